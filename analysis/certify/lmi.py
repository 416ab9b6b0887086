"""The largest certified invariant ellipsoid by semidefinite programs (cvxpy + clarabel).

In Q = P^-1 (congruence by diag(Q, 1)) the S-procedure condition of
`analysis.certify.verify` reads, for the set {e' Q^-1 e <= 1},

    [Q A' + A Q + lambda Q, B; B', -lambda / w_bar^2] <= 0,

which is linear in Q for a fixed multiplier lambda; so are the containment constraints
(|e_bar2| <= slab on the set: Q_22 <= slab^2; |n . e_bar| <= budget: n' Q n <= budget^2)
and the objective. The problem is bilinear in (Q, lambda): lambda is searched in one
dimension (a geometric grid on (0, 2 alpha), alpha = -spectral abscissa of A_pvc, beyond
which no Q exists, then golden-section refinement of the best bracket), one SDP per
value. With w_bar = 0 the weakest condition lambda = 0 is the only one solved.

Objective (chosen): the length of the level-start segment {(e1, e_bar2(0), e_bar3(0))}
inside the set, i.e. the extent along the depth-error direction through the level
start that the simulated region of attraction is compared with: two points (lo, .),
(hi, .) of that line must lie in the set ([1, p'; p, Q] >= 0, a Schur complement), and
hi - lo is maximised.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from analysis.certify._resolve import Resolver, assign
from analysis.certify.problem import RegionProblem

# Strict margin of the LMI: M(Q) <= -MARGIN * I. The optimum makes the LMI singular;
# the margin keeps it strictly negative so that rounding P to 12 significant digits
# (relative error 1e-12) cannot make it indefinite; 1e-9 is far below what moves the
# interval. For small sets (entries of Q ~ 1e-5, of P ~ 1e5) an absolute margin is too
# small against the rounding of P B: `relative_margins` then re-solves at the chosen
# multiplier with a margin scaled to the LMI's blocks (`margin` of solve_sdp).
MARGIN = 1e-9
RELATIVE_MARGINS = (1e-8, 1e-6, 1e-4)
# Containment is imposed with this relative back-off (slab^2 (1 - BACKOFF)): clarabel's
# feasibility tolerance is 1e-8, so the rounded optimum stays inside the slab exactly.
BACKOFF = 1e-7
GRID = 12            # geometric grid points of the multiplier search
GOLDEN_STEPS = 10    # golden-section refinements of the best bracket


@dataclass(frozen=True)
class SdpPoint:
    """One SDP: the multiplier, cvxpy's status, the objective (hi - lo) and the solution."""
    multiplier: float
    status: str
    width: float
    interval: tuple[float, float] | None
    Q: np.ndarray | None


def _floats(problem: RegionProblem):
    A = np.array([[float(v) for v in row] for row in problem.A])
    start = np.array([float(v) for v in problem.start_offset])
    return A, start


@dataclass(frozen=True)
class Program:
    """The SDP of `solve_sdp` for one RegionProblem with every number that varies between
    its solves as a cvxpy Parameter (the multiplier, the slab, the linear budget, the
    segment's line and the margins): built and canonicalised once, then re-solved
    (`Resolver`: cvxpy's per-solve data path costs more than clarabel's solve at this size;
    the numbers are cvxpy's own). Canonicalising costs about 30 clarabel solves, so one
    Program serves a whole certified region: every search and every margin re-solve.
    Whether the budget constraint exists is structural: `budget` says which it has."""
    region: RegionProblem
    budget: bool
    problem: cp.Problem
    Q: cp.Variable
    lo: cp.Variable
    hi: cp.Variable
    multiplier: cp.Parameter
    slab2: cp.Parameter
    budget2: cp.Parameter | None
    offset: cp.Parameter
    margins: tuple[cp.Parameter, cp.Parameter]
    resolve: Resolver


def program(problem: RegionProblem, budget: bool = False) -> Program:
    """The SDP of solve_sdp (with the linear-budget constraint if `budget`), its numbers
    left as parameters; set by `_solve`."""
    A, _ = _floats(problem)
    wb = float(problem.w_bar)
    Q = cp.Variable((3, 3), PSD=True)
    lo, hi = cp.Variable(), cp.Variable()
    lam = cp.Parameter(nonneg=True)
    slab2, offset = cp.Parameter(), cp.Parameter(2)
    top, corner = cp.Parameter(), cp.Parameter()
    lyap = Q @ A.T + A @ Q + lam * Q
    if wb > 0:
        b = np.array([[0.0], [0.0], [1.0]])
        lmi = cp.bmat([[lyap, b], [b.T, cp.reshape(-lam / wb**2, (1, 1), order="F")]])
        margin = top * np.diag([1.0, 1.0, 1.0, 0.0]) + corner * np.diag([0.0, 0.0, 0.0, 1.0])
    else:
        lmi = lyap
        margin = top * np.eye(3)
    cons = [0.5 * (lmi + lmi.T) << -margin, Q[1, 1] <= slab2, hi >= lo]
    cons += segment_inside(Q, lo, hi, offset)
    budget2 = cp.Parameter() if budget else None
    if budget:
        n = np.array([float(v) for v in problem.gains])
        cons.append(cp.quad_form(n, Q) <= budget2)
    sdp = cp.Problem(cp.Maximize(hi - lo), cons)
    return Program(problem, budget, sdp, Q, lo, hi, lam, slab2, budget2, offset, (top, corner),
                   Resolver(sdp))


def segment_inside(Q, lo, hi, offset) -> list:
    """The segment {(t, d1, d2) : lo <= t <= hi} (d = offset, numbers or a cvxpy Parameter
    of shape (2,)) inside {e : e' Q^-1 e <= 1}: both ends inside ([1, p'; p, Q] >= 0 by the
    Schur complement), the set being convex."""
    d = offset if isinstance(offset, cp.Expression) else [float(x) for x in offset]
    out = []
    for t in (lo, hi):
        p = cp.reshape(cp.hstack([t, d[0], d[1]]), (3, 1), order="F")
        out.append(cp.bmat([[np.ones((1, 1)), p.T], [p, Q]]) >> 0)
    return out


def _set(program: Program, multiplier: float, linear_budget: float | None = None,
         slab: float | None = None, offset=None,
         margin: tuple[float, float] | None = None) -> None:
    """The parameters for one solve (see solve_sdp), computed as the constants were when
    each solve built its own program (so the data are the same to the bit)."""
    problem = program.region
    if (linear_budget is not None) != program.budget:
        raise ValueError(f"linear_budget must be {'given' if program.budget else 'None'} for "
                         f"this program, got {linear_budget!r}")
    _, start = _floats(problem)
    start = start if offset is None else np.asarray(offset, float)
    slab = float(problem.slab) if slab is None else slab
    assign(program.multiplier, multiplier)
    assign(program.slab2, slab**2 * (1 - BACKOFF))
    assign(program.offset, np.array([float(x) for x in start]))
    for param, value in zip(program.margins, (MARGIN, MARGIN) if margin is None else margin):
        assign(param, value)
    if program.budget:
        assign(program.budget2, linear_budget**2 * (1 - BACKOFF))


def _solve(program: Program, multiplier: float, **constraints) -> SdpPoint:
    _set(program, multiplier, **constraints)
    with warnings.catch_warnings():
        # "solution may be inaccurate" is cvxpy's word for status optimal_inaccurate,
        # which is rejected below; the warning itself adds nothing
        warnings.simplefilter("ignore", UserWarning)
        out = program.resolve()
    Q, lo, hi = program.Q, program.lo, program.hi
    if out.status != "optimal" or Q.value is None:
        return SdpPoint(multiplier, out.status, -math.inf, None, None)
    return SdpPoint(multiplier, out.status, float(hi.value - lo.value),
                    (float(lo.value), float(hi.value)), 0.5 * (Q.value + Q.value.T))


def _program_for(problem: RegionProblem, given: Program | None, linear_budget) -> Program:
    if given is None:
        return program(problem, linear_budget is not None)
    if given.region is not problem:
        raise ValueError("program must be built for this problem (lmi.program(problem))")
    return given


def solve_sdp(problem: RegionProblem, multiplier: float, linear_budget: float | None = None,
              slab: float | None = None, offset=None,
              margin: tuple[float, float] | None = None,
              program: Program | None = None) -> SdpPoint:
    """maximise hi - lo over Q for a fixed multiplier (see the module docstring).

    linear_budget : bound on |n . e_bar| over the set (actuator constraint), or None
    slab : bound on |e_bar2| over the set (default the problem's pitch slab)
    offset : (e_bar2, e_bar3) of the segment's line (default the level start's)
    margin : (top-left, bottom-right) strict margins of the LMI, default MARGIN for both
    program : `program(problem, budget)` to re-solve (default a new one)
    """
    sdp = _program_for(problem, program, linear_budget)
    return _solve(sdp, multiplier, linear_budget=linear_budget, slab=slab, offset=offset,
                  margin=margin)


def relative_margins(problem: RegionProblem, point: SdpPoint):
    """Margins (top-left, bottom-right) proportional to trace(Q) and lambda / w_bar^2 of a
    solved point, one pair per RELATIVE_MARGINS."""
    wb = float(problem.w_bar)
    corner = point.multiplier / wb**2 if wb > 0 else 0.0
    scale = float(np.trace(point.Q))
    return [(r * scale, r * corner) for r in RELATIVE_MARGINS]


def decay_bound(problem: RegionProblem) -> float:
    """2 alpha, alpha = -max Re eig(A_pvc): the LMI needs A + lambda/2 I Hurwitz."""
    A, _ = _floats(problem)
    return -2.0 * float(np.linalg.eigvals(A).real.max())


def search(problem: RegionProblem, grid: int = GRID, golden: int = GOLDEN_STEPS,
           program: Program | None = None, **constraints) -> tuple[SdpPoint, list[SdpPoint]]:
    """The best SDP over the multiplier (`grid` geometric points, `golden` refinements),
    and every point solved (in order); constraints go to `solve_sdp`, and so does `program`
    (to re-solve one program across searches)."""
    sdp = _program_for(problem, program, constraints.get("linear_budget"))

    def at(x: float) -> SdpPoint:
        return _solve(sdp, x, **constraints)

    if problem.w_bar == 0:
        point = at(0.0)
        return point, [point]
    top = decay_bound(problem)
    if top <= 0:
        return SdpPoint(0.0, "A_pvc not Hurwitz", -math.inf, None, None), []
    values = top * np.geomspace(1e-4, 0.999, grid)
    points = [at(float(x)) for x in values]
    k = int(np.argmax([p.width for p in points]))
    if not math.isfinite(points[k].width):
        return points[k], points
    a = values[max(k - 1, 0)]
    b = values[min(k + 1, grid - 1)]
    ratio = (math.sqrt(5) - 1) / 2
    best = points[k]
    x1, x2 = b - ratio * (b - a), a + ratio * (b - a)
    f1, f2 = at(x1), at(x2)
    points += [f1, f2]
    for _ in range(golden):
        if f1.width >= f2.width:
            b, x2, f2 = x2, x1, f1
            x1 = b - ratio * (b - a)
            f1 = at(x1)
            points.append(f1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + ratio * (b - a)
            f2 = at(x2)
            points.append(f2)
    best = max([best, f1, f2], key=lambda p: p.width)
    return best, points
