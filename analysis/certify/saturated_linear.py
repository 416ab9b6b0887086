"""A certified region of a *linear* law (the LQR baseline, any u = u_ref(t) - K (x - x_ref(t))
of analysis.practice.baseline_sim.linear_law) on the nonlinear plant (61) with the stern-plane
limit binding: the generalized sector condition for the dead-zone, as analysis.certify.saturated
does for (21), robust over a range of input-gain ratios.

The loop (conventions in analysis.certify.saturated_linear_verify). With the command clipped to
|u| <= u_max, the true input gain kappa k, and x~ = x - x_ref(t):

    x~' = (A - kappa k B K) x~ - kappa k B psi(u) + B w_B + N,

w_B = (kappa - 1) k u_ref(t) + d_q (|w_B| <= W_B), N = (sin x2 - x2) (-c, 0, 1/b)' (not in
the span of B), psi(u) = u - sat(u) the dead-zone. Sector condition: |u - G x~| <= u_max
gives psi (psi - G x~) <= 0; on E = {x~' P x~ <= 1}, |u - G x~| <= max|u_ref| +
sqrt((K + G) P^-1 (K + G)'), so requiring that <= u_max makes it hold on E. On E,
|x2| <= |x~2| + max|x2_ref| <= X2 and |sin x2 - x2| <= X2^3 / 6 = eta. With T, lambda > 0
and mu_B, mu_N >= 0, the exact matrix of analysis.certify.saturated_verify.sector_matrix in
(x~, psi, w_B, sin x2 - x2) <= 0 at both ends of the gain range (affine in kappa) gives, on E,

    V' <= -lambda V + mu_B w_B^2 + mu_N (sin x2 - x2)^2 <= -lambda (V - rho),
    rho = (mu_B W_B^2 + mu_N eta^2) / lambda <= 1 (the channel budget).

What it guarantees: E is invariant for every admissible disturbance |d_q| <= its bound and
every gain ratio in the range (constant or not), so a tracking error x~(0) in E stays in E
for all t (|x1 - y_t| <= sqrt(P^-1_11)), and V(t) <= rho + (V(0) - rho) e^(-lambda t): the
error is ultimately bounded, not convergent (w_B does not vanish unless kappa = 1 and
d_q = 0). The plant is the model but for the input gain. What it does not cover: the rate
limit, sampling and sensor noise (the design search's Monte Carlo has them).

The SDP (cvxpy + clarabel) in Q = P^-1, S = T^-1, Y = G Q (congruence diag(Q, S, 1, 1)) is
affine in (Q, Y, S, mu_B, mu_N) for fixed lambda and a pitch budget (which bounds eta); the
objective is the level-start segment inside E (as analysis.certify.saturated). The rounded
certificate is re-verified exactly with bounds recomputed from P (`verify_linear`), else the
result is inconclusive with the reason.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from fractions import Fraction

import cvxpy as cp
import numpy as np

from analysis.certify._resolve import Resolver, assign
from analysis.certify.lmi import segment_inside
from analysis.certify.region import _inward, level_start_interval, rational
from analysis.certify.saturated import LevelCertificate
from analysis.certify.saturated_linear_verify import (LinearProblem, LinearVerification, binds,
                                                      hurwitz, linear_problem, verify_linear)
from analysis.certify.verify import Matrix, inverse
from analysis.params import Params

# Budgets (chosen): the pitch [deg] the set may reach; wider gives a larger set but a larger
# nonlinear term eta. The exact check recomputes every bound from P, so a budget only steers.
PITCH_BUDGETS_DEG = (30.0, 15.0, 8.0, 4.0)
MULTIPLIERS = 7                          # geometric grid of lambda on (0, 2 alpha)
MARGIN = 1e-9                            # strict margin of the LMI (analysis.certify.lmi.MARGIN)
RELATIVE_MARGINS = (1e-7, 1e-5, 1e-3)    # re-solve margins x trace(Q) when rounding breaks it
BACKOFF = 1e-6                           # relative back-off of the budgets (clarabel's 1e-8)


@dataclass(frozen=True)
class LinearSaturatedRegion(LevelCertificate):
    """The certified invariant set {x~' P x~ <= 1} of a linear law with the limit binding.

    status : "verified", "empty" (a necessary condition fails: no certificate of this kind
        exists, `reason` says which) or "inconclusive" (none found or it did not survive the
        exact check; `reason` says which)
    depth_interval : level starts (x2 = x3 = 0 at t = 0) inside the set [m], inward-rounded,
        None when the set misses the level-start line
    ultimate : the level V tends to at most (rho of the module docstring)
    depth_extent, pitch_extent : max |x1 - y_t| [m] and a bound of max |x2| [rad] on the set
    """
    status: str
    reason: str
    problem: LinearProblem
    P: Matrix | None = None
    G: tuple[Fraction, ...] | None = None
    T: Fraction | None = None
    multiplier: Fraction | None = None
    mu: tuple[Fraction, Fraction] | None = None
    depth_interval: tuple[float, float] | None = None
    limit_binds: bool | None = None
    verification: LinearVerification | None = None
    budget_deg: float | None = None
    solves: int = 0
    start: str = "level"


    @property
    def ultimate(self) -> float | None:
        v = self.verification
        return None if v is None or v.ultimate is None else float(v.ultimate)

    @property
    def depth_extent(self) -> float | None:
        return None if self.P is None else math.sqrt(float(inverse(self.P)[0][0]))

    @property
    def pitch_extent(self) -> float | None:
        v = self.verification
        return None if v is None or v.bounds is None else float(v.bounds.X2)

    def to_json(self) -> dict:
        q = lambda f: None if f is None else str(f)  # noqa: E731
        return {"law": "linear", "status": self.status, "reason": self.reason,
                "P": None if self.P is None else [[q(v) for v in r] for r in self.P],
                "G": None if self.G is None else [q(v) for v in self.G], "T": q(self.T),
                "multiplier": q(self.multiplier),
                "mu": None if self.mu is None else [q(v) for v in self.mu],
                "K": [str(v) for v in self.problem.K], "depth_interval": self.depth_interval,
                "limit_binds": self.limit_binds, "ultimate_level": self.ultimate,
                "depth_extent_m": self.depth_extent if self.verified else None,
                "pitch_extent_rad": self.pitch_extent if self.verified else None,
                "budget_deg": self.budget_deg, "gain_ratios": [str(k) for k in self.problem.kappas],
                "limit_rad": str(self.problem.limit), "solves": self.solves, "start": self.start}


class _Sdp:
    """The SDP of the module docstring for one problem and one start line, compiled once
    (parameters: lambda, the margin, the pitch budget and its eta^2)."""

    def __init__(self, lp: LinearProblem, offset):
        K = np.array([float(v) for v in lp.K])
        kk = float(lp.model[3])
        self.Q = Q = cp.Variable((3, 3), PSD=True)
        self.Y = Y = cp.Variable((1, 3))
        self.S = Sv = cp.Variable(nonneg=True)
        self.mu = mu = cp.Variable(2, nonneg=True)
        lo, hi = cp.Variable(), cp.Variable()
        self.lam, self.margin = cp.Parameter(nonneg=True), cp.Parameter(nonneg=True)
        self.e2, self.eta2 = cp.Parameter(nonneg=True), cp.Parameter(nonneg=True)
        B = np.array([[0.0], [0.0], [1.0]])
        N = np.array([[float(v)] for v in lp.N])
        wb2 = float(lp.W_B) ** 2
        z = np.zeros((1, 1))
        cons = []
        for kp in lp.kappas:
            A = np.array([[float(v) for v in r] for r in lp.A(kp)])
            top = Q @ A.T + A @ Q + self.lam * Q
            col = -float(kp) * kk * B * Sv + Y.T
            chans = ([B] if wb2 > 0 else []) + [N]
            corners = ([-mu[0]] if wb2 > 0 else []) + [-mu[1]]
            size = 4 + len(chans)
            rows = [[top, col] + chans, [col.T, cp.reshape(-2 * Sv, (1, 1), order="F")] + [z] * len(chans)]
            for i, (ch, cr) in enumerate(zip(chans, corners)):
                rows.append([ch.T, z] + [cp.reshape(cr, (1, 1), order="F") if j == i else z
                                         for j in range(len(chans))])
            M = cp.bmat(rows)
            cons.append(0.5 * (M + M.T) << -self.margin * np.eye(size))
        beta = float(lp.limit - lp.uref_hi)
        v = K[None, :] @ Q + Y
        cons += [cp.bmat([[np.array([[beta**2 * (1 - BACKOFF)]]), v], [v.T, Q]]) >> 0,
                 Q[1, 1] <= self.e2, hi >= lo, Sv >= 1e-9,
                 mu[0] * wb2 + mu[1] * self.eta2 <= self.lam * (1 - BACKOFF)]
        cons += segment_inside(Q, lo, hi, offset)
        self.lo, self.hi = lo, hi
        self.problem = cp.Problem(cp.Maximize(hi - lo), cons)
        self.resolve = Resolver(self.problem)

    def __call__(self, lam: float, e2: float, eta: float, margin: float = MARGIN):
        """(width, Q, Y, S, mu) at multiplier lam and |x~2| budget e2 [rad], or None."""
        for param, value in ((self.lam, lam), (self.margin, margin),
                             (self.e2, e2**2 * (1 - BACKOFF)), (self.eta2, eta**2)):
            assign(param, value)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            out = self.resolve()
        if out.status != "optimal" or self.Q.value is None:
            return None
        Qv = 0.5 * (self.Q.value + self.Q.value.T)
        return (float(self.hi.value - self.lo.value), Qv, self.Y.value.reshape(3),
                float(self.S.value), np.maximum(self.mu.value, 0.0))


def _round(sol, lam: float):
    _, Qf, Yf, Sf, mu = sol
    Pf = np.linalg.inv(Qf)
    r = [[rational(Pf[i, j]) for j in range(3)] for i in range(3)]
    P = tuple(tuple((r[i][j] + r[j][i]) / 2 for j in range(3)) for i in range(3))
    return (P, tuple(rational(v) for v in Yf @ Pf), rational(1.0 / Sf), rational(lam),
            tuple(rational(v) for v in mu))


def _empty(lp: LinearProblem) -> str:
    """Why no certificate of this kind can exist ("" if no necessary condition fails)."""
    for kp in lp.kappas:
        ok, coeffs = hurwitz(lp, kp)
        if not ok:
            return (f"the linearised error loop A - kappa k B K is not Hurwitz at gain ratio "
                    f"{float(kp):.4g} (characteristic coefficients "
                    f"[{', '.join(f'{float(c):.4g}' for c in coeffs)}]): no invariant ellipsoid exists")
    if lp.uref_lo >= lp.limit:
        return (f"the law's feedforward u_ref needs |u| up to {math.degrees(float(lp.uref_lo)):.4g} deg "
                f">= the limit {math.degrees(float(lp.limit)):.4g} deg: the sector condition "
                f"|u - G x~| <= u_max fails on the reference itself (x~ = 0) for every G, so no "
                f"certificate of this kind exists")
    return ""


def _decay(lp: LinearProblem) -> float:
    return min(-2.0 * float(np.linalg.eigvals(np.array([[float(v) for v in r] for r in lp.A(k)]))
                            .real.max()) for k in lp.kappas)


def _try(sdp: _Sdp, lp: LinearProblem, lam: float, e2: float, eta: float):
    """Solve, round and verify; a certificate the rounding breaks is re-solved with margins
    scaled to trace(Q) (RELATIVE_MARGINS). None when the SDP fails."""
    sol = sdp(lam, e2, eta)
    if sol is None:
        return None
    cert = _round(sol, lam)
    check = verify_linear(*cert[:4], *cert[4], lp)
    for rel in RELATIVE_MARGINS:
        if check.ok:
            break
        again = sdp(lam, e2, eta, margin=rel * float(np.trace(sol[1])))
        if again is None:
            break
        sol, cert = again, _round(again, lam)
        check = verify_linear(*cert[:4], *cert[4], lp)
    return sol[0], cert, check


def linear_saturated_region(params: Params, K, actuator_limit_deg: float,
                            gain_ratio: tuple[float, float] = (1.0, 1.0), *,
                            pitch_budgets=PITCH_BUDGETS_DEG,
                            multipliers: int = MULTIPLIERS) -> LinearSaturatedRegion:
    """The widest verified set (level-start segment) of u = u_ref - K x~ on (61) with the
    limit binding, over the pitch budgets and multipliers. K : (3,) or sympy (1, 3)."""
    lp = linear_problem(params, list(K), actuator_limit_deg, gain_ratio)
    why = _empty(lp)
    if why:
        return LinearSaturatedRegion("empty", why, lp)
    if lp.uref_hi >= lp.limit:
        return LinearSaturatedRegion("inconclusive", "the feedforward's bound max|u_ref| meets the "
                                     "limit within rounding: no room for the sector condition", lp)
    budgets = [(deg, math.radians(deg) - float(lp.x2r)) for deg in pitch_budgets]
    budgets = [(deg, e2, math.radians(deg) ** 3 / 6) for deg, e2 in budgets if e2 > 0]
    if not budgets:
        return LinearSaturatedRegion("inconclusive", "every pitch budget is below the "
                                     "reference's own pitch", lp)
    top, total = _decay(lp), 0
    for start, offset in (("level", lp.start_offset), ("reference", (0, 0))):
        region = _search(lp, _Sdp(lp, offset), budgets, top, multipliers, start)
        total += region.solves
        if region.verified:
            break
    return replace(region, solves=total)


def _search(lp, sdp, budgets, top, multipliers, start) -> LinearSaturatedRegion:
    best, solves = None, 0
    last = ("no invariant ellipsoid of this kind was found: the SDP is infeasible or inaccurate "
            f"for every pitch budget ({', '.join(f'{b[0]:g}' for b in budgets)} deg) and each of "
            f"{multipliers} multipliers, through the level starts and through the reference")
    for deg, e2, eta in budgets:
        for lam in top * np.geomspace(1e-3, 0.9, multipliers):
            got = _try(sdp, lp, float(lam), e2, eta)
            solves += 1
            if got is None:
                continue
            width, cert, check = got
            if not check.ok:
                last = ("the rounded certificate does not survive exact re-verification: "
                        + "; ".join(check.failures()))
            elif best is None or width > best[0]:
                best = (width, cert, check, deg)
    if best is None:
        return LinearSaturatedRegion("inconclusive", last, lp, solves=solves, start=start)
    _, (P, G, T, lam, mu), check, deg = best
    return _verified(lp, P, G, T, lam, mu, check, deg, solves, start)


def _verified(lp, P, G, T, lam, mu, check, deg, solves=0, start="level") -> LinearSaturatedRegion:
    iv = level_start_interval(P, Fraction(1), None, offset=lp.start_offset)
    why = "" if iv is not None else (
        "the certified set (maximised along the reference's own starts x~2 = x~3 = 0) contains "
        "no level start" if start == "reference" else "no level start in the set")
    return LinearSaturatedRegion("verified", why, lp, P, G, T, lam, mu,
                                 None if iv is None else _inward(*iv), binds(inverse(P), lp),
                                 check, deg, solves, start)


def reverify_linear(region_json: dict, params: Params, K, actuator_limit_deg: float,
                    gain_ratio: tuple[float, float]) -> LinearSaturatedRegion:
    """A stored certificate (`LinearSaturatedRegion.to_json`) re-verified exactly for
    `params` and the law K: nothing stored is trusted but the rationals P, G, T, lambda, mu."""
    lp = linear_problem(params, list(K), actuator_limit_deg, gain_ratio)
    try:
        P = tuple(tuple(Fraction(v) for v in r) for r in region_json["P"])
        G = tuple(Fraction(v) for v in region_json["G"])
        T, lam = Fraction(region_json["T"]), Fraction(region_json["multiplier"])
        mu = tuple(Fraction(v) for v in region_json["mu"])
    except (KeyError, TypeError, ValueError, ZeroDivisionError) as exc:
        return LinearSaturatedRegion("inconclusive", f"stored certificate unreadable: {exc}", lp)
    check = verify_linear(P, G, T, lam, *mu, lp)
    if not check.ok:
        return LinearSaturatedRegion("inconclusive", "the stored certificate does not survive "
                                     "exact re-verification: " + "; ".join(check.failures()), lp,
                                     P, G, T, lam, mu, verification=check)
    return _verified(lp, P, G, T, lam, mu, check, region_json.get("budget_deg"),
                     start=region_json.get("start", "level"))


__all__ = ["LinearProblem", "LinearSaturatedRegion", "LinearVerification", "linear_problem",
           "linear_saturated_region", "reverify_linear", "verify_linear"]
