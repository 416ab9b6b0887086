"""What Theorem 4 guarantees for one parameter set of the vehicle: its hypotheses with
their margins, the constants, and the bounds (47), (49), (50) as numbers.

Hypotheses (each with a margin: positive means it holds, by how much):
- (14) A_pvc Hurwitz: margin = -(spectral abscissa of A_pvc); also the Hurwitz minors;
- (16) the solution P of A^T P + P A = -I positive definite: margin = lambda_min(P);
- (22a) N2 > 0: margin = N2; with the ranges of sigma (at the active delta and at the
  best delta) and of delta (at the active sigma) for which N2 stays positive;
- (3), (5) relative degree r and the pitch domain |x2| < x2_max where L_g L_f^{r-1} h != 0.

The input gain k of (61c) cancels: (21) divides by u_d = L_g L_f^2 h = -c k cos x2, so the
error dynamics (34b) and every constant and bound here (P, Phi_xi, m11, N2, omega, r, (47),
(49)) are the same for every k; what k changes is the command, u ~ 1/k (`command_scale`). A
design with a smaller k has the same screen of constants and a larger actuator demand
(`INPUT_GAIN_CANCELS` says so in words, for the audit).

Units: time in s; e1 in m; e_bar = (e1, sigma e2, sigma^2 e3) is measured in m (its
norm is the radius of B_r); sup|theta| is in the units of the disturbance of (61c).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from analysis.params import Params, paper
from analysis.symbolic import bounds
from analysis.symbolic.constants import VehicleConstants, vehicle_constants
from analysis.symbolic.lie import relative_degree
from analysis.symbolic.lyapunov import companion_eigenvalues, hurwitz_minors
from analysis.symbolic.model import exact, vehicle

INPUT_GAIN_CANCELS = ("independent of (61c)'s input gain k, which cancels in (21); the command "
                      "scales as 1/k")


@dataclass(frozen=True)
class Hypothesis:
    """One hypothesis of Theorem 4: name, whether it holds, its margin and what it means."""
    name: str
    label: str
    holds: bool
    margin: float | None   # None: the quantity does not exist for these parameters
    detail: str


@dataclass(frozen=True)
class Design:
    """Theorem 4 for one parameter set (see the module docstring for the margins' signs).

    Quantities that do not exist for these parameters (P indefinite, N2 <= 0) are None.
    """
    gains: tuple[float, ...]
    sigma: float
    delta: float | None                # None: (16) has no unique solution, so no delta rule applies
    delta_rule: str
    disturbance_bound: float
    hurwitz_minors: tuple[float, ...]
    spectral_abscissa: float           # max Re eig(A_pvc); poles of (34b) are eig / sigma
    fastest_pole: float                # max |eig(A_pvc)| / sigma [1/s]
    lam_min: float | None
    lam_max: float | None
    relative_degree: int | None
    pitch_domain: float | None         # |x2| < pitch_domain [rad] where u_d != 0; None: everywhere
    input_gain: float                  # k of (61c): cancels in every constant below (module docstring)
    command_scale: float               # (the paper's k) / k: the command's size against the paper's
    N1: float
    m11: float | None
    N2: float | None
    omega1: float | None
    omega2: float | None
    sigma_max_at_delta: float | None   # N2 > 0 at the active delta iff sigma < this
    sigma_max_best_delta: float | None  # N2 > 0 for some delta iff sigma < this
    delta_interval: tuple[float, float] | None  # N2 > 0 at the active sigma iff delta inside

    # -- hypotheses ---------------------------------------------------------------
    @property
    def hurwitz(self) -> bool:
        return all(m > 0 for m in self.hurwitz_minors)

    @property
    def p_positive_definite(self) -> bool:
        return self.lam_min is not None and self.lam_min > 0

    @property
    def n2_positive(self) -> bool:
        return self.p_positive_definite and self.N2 is not None and self.N2 > 0

    @property
    def condition_number(self) -> float | None:
        return self.lam_max / self.lam_min if self.p_positive_definite else None

    def hypotheses(self) -> tuple[Hypothesis, ...]:
        minors = ", ".join(f"{m:.4g}" for m in self.hurwitz_minors)
        h = [Hypothesis("hurwitz", "(14) A_pvc Hurwitz", self.hurwitz, -self.spectral_abscissa,
                        f"spectral abscissa {self.spectral_abscissa:.4g}, the rightmost pole of (34b) at "
                        f"Re = {self.spectral_abscissa / self.sigma:.4g} 1/s; Hurwitz minors [{minors}]")]
        h.append(Hypothesis("lyapunov_pd", "(16) P positive definite", self.p_positive_definite,
                            self.lam_min,
                            (f"lambda_min(P) = {self.lam_min:.4g}" + (
                                f", condition number {self.condition_number:.4g}"
                                if self.p_positive_definite else ""))
                            if self.lam_min is not None else "(16) has no unique solution"))
        if self.p_positive_definite:   # N2 of (22a) is defined only for a positive definite P
            h.append(Hypothesis("n2_positive", "(22a) N2 > 0", self.N2 > 0, self.N2,
                                f"N2 = {self.N2:.4g} at delta = {self.delta:.4g}"))
        return tuple(h)

    def failing(self, *names: str) -> tuple[Hypothesis, ...]:
        """The hypotheses among `names` (all if none given) that fail."""
        return tuple(h for h in self.hypotheses() if not h.holds and (not names or h.name in names))

    @property
    def applies(self) -> bool:
        return not self.failing()

    # -- guaranteed constants and bounds (None unless the theorem applies) --------
    @property
    def r(self) -> float | None:
        """r = sqrt(N1/N2) [m] (0 without disturbance: B_r is the origin)."""
        return math.sqrt(self.N1 / self.N2) if self.applies else None

    def alpha_star(self, radius: float) -> float | None:
        """Corrected rate (N2 - N1/R^2)/omega2 [1/s] of V outside B_R; N2/omega2 when N1 = 0."""
        if not self.applies:
            return None
        if self.N1 == 0:
            return self.N2 / self.omega2
        return (self.N2 - self.N1 / radius**2) / self.omega2 if radius > 0 else None

    @property
    def gain_47(self) -> float | None:
        """sqrt(omega2 / (2 N2 sigma delta lambda_min)): (47)'s gain on sup|theta|."""
        if not self.applies:
            return None
        return math.sqrt(self.omega2 / (2 * self.N2 * self.sigma * self.delta * self.lam_min))

    @property
    def ultimate_e1_47(self) -> float | None:
        """(47)'s disturbance term: the ultimate bound on |e1| [m]."""
        return None if self.gain_47 is None else self.gain_47 * self.disturbance_bound

    @property
    def decay_47(self) -> float | None:
        """(47)'s exponential rate N2 / (2 omega2) [1/s]."""
        return self.N2 / (2 * self.omega2) if self.applies else None

    @property
    def mean_square_49(self) -> float | None:
        """(49) divided by t, t -> oo, with |theta| <= sup|theta|: mean of e1^2 <= D^2/(2 N2) [m^2]."""
        return self.disturbance_bound**2 / (2 * self.N2) if self.applies else None

    @property
    def attractor_radius(self) -> float | None:
        """(50) gives the invariant attracting set {V <= omega2 r^2}, inside the ball of
        radius r sqrt(omega2/omega1) [m] (claim proof-50-51)."""
        return self.r * math.sqrt(self.omega2 / self.omega1) if self.applies else None


def _sigma_limits(k: VehicleConstants, sigma, depth_coef) -> tuple[float | None, float]:
    """sigma below which N2 > 0: at the active delta, and for the best delta (exact).

    ||Phi_xi|| = |c| sigma^3 on the domain (sup at x2 = 0), so m11 = delta - (2 delta c
    sigma^3 ||P||)^2 - 1/4 > 0 iff sigma^6 < (delta - 1/4) / (2 delta c ||P||)^2, and
    max_delta m11 > 0 iff 2 c sigma^3 ||P|| < 1.
    """
    c = k.phi_xi_sup / exact(sigma) ** 3
    p = sp.Rational(k.p_norm)
    delta = sp.Rational(k.delta)
    at = (((delta - sp.Rational(1, 4)) / (2 * delta * c * p) ** 2) ** sp.Rational(1, 6)
          if delta > sp.Rational(1, 4) else None)
    best = (1 / (2 * c * p)) ** sp.Rational(1, 3)
    return (None if at is None else float(at)), float(best)


def _delta_interval(k: VehicleConstants) -> tuple[float, float] | None:
    """The open interval of delta with m11(delta) > 0 at the active sigma, or None."""
    q = (2 * k.phi_xi_sup * sp.Rational(k.p_norm)) ** 2      # m11 = delta - q delta^2 - 1/4
    disc = 1 - q
    if disc <= 0:
        return None
    return (float((1 - sp.sqrt(disc)) / (2 * q)), float((1 + sp.sqrt(disc)) / (2 * q)))


def _pitch_domain(params: Params) -> tuple[int | None, float | None]:
    """(relative degree, smallest |x2| > 0 where L_g L_f^{r-1} h vanishes; None: nowhere)."""
    return _pitch_domain_of(vehicle(params))


@functools.lru_cache(maxsize=64)
def _pitch_domain_of(system) -> tuple[int | None, float | None]:
    rd = relative_degree(system)
    if rd.r is None:
        return None, None
    zeros = sp.solveset(rd.decoupling, system.states[1], sp.Interval(0, sp.pi))
    if zeros == sp.EmptySet:
        return rd.r, None
    if not isinstance(zeros, sp.FiniteSet):
        return rd.r, 0.0
    return rd.r, float(min(zeros, key=float))


@functools.lru_cache(maxsize=16)
def theorem4_design(params: Params) -> Design:
    """Theorem 4's hypotheses, constants and bounds for the vehicle with `params` (frozen
    values of frozen parameters, remembered: the claims of a run, the audit's summary and a
    design candidate's judge ask for the same parameters' design)."""
    gains = [exact(n) for n in params.controller.gains]
    minors = tuple(float(m) for m in hurwitz_minors(gains))
    eig = np.array(companion_eigenvalues(params.controller.gains))   # exact roots: repeated ones too
    sigma = params.controller.sigma
    r, pitch = _pitch_domain(params)
    n1 = float(bounds.n1(exact(params.disturbance.bound)))
    common = dict(gains=tuple(params.controller.gains), sigma=sigma,
                  disturbance_bound=params.disturbance.bound, hurwitz_minors=minors,
                  spectral_abscissa=float(eig.real.max()),
                  fastest_pole=float(np.abs(eig).max() / sigma),
                  relative_degree=r, pitch_domain=pitch, N1=n1,
                  input_gain=params.model.input_gain,
                  command_scale=abs(paper().model.input_gain / params.model.input_gain))
    try:
        k = vehicle_constants(params)
    except ValueError:   # (16) has no unique solution (eigenvalues of A_pvc summing to 0)
        return Design(**common, delta=None, delta_rule=str(params.proof.delta),
                      lam_min=None, lam_max=None, m11=None, N2=None, omega1=None, omega2=None,
                      sigma_max_at_delta=None, sigma_max_best_delta=None, delta_interval=None)
    at, best = _sigma_limits(k, sigma, params.model.depth_coef)
    return Design(**common, delta=k.delta, delta_rule=k.delta_rule, lam_min=k.lam_min,
                  lam_max=k.lam_max, m11=k.m11, N2=k.N2, omega1=k.omega1, omega2=k.omega2,
                  sigma_max_at_delta=at, sigma_max_best_delta=best,
                  delta_interval=_delta_interval(k))
