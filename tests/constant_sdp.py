"""The certified region's SDP as analysis.certify.lmi built it before its re-solve path: a
new cvxpy program per search, the multiplier a Parameter and every other number a
constant, each solve through `problem.solve`. The oracle of tests/unit/test_lmi.py (the
parametrised program must hand clarabel exactly its data) and the baseline of
benchmarks/bench_sdp.py. Written from the LMI of lmi's docstring, sharing none of its
code but its constants."""
from __future__ import annotations

import cvxpy as cp
import numpy as np

from analysis.certify import lmi


def constant_program(problem, linear_budget=None, slab=None, offset=None, margin=None):
    """(cvxpy Problem, Q, lo, hi, multiplier Parameter) for the constraints of lmi's SDP."""
    A = np.array([[float(v) for v in row] for row in problem.A])
    start = [float(v) for v in (problem.start_offset if offset is None else offset)]
    wb, slab = float(problem.w_bar), float(problem.slab) if slab is None else slab
    Q = cp.Variable((3, 3), PSD=True)
    lo, hi = cp.Variable(), cp.Variable()
    lam = cp.Parameter(nonneg=True)
    lyap = Q @ A.T + A @ Q + lam * Q
    b = np.array([[0.0], [0.0], [1.0]])
    M = (cp.bmat([[lyap, b], [b.T, cp.reshape(-lam / wb**2, (1, 1), order="F")]])
         if wb > 0 else lyap)
    top, corner = (lmi.MARGIN, lmi.MARGIN) if margin is None else margin
    cons = [0.5 * (M + M.T) << -np.diag([top] * 3 + [corner] * (M.shape[0] - 3)),
            Q[1, 1] <= slab**2 * (1 - lmi.BACKOFF), hi >= lo]
    for t in (lo, hi):   # both ends of the segment inside the set (Schur complement)
        p = cp.reshape(cp.hstack([t, start[0], start[1]]), (3, 1), order="F")
        cons.append(cp.bmat([[np.ones((1, 1)), p.T], [p, Q]]) >> 0)
    if linear_budget is not None:
        n = np.array([float(v) for v in problem.gains])
        cons.append(cp.quad_form(n, Q) <= linear_budget**2 * (1 - lmi.BACKOFF))
    return cp.Problem(cp.Maximize(hi - lo), cons), Q, lo, hi, lam
