"""The data and the exact re-verification of a linear law's saturated-region certificate
(analysis.certify.saturated_linear): the problem in exact rationals, the bounds on the set
recomputed from P itself, and the checks in rational arithmetic (the S-procedure matrix and
the quadratic forms of analysis.certify.saturated_verify, PSD by exact LDL^T), so nothing of
the solver is trusted but the six rationals (P, G, T, lambda, mu_B, mu_N).

Conventions of (61) as the suite integrates it (analysis.practice.baseline_sim): x1' =
-c sin x2, x2' = x3, x3' = x3 / a + sin x2 / b + k u + d, with (c, a, b, k) the model's and
the true input gain kappa k. The law u = u_ref(t) - K x~, x~ = x - x_ref(t), with x_ref =
(y_t, -y_t' / c, -y_t'' / c) and u_ref = (-y_t''' / c - x3_ref / a - x2_ref / b) / k: x_ref
solves the model's linearisation x' = A x + B k u exactly under u_ref (B = (0, 0, 1)').
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from analysis.certify.problem import PI_LOWER, exact, sqrt_lower, sqrt_upper
from analysis.certify.region import rational
from analysis.certify.saturated_verify import quad, sector_matrix
from analysis.certify.verify import Matrix, inverse
from analysis.params import Params
from analysis.systems.sos import ldl_psd

B = (Fraction(0), Fraction(0), Fraction(1))


def as_fraction(v) -> Fraction:
    """A gain (float, int, Fraction or sympy Rational) as the exact Fraction of its value."""
    r = sp.Rational(v) if not isinstance(v, Fraction) else v
    return r if isinstance(r, Fraction) else Fraction(int(r.p), int(r.q))


@dataclass(frozen=True)
class LinearProblem:
    """The exact data: K (u = u_ref - K x~), the model (c, a, b, k), the gain ratios kappa,
    the limit [rad, rounded down], the disturbance bound d_bar (sup |d_q|), bounds of
    max_t |u_ref(t)| from below and above (`uref_lo`, `uref_hi`), x2r = max_t |x2_ref(t)|
    (|A w / c|), the level start's (x~2(0), x~3(0)) = (A w / c, 0), and the B-channel bound
    W_B = d_bar + max|kappa - 1| |k| uref_hi of w_B = (kappa - 1) k u_ref + d."""
    K: tuple[Fraction, Fraction, Fraction]
    model: tuple[Fraction, Fraction, Fraction, Fraction]
    kappas: tuple[Fraction, ...]
    limit: Fraction
    d_bar: Fraction
    uref_lo: Fraction
    uref_hi: Fraction
    x2r: Fraction
    start_offset: tuple[Fraction, Fraction]
    W_B: Fraction

    @property
    def N(self) -> tuple[Fraction, Fraction, Fraction]:
        """The direction of the nonlinear term (sin x2 - x2) (-c, 0, 1/b)' (not along B)."""
        c, _, b, _ = self.model
        return (-c, Fraction(0), 1 / b)

    def A(self, kappa: Fraction) -> list[list[Fraction]]:
        """A - kappa k B K: the linearised error loop at gain ratio kappa."""
        c, a, b, k = self.model
        return [[Fraction(0), -c, Fraction(0)], [Fraction(0), Fraction(0), Fraction(1)],
                [-kappa * k * self.K[0], 1 / b - kappa * k * self.K[1], 1 / a - kappa * k * self.K[2]]]


def linear_problem(params: Params, K, actuator_limit_deg: float,
                   gain_ratio: tuple[float, float] = (1.0, 1.0)) -> LinearProblem:
    m = params.model
    c, a, b, k = (exact(v) for v in (m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain))
    amp, w = exact(params.reference.amplitude), exact(params.reference.frequency)
    # u_ref = (A w / (c k)) ((w^2 + 1/b) cos wt - (w / a) sin wt): its amplitude, squared
    u2 = (amp * w / (c * k)) ** 2 * ((w * w + 1 / b) ** 2 + (w / a) ** 2)
    kappas = tuple(sorted({rational(v) for v in gain_ratio}))
    d_bar = exact(params.disturbance.bound)
    hi = sqrt_upper(u2)
    worst = max(abs(kp - 1) for kp in kappas)
    return LinearProblem(tuple(as_fraction(v) for v in K), (c, a, b, k), kappas,
                         exact(actuator_limit_deg) * PI_LOWER / 180, d_bar, sqrt_lower(u2), hi,
                         abs(amp * w / c), (amp * w / c, Fraction(0)), d_bar + worst * abs(k) * hi)


@dataclass(frozen=True)
class LinearBounds:
    """Bounds on E = {x~' P x~ <= 1} (exact): e2 >= max|x~2|, X2 >= max|x2| (for every t),
    eta >= |sin x2 - x2| (<= X2^3 / 6), beta = limit - uref_hi (the room the sector
    condition leaves the feedback), W_B the B-channel bound."""
    e2: Fraction
    X2: Fraction
    eta: Fraction
    beta: Fraction
    W_B: Fraction


def linear_bounds(Q: Matrix, lp: LinearProblem) -> LinearBounds:
    e2 = sqrt_upper(Q[1][1])
    X2 = e2 + lp.x2r
    return LinearBounds(e2, X2, X2**3 / 6, lp.limit - lp.uref_hi, lp.W_B)


def channels(lp: LinearProblem, mu_b: Fraction, mu_n: Fraction):
    """The disturbance channels of the S-procedure: B (dropped when W_B = 0) and N."""
    return (((B, mu_b),) if lp.W_B > 0 else ()) + ((lp.N, mu_n),)


@dataclass(frozen=True)
class LinearVerification:
    """The exact checks: P > 0; T, lambda > 0, mu >= 0; beta > 0 and the sector condition
    (K + G) P^-1 (K + G)' <= beta^2; the channel budget mu_B W_B^2 + mu_N eta^2 <= lambda;
    the S-procedure matrix <= 0 at every kappa. `ultimate` = (mu_B W_B^2 + mu_N eta^2) /
    lambda: V tends to at most that level (<= 1)."""
    p_positive_definite: bool
    multipliers_positive: bool
    beta_positive: bool
    sector: bool
    sector_margin: Fraction | None
    budget: bool
    invariance: tuple[bool, ...]
    bounds: LinearBounds | None
    ultimate: Fraction | None

    @property
    def ok(self) -> bool:
        return (self.p_positive_definite and self.multipliers_positive and self.beta_positive
                and self.sector and self.budget and bool(self.invariance) and all(self.invariance))

    def failures(self) -> list[str]:
        out = []
        if not self.p_positive_definite:
            out.append("P is not positive definite (exact LDL)")
        if not self.multipliers_positive:
            out.append("T or lambda is not positive, or a channel multiplier is negative")
        if not self.beta_positive:
            out.append("the reference's feedforward u_ref alone reaches the limit (beta <= 0)")
        if self.beta_positive and not self.sector:
            out.append("|u - G x~| can exceed the limit on the set (sector condition)")
        if not self.budget:
            out.append("the channel multipliers exceed lambda: mu_B W_B^2 + mu_N eta^2 > lambda")
        if not all(self.invariance):
            out.append("the S-procedure matrix is not negative semidefinite in exact arithmetic "
                       "at kappa index " + ", ".join(str(i) for i, ok in enumerate(self.invariance)
                                                     if not ok))
        return out


def verify_linear(P: Matrix, G, T: Fraction, lam: Fraction, mu_b: Fraction, mu_n: Fraction,
                  lp: LinearProblem) -> LinearVerification:
    """Re-verify (P, G, T, lambda, mu_B, mu_N) exactly for `lp`."""
    psd, piv = ldl_psd([list(r) for r in P])
    pd = bool(psd and piv is not None and piv > 0)
    mult = bool(T > 0 and lam > 0 and mu_b >= 0 and mu_n >= 0)
    if not pd or not mult:
        return LinearVerification(pd, mult, False, False, None, False, (False,), None, None)
    Q = inverse(P)
    bd = linear_bounds(Q, lp)
    beta_ok = bd.beta > 0
    margin = bd.beta**2 - quad([lp.K[i] + G[i] for i in range(3)], Q) if beta_ok else None
    load = (mu_b * lp.W_B**2 if lp.W_B > 0 else Fraction(0)) + mu_n * bd.eta**2
    inv = tuple(bool(ldl_psd([[-v for v in r] for r in sector_matrix(
        P, lp.A(kp), tuple(-kp * lp.model[3] * v for v in B), G, T, lam,
        channels(lp, mu_b, mu_n))])[0]) for kp in lp.kappas)
    return LinearVerification(pd, mult, beta_ok, bool(beta_ok and margin >= 0), margin,
                              load <= lam, inv, bd, load / lam)


def hurwitz(lp: LinearProblem, kappa: Fraction) -> tuple[bool, tuple[Fraction, ...]]:
    """Exact Routh-Hurwitz of A - kappa k B K: s^3 + a2 s^2 + a1 s + a0 is Hurwitz iff
    a2 > 0, a0 > 0 and a2 a1 > a0; returns (verdict, (a2, a1, a0))."""
    M = lp.A(kappa)
    tr = M[0][0] + M[1][1] + M[2][2]
    minors = sum((M[i][i] * M[j][j] - M[i][j] * M[j][i] for i, j in ((0, 1), (0, 2), (1, 2))),
                 Fraction(0))
    det = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
           - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
           + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))
    a2, a1, a0 = -tr, minors, -det
    return bool(a2 > 0 and a0 > 0 and a2 * a1 > a0), (a2, a1, a0)


def binds(Q: Matrix, lp: LinearProblem) -> bool:
    """True when some (t, x~) of the set certainly commands |u| > limit: x~ ranges over a
    set symmetric about 0 for every t, so max |u_ref(t) - K x~| = max|u_ref| + sqrt(K Q K')."""
    return lp.uref_lo + sqrt_lower(quad(lp.K, Q)) > lp.limit
