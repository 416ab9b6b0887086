"""The certified region's SDPs: the fast path of analysis.certify.lmi against the previous one.

The previous path (the baseline, kept only here): one cvxpy program per search and per
margin re-solve, every number but the multiplier a constant, each solve through
`problem.solve(solver="CLARABEL")` (cvxpy's DPP fast path: apply the parameters, solve,
recover every primal and dual variable). The fast path: one program per certified region
with every varying number a Parameter, re-solved by analysis.certify._resolve.Resolver.

Two measures, on the paper's design and on another (gains (6, 11, 6), poles -1, -2, -3),
CPU time (the machine is shared) in one run:
1. per solve: the 12 multipliers of the search grid, each solved `REPEAT` times by each
   path on an already canonicalised program, beside clarabel alone on the same data (a
   new solver and its solve, the floor of any path) and clarabel's reported solve_time;
2. the whole `certified_region`, without and with the actuator limit (20 deg), by each path
   (for the baseline, region.py's calls of lmi.search / lmi.solve_sdp are pointed at the
   previous ones, here, for the duration of the call: mock.patch, in this script only), and
   whether both return the same certificate (P, lambda, intervals, solves).

    python benchmarks/bench_sdp.py
"""
from __future__ import annotations

import math
import sys
import time
import warnings
from pathlib import Path
from unittest import mock

import clarabel
import cvxpy as cp
import numpy as np
import scipy.sparse as sps
from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL, dims_to_solver_cones

from analysis.certify import certified_region, lmi, region_problem
from analysis.params import paper
from analysis.systems.sos import solve

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.constant_sdp import constant_program  # noqa: E402  (the previous program)

REPEAT = 5
DESIGNS = {"paper": paper(),
           "gains (6, 11, 6)": paper().replace({"controller": {"gains": [6.0, 11.0, 6.0]}})}


def _old_solve(program, multiplier: float) -> lmi.SdpPoint:
    problem, Q, lo, hi, lam = program
    lam.value = multiplier
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        out = solve(problem)
    if out.status != "optimal" or Q.value is None:
        return lmi.SdpPoint(multiplier, out.status, -math.inf, None, None)
    return lmi.SdpPoint(multiplier, out.status, float(hi.value - lo.value),
                        (float(lo.value), float(hi.value)), 0.5 * (Q.value + Q.value.T))


def _old_search(problem, grid=lmi.GRID, golden=lmi.GOLDEN_STEPS, program=None, **constraints):
    """The previous lmi.search: a new constant program per call (`program` ignored)."""
    old = constant_program(problem, **constraints)
    if problem.w_bar == 0:
        point = _old_solve(old, 0.0)
        return point, [point]
    top = lmi.decay_bound(problem)
    if top <= 0:
        return lmi.SdpPoint(0.0, "A_pvc not Hurwitz", -math.inf, None, None), []
    values = top * np.geomspace(1e-4, 0.999, grid)
    points = [_old_solve(old, float(x)) for x in values]
    k = int(np.argmax([p.width for p in points]))
    if not math.isfinite(points[k].width):
        return points[k], points
    a, b = values[max(k - 1, 0)], values[min(k + 1, grid - 1)]
    ratio = (math.sqrt(5) - 1) / 2
    best = points[k]
    x1, x2 = b - ratio * (b - a), a + ratio * (b - a)
    f1, f2 = _old_solve(old, x1), _old_solve(old, x2)
    points += [f1, f2]
    for _ in range(golden):
        if f1.width >= f2.width:
            b, x2, f2 = x2, x1, f1
            x1 = b - ratio * (b - a)
            f1 = _old_solve(old, x1)
            points.append(f1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + ratio * (b - a)
            f2 = _old_solve(old, x2)
            points.append(f2)
    return max([best, f1, f2], key=lambda p: p.width), points


def _old_solve_sdp(problem, multiplier, program=None, **constraints):
    return _old_solve(constant_program(problem, **constraints), multiplier)


def _cpu(f):
    t0 = time.process_time()
    out = f()
    return time.process_time() - t0, out


def _clarabel(data: dict):
    """clarabel alone on cvxpy's data, as cvxpy's interface calls it: the floor of any path."""
    c = data["c"]
    P = sps.triu(sps.csc_array((c.size, c.size))).tocsc()
    cones = dims_to_solver_cones(data["dims"])
    settings = CLARABEL.parse_solver_opts(False, {})
    return clarabel.DefaultSolver(P, c, data["A"], data["b"], cones, settings).solve()


def per_solve(params) -> tuple[float, float, float, float]:
    """CPU seconds per solve over the search grid: old path, new path, clarabel alone
    (setup and solve), and clarabel's own solve_time (its iterations only)."""
    problem = region_problem(params)
    grid = [float(x) for x in lmi.decay_bound(problem) * np.geomspace(1e-4, 0.999, lmi.GRID)]
    old, new = constant_program(problem), lmi.program(problem)
    _old_solve(old, grid[0]), lmi._solve(new, grid[0])        # canonicalise both first
    t_old, _ = _cpu(lambda: [_old_solve(old, x) for _ in range(REPEAT) for x in grid])
    t_new, _ = _cpu(lambda: [lmi._solve(new, x) for _ in range(REPEAT) for x in grid])
    datas = []
    for x in grid:
        old[4].value = x
        datas.append(old[0].get_problem_data(cp.CLARABEL, solver_opts={})[0])
    t_own, sols = _cpu(lambda: [_clarabel(d) for _ in range(REPEAT) for d in datas])
    n = REPEAT * len(grid)
    return t_old / n, t_new / n, t_own / n, sum(s.solve_time for s in sols) / n


def _key(r) -> tuple:
    return (r.status, r.P, r.multiplier, r.depth_interval, r.level_interval, r.solves, r.start)


def region(params, limit, old: bool = False):
    """certified_region by the fast path, or (old) by the previous one."""
    if not old:
        return certified_region(params, actuator_limit=limit)
    with mock.patch.object(lmi, "search", _old_search), \
            mock.patch.object(lmi, "solve_sdp", _old_solve_sdp), \
            mock.patch.object(lmi, "program", lambda *a, **k: None):
        return certified_region(params, actuator_limit=limit)


def whole(params, limit) -> tuple[float, float, bool, int]:
    """(old, new) CPU seconds of certified_region, same certificate, solves."""
    t_new, new = _cpu(lambda: region(params, limit))
    t_old, old = _cpu(lambda: region(params, limit, old=True))
    return t_old, t_new, _key(old) == _key(new), new.solves


def main() -> int:
    certified_region(paper())                                 # imports, first compile
    print(f"{'per solve [ms]':<18} {'old':>6} {'new':>6} {'clarabel':>9} {'its solve':>10} "
          f"{'old/new':>8} {'new/clarabel':>13}")
    for name, params in DESIGNS.items():
        old, new, own, iterations = per_solve(params)
        print(f"{name:<18} {old * 1e3:6.2f} {new * 1e3:6.2f} {own * 1e3:9.2f} "
              f"{iterations * 1e3:10.2f} {old / new:8.2f} {new / own:13.2f}")
    print(f"\n{'certified_region':<30} {'solves':>6} {'old [s]':>8} {'new [s]':>8} "
          f"{'old/new':>8} {'same':>5}")
    for name, params in DESIGNS.items():
        for limit in (None, 20.0):
            t_old, t_new, same, solves = whole(params, limit)
            label = f"{name}, {'no limit' if limit is None else f'limit {limit:g} deg'}"
            print(f"{label:<30} {solves:6d} {t_old:8.2f} {t_new:8.2f} {t_old / t_new:8.2f} "
                  f"{'yes' if same else 'NO':>5}")
    print("CPU time (process_time). clarabel: clarabel alone on cvxpy's data (a new solver "
          "and its solve, as every path calls it); its solve: clarabel's reported solve_time; "
          "same: both paths return the same certificate (P, lambda, intervals, solves)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
