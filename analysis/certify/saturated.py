"""A certified region of (21) with the stern-plane limit *binding*: the generalized sector
condition for the dead-zone (Tarbouriech, Garcia, Gomes da Silva and Queinnec, "Stability
and Stabilization of Linear Systems with Saturating Actuators", 2011, Lemma 1.6; Hu and
Lin, "Control Systems with Actuator Saturation", 2001), on the error dynamics (34b).

The loop. With u of (21) clipped to |u| <= u_max and a true input gain kappa times the
model's (plant otherwise as the model), in e_bar (11) on |x2| < pi/2:

    sigma e_bar' = A_k e_bar - kappa B psi(nu) + B ((kappa - 1) rho + w),

A_k = A_0 - kappa B n (A_0 the shift matrix, A_1 = A_pvc of (14)); nu = sigma^3 g u =
-n . e_bar + rho the scaled command, g = L_g L_f^2 h = -c k cos x2 (64b),
rho = sigma^3 (y_t''' - L_f^3 h) (64c) (the nonlinear terms: x3^2 sin x2, cos x2 (x3/a +
sin x2/b)), psi(nu) = nu - sat_L(nu) the dead-zone at the state-dependent level
L = sigma^3 |c k cos x2| u_max, and w = -sigma^3 c cos(x2) theta of (22d), |w| <= w_bar.

The sector condition: if |nu - G e_bar| <= L then psi (psi - G e_bar) <= 0 (Lemma 1.6;
it holds for every L' >= L too, so the least level nu_max on the set is enough). On an
ellipsoid E = {e' P e <= 1} the nonlinear terms are bounded as the unsaturated
certificate bounds them (analysis.certify.verify.actuator_bound): |sin x2| <= S,
cos x2 >= C, |x3| <= X3, hence |rho| <= R and L >= nu_max = sigma^3 |c k| C u_max, and
|nu - G e| <= sqrt((n + G) P^-1 (n + G)') + R; requiring that <= nu_max makes the sector
condition hold on E. Then, with T > 0 and lambda > 0, the matrix

    M_k = [[A_k' P + P A_k + lambda P, -kappa P B + G' T, P B],
           [.,                         -2 T,              0  ],
           [.,                         0,         -lambda / W^2]]  <= 0

at both ends of the gain range (M is affine in kappa) gives, on E, for every
|(kappa - 1) rho + w| <= W = w_bar + max|kappa - 1| R:
sigma V' <= -lambda (V - ((kappa - 1) rho + w)^2 / W^2) - 2 T psi (G e - psi) <= -lambda (V - 1),
so E is invariant for every admissible disturbance and gain ratio, and without them
(W = 0) V decays as exp(-lambda t / sigma): convergence to the reference while the limit
binds. What it does not cover: the rate limit, sampling and noise (the Monte Carlo of
analysis.design has them).

The SDP (cvxpy + clarabel) is solved in Q = P^-1, S = T^-1, Y = G Q (the congruence
diag(Q, S, 1)) for fixed multiplier and budgets of pitch and pitch rate; the rounded
(P, G, T, lambda) is re-verified in exact rational arithmetic with bounds recomputed from
the certificate itself (`verify_saturated`), else the result is inconclusive with the
reason (the checks: analysis.certify.saturated_verify). The objective is the one of analysis.certify.lmi: the length of the level-start
segment inside E.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from fractions import Fraction

import cvxpy as cp
import numpy as np
import sympy as sp

from analysis.certify._resolve import Resolver, assign
from analysis.certify.lmi import segment_inside
from analysis.certify.problem import sqrt_lower
from analysis.certify.region import _inward, level_start_interval, rational
from analysis.certify.saturated_verify import (SaturatedProblem, SaturatedVerification, SetBounds,
                                               invariance_matrix, saturated_problem, set_bounds,
                                               verify_saturated)
from analysis.certify.verify import Matrix, inverse
from analysis.params import Params
from analysis.symbolic.lyapunov import hurwitz_minors

# Budgets the SDP is solved for (chosen): the pitch [deg] and pitch rate [rad/s] the set
# may reach; the exact check recomputes every bound from the certificate, so a budget only
# steers the search. Wider budgets give a larger set but larger nonlinear terms R.
PITCH_BUDGETS_DEG = (20.0, 10.0, 5.0)
RATE_BUDGETS = (0.5, 0.15, 0.05)
MULTIPLIERS = 7          # geometric grid of lambda on (0, 2 alpha)
MARGIN = 1e-9            # strict margin of the LMI (see analysis.certify.lmi.MARGIN)
RELATIVE_MARGINS = (1e-7, 1e-5, 1e-3)   # re-solve margins x trace(Q) when rounding breaks it
BACKOFF = 1e-6           # relative back-off of the budget constraints (clarabel's 1e-8)


class LevelCertificate:
    """What a certified set with the limit binding says of the level starts, from the
    `status` and `depth_interval` fields of SaturatedRegion and LinearSaturatedRegion."""

    @property
    def verified(self) -> bool:
        return self.status == "verified"

    @property
    def width(self) -> float:
        """Length of the certified level-start interval [m] (0 when none)."""
        if not self.verified or self.depth_interval is None:
            return 0.0
        return self.depth_interval[1] - self.depth_interval[0]


@dataclass(frozen=True)
class SaturatedRegion(LevelCertificate):
    """The certified invariant set {e' P e <= 1} with the limit binding (or why not).

    status : "verified", "empty" (a necessary condition fails: no set of this kind can
        exist, `reason` says which) or "inconclusive" (no certificate found or it did not
        survive the exact check, `reason` says which)
    depth_interval : level starts (x2 = x3 = 0 at t = 0) inside the set [m], inward-rounded,
        None when the set misses the level-start line
    start : the line the set was maximised along: "level" (the level starts) or, when no
        set through them is found, "reference" (e_bar2 = e_bar3 = 0); reason then says
        whether any level start lies inside
    limit_binds : whether the set reaches states where |u| of (21) exceeds the limit (the
        sector condition is then doing work: |n . e_bar| can exceed nu_max - R)
    """
    status: str
    reason: str
    problem: SaturatedProblem
    P: Matrix | None = None
    G: tuple[Fraction, ...] | None = None
    T: Fraction | None = None
    multiplier: Fraction | None = None
    depth_interval: tuple[float, float] | None = None
    limit_binds: bool | None = None
    verification: SaturatedVerification | None = None
    budgets: tuple[float, float] | None = None
    solves: int = 0
    start: str = "level"


    def to_json(self) -> dict:
        q = lambda f: None if f is None else str(f)  # noqa: E731
        return {"status": self.status, "reason": self.reason,
                "P": None if self.P is None else [[q(v) for v in r] for r in self.P],
                "G": None if self.G is None else [q(v) for v in self.G], "T": q(self.T),
                "multiplier": q(self.multiplier), "depth_interval": self.depth_interval,
                "limit_binds": self.limit_binds, "budgets": self.budgets,
                "gain_ratios": [str(k) for k in self.problem.kappas],
                "limit_rad": str(self.problem.limit), "solves": self.solves, "start": self.start}


class _Sdp:
    """The SDP of the module docstring for one problem and one start line, compiled once
    (cvxpy parameters: the multiplier, the corner -lambda / W^2, beta^2 and the budgets),
    so the search over budgets and multipliers re-solves without re-compiling."""

    def __init__(self, sp_: SaturatedProblem, offset):
        n = np.array([float(v) for v in sp_.base.gains])
        self.Q = Q = cp.Variable((3, 3), PSD=True)
        self.Y = Y = cp.Variable((1, 3))
        self.S = Sv = cp.Variable(nonneg=True)
        lo, hi = cp.Variable(), cp.Variable()
        self.lam, self.corner = cp.Parameter(nonneg=True), cp.Parameter(nonpos=True)
        self.beta2, self.s2, self.e3 = (cp.Parameter(nonneg=True) for _ in range(3))
        self.margin = cp.Parameter(nonneg=True)
        B = np.array([[0.0], [0.0], [1.0]])
        shift = np.array([[0, 1, 0], [0, 0, 1], [0, 0, 0]], float)
        self.with_w = sp_.base.w_bar > 0 or any(k != 1 for k in sp_.kappas)
        cons = []
        for kp in (float(k) for k in sp_.kappas):
            A = shift - kp * B @ n[None, :]
            top = Q @ A.T + A @ Q + self.lam * Q
            col = -kp * B * Sv + Y.T
            mid = cp.reshape(-2 * Sv, (1, 1), order="F")
            if self.with_w:
                M = cp.bmat([[top, col, B], [col.T, mid, np.zeros((1, 1))],
                             [B.T, np.zeros((1, 1)), cp.reshape(self.corner, (1, 1), order="F")]])
            else:
                M = cp.bmat([[top, col], [col.T, mid]])
            cons.append(0.5 * (M + M.T) << -self.margin * np.eye(M.shape[0]))
        v = n[None, :] @ Q + Y
        cons += [cp.bmat([[cp.reshape(self.beta2, (1, 1), order="F"), v], [v.T, Q]]) >> 0,
                 Q[1, 1] <= self.s2, Q[2, 2] <= self.e3, hi >= lo, Sv >= 1e-9]
        cons += segment_inside(Q, lo, hi, offset)
        self.lo, self.hi = lo, hi
        self.problem = cp.Problem(cp.Maximize(hi - lo), cons)
        self.resolve = Resolver(self.problem)

    def __call__(self, lam: float, budget, margin: float = MARGIN):
        """(width, Q, Y, S) at multiplier lam for budget (slab^2, e3, bounds), or None."""
        s2, e3b, bound = budget
        W = float(bound.W)
        for param, value in ((self.margin, margin), (self.lam, lam),
                             (self.corner, -lam / W**2 if W > 0 else 0.0),
                             (self.beta2, float(bound.beta) ** 2 * (1 - BACKOFF)),
                             (self.s2, s2 * (1 - BACKOFF)), (self.e3, e3b**2 * (1 - BACKOFF))):
            assign(param, value)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            out = self.resolve()
        if out.status != "optimal" or self.Q.value is None:
            return None
        Qv = 0.5 * (self.Q.value + self.Q.value.T)
        return float(self.hi.value - self.lo.value), Qv, self.Y.value.reshape(3), float(self.S.value)


def _budget_bounds(sp_: SaturatedProblem, pitch: float, rate: float):
    """(slab^2, e_bar3 budget, bounds) for a pitch [rad] and pitch-rate [rad/s] budget, or None."""
    pr = sp_.base
    s, c = float(pr.sigma), abs(float(pr.model[0]))
    slab = min(s * (c * math.sin(pitch) - float(pr.ref_rate[0])), float(pr.slab))
    e3b = s**2 * (c * math.cos(pitch) * rate - float(pr.ref_rate[1]))
    if slab <= 0 or e3b <= 0:
        return None
    Qb = ((Fraction(0),) * 3, (Fraction(0), rational(slab**2), Fraction(0)),
          (Fraction(0), Fraction(0), rational(e3b**2)))
    bound = set_bounds(Qb, sp_)
    if bound is None or bound.beta <= 0:
        return None
    return slab**2, e3b, bound


def _round(sol, sp_: SaturatedProblem, lam: float):
    width, Qf, Yf, Sf = sol
    Pf = np.linalg.inv(Qf)
    r = [[rational(Pf[i, j]) for j in range(3)] for i in range(3)]
    P = tuple(tuple((r[i][j] + r[j][i]) / 2 for j in range(3)) for i in range(3))
    G = tuple(rational(v) for v in Yf @ Pf)
    return P, G, rational(1.0 / Sf), rational(lam)


def _reference_demand(sp_: SaturatedProblem, samples: int = 721) -> float:
    """max over one period of |u| that (21) needs on the reference itself (e_bar = 0)
    [rad], sampled: a lower bound of the true maximum."""
    pr = sp_.base
    c, a, b, k = (float(v) for v in pr.model)
    amp_w = float(pr.ref_rate[0])
    w = float(pr.ref_rate[1] / pr.ref_rate[0]) if pr.ref_rate[0] else 0.0
    t = np.linspace(0.0, 2 * math.pi, samples)
    y1, y2, y3 = amp_w * np.cos(t), -amp_w * w * np.sin(t), -amp_w * w * w * np.cos(t)
    x2 = np.arcsin(np.clip(-y1 / c, -1, 1))
    x3 = -y2 / (c * np.cos(x2))
    lf3 = c * x3**2 * np.sin(x2) - c * np.cos(x2) * (x3 / a + np.sin(x2) / b)
    return float(np.max(np.abs((y3 - lf3) / (-c * k * np.cos(x2)))))


def _empty(sp_: SaturatedProblem) -> str:
    """Why no certificate of this kind can exist ("" if no necessary condition fails)."""
    pr = sp_.base
    for kp in sp_.kappas:
        minors = hurwitz_minors([sp.Rational(kp * g) for g in pr.gains])
        if not all(m > 0 for m in minors):
            return (f"the error dynamics A_k are not Hurwitz at gain ratio {float(kp):.4g} "
                    f"(Hurwitz minors [{', '.join(f'{float(m):.4g}' for m in minors)}]): no invariant "
                    f"ellipsoid exists")
    if pr.slab <= 0:
        return "the reference's depth rate leaves no pitch margin inside the domain"
    demand = _reference_demand(sp_)
    if demand > float(sp_.limit):
        return (f"the reference itself needs |u| up to {math.degrees(demand):.4g} deg > the limit "
                f"{math.degrees(float(sp_.limit)):.4g} deg, so no set on which the loop converges "
                f"to the reference exists")
    return ""


def _binds(Q: Matrix, sp_: SaturatedProblem, bounds: SetBounds) -> bool:
    """True when some state of the set certainly commands |u| > limit: there |nu| >=
    sqrt(n Q n') - R and |u| = |nu| / (sigma^3 |g|) >= that / (sigma^3 |c k|)."""
    pr = sp_.base
    n = pr.gains
    nqn = sum((n[i] * Q[i][j] * n[j] for i in range(3) for j in range(3)), Fraction(0))
    c, k = abs(pr.model[0]), abs(pr.model[3])
    return sqrt_lower(nqn) - bounds.R > pr.sigma**3 * c * k * sp_.limit


def _decay(sp_: SaturatedProblem) -> float:
    B = np.array([[0.0], [0.0], [1.0]])
    n = np.array([[float(v) for v in sp_.base.gains]])
    shift = np.array([[0, 1, 0], [0, 0, 1], [0, 0, 0]], float)
    return min(-2.0 * float(np.linalg.eigvals(shift - float(k) * B @ n).real.max())
               for k in sp_.kappas)


def _try(sdp: _Sdp, sp_: SaturatedProblem, budget, lam: float):
    """Solve, round and verify at one (budget, multiplier); None when the SDP fails. A
    certificate the rounding breaks is re-solved with margins scaled to trace(Q)
    (RELATIVE_MARGINS), as analysis.certify.region does."""
    sol = sdp(lam, budget)
    if sol is None:
        return None
    P, G, T, lr = _round(sol, sp_, lam)
    check = verify_saturated(P, G, T, lr, sp_)
    for rel in RELATIVE_MARGINS:
        if check.ok:
            break
        again = sdp(lam, budget, margin=rel * float(np.trace(sol[1])))
        if again is None:
            break
        sol = again
        P, G, T, lr = _round(sol, sp_, lam)
        check = verify_saturated(P, G, T, lr, sp_)
    return sol[0], P, G, T, lr, check


def saturated_region(params: Params, actuator_limit_deg: float,
                     gain_ratio: tuple[float, float] = (1.0, 1.0), *,
                     pitch_budgets=PITCH_BUDGETS_DEG, rate_budgets=RATE_BUDGETS,
                     multipliers: int = MULTIPLIERS) -> SaturatedRegion:
    """The widest verified set (level-start segment) over the budgets and multipliers."""
    sp_ = saturated_problem(params, actuator_limit_deg, gain_ratio)
    why = _empty(sp_)
    if why:
        return SaturatedRegion("empty", why, sp_)
    top = _decay(sp_)
    budgets = [(pitch, rate, _budget_bounds(sp_, math.radians(pitch), rate))
               for pitch in pitch_budgets for rate in rate_budgets]
    budgets = [b for b in budgets if b[2] is not None]
    if not budgets:
        return SaturatedRegion("inconclusive", "for every pitch and pitch-rate budget the "
                               "nonlinear terms alone reach the limit", sp_)
    total = 0
    for start, offset in (("level", sp_.base.start_offset), ("reference", (0, 0))):
        region = _search(sp_, _Sdp(sp_, offset), budgets, top, multipliers, start)
        total += region.solves
        if region.verified:
            return replace(region, solves=total)
    return replace(region, solves=total)


def _search(sp_, sdp, budgets, top, multipliers, start) -> SaturatedRegion:
    best, last, solves = None, "the SDP is infeasible or inaccurate for every budget and multiplier", 0
    for pitch, rate, budget in budgets:
        for lam in top * np.geomspace(1e-3, 0.9, multipliers):
            got = _try(sdp, sp_, budget, float(lam))
            solves += 1
            if got is None:
                continue
            width, P, G, T, lr, check = got
            if not check.ok:
                last = "the rounded certificate does not survive exact re-verification: " + \
                    "; ".join(check.failures())
                continue
            if best is None or width > best[0]:
                best = (width, P, G, T, lr, check, (pitch, rate))
    if best is None:
        return SaturatedRegion("inconclusive", last, sp_, solves=solves)
    _, P, G, T, lr, check, budgets = best
    iv = level_start_interval(P, Fraction(1), sp_.base)
    if iv is None:
        why = ("the certified set (maximised along the reference's own starts e_bar2 = e_bar3 = 0) "
               "contains no level start" if start == "reference" else "no level start in the set")
        return SaturatedRegion("verified", why, sp_, P, G, T, lr, None,
                               _binds(inverse(P), sp_, check.bounds), check, budgets, solves, start)
    return SaturatedRegion("verified", "", sp_, P, G, T, lr, _inward(*iv),
                           _binds(inverse(P), sp_, check.bounds), check, budgets, solves, start)


def reverify(region_json: dict, params: Params, actuator_limit_deg: float,
             gain_ratio: tuple[float, float]) -> SaturatedRegion:
    """A stored certificate (`SaturatedRegion.to_json`) re-verified exactly for `params`:
    nothing stored is trusted but the rationals P, G, T, lambda themselves."""
    sp_ = saturated_problem(params, actuator_limit_deg, gain_ratio)
    try:
        P = tuple(tuple(Fraction(v) for v in r) for r in region_json["P"])
        G = tuple(Fraction(v) for v in region_json["G"])
        T, lam = Fraction(region_json["T"]), Fraction(region_json["multiplier"])
    except (KeyError, TypeError, ValueError, ZeroDivisionError) as exc:
        return SaturatedRegion("inconclusive", f"stored certificate unreadable: {exc}", sp_)
    check = verify_saturated(P, G, T, lam, sp_)
    if not check.ok:
        return SaturatedRegion("inconclusive", "the stored certificate does not survive exact "
                               "re-verification: " + "; ".join(check.failures()), sp_, P, G, T,
                               lam, verification=check)
    iv = level_start_interval(P, Fraction(1), sp_.base)
    return SaturatedRegion("verified", "", sp_, P, G, T, lam, None if iv is None else _inward(*iv),
                           _binds(inverse(P), sp_, check.bounds), check,
                           region_json.get("budgets"))


__all__ = ["SaturatedProblem", "SaturatedRegion", "SaturatedVerification", "SetBounds",
           "invariance_matrix", "reverify", "saturated_problem", "saturated_region", "set_bounds",
           "verify_saturated"]
