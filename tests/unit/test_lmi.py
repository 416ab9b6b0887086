"""The region's SDP re-solved fast (analysis.certify.lmi, analysis.certify._resolve) gives
what cvxpy's own path gives, to the bit: the parametrised program's data are those of a
program built with the numbers as constants, the fast re-solve returns the SdpPoint of a
plain `problem.solve` (also for the saturated certificate's program), and another design
changes the answer (so the comparison can fail)."""
from __future__ import annotations

import functools
import math
import warnings

import cvxpy as cp
import numpy as np
import pytest

from analysis.certify import lmi, region_problem, saturated
from analysis.params import paper
from analysis.systems.sos import solve

from tests.constant_sdp import constant_program

PAPER = region_problem(paper())
NO_DISTURBANCE = region_problem(paper().replace({"disturbance": {"amplitude": 0.0}}))
OTHER_GAINS = region_problem(paper().replace({"controller": {"gains": [6.0, 11.0, 6.0]}}))
SATURATED_DESIGN = {"controller": {"gains": [1.0, 3.0, 3.0], "sigma": 0.1}}
TOP = lmi.decay_bound(PAPER)
# multipliers across the grid's range, and two with no solution: lambda = 0 with a
# disturbance (the corner -lambda / w_bar^2 must be < 0) and lambda > 2 alpha
MULTIPLIERS = [1e-3 * TOP, 0.1 * TOP, 0.6 * TOP, 0.0, 1.5 * TOP]
SETTINGS = [dict(), dict(offset=(0.0, 0.0)), dict(margin=(1e-6, 3e-3)),
            dict(linear_budget=0.4, slab=0.05), dict(linear_budget=0.4, offset=(0.0, 0.0))]


def _data(problem: cp.Problem) -> tuple:
    data, _, _ = problem.get_problem_data(cp.CLARABEL, solver_opts={})
    A = data["A"]
    return (A.shape, A.indices.tobytes(), A.indptr.tobytes(), A.data.tobytes(),
            np.asarray(data["b"]).tobytes(), data["c"].tobytes(), str(data["dims"]))


@pytest.mark.parametrize("problem", [PAPER, NO_DISTURBANCE], ids=["paper", "no-disturbance"])
@pytest.mark.parametrize("setting", SETTINGS, ids=lambda s: ",".join(s) or "default")
def test_the_parametrised_program_hands_clarabel_the_constant_programs_data(problem, setting):
    lam = 0.0 if problem.w_bar == 0 else 0.1 * TOP
    program = lmi.program(problem, "linear_budget" in setting)
    lmi._set(program, lam, **setting)
    constant, *_, multiplier = constant_program(problem, **setting)
    multiplier.value = lam
    assert _data(program.problem) == _data(constant)


def _plain(program: lmi.Program, multiplier: float) -> lmi.SdpPoint:
    """The SdpPoint from cvxpy's own `problem.solve` (no fast path)."""
    lmi._set(program, multiplier)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        out = solve(program.problem)
    if out.status != "optimal" or program.Q.value is None:
        return lmi.SdpPoint(multiplier, out.status, -np.inf, None, None)
    Q, lo, hi = program.Q.value, float(program.lo.value), float(program.hi.value)
    return lmi.SdpPoint(multiplier, out.status, hi - lo, (lo, hi), 0.5 * (Q + Q.T))


def _same(a: lmi.SdpPoint, b: lmi.SdpPoint) -> bool:
    same_q = (a.Q is None and b.Q is None) or (
        a.Q is not None and b.Q is not None and a.Q.tobytes() == b.Q.tobytes())
    return (a.multiplier, a.status, a.width, a.interval) == (
        b.multiplier, b.status, b.width, b.interval) and same_q


@pytest.fixture(scope="module")
def fast():
    """One program re-solved at every multiplier in turn, as a search does."""
    program = lmi.program(PAPER)
    return program, [lmi.solve_sdp(PAPER, x, program=program) for x in MULTIPLIERS]


@pytest.mark.parametrize("k", range(len(MULTIPLIERS)), ids=[f"{x:.3g}" for x in MULTIPLIERS])
def test_a_fast_resolve_is_cvxpys_own_solve(fast, k):
    _, points = fast
    assert _same(points[k], _plain(lmi.program(PAPER), MULTIPLIERS[k]))


def test_the_multipliers_include_an_infeasible_one(fast):
    _, points = fast
    assert {p.status for p in points} >= {"optimal", "infeasible"}


def test_the_fast_path_is_in_use(fast):
    """Its bitwise self-check against cvxpy's data passed (else it falls back, slowly)."""
    program, _ = fast
    assert program.resolve.fast


def test_another_design_changes_the_answer(fast):
    _, points = fast
    other = lmi.solve_sdp(OTHER_GAINS, MULTIPLIERS[1])
    assert other.status == "optimal" and not _same(points[1], other)


def test_a_program_with_the_budget_needs_one():
    with pytest.raises(ValueError, match="linear_budget must be given"):
        lmi.solve_sdp(PAPER, 0.1, program=lmi.program(PAPER, budget=True))


def _saturated_points(resolve_plain: bool) -> list:
    """The saturated certificate's SDP (six parameters) over its multiplier grid, by the
    fast path or, with `resolve_plain`, by cvxpy's own `problem.solve`."""
    sp_ = saturated.saturated_problem(paper().replace(SATURATED_DESIGN), 20.0, (0.8, 1.0))
    budget = saturated._budget_bounds(sp_, math.radians(20.0), 0.5)
    sdp = saturated._Sdp(sp_, sp_.base.start_offset)
    if resolve_plain:
        sdp.resolve = functools.partial(solve, sdp.problem)
    top = saturated._decay(sp_)
    return [sdp(float(x), budget) for x in top * np.geomspace(1e-3, 0.9, 4)]


def test_the_saturated_programs_fast_resolve_is_cvxpys_own_solve():
    fast, plain = _saturated_points(False), _saturated_points(True)
    as_bytes = [None if p is None else tuple(np.asarray(v).tobytes() for v in p) for p in fast]
    assert any(p is not None for p in fast) and as_bytes == [
        None if p is None else tuple(np.asarray(v).tobytes() for v in p) for p in plain]
