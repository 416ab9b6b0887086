"""The dynamic claims' verdict logic changes when fed wrong printed values or wrong
parameters (each check can fail). Small batches stand in for the Monte Carlo."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analysis.simulation import measures as C
from analysis.simulation import scenarios as SC
from analysis.simulation import core as S
from analysis.simulation.level_starts import level_start_set
from analysis.params import paper
from claims import Context, Status, shared_context
from claims.dynamic._sim_common import (PRINTED_N2, RECHECK, MonteCarlo, deciding_trajectories, montecarlo,
                                        suite_half_step, sweep, tail_over_radius)
from claims.model.eq62_lyapunov import P_PRINTED, _matrix
from claims.dynamic.sim_bounds import REL_TOL_41, judge
from claims.dynamic.sim_global import attenuation, judge_attenuation, rate_55
from claims.dynamic.sim_global_findings import tightness

P = paper()
PM = P.domain.pitch_max
B = 16
X0 = SC.initial_states(np.random.default_rng(3), B, SC.NEAR_BOX, P)


def _summary(printed_n2=PRINTED_N2, suite_n2=None, printed_p=P_PRINTED):
    sigma = np.full(B, P.controller.sigma)
    rd = (C.constants(P, sigma, P.disturbance.bound, N2=suite_n2, label="suite"),
          C.constants(P, sigma, P.disturbance.bound, P=None if printed_p is None else _matrix(printed_p),
                      N2=printed_n2, label="printed"))
    b = S.batch(P, x0=X0, t_final=20.0, dt=0.005, save_every=20)
    return SC.run_and_summarise(b, rd)


@pytest.fixture(scope="module")
def paper_summary():
    return _summary()


JUDGED_47 = [  # (id, summary arguments, expected status)
    ("as-printed", {}, Status.HOLDS),
    ("printed-N2-1e4", {"printed_n2": 1e4}, Status.CORRECTED),
    ("suite-N2-1e4", {"printed_n2": 1e4, "suite_n2": 1e4}, Status.REFUTED),
]


@pytest.mark.parametrize("kwargs,expected", [c[1:] for c in JUDGED_47], ids=[c[0] for c in JUDGED_47])
def test_47_verdict_follows_the_constants(kwargs, expected):
    s = _summary(**kwargs)
    assert judge(s, s.ratio_47, 1.0, "ratio", "sim-47-pointwise", pitch_max=PM)[0] is expected


def test_a_printed_reading_not_comparable_is_named_apart_from_the_count(paper_summary):
    # the count of trajectories belongs to the readings judged, not to the one left out
    s = paper_summary
    status, finding, _ = judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=PM, printed_comparable=False)
    judged, _, left_out = finding.partition(" (printed reading not judged: ")
    assert judged.startswith("with the exact P of (16): worst ratio") and "trajectories that stay" in judged
    assert "printed" not in judged and left_out.startswith("parameters differ")
    assert status is Status.HOLDS


def test_trajectories_past_the_pitch_domain_are_counted_and_named(paper_summary):
    # the same runs judged against a narrower pitch domain: the verdict is the bounds', the
    # finding says how many runs pass |x2| = pitch_max and whether the violations are there
    s = paper_summary
    narrow = float(np.sort(s.max_x2)[B // 2])   # half the runs pass it
    past = int((s.completed & (s.max_x2 > narrow)).sum())
    status, finding, per = judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=narrow)
    wide = judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=PM)
    assert past and status is wide[0] and "pitch limit" not in wide[1]
    assert f"; {past} of them pass the declared pitch limit |x2| = " in finding
    assert "every violation" not in finding
    assert per["suite"]["passes_pitch_max"] == bool(s.max_x2[per["suite"]["trajectory"]] > narrow)
    tight = np.where(s.max_x2 > narrow, 2.0, 0.5)[:, None] * np.ones_like(s.ratio_47)   # fails only past it
    refuted = judge(s, tight, 1.0, "ratio", "x", pitch_max=narrow)
    assert refuted[0] is Status.REFUTED and refuted[1].endswith("and every violation is on one of them")


def test_a_deciding_trajectory_that_changes_side_at_half_the_step_makes_the_verdict_inconclusive(paper_summary):
    # the half-step re-run is fed, not simulated: the verdict follows it
    s = paper_summary
    done = np.flatnonzero(s.completed)[:3]
    same = (done, s.ratio_47[done], np.ones(3, bool))
    assert judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=PM, rechecked=same)[0] is Status.HOLDS
    over = s.ratio_47[done].copy()
    over[1] = 1.5                                              # the second one fails at half the step
    status, finding, per = judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=PM, rechecked=(done, over, same[2]))
    assert status is Status.INCONCLUSIVE and per["suite"]["half_step"]["crossing_the_limit"] == [int(done[1])]
    assert finding.startswith(f"re-run at half the step, deciding trajectory {done[1]} changes side of the limit "
                              "or stops: ")
    stopped = judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=PM, rechecked=(done, same[1], np.array([1, 0, 1], bool)))
    assert stopped[0] is Status.INCONCLUSIVE                   # one that stops at half the step counts too


def test_the_deciding_trajectories_are_completed_ones_even_when_few_complete(paper_summary):
    s = paper_summary
    stopped = dataclasses.replace(s, reason=np.where(np.arange(B) < 2, 0, 1))   # only 0 and 1 complete
    assert list(deciding_trajectories(stopped, RECHECK)) == [0, 1]


def test_the_monte_carlo_re_runs_its_deciding_trajectories_at_half_the_step():
    mc = montecarlo(Context(P.replace({"simulation": {"mc_size": 100}})))
    s, idx, fine = mc.summary, mc.half_step_index, mc.half_step
    assert list(idx) == list(deciding_trajectories(s, RECHECK)) and len(idx) <= 4 * 2 * RECHECK
    worst = np.nanargmax(np.where(s.completed, s.ratio_47[:, 0], np.nan))
    assert worst in idx and np.array_equal(fine.x0, s.x0[idx])          # the same starts
    assert fine.completed.all() and np.abs(fine.ratio_47 - s.ratio_47[idx]).max() < 1e-4


def test_tightness_names_no_ratio_where_no_start_lies_outside_B_r():
    # sigma = 0.05 on 200 runs of 20 s: no completed start outside B_r, so (55) measured nothing
    ctx = Context(P.replace({"controller": {"sigma": 0.05}, "simulation": {"mc_size": 200, "t_final": 20.0}}))
    s = montecarlo(ctx).summary
    assert not ((s.ebar0 > s.radius[:, 0]) & s.completed).any()
    v = tightness(ctx)
    assert v.recomputed["(55) ||e_bar|| / bound outside B_r"] is None
    assert "(55) ||e_bar|| / bound outside B_r n/a (no completed start outside B_r)" in v.finding
    r55 = rate_55(ctx)   # and (55) itself says nothing was checked
    assert (r55.status, r55.recomputed["worst_ratio"]) == (Status.INCONCLUSIVE, None)
    assert r55.finding.startswith("no completed Monte-Carlo trajectory starts outside B_r")


def test_the_attractor_and_55_measures_are_re_checked_at_half_the_step(paper_summary):
    # the half-step summary is fed: a tail past r there is a change of side; a mask (55's
    # starts outside B_r) leaves the others out
    s = paper_summary
    idx = np.flatnonzero(s.completed)[:2]
    fine = C.Summary(**{f: getattr(s, f) if f == "labels" else getattr(s, f)[idx]
                        for f in C.Summary.__dataclass_fields__})
    mc = MonteCarlo(s, np.array(["near"] * B), {}, idx, fine)
    assert suite_half_step(mc, tail_over_radius) == (
        {"rerun_at_half_step": 2, "max_change": 0.0, "crossing_the_limit": []}, "")
    far = dataclasses.replace(mc, half_step=dataclasses.replace(fine, tail_ebar=fine.tail_ebar + 2 * fine.radius[:, 0]))
    check, moved = suite_half_step(far, tail_over_radius)
    assert check["crossing_the_limit"] == list(idx)
    assert moved == f"re-run at half the step, deciding trajectory {idx[0]} changes side of the limit or stops (2 such trajectories)"
    mask = np.zeros(B, bool)
    mask[idx[1]] = True
    assert suite_half_step(far, tail_over_radius, mask)[0]["crossing_the_limit"] == [int(idx[1])]


def test_41_holds_when_the_printed_P_is_replaced_by_the_exact_one():
    s = _summary(printed_p=None)
    rel = s.excess_41 / s.scale_41
    assert judge(s, rel, REL_TOL_41, "excess", "sim-41-derivative", pitch_max=PM)[0] is Status.HOLDS


def test_41_is_corrected_with_the_printed_P(paper_summary):
    s = paper_summary
    rel = s.excess_41 / s.scale_41
    assert judge(s, rel, REL_TOL_41, "excess", "sim-41-derivative", pitch_max=PM)[0] is Status.CORRECTED


def test_an_inaccurate_integrator_makes_the_verdict_inconclusive(paper_summary):
    s = paper_summary
    assert judge(s, s.ratio_47, 1.0, "ratio", "x", pitch_max=PM, accurate=False)[0] is Status.INCONCLUSIVE


@pytest.mark.parametrize("alpha,violated", [(0.0, False), (500.0, True)], ids=["printed-0", "wrong-500"])
def test_55_fails_for_a_rate_the_loop_does_not_reach(alpha, violated):
    # starts outside B_r that stay in the domain (found by the Monte Carlo); they enter B_r
    # within 0.05 s, so only a rate far beyond the loop's (alpha = 500) is contradicted
    x0 = np.array([[0.2222, 1.1821, -12.2442], [0.2951, 1.0243, -12.8351]])
    b = S.batch(P, x0=x0, t_final=10.0, dt=0.001, save_every=10)
    k = C.constants(P, b.sigma, P.disturbance.bound)
    assert (C.ratio_55(S.simulate(b), k, alpha=alpha).max() > 1.0) == violated


@pytest.fixture(scope="module")
def sweep_data():
    return sweep(shared_context(None))   # the paper's sweep, shared with the claim items


def test_attenuation_is_conditional_on_the_sweep(sweep_data):
    assert attenuation(Context(P), sw=sweep_data).status is Status.CONDITIONAL


def test_attenuation_is_refuted_when_the_measured_error_grows(sweep_data):
    wrong = {**sweep_data, "measured_tail_e1": sweep_data["measured_tail_e1"][::-1]}
    assert not judge_attenuation(wrong)["ok"]


@pytest.mark.parametrize("sigma", [0.05, 0.2])
def test_the_level_start_set_moves_with_sigma(sigma):
    # the global claim's counterexample is computed, not typed in: it moves with sigma
    base = level_start_set(P, points=101).starts
    assert level_start_set(P, sigma=sigma, points=101).starts.intervals != base.intervals


def test_47_is_only_conditional_when_some_trajectory_leaves_the_domain():
    sigma = np.full(2, P.controller.sigma)
    rd = (C.constants(P, sigma, P.disturbance.bound, label="suite"),
          C.constants(P, sigma, P.disturbance.bound, label="printed"))
    x0 = np.array([[0.05, 0.0, 0.0], [1.0, 0.0, 0.0]])  # the second demands |z'| > u0
    s = SC.run_and_summarise(S.batch(P, x0=x0, t_final=5.0, dt=0.005, save_every=20), rd)
    assert (bool(s.completed.all()), judge(s, s.ratio_47, 1.0, "ratio", "sim-47-pointwise", pitch_max=PM)[0]) == (
        False, Status.CONDITIONAL)


def test_attenuation_has_no_measured_tail_for_a_run_that_left_and_says_whose_inputs(sweep_data):
    left = {**sweep_data, "measured_tail_e1": [None, *sweep_data["measured_tail_e1"][1:]],
            "completed": [False, *sweep_data["completed"][1:]]}
    other = Context(P.replace({"simulation": {"t_final": 40.0}, "disturbance": {"amplitude": 0.2}}))
    record = attenuation(other, sw=left)
    assert (record.status, judge_attenuation(left)["all_completed"]) == (Status.REFUTED, False)
    assert "[20, 40] s" in record.evidence["measured"] and "0.2 sin" in record.evidence["measured"]
