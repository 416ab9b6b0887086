"""Exact re-verification of a saturated-region certificate (P, G, T, lambda): the checks
of analysis.certify.saturated's docstring in rational arithmetic (Fractions; PSD by the exact
LDL^T of analysis.systems.sos), with every bound on the set recomputed from P itself, so
nothing of the solver is trusted but the four rationals. `sector_matrix` and `quad` are the
exact pieces shared with the linear-law certificate (analysis.certify.saturated_linear)."""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from analysis.certify.problem import RegionProblem, region_problem, sqrt_lower, sqrt_upper
from analysis.certify.region import rational
from analysis.certify.verify import Matrix, _mul, _t, inverse
from analysis.params import Params
from analysis.systems.sos import ldl_psd


@dataclass(frozen=True)
class SaturatedProblem:
    """The data of the saturated certificate, exact: the unsaturated problem (gains,
    sigma, model, reference bounds, w_bar, pitch slab, level start), the actuator limit
    [rad, rounded down] and the input-gain ratios kappa covered (true / model)."""
    base: RegionProblem
    limit: Fraction
    kappas: tuple[Fraction, ...]


def saturated_problem(params: Params, actuator_limit_deg: float,
                      gain_ratio: tuple[float, float] = (1.0, 1.0)) -> SaturatedProblem:
    base = region_problem(params, actuator_limit=actuator_limit_deg)
    lo, hi = (rational(v) for v in gain_ratio)
    return SaturatedProblem(base, base.actuator_limit, tuple(sorted({lo, hi})))


@dataclass(frozen=True)
class SetBounds:
    """Bounds on the set E (exact): e_bar2, e_bar3 extents, S >= |sin x2|, C <= cos x2,
    X3 >= |x3|, R >= |rho|, nu_max <= L, beta = nu_max - R, W the channel bound."""
    e2: Fraction
    e3: Fraction
    S: Fraction
    C: Fraction
    X3: Fraction
    R: Fraction
    nu_max: Fraction
    beta: Fraction
    W: Fraction


def set_bounds(Q: Matrix, sp_: SaturatedProblem) -> SetBounds | None:
    """The bounds of the module docstring on {e' Q^-1 e <= 1}, or None when the set
    reaches |x2| = pi/2 (no cos bound)."""
    pr = sp_.base
    s = pr.sigma
    c, a, b, k = (abs(v) for v in pr.model)
    r1, r2, r3 = pr.ref_rate
    e2, e3 = sqrt_upper(Q[1][1]), sqrt_upper(Q[2][2])
    S = (r1 + e2 / s) / c
    if S >= 1:
        return None
    C = sqrt_lower(1 - S * S)
    if C <= 0:
        return None
    X3 = (r2 + e3 / s**2) / (c * C)
    R = s**3 * (r3 + c * X3 * X3 * S + c * (X3 / a + S / b))
    nu_max = s**3 * c * k * C * sp_.limit
    worst = max(abs(kp - 1) for kp in sp_.kappas)
    return SetBounds(e2, e3, S, C, X3, R, nu_max, nu_max - R, pr.w_bar + worst * R)


def sector_matrix(P: Matrix, A, psi_dir, G, T: Fraction, lam: Fraction,
                  channels=()) -> list[list[Fraction]]:
    """The generalized-sector S-procedure matrix of a loop x' = A x + psi_dir psi + sum v_i w_i,
    exact, in the order (x, psi, w_1, ...):

        [[A'P + PA + lam P, P psi_dir + G'T, P v_1, ...],
         [.,                -2 T,            0,     ...],
         [.,                0,               -mu_1, ...], ...]

    channels : (v_i, mu_i), a direction (3,) and its multiplier. <= 0 gives, wherever the
    sector condition psi (psi - G x) <= 0 holds, V' <= -lam V + sum mu_i w_i^2."""
    ap = _mul(_t(A), P)
    m = [[ap[i][j] + ap[j][i] + lam * P[i][j] for j in range(3)] for i in range(3)]
    col = [sum((P[i][j] * psi_dir[j] for j in range(3)), Fraction(0)) + G[i] * T for i in range(3)]
    rows = [m[i] + [col[i]] for i in range(3)] + [col + [-2 * T]]
    for v, mu in channels:
        pv = [sum((P[i][j] * v[j] for j in range(3)), Fraction(0)) for i in range(3)]
        rows = [r + [pv[i] if i < 3 else Fraction(0)] for i, r in enumerate(rows)]
        rows.append(pv + [Fraction(0)] * (len(rows) - 3) + [-mu])
    return rows


def quad(v, Q: Matrix) -> Fraction:
    """v Q v' for a row v (3,), exact."""
    return sum((v[i] * Q[i][j] * v[j] for i in range(3) for j in range(3)), Fraction(0))


def invariance_matrix(P: Matrix, G, T: Fraction, lam: Fraction, W: Fraction, kappa: Fraction,
                      gains) -> list[list[Fraction]]:
    """M_kappa of the module docstring (5 x 5, or 4 x 4 when W = 0), exact."""
    n = gains
    A = [[Fraction(0), Fraction(1), Fraction(0)], [Fraction(0), Fraction(0), Fraction(1)],
         [-kappa * n[0], -kappa * n[1], -kappa * n[2]]]
    B = (Fraction(0), Fraction(0), Fraction(1))
    channels = () if W == 0 else ((B, lam / W**2),)
    return sector_matrix(P, A, tuple(-kappa * v for v in B), G, T, lam, channels)


@dataclass(frozen=True)
class SaturatedVerification:
    """The exact checks, each with its margin: P > 0; the set inside the pitch domain;
    beta > 0 and the sector condition (n + G) P^-1 (n + G)' <= beta^2; M_kappa <= 0 at
    every kappa of the problem; T > 0, lambda > 0."""
    p_positive_definite: bool
    pitch_contained: bool
    beta_positive: bool
    sector: bool
    sector_margin: Fraction | None
    invariance: tuple[bool, ...]
    bounds: SetBounds | None

    @property
    def ok(self) -> bool:
        return (self.p_positive_definite and self.pitch_contained and self.beta_positive
                and self.sector and all(self.invariance) and bool(self.invariance))

    def failures(self) -> list[str]:
        out = []
        if not self.p_positive_definite:
            out.append("P is not positive definite (exact LDL)")
        if not self.pitch_contained:
            out.append("the set leaves the pitch domain")
        if not self.beta_positive:
            out.append("the nonlinear terms alone reach the limit on the set (beta <= 0)")
        if not self.sector:
            out.append("|nu - G e_bar| can exceed the least saturation level on the set")
        if not all(self.invariance):
            out.append("M_kappa is not negative semidefinite in exact arithmetic at kappa index "
                       + ", ".join(str(i) for i, ok in enumerate(self.invariance) if not ok))
        return out


def verify_saturated(P: Matrix, G, T: Fraction, lam: Fraction,
                     sp_: SaturatedProblem) -> SaturatedVerification:
    """Re-verify (P, G, T, lambda) exactly for `sp_`; nothing from the solver is trusted."""
    psd, piv = ldl_psd([list(r) for r in P])
    pd = bool(psd and piv is not None and piv > 0)
    if not pd or T <= 0 or lam <= 0:
        return SaturatedVerification(pd, False, False, False, None, (False,), None)
    Q = inverse(P)
    pr = sp_.base
    contained = bool(pr.slab > 0 and Q[1][1] <= pr.slab**2)
    bounds = set_bounds(Q, sp_) if contained else None
    if bounds is None:
        return SaturatedVerification(pd, False, False, False, None, (False,), None)
    ng = [pr.gains[i] + G[i] for i in range(3)]
    beta_ok = bounds.beta > 0
    margin = bounds.beta**2 - quad(ng, Q) if beta_ok else None
    sector = bool(beta_ok and margin >= 0)
    inv = tuple(bool(ldl_psd([[-v for v in r] for r in
                              invariance_matrix(P, G, T, lam, bounds.W, kp, pr.gains)])[0])
                for kp in sp_.kappas)
    return SaturatedVerification(pd, contained, beta_ok, sector, margin, inv, bounds)
