"""The certified region of the tracking guarantee: `certified_region(params)`.

Solve (analysis.certify.lmi), round P and the multiplier to rationals, re-verify
exactly (analysis.certify.verify), and read the set off in the quantities a reader
compares with simulation: the interval of initial depth errors from a level start
(x2 = x3 = 0 at t = 0, so e_bar(0) = (e1, -sigma y_t'(0), -sigma^2 y_t''(0))), computed
exactly from P, and the largest pitch the set allows.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np
import sympy as sp

from analysis.certify import lmi
from analysis.certify.problem import RegionProblem, region_problem
from analysis.certify.verify import Matrix, Verification, inverse, verify
from analysis.params import Params
from analysis.symbolic.lyapunov import hurwitz_minors

DIGITS = 12   # P and the multiplier are rounded to 12 significant digits (exact decimals)
# Actuator search (chosen): pitch budgets [rad] tried for the actuator-limited set, and
# the share of the limit given to the linear term n . e_bar / (sigma^3 c k cos x2) of (21)
# (the rest covers the x3, sin x2 and y_t''' terms; the exact bound decides).
ACTUATOR_PITCHES = tuple(math.radians(d) for d in (30.0, 15.0, 8.0, 4.0))
ACTUATOR_SHARES = (0.9, 0.5)
ACTUATOR_SEARCH = dict(grid=12, golden=4)   # a shorter refinement per budget


def rational(x: float, digits: int = DIGITS) -> Fraction:
    """x rounded to `digits` significant digits, as an exact decimal Fraction."""
    return Fraction(f"{float(x):.{digits - 1}e}")


@dataclass(frozen=True)
class CertifiedRegion:
    """An invariant set {e_bar' P e_bar <= level} of (34b) inside the controller's domain.

    status : "verified" (every exact check of `verification` passed) or "inconclusive"
    reason : why not verified ("" when verified)
    P : exact rational 3 x 3 matrix; level : c; multiplier : lambda of the S-procedure
    depth_interval : (lo, hi) [m], initial depth errors of level starts inside the set
        (rounded inward from the exact endpoints)
    start : which line the SDP maximised and depth_interval is about: "level" (x2 = x3 = 0
        at t = 0) or, when no invariant ellipsoid meets the level-start line (a fast
        reference, or an actuator limit the level start itself violates), "reference"
        (e_bar2 = e_bar3 = 0: the reference's pitch and pitch rate, the centre of every set)
    level_interval : the set's intersection with the level-start line (rounded inward),
        or None when it is empty: a verified set may contain no level start
    level_search : "feasible" when the SDP on the level-start line had a solution,
        else cvxpy's status there (then the set, if any, comes from the reference line)
    depth_extent : max |e1| over the set [m]; pitch_extent : max |x2| over the set, for
        every phase of the reference [rad]
    """
    status: str
    reason: str
    sigma: float
    problem: RegionProblem
    P: Matrix | None = None
    level: Fraction = Fraction(1)
    multiplier: Fraction | None = None
    depth_interval: tuple[float, float] | None = None
    depth_extent: float | None = None
    pitch_extent: float | None = None
    actuator_limit_deg: float | None = None
    start: str = "level"
    verification: Verification | None = None
    solves: int = 0
    solver_width: float | None = None
    level_interval: tuple[float, float] | None = None
    level_search: str = "feasible"

    @property
    def verified(self) -> bool:
        """The invariant ellipsoid survived exact re-verification (whatever it contains)."""
        return self.status == "verified"

    @property
    def contains_level_starts(self) -> bool:
        return self.verified and self.level_interval is not None


def level_start_interval(P: Matrix, level: Fraction, problem: RegionProblem,
                         offset=None) -> tuple[sp.Expr, sp.Expr] | None:
    """The exact endpoints of {e1 : (e1, d)' P (e1, d) <= level}, or None if empty;
    d = (e_bar2(0), e_bar3(0)) of the level start unless `offset` gives another.

    A quadratic a e1^2 + b e1 + c0 <= 0 with a = P11, b = 2 P[0, 1:] . d, c0 = d' P[1:, 1:] d - level.
    """
    d = problem.start_offset if offset is None else tuple(offset)
    a = P[0][0]
    b = 2 * (P[0][1] * d[0] + P[0][2] * d[1])
    c0 = P[1][1] * d[0]**2 + 2 * P[1][2] * d[0] * d[1] + P[2][2] * d[1]**2 - level
    disc = b * b - 4 * a * c0
    if disc < 0:
        return None
    q = lambda f: sp.Rational(f.numerator, f.denominator)  # noqa: E731
    root = sp.sqrt(q(disc))
    return (-q(b) - root) / (2 * q(a)), (-q(b) + root) / (2 * q(a))


def _inward(lo: sp.Expr, hi: sp.Expr) -> tuple[float, float]:
    flo, fhi = float(lo.evalf(30)), float(hi.evalf(30))
    return math.nextafter(flo, math.inf), math.nextafter(fhi, -math.inf)


def _rounded(Q: np.ndarray) -> Matrix:
    p = np.linalg.inv(Q)
    r = [[rational(p[i, j]) for j in range(3)] for i in range(3)]
    return tuple(tuple((r[i][j] + r[j][i]) / 2 for j in range(3)) for i in range(3))


def _readings(P: Matrix, level: Fraction, problem: RegionProblem):
    Q = inverse(P)
    s = float(problem.sigma)
    c = abs(float(problem.model[0]))
    sin_hi = (float(problem.ref_rate[0]) + math.sqrt(float(level * Q[1][1])) / s) / c
    return math.sqrt(float(level * Q[0][0])), math.asin(min(1.0, sin_hi))


ON_REFERENCE = (Fraction(0), Fraction(0))
OFFSETS = {"level": None, "reference": ON_REFERENCE}


def _line(start: str) -> tuple[float, float] | None:
    """The SDP's `offset` for the segment `start` maximises (lmi.solve_sdp): None for the
    level starts' line, else (e_bar2, e_bar3) of the line."""
    return None if OFFSETS[start] is None else tuple(float(v) for v in OFFSETS[start])


def _certify(problem: RegionProblem, point: lmi.SdpPoint, solves: int, sigma: float,
             start: str, constraints: dict, program: lmi.Program) -> CertifiedRegion:
    """Round and re-verify `point`; if the rounding breaks it, re-solve at its multiplier
    with margins scaled to the LMI (lmi.relative_margins), on the line of `start`, and try
    again."""
    region = _rounded_region(problem, point, solves, sigma, start)
    if region.verified or point.Q is None:
        return region
    for margin in lmi.relative_margins(problem, point):
        again = lmi.solve_sdp(problem, point.multiplier, margin=margin, program=program,
                              **{**constraints, "offset": _line(start)})
        solves += 1
        if again.Q is None:
            break
        retry = _rounded_region(problem, again, solves, sigma, start)
        if retry.verified:
            return retry
    return replace(region, solves=solves)


def _rounded_region(problem: RegionProblem, point: lmi.SdpPoint, solves: int, sigma: float,
                    start: str) -> CertifiedRegion:
    base = dict(sigma=sigma, problem=problem, actuator_limit_deg=problem.actuator_limit_deg,
                solves=solves, start=start)
    if point.Q is None:
        return CertifiedRegion("inconclusive", f"no feasible invariant ellipsoid: the SDP returned "
                               f"{point.status} (at multiplier {point.multiplier:.4g})", **base)
    P = _rounded(point.Q)
    lam = Fraction(0) if problem.w_bar == 0 else rational(point.multiplier)
    check = verify(P, Fraction(1), lam, problem)
    pd = check.p_positive_definite
    interval = level_start_interval(P, Fraction(1), problem, OFFSETS[start]) if pd else None
    level = level_start_interval(P, Fraction(1), problem) if pd else None
    depth, pitch = _readings(P, Fraction(1), problem) if pd else (None, None)
    out = dict(P=P, level=Fraction(1), multiplier=lam, verification=check,
               depth_interval=None if interval is None else _inward(*interval),
               level_interval=None if level is None else _inward(*level),
               depth_extent=depth, pitch_extent=pitch, solver_width=point.width, **base)
    if not check.ok:
        return CertifiedRegion("inconclusive", "the rounded certificate does not survive exact "
                               "re-verification: " + "; ".join(check.failures()), **out)
    return CertifiedRegion("verified", "", **out)


def certified_region(params: Params, *, sigma: float | None = None,
                     actuator_limit: float | None = None) -> CertifiedRegion:
    """The largest certified invariant set of (34b) (level-start segment maximised) inside
    the domain |x2| <= params.domain.pitch_max, for every |theta| <= disturbance.bound.

    sigma : overrides params.controller.sigma
    actuator_limit : degrees (as params.simulation.actuator_limit_deg); if given, |u| of
        (21) must also stay within it on the set (a conservative bound, see
        analysis.certify.verify.actuator_bound); None for the domain alone
    """
    problem = region_problem(params, sigma=sigma, actuator_limit=actuator_limit)
    s = float(problem.sigma)
    base = dict(sigma=s, problem=problem, actuator_limit_deg=problem.actuator_limit_deg)
    minors = hurwitz_minors([sp.Rational(g.numerator, g.denominator) for g in problem.gains])
    if not all(m > 0 for m in minors):
        return CertifiedRegion("inconclusive", "A_pvc is not Hurwitz (Hurwitz minors "
                               f"{[str(m) for m in minors]}): no invariant ellipsoid exists", **base)
    if problem.slab <= 0:
        return CertifiedRegion("inconclusive", f"the reference's depth rate |A| w = "
                               f"{float(problem.ref_rate[0]):.4g} m/s leaves no pitch margin "
                               f"below |c| sin(pitch_max) = "
                               f"{float(abs(problem.model[0]) * problem.sin_pitch_max):.4g} m/s", **base)
    if problem.actuator_limit is None:
        program = lmi.program(problem)
        best, points = lmi.search(problem, program=program)
        region = _certify(problem, best, len(points), s, "level", {}, program)
        if best.Q is not None:
            return region
        # no ellipsoid meets the level-start line: is there an invariant ellipsoid at all?
        # Every set {e' P e <= 1} contains its centre, the reference (e_bar = 0), so the
        # same SDP on the line through it is feasible exactly when one exists.
        other, more = lmi.search(problem, program=program, offset=_line("reference"))
        found = _certify(problem, other, len(points) + len(more), s, "reference", {}, program)
        return replace(found, level_search=best.status)
    return _with_actuator(problem, s)


def _with_actuator(problem: RegionProblem, sigma: float) -> CertifiedRegion:
    """The widest verified set through the level starts, else through the starts on the
    reference (`CertifiedRegion.start`); one SDP program serves every search."""
    program = lmi.program(problem, budget=True)
    region = _actuator_search(problem, sigma, "level", program)
    if region.verified:
        return region
    other = _actuator_search(problem, sigma, "reference", program)
    if other.verified:
        return replace(other, solves=region.solves + other.solves,
                       level_search=region.reason or "infeasible")
    return replace(region, reason="no invariant ellipsoid keeping |u| within the limit was found "
                                  "for the pitch budgets and limit shares tried, on the level-start "
                                  f"line or through the reference ({region.reason})")


def _actuator_search(problem: RegionProblem, sigma: float, start: str,
                     program: lmi.Program) -> CertifiedRegion:
    """Try each pitch budget and share (ACTUATOR_PITCHES x ACTUATOR_SHARES); the widest
    verified set wins, else the last attempt's reason."""
    c, k = (abs(float(v)) for v in (problem.model[0], problem.model[3]))
    limit = float(problem.actuator_limit)
    best, last, solves = None, None, 0
    for pitch in (float(problem.pitch_max),) + tuple(p for p in ACTUATOR_PITCHES
                                                    if p < float(problem.pitch_max)):
        slab = sigma * (c * math.sin(pitch) - float(problem.ref_rate[0]))
        if slab <= 0:
            continue
        slab = min(slab, float(problem.slab))
        for share in ACTUATOR_SHARES:
            budget = share * sigma**3 * c * k * math.cos(pitch) * limit
            constraints = dict(linear_budget=budget, slab=slab)
            point, points = lmi.search(problem, program=program, offset=_line(start),
                                       **constraints, **ACTUATOR_SEARCH)
            solves += len(points)
            region = _certify(problem, point, solves, sigma, start, constraints, program)
            last = region
            if point.Q is None:
                break   # a smaller share of the limit is infeasible too
            if region.verified:
                if best is None or _width(region) > _width(best):
                    best = region
                break
    chosen = best or last
    if chosen is None:
        return CertifiedRegion("inconclusive", "no pitch budget leaves room for the reference",
                               sigma=sigma, problem=problem,
                               actuator_limit_deg=problem.actuator_limit_deg, start=start)
    return replace(chosen, solves=solves)


def _width(region: CertifiedRegion) -> float:
    if region.depth_interval is None:
        return -math.inf
    lo, hi = region.depth_interval
    return hi - lo


def start_state(ebar: np.ndarray, problem: RegionProblem) -> np.ndarray | None:
    """The state x at t = 0 whose e_bar (11) is `ebar` (shape (3,)), on the branch
    |x2| < pi/2, or None if none exists (|xi2| >= |c|): x1 = y_t(0) + e1,
    -c sin x2 = y_t'(0) + e_bar2 / sigma, -c x3 cos x2 = y_t''(0) + e_bar3 / sigma^2."""
    s = float(problem.sigma)
    c = float(problem.model[0])
    y1 = -float(problem.start_offset[0]) / s
    y2 = -float(problem.start_offset[1]) / s**2
    sin2 = -(y1 + ebar[1] / s) / c
    if abs(sin2) >= 1:
        return None
    x2 = math.asin(sin2)
    return np.array([ebar[0], x2, -(y2 + ebar[2] / s**2) / (c * math.cos(x2))])


def level_start_section(region: CertifiedRegion, points: int = 200) -> np.ndarray:
    """The boundary of the set's section e_bar3 = e_bar3(0) (x3 = 0 at t = 0) in state
    coordinates (e1 [m], x2 [rad]), shape (m, 2); points with no state (|xi2| >= |c|)
    are dropped."""
    P = np.array([[float(v) for v in row] for row in region.P])
    d3 = float(region.problem.start_offset[1])
    # (e1, e2, d3)' P (.) = level: shift by the d3 terms, then a 2-D ellipse
    M = P[:2, :2]
    g = P[:2, 2] * d3
    centre = -np.linalg.solve(M, g)
    rhs = float(region.level) - P[2, 2] * d3**2 + centre @ M @ centre
    if rhs <= 0:
        return np.zeros((0, 2))
    w, v = np.linalg.eigh(M)
    t = np.linspace(0.0, 2 * np.pi, points)
    pts = centre + (v @ (np.sqrt(rhs / w)[:, None] * np.vstack([np.cos(t), np.sin(t)]))).T
    out = []
    for e1, e2 in pts:
        x = start_state(np.array([e1, e2, d3]), region.problem)
        if x is not None:
            out.append((x[0], x[1]))
    return np.array(out).reshape(-1, 2)
