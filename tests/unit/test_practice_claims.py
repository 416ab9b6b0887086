"""For every kind of practice claim: a wrong printed value, wrong parameters or a wrong system
changes the verdict (each row: claim, how to perturb, status after; the status on the paper's
input must differ)."""
import dataclasses

import pytest
import sympy as sp

from analysis.params import paper
from analysis.symbolic.model import X3, vehicle
from claims import Context, Status, get, run, shared_context
from claims.practice import practice_nonlinear as PN
from claims.practice import practice_paper_text as PT
from claims.practice import practice_plausibility as PP
from claims.practice import practice_linear as PL

CTX = shared_context(None)   # the paper's records, computed once per session (claims items, report)


def _with(overrides):
    return Context(paper().replace(overrides))


def _past_validation(**sections):
    """Parameters outside the validated ranges (no actuator limit at all, a tolerance no
    run meets): the claims' own answer to them, built past the validation."""
    p = paper()
    return Context(dataclasses.replace(p, **{name: dataclasses.replace(getattr(p, name), **kv)
                                             for name, kv in sections.items()}))


_V = vehicle(paper())
NO_SIN = dataclasses.replace(_V, f=sp.ImmutableMatrix([_V.f[0], _V.f[1], X3 / sp.Rational(699, 200)]))
NOT_STRICT = dataclasses.replace(_V, f=sp.ImmutableMatrix([_V.f[0] + X3, _V.f[1], _V.f[2]]))

CHECKS = [  # (check, keyword arguments of a wrong input, status with it)
    (PP.assumptions, {"system": NO_SIN}, Status.HOLDS),
    (PT.backstepping, {"system": NOT_STRICT}, Status.HOLDS),
    (PT.def2_global, {"printed": {"k1": "oo", "k2": "oo"}}, Status.REFUTED),
    (PT.def3_form, {"printed": {"20b_argument": "||x_e0||", "same_beta33": False}}, Status.HOLDS),
    (PL.critical_ts, {"ts_max": 0.01}, Status.INCONCLUSIVE),
]


@pytest.mark.parametrize("check, wrong, status", CHECKS, ids=lambda v: getattr(v, "__name__", None))
def test_wrong_input_changes_the_verdict(check, wrong, status):
    assert (check(CTX).status != status, check(CTX, **wrong).status) == (True, status)


def test_fuzzy_ball_as_printed_only_if_n1_includes_the_fuzzy_term():
    n1 = PT.fuzzy_term(CTX).recomputed["N1"]
    assert PT.fuzzy_term(CTX, printed={"N1": n1}).status is Status.HOLDS


def test_under_another_disturbance_the_printed_n1_does_not_decide_the_fuzzy_ball():
    ctx = Context(paper().replace({"disturbance": {"amplitude": 1.0}}))
    n1 = PT.fuzzy_term(ctx).recomputed["N1"]
    r = PT.fuzzy_term(ctx, printed={"N1": n1})   # a printed value equal to the answer: context only
    assert r.status is Status.CORRECTED and r.evidence["printed_comparison"]["applies"] is False


def test_a_small_fuzzy_term_keeps_its_ball_inside_the_domain_and_says_so():
    ctx = Context(paper().replace({"disturbance": {"amplitude": 0.1}, "fuzzy": {"u_range": 0.001}}))
    r = PT.fuzzy_term(ctx)
    assert "<= u0 = 1.54 m/s" in r.finding and "vacuous" not in r.evidence
    assert "vacuous" in PT.fuzzy_term(CTX).evidence   # the paper's: |e2| up to 85.7 m/s


def test_47_without_its_disturbance_term_is_refuted():
    assert (PN.uncertain_47(CTX).status, PN.uncertain_47(CTX, disturbance_gain=0.0).status) == (
        Status.CONDITIONAL, Status.REFUTED)


PARAMS = [  # (claim id, override, status after)
    ("practice-poles", {"controller": {"gains": [3.0, 1.0, 1.0]}}, Status.REFUTED),
    ("practice-gain-ratio", {"controller": {"gains": [3.0, 1.0, 1.0]}}, Status.INCONCLUSIVE),  # (14) fails
    ("practice-60-physics-plant", {"model": {"input_gain": 4.41749}}, Status.HOLDS),
    ("practice-model-errors", {"model": {"input_gain": 4.41749}}, Status.CONDITIONAL),
    ("practice-noise-gain", {"controller": {"sigma": 0.5}}, Status.HOLDS),
    ("practice-61-remus", {"model": {"x3_divisor": -3.495, "sin_divisor": -3.495}}, Status.HOLDS),
    ("practice-saturation-fig5", dict(simulation={"actuator_limit_deg": 1e6},
                                      practice={"rate_limit_deg_s": 1e9}), Status.HOLDS),
    ("practice-saturation-region", dict(simulation={"actuator_limit_deg": 1e6}), Status.HOLDS),
    ("practice-sigma-tradeoff", {"practice": {"sigma_grid": [0.05, 0.1]}}, Status.REFUTED),
    ("practice-gain-nonlinear", dict(practice={"track_tol": 1e-9}), Status.REFUTED),
    ("practice-noise", {"practice": {"noise_std": [1e-6, 1e-7, 1e-7]}}, Status.HOLDS),
    ("practice-sampled-nonlinear", {"practice": {"sample_periods": [0.02, 0.05]}}, Status.HOLDS),
    ("practice-intro-linear", dict(practice={"lqr_r": 1e6}), Status.CONDITIONAL),
]


PAST = {  # rows outside the validated ranges
        "practice-saturation-fig5", "practice-saturation-region", "practice-gain-nonlinear",
        "practice-intro-linear"}


@pytest.mark.parametrize("claim_id, override, status", PARAMS, ids=[p[0] for p in PARAMS])
def test_wrong_parameters_change_the_verdict(claim_id, override, status):
    before = run(get(claim_id), CTX).status
    ctx = _past_validation(**override) if claim_id in PAST else _with(override)
    after = run(get(claim_id), ctx).status
    assert (before != status, after) == (True, status)


# Practice findings that compare a practical variant with the nominal loop: for gains that
# are not Hurwitz (14) the nominal loop itself diverges, so each is not applicable, naming
# (14), and says so before anything is simulated.
GATED = ("practice-gain-ratio", "practice-60-physics-plant", "practice-noise-gain",
         "practice-critical-ts", "practice-saturation-fig5", "practice-saturation-region",
         "practice-sigma-tradeoff", "practice-gain-nonlinear", "practice-47-uncertain",
         "practice-noise", "practice-sampled-nonlinear", "practice-def2-global",
         "practice-def3-form", "practice-56-theorem", "practice-model-errors")
UNSTABLE = _with({"controller": {"gains": [1.5, 1.5, -1.0]}})


@pytest.mark.parametrize("claim_id", GATED)
def test_a_loop_that_is_not_hurwitz_makes_the_finding_not_applicable(claim_id):
    record = run(get(claim_id), UNSTABLE, contain=True)
    names = [h["name"] for h in record.evidence["not_applicable"]["failing_hypotheses"]]
    assert (record.status, "hurwitz" in names) == (Status.INCONCLUSIVE, True)


def test_the_noise_record_reports_the_transfer_peak_above_the_instantaneous_gain():
    rc = run(get("practice-noise-gain"), CTX).recomputed
    assert rc["peak_deg_per_cm"] > rc["deg_per_cm"] and "static" not in run(get("practice-noise-gain"), CTX).finding


def test_the_remus_record_reports_the_coupled_heave_pitch_mode():
    heave = run(get("practice-61-remus"), CTX).evidence["heave_kept"]
    assert (heave["stable"], heave["growth_rate_1_s"] > 0,
            all(re < 0 for re, _ in heave["poles_without_munk_moment"])) == (False, True, True)


def test_the_baseline_table_of_a_loop_without_a_critical_period_prints_no_unit_after_n_a():
    """(21) and the small-angle law of a non-Hurwitz design have no critical sample period:
    the table says n/a for it, with no unit after it (NEVER_PRINTED)."""
    import re
    from claims._format import NEVER_PRINTED
    finding = run(get("practice-baseline-table"), UNSTABLE, contain=True).finding
    assert ("Ts* n/a," in finding,
            [name for name, pattern in NEVER_PRINTED.items() if re.search(pattern, finding)]) == (True, [])


def test_the_physics_plant_has_a_tail_error_only_when_its_run_completes():
    record = run(get("practice-gain-nonlinear"), shared_context(None))
    plant = record.evidence["physics_plant"]
    assert (plant["exit"] == "completed") == (plant["tail_max_abs_e1"] is not None), plant


@pytest.mark.parametrize("sigma", [0.025, 0.1])
def test_the_trade_off_says_which_unsaturated_runs_leave_the_domain_as_the_oracle_does(sigma):
    from analysis.practice.scenarios import T_TASK
    from tests.oracle.brute import Loop, simulate
    row = next(r for r in run(get("practice-sigma-tradeoff"), shared_context(None)).recomputed
               if r["sigma"] == sigma)
    loop = Loop.of({"controller": {"sigma": sigma}})
    assert row["unsaturated_run_completed"] == simulate(loop, loop.x0, T_TASK, peak=False).completed


def test_the_baseline_table_says_which_peaks_end_where_a_run_stops():
    record = run(get("practice-baseline-table"), shared_context(None))
    rows = record.recomputed
    assert all(r["run_completed"] == (r["rms_command_deg"] is not None) for r in rows.values()), rows
    stopped = [n for n, r in rows.items() if not r["run_completed"]]
    assert [n for n in rows if f"{n}: " in record.evidence["finding"] and n in stopped] == stopped
    assert record.evidence["finding"].count("before the run stops") == len(stopped)
