"""The bounds of Theorem 4's proof checked on simulated trajectories of the vehicle:
(41) pointwise, (46) and (47) over time, (49) in integral form.

Each is checked on the Monte-Carlo batch (claims.dynamic._sim_common.montecarlo: 10^4
trajectories of 100 s, initial states in two boxes, four disturbance shapes with
sup |theta| <= 0.5, seed params.simulation.mc_seed), up to each trajectory's
exit time, against two readings of the constants ("printed", "suite").
"""
from __future__ import annotations

import numpy as np

from analysis.simulation.measures import STATE_TOL
from analysis.simulation.trajectories import REASONS
from analysis.simulation.measures import Summary
from analysis.simulation.scenarios import MC_SAVE_DT
from claims import Status, Verdict, claim
from claims._audit import NOT_COMPARABLE
from claims.dynamic._sim_common import (HALF_STEP_RULE, PRINTED_N2, accuracy_line, half_step_check,
                                        half_step_values, half_step_words, mc_evidence, montecarlo,
                                        past_pitch, printed_reading_comparable, rest_start, worst)

# the two readings of a bound, as a verdict and its recomputed values name them (the
# evidence keeps the labels): "printed" alone would read as a value the paper printed
READINGS = {"suite": "with the exact P of (16)", "printed": f"with the printed P_pd (63) and N2 = {PRINTED_N2:g}"}
RECOMPUTED_KEYS = {"suite": "with_exact_P", "printed": "with_printed_P_and_N2"}


def _recomputed(s: Summary, per: dict) -> dict:
    return {RECOMPUTED_KEYS.get(lab, lab): per[lab]["worst"] for lab in s.labels}

# (41) is algebraic in (e_bar, x2, theta): its two sides are sums of O(10) float terms,
# so a relative excess below 1e-9 is rounding; any real violation seen is O(1e-2) or more.
REL_TOL_41 = 1e-9


def _minimal(ctx, values_of) -> dict:
    """The shrunk counterexample (start at rest, no disturbance) rerun at ctx's parameters."""
    m = rest_start(ctx)
    return {"x0": [0.0, 0.0, 0.0], "theta": 0.0, "t_final": 20.0,
            "value_per_reading": dict(zip(m.labels, (float(v) for v in values_of(m)[0]))),
            "source": "hypothesis find + shrink, tests/fixtures/sim_bound_counterexamples.json",
            "rerun": "pytest tests/property/test_sim_bounds.py -k kept"}


def _case(s: Summary, k: int, beyond: np.ndarray) -> dict:
    return {"trajectory": k, "x0": [float(v) for v in s.x0[k]],
            "exit": REASONS[int(s.reason[k])], "t_exit": float(s.t_exit[k]),
            "max_abs_x2_rad": float(s.max_x2[k]), "passes_pitch_max": bool(beyond[k]),
            "rerun": f"reproduce claim ID (Monte-Carlo trajectory {k} of simulation.mc_seed)"}


def _violations_past(beyond, per: dict, fails: dict) -> str:
    """", and every violation is on one of them" when each failing reading fails only on
    trajectories past the pitch domain; "" otherwise."""
    past = fails and beyond.any() and all(per[lab]["violations"] == per[lab]["violations_past_pitch_max"]
                                          for lab in fails)
    return ", and every violation is on one of them" if past else ""


def judge(s: Summary, values: np.ndarray, limit: float, what: str, rerun: str, *, pitch_max: float,
          accurate: bool = True, printed_comparable: bool = True, inaccurate: str = "",
          rechecked=None):
    """Verdict parts from per-trajectory values (B, J) that must stay <= limit per reading,
    judged on the trajectories that stay in the domain (|cos x2| >= cos_min); those of them
    that pass |x2| = pitch_max, the declared domain, are counted in the finding.

    holds: every reading within limit on every trajectory; conditional: the same, but
    only on the trajectories that stay in the controller's domain, some having left it
    (the bounds are claimed for all); corrected: the printed reading fails and the
    suite's holds; refuted: the suite's reading fails as well; inconclusive: the
    integrator's accuracy estimate exceeds the tolerance the bounds are granted (the
    finding then starts with `inaccurate`, one line saying why), or a deciding trajectory
    re-run at half the step (`rechecked`, see _sim_common.half_step_check) changes side of the limit
    or stops. With printed_comparable False (an audit whose parameters are not those the
    paper printed P, N2 for) the printed reading is reported but does not decide the verdict.
    """
    every = s.completed
    beyond, past_note = past_pitch(s, every, pitch_max)
    per = {}
    fails = {}
    for j, label in enumerate(s.labels):
        value, k = worst(values[:, j], every)
        case = _case(s, k, beyond)
        case["rerun"] = case["rerun"].replace("ID", rerun)
        per[label] = {"worst": value, **case, "violations": int((values[every, j] > limit).sum()),
                      "violations_past_pitch_max": int((values[beyond, j] > limit).sum())}
        if value > limit and (printed_comparable or label != "printed"):
            fails[label] = value
    judged = [lab for lab in s.labels if printed_comparable or lab != "printed"]
    crossing = set()
    if rechecked is not None:
        for label, check in half_step_check(values, rechecked, limit,
                                             [(j, lab) for j, lab in enumerate(s.labels) if lab in judged]).items():
            per[label]["half_step"] = check
            crossing.update(check["crossing_the_limit"])
    suite_ok = "suite" not in fails
    within = Status.HOLDS if every.all() else Status.CONDITIONAL
    status = (Status.INCONCLUSIVE if not accurate or crossing else within if not fails else
              Status.CORRECTED if suite_ok else Status.REFUTED)
    parts = [f"{READINGS.get(lab, lab)}: worst {what} {per[lab]['worst']:.3g}" for lab in judged]
    finding = (f"{'; '.join(parts)} over the {int(every.sum())} of {len(s.reason)} Monte-Carlo "
               f"trajectories that stay in the domain") + past_note + _violations_past(beyond, per, fails)
    if len(judged) < len(s.labels):
        finding += f" (printed reading not judged: {NOT_COMPARABLE})"
    if status is Status.INCONCLUSIVE:
        finding = ((inaccurate or "integrator accuracy estimate above tolerance") if not accurate
                   else half_step_words(crossing)) + ": " + finding
    if status is Status.CORRECTED:
        finding = "holds with the exact P, fails with the printed constants; " + finding
    return status, finding, per


def _judge_mc(ctx, mc, measure, limit, what, rerun):
    """judge measure(summary) on the Monte Carlo at ctx's parameters (pitch domain, accuracy,
    printed reading, the deciding trajectories re-run at half the step)."""
    return judge(mc.summary, measure(mc.summary), limit, what, rerun, pitch_max=ctx.params.domain.pitch_max,
                 accurate=mc.accurate, printed_comparable=printed_reading_comparable(ctx),
                 inaccurate=accuracy_line(ctx, mc), rechecked=half_step_values(mc, measure))


@claim(id="sim-47-pointwise", equations=["47", "46", "44"],
       statement="Along every trajectory |e1(t)| <= sqrt(V(t0)/(sigma delta lam_min)) "
                 "exp(-(N2/2 omega2) t) + sqrt(omega2/(2 N2 sigma delta lam_min)) sup |theta|.",
       printed={"N2": PRINTED_N2, "P_pd": "(63)"})
def pointwise_47(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    status, finding, per = _judge_mc(ctx, mc, lambda m: m.ratio_47, 1.0, "|e1| / bound",
                                     "sim-47-pointwise")
    return Verdict(status, recomputed=_recomputed(s, per),
                   finding=finding,
                   evidence={"per_reading": per, "integrator_accuracy": mc.accuracy,
                             "half_step": HALF_STEP_RULE,
                             "tightness": "worst observed / bound, per reading",
                             "tolerance": f"bound + {STATE_TOL} (integrator accuracy of e1, "
                                          "established against DOP853)",
                             "sampling": "every RK4 step, sup |theta| over the evaluated stages",
                             "monte_carlo": mc_evidence(ctx),
                             "rerun": "reproduce claim sim-47-pointwise",
                             "hypothesis": "tests/property/test_sim_bounds.py (batches of mixed "
                                           "disturbance shapes, sigma, declared bounds)"},
                   figures=("sim_fig5_tracking",))


@claim(id="sim-49-integral", equations=["49", "48"],
       statement="Along every trajectory int_0^t e1^2 <= V(t0)/N2 + (1/(2 N2)) int_0^t theta^2.",
       printed={"N2": PRINTED_N2, "P_pd": "(63)"})
def integral_49(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    status, finding, per = _judge_mc(ctx, mc, lambda m: m.ratio_49, 1.0, "int e1^2 / bound",
                                     "sim-49-integral")
    return Verdict(status, recomputed=_recomputed(s, per),
                   finding=finding,
                   evidence={"per_reading": per, "integrator_accuracy": mc.accuracy,
                             "half_step": HALF_STEP_RULE,
                             "tightness": "worst observed / bound, per reading",
                             "tolerance": "integrals carried as RK4 states; slack "
                                          f"(sqrt(lhs) + sqrt(t) {STATE_TOL})^2 - lhs",
                             "horizon": "[0, t_exit] (t_exit = 100 s for completed trajectories)",
                             "monte_carlo": mc_evidence(ctx),
                             "rerun": "reproduce claim sim-49-integral",
                             "hypothesis": "tests/property/test_sim_bounds.py"})


@claim(id="sim-41-derivative", equations=["41", "38", "37"],
       statement="Along trajectories dV/dt <= -N2 ||e_bar||^2 + (1/2) ||theta||^2 with "
                 "V = sigma delta e_bar^T P_pd e_bar.",
       printed={"N2": PRINTED_N2, "P_pd": "(63)"}, expect="corrected")
def derivative_41(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    status, finding, per = _judge_mc(ctx, mc, lambda m: m.relative_41, REL_TOL_41, "(dV/dt - rhs) / scale",
                                     "sim-41-derivative")
    return Verdict(status, recomputed=_recomputed(s, per),
                   finding=finding,
                   evidence={"per_reading": per, "integrator_accuracy": mc.accuracy,
                             "half_step": HALF_STEP_RULE,
                             "minimal_counterexample": _minimal(
                                 ctx, lambda m: m.relative_41),
                             "measure": "max over samples of dV/dt - (-N2 ||e_bar||^2 + theta^2/2), "
                                        "relative to max(|dV/dt| + |rhs|); > 0 is a violation",
                             "dV_dt": "2 sigma delta e_bar^T P de_bar/dt with de_bar/dt from (61) at the "
                                      "sampled state, control and disturbance (exact, not differenced)",
                             "tolerance": f"relative excess <= {REL_TOL_41} (rounding)",
                             "why_printed_fails": "P (63) does not solve (16): A^T P + P A + I != 0 "
                                                  "(claim lyapunov-63), so dV/dt has an indefinite "
                                                  "quadratic part",
                             "sampling": f"every {MC_SAVE_DT} s",
                             "rerun": "reproduce claim sim-41-derivative"})


@claim(id="sim-46-lyapunov", equations=["46", "45"],
       statement="Along trajectories V(t) <= V(t0) exp(-(N2/omega2) t) + omega2/(2 N2) sup |theta|^2.",
       printed={"N2": PRINTED_N2, "P_pd": "(63)"}, expect="corrected")
def lyapunov_46(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    status, finding, per = _judge_mc(ctx, mc, lambda m: m.ratio_46, 1.0, "V / bound", "sim-46-lyapunov")
    return Verdict(status, recomputed=_recomputed(s, per),
                   finding=finding,
                   evidence={"per_reading": per, "integrator_accuracy": mc.accuracy,
                             "half_step": HALF_STEP_RULE,
                             "minimal_counterexample": _minimal(ctx, lambda m: m.ratio_46),
                             "tightness": "worst observed / bound (1 at t = 0 "
                                                              "by construction)",
                             "tolerance": f"bound + 2 sqrt(omega2 V) {STATE_TOL} + omega2 {STATE_TOL}^2",
                             "sampling": f"every {MC_SAVE_DT} s; sup |theta| over the samples",
                             "rerun": "reproduce claim sim-46-lyapunov"},
                   figures=("sim_fig5_panels",))
