"""analysis.fuzzy.composite: (56) through the batch kernel, its measures, and kept counterexamples."""
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from analysis.fuzzy import composite as C
from analysis.simulation import core as S
from analysis.symbolic.constants import vehicle_constants
from analysis.fuzzy.inference import FuzzyParams
from analysis.params import paper

P = paper()
R = vehicle_constants(P).r
TABLE = C.tabulate()
CASES = json.loads((Path(__file__).parents[1] / "fixtures" / "fuzzy_counterexamples.json")
                   .read_text())["cases"]


def test_feedback_only_run_is_the_plain_kernel_run():
    x0 = np.array([[0.1, 0.0, 0.0], [0.0, 0.0, 20.0]])
    ours = C.simulate(P, None, x0, R, table=TABLE, t_final=1.0)
    plain = S.simulate(S.batch(P, x0=x0, t_final=1.0, dt=0.005))
    assert np.array_equal(ours.x, plain.x)


def test_zero_gain_composite_equals_feedback_only():
    x0 = np.array([[0.0, 0.0, -20.0]])
    fp = FuzzyParams(u_range=1e-300)  # the lookup term underflows to 0 after scaling
    a = C.simulate(P, fp, x0, R, table=TABLE, t_final=1.0)
    b = C.simulate(P, None, x0, R, table=TABLE, t_final=1.0)
    assert np.array_equal(a.x, b.x)


def test_table_interpolation_error_is_small():
    # bilinear interpolation of a map with kinks along diagonals errs O(grid spacing);
    # 1/120 spacing times slope jumps ~0.5 gives ~5e-3 at worst
    assert C.interpolation_error(TABLE, samples=2000) < 1e-2


@pytest.mark.parametrize("x0, starts_inside", [((0.1, 0.0, 0.0), True), ((0.0, 0.0, 20.0), False)])
def test_switch_time_is_zero_exactly_when_starting_in_the_ball(x0, starts_inside):
    tr = C.simulate(P, FuzzyParams(), np.array([x0]), R, table=TABLE, t_final=0.5)
    assert (tr.monitor("switch_time")[0] == 0.0) == starts_inside


def test_feedback_only_and_composite_share_t1():
    x0 = np.array([[0.0, 0.0, 20.0], [0.2, 0.2, -10.0]])
    a = C.simulate(P, None, x0, R, table=TABLE, t_final=0.5)
    b = C.simulate(P, FuzzyParams(sign=-1, u_range=3.0), x0, R, table=TABLE, t_final=0.5)
    assert np.array_equal(a.monitor("switch_time"), b.monitor("switch_time"))


def test_switch_jump_is_zero_when_the_ball_is_never_touched():
    tr = C.simulate(P, FuzzyParams(), np.array([[0.1, 0.0, 0.0]]), -1.0, table=TABLE, t_final=0.1)
    assert C.switch_jump(tr, FuzzyParams())[0] == 0.0


def test_kernel_with_table_matches_exact_map_reference():
    # the table errs <= ~5e-3 * u_range in u (test above); DOP853 at 1e-10 is exact here.
    # The ISE of e1 over 2 s then agrees to ~1e-5 relative; 1e-3 leaves room for the
    # RK4 step (dt 0.005 s, error ~1e-8) and for t1 being late by < dt
    fp = FuzzyParams(sign=-1, u_range=3.0)
    x0 = np.array([[0.0, 0.0, 20.0]])
    tr = C.simulate(P, fp, x0, R, table=TABLE, t_final=2.0)
    ref = C.reference_solution(P, fp, x0[0], float(tr.monitor("switch_time")[0]), tr.times)
    y = np.sin(0.1 * tr.times)
    ise, ise_ref = (np.trapezoid((x - y) ** 2, tr.times) for x in (tr.x[0, :, 0], ref[:, 0]))
    assert abs(ise / ise_ref - 1) < 1e-3


def test_fitted_decay_rate_of_feedback_only_matches_linear_theory():
    # the window spans ~14 periods of the lightly damped pair, so a log-linear fit is
    # good to ~1 %; 2 % is the claim's acceptance margin halved
    x0 = np.array([[0.1, 0.0, 0.0]])
    tr = C.simulate(P, None, x0, R, table=TABLE, disturbance=C.zero_disturbance(1))
    fitted = C.measures(tr, R, 8.0).rate[0]
    theory = C.linear_rate(P, None, (0.0, 0.0))
    assert fitted == pytest.approx(theory, rel=0.02)


def _run(case, fp):
    dist = C.zero_disturbance(1) if case["disturbance"] == "none" else None
    tr = C.simulate(P, fp, np.array([case["x0"]]), R, table=TABLE, disturbance=dist)
    return C.measures(tr, R, 8.0)


@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_kept_counterexample_still_fails(case):
    fp = FuzzyParams(**case["fuzzy"])
    comp, base = _run(case, fp), _run(case, None)
    kind = case["kind"]
    if kind == "leaves_ball":
        assert base.exits[0] == 0 and comp.exits[0] > 0
    elif kind == "leaves_domain":
        assert base.completed[0] and not comp.completed[0]
    else:
        assert comp.rate[0] < base.rate[0]


def test_table_is_accurate_relative_to_the_map_near_the_origin():
    # the geometric cells [x, 1.2 x]^2 on the diagonal kink err by ~0.2 x * 0.25 / (4 x)
    # ~ 1.3 % of |y|; 3 % leaves room for sampling
    assert C.interpolation_error(TABLE, samples=5000, relative=True) < 0.03


def test_decay_rate_with_table_matches_exact_map_reference():
    # a near-cancelling scaling (sign +1 lowers the e1 gain 1500 -> ~70 along the axis)
    # is the most sensitive to the map's gain near 0; the table's <= 3 % relative error
    # there moves this rate by ~0.1 %; 2 % is the claim's 10 % margin with room
    fp = FuzzyParams(e_range=0.25, edot_range=5.0, u_range=10.0, sign=1)
    x0, still = np.array([[0.1, 0.0, 0.0]]), C.zero_disturbance(1)
    tr = C.simulate(P, fp, x0, R, table=TABLE, disturbance=still, t_final=8.0)
    ref = C.reference_solution(P, fp, x0[0], 0.0, tr.times, disturbance=still, rtol=1e-11,
                               atol=1e-13)
    rate = C.measures(tr, R, 8.0).rate[0]
    assert rate == pytest.approx(C.decay_rate(tr.times, C.ebar_norm(P, ref, tr.times)), rel=0.02)


def test_sweep_verdicts_do_not_depend_on_the_step():
    # the printed-sign scalings that improve sit closest to the 10 % margin; halving dt
    # (t1 then late by < 2.5 ms, RK4 error / 16) must not move any across it
    from analysis.fuzzy.sweep import SweepSpec, run_sweep
    spec = SweepSpec(signs=(1,), u_ranges=(1.0, 3.0), e_factors=(0.5, 1.0), edot_factors=(2.0, 4.0))
    coarse = run_sweep(P, R, spec, table=TABLE)
    fine = run_sweep(P, R, replace(spec, dt=0.0025), table=TABLE)
    assert np.array_equal(coarse.improves(), fine.improves())
