"""Theorem 4's global statements checked on simulated trajectories: the final
attractor B_r (50)-(51), the rate (55), "globally solvable", "without restricting
the pitch angle", and attenuation by N2. The actuator finding, the Fig. 5 run and the
tightness of the bounds are in `sim_global_findings`."""
from __future__ import annotations

import numpy as np

from analysis.simulation import core as S
from analysis.simulation.measures import STATE_TOL
from claims import Inapplicable, Status, Verdict, claim
from claims._audit import design, disturbance_text, require
from claims._format import count, num, start_set, union
from claims.dynamic._sim_common import (HALF_STEP_RULE, ROA_DEPTHS, ROA_PITCHES, SWEEP_SIGMAS,
                                        applies_note, level_starts, linear_starts,
                                        mc_evidence, montecarlo, montecarlo_or_none, outside_start,
                                        past_pitch, readings, roa, run_start, suite_half_step, sweep,
                                        tail_over_radius, why_inconclusive, worst)


def _counterexample(ctx):
    """The level start nearest 0 outside the tracking set, rerun: (e1, Exit, tail |e1|, edge)."""
    starts = level_starts(ctx).starts
    e1 = outside_start(starts)
    ex, tail = run_start(ctx, e1)
    around = starts.interval_around(0.0)
    edge = None if around is None else (around[1] if e1 > around[1] else around[0])
    return e1, ex, tail, edge


def _outcome(ex, tail, tol) -> str:
    if ex.reason != "completed":
        return f"reaches {ex.reason} at t = {num(ex.time, 3)} s"
    return f"stays in the domain but its tail |e1| = {num(tail, 3, against=tol)} m exceeds {num(tol)} m"


@claim(id="sim-attractor-50-51", equations=["50", "51", "23e"],
       statement="The ball B_r, r = sqrt(N1/N2), is a global final attractor: every trajectory "
                 "ends in ||e_bar|| <= r.",
       printed={"N1": 0.125, "N2": 1.75}, expect="refuted")
def attractor(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    r = s.radius[:, 0]
    done = s.completed
    origin = bool(r[0] == 0)   # no disturbance: N1 = 0, B_r is the origin
    # with r = 0 the tail is judged in absolute terms, against the integrator's accuracy
    tail, k = worst(tail_over_radius(s)[:, 0], done)
    check, moved = suite_half_step(mc, tail_over_radius)
    beyond, past = past_pitch(s, done, ctx.params.domain.pitch_max)
    e1, ex, ex_tail, edge = _counterexample(ctx)
    ebar0 = float(np.hypot(e1, ctx.params.controller.sigma * ctx.params.reference.amplitude
                           * ctx.params.reference.frequency))
    inside = bool(ebar0 <= r[0])
    tol = ctx.params.practice.track_tol
    diverged = ex.reason != "completed" or (ex_tail is not None and ex_tail > tol)
    left = int((~done).sum())
    # the level start's own run refutes whatever the Monte Carlo's accuracy; the tails only
    # where the Monte Carlo's step is checked
    why = why_inconclusive(ctx, mc, moved)
    status = (Status.REFUTED if diverged else Status.INCONCLUSIVE if why else
              Status.REFUTED if tail > 1.0 else Status.CONDITIONAL if left else Status.HOLDS)
    where = ("at the origin" if tail <= 1.0 else "away from the origin") if origin else \
        "deep inside B_r" if tail <= 0.1 else "inside B_r" if tail <= 1.0 else "outside B_r"
    ball = (f"{where} (r = 0: no disturbance; worst tail ||e_bar|| / integrator tolerance {STATE_TOL:g} = "
            if origin else f"{where} (worst tail ||e_bar||/r = ")
    reason = f"{why}: " if status is Status.INCONCLUSIVE else ""
    level = (f"; from the level start x0 = ({num(e1, against=edge)}, 0, 0), ||e_bar(0)|| = "
             f"{num(ebar0, 3, against=r[0])} {'<' if inside else '>'} r = {num(r[0], 3, against=ebar0)}, "
             f"the loop {_outcome(ex, ex_tail, tol)}" if diverged else "")
    return Verdict(
        status,
        recomputed={"r": float(r[0]), ("worst_tail_ebar_over_state_tol_completed" if origin else
                                       "worst_tail_ebar_over_r_completed"): tail,
                    "exited_fraction": float(1 - done.mean())},
        finding=reason + (f"trajectories that stay in the domain end {ball}{tail:.3g}){past}, but {left} of "
                          f"{len(done)} leave the domain first" if left else
                          f"every trajectory ends {ball}{tail:.3g}){past}") + level,
        evidence={"counterexample": {"x0": [e1, 0.0, 0.0], "exit": ex.reason,
                                     "t_exit": ex.time, "state_at_exit": list(ex.state),
                                     "tail_max_abs_e1_m": ex_tail,
                                     "ebar0_norm": ebar0, "starts_inside_B_r": inside,
                                     "rerun": "reproduce claim sim-attractor-50-51"},
                  "level_starts_tracked": level_starts(ctx).to_json(),
                  "tail": "max ||e_bar|| over the second half of each run's horizon",
                  "monte_carlo": {**mc_evidence(ctx), "integrator_accuracy": mc.accuracy},
                  "worst_tail_trajectory": k, "completed_past_pitch_max": int(beyond.sum()),
                  "half_step": {"rule": HALF_STEP_RULE, **(check or {})}},
        figures=("sim_roa",))


@claim(id="sim-55-rate", equations=["55", "52", "53", "23d"],
       statement="Outside B_r, ||e_bar(t)|| <= sqrt(omega2/omega1) ||e_bar(t0)|| exp(-alpha* t/2): "
                 "the convergence rate toward B_r is alpha*/2.",
       printed={"alpha_star": "(23d) with r = sqrt(N1/N2)"})
def rate_55(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    outside = s.starts_outside_ball & s.completed
    k0 = readings(ctx, np.array([ctx.params.controller.sigma]))[0]
    alpha = float(k0.alpha_star[0])
    # alpha* of (23d) is identically 0 when r = sqrt(N1/N2) > 0 (claim rate-23d): exact
    # test on N1, not on the float alpha (which rounds to ~1e-16)
    vacuous = bool(k0.N1[0] > 0)
    value, k = worst(s.ratio_55[:, 0], outside)
    ok = value is not None and value <= 1.0
    left = int((~s.completed).sum())
    check, moved = suite_half_step(mc, lambda m: m.ratio_55[:, :1], outside)
    why = why_inconclusive(ctx, mc, moved)
    if why:
        status = Status.INCONCLUSIVE
    elif not outside.any():
        status = Status.INCONCLUSIVE
    elif not ok:
        status = Status.REFUTED
    else:   # a bound that promises no decay, or one seen only on trajectories in the domain
        status = Status.CONDITIONAL if (vacuous or left) else Status.HOLDS
    beyond, past = past_pitch(s, outside, ctx.params.domain.pitch_max)
    seen = (f"on the {count(int(outside.sum()), 'completed trajectory')} starting outside B_r (worst "
            f"||e_bar|| / bound = {value:.3g}){past}") if outside.any() else ""   # value None: none
    finding = (f"no completed Monte-Carlo trajectory starts outside B_r (r = {float(k0.r[0]):.3g} m): "
               "nothing to check" if not outside.any() else
               f"vacuous: (55) holds {seen}, but alpha* = 0: with r = sqrt(N1/N2), (23d) is "
               "identically 0, so (55) promises no decay at all" if ok and vacuous else
               f"(55) holds {seen} with alpha* = {alpha:.3g}/s" if ok else
               f"worst ||e_bar|| / bound = {value:.3g} with alpha* = {alpha:.3g} on "
               f"{count(int(outside.sum()), 'completed start')} outside B_r{past}")
    if why:
        finding = f"{why}: {finding}"
    evidence = {"worst_trajectory": k, "x0": [float(v) for v in s.x0[k]] if k >= 0 else None,
                "alpha_star_note": "N2/omega2 - N1/(omega2 r^2) = 0 at r^2 = N1/N2; (52) also "
                                   "divides N1 by omega2 ||y||^2 where V <= omega2 ||y||^2 "
                                   "needs omega1, so its direction is unsupported",
                "checked_while": "||e_bar|| > r, from t = 0 to the first entry into B_r",
                "hypothesis": "tests/property/test_sim_global.py::test_55_holds_while_outside_B_r",
                "tolerance": f"bound + {STATE_TOL}", "integrator_accuracy": mc.accuracy,
                "left_domain": left, "judged_past_pitch_max": int(beyond.sum()),
                "half_step": {"rule": HALF_STEP_RULE, **(check or {})},
                "rerun": "reproduce claim sim-55-rate"}
    if vacuous:
        evidence["vacuous"] = ("alpha* = 0 identically: (55) reduces to ||e_bar(t)|| <= "
                               "sqrt(omega2/omega1) ||e_bar(0)||, a bound without decay; "
                               "conditional rather than holds because it promises no rate")
    return Verdict(
        status,
        recomputed={"alpha_star": alpha, "worst_ratio": value,
                    "completed_trajectories_starting_outside_B_r": int(outside.sum())},
        finding=finding, evidence=evidence)


@claim(id="sim-global-solvable", equations=["21", "47", "49"],
       statement="Theorem 4: the tracking problem is globally solvable by (21) for the vehicle "
                 "(every initial state, every bounded disturbance).",
       printed="globally solvable", expect="refuted")
def global_solvable(ctx):
    mc = montecarlo_or_none(ctx)
    s = mc.summary if mc is not None else None
    tracked = level_starts(ctx)
    domain = level_starts(ctx, "domain")
    st = tracked.starts
    e1, ex, tail, edge = _counterexample(ctx)
    tol = ctx.params.practice.track_tol
    reasons = ({S.REASONS[i]: int((s.reason == i).sum()) for i in range(len(S.REASONS))}
               if s is not None else None)
    whole = len(st.intervals) == 1 and st.open_lo and st.open_hi
    fails = ex.reason != "completed" or (tail is not None and tail > tol)
    refuted = fails or not whole or (s is not None and not s.completed.all())
    if not st.accurate and not fails and (s is None or s.completed.all()):
        refuted = None
    if not refuted and not design(ctx).applies:   # never "holds" on a loop Theorem 4 does not cover
        raise Inapplicable(f"{applies_note(ctx)}every level start of the scan tracks "
                           f"({start_set(st)}), but no guarantee stands behind it",
                           hypotheses=[{"name": h.name, "hypothesis": h.label, "margin": h.margin,
                                        "detail": h.detail} for h in design(ctx).failing()])
    lin = linear_starts(ctx)
    around = st.interval_around(0.0)
    guard = reasons.get("control_bound", 0) if s is not None else 0
    mc_part = (f"; {reasons.get('pitch_singular', 0)} of {len(s.reason)} Monte-Carlo "
               f"trajectories hit |cos x2| < {ctx.params.simulation.cos_min}"
               + (f" and {guard} the command guard |u| > u_max first" if guard else "")
               if s is not None else " (no Monte Carlo: its bounds are undefined here)")
    where = (f"{start_set(st)} (sigma = {num(ctx.params.controller.sigma)}; scan resolution "
             f"{num(st.resolution, 3)} m, edges within {num(st.edge_error, 2)} m"
             + ("; 0 is not in it" if not st.contains(0.0) else "") + ")")
    status = Status.INCONCLUSIVE if refuted is None else Status.REFUTED if refuted else Status.HOLDS
    tracks = (f"from a level start the loop tracks only for initial depth errors in {where}"
              if not st.empty else
              f"from no level start of the scan [{num(st.lo)}, {num(st.hi)}] m does the loop track "
              f"({start_set(st)}; sigma = {num(ctx.params.controller.sigma)}, scan resolution "
              f"{num(st.resolution, 3)} m)")
    finding = (f"{applies_note(ctx)}{tracks}; x0 = "
               f"({num(e1, against=edge)}, 0, 0) {_outcome(ex, tail, tol)}{mc_part}"
               if refuted else
               f"the level starts' set is not accurate ({_accuracy(st)}): {where}" if refuted is None
               else f"every level start of the scan tracks ({where}) and every simulated trajectory completes")
    return Verdict(
        status,
        recomputed={"depth_error_limits_m": list(around) if around else None,
                    "level_starts_tracked_m": [list(iv) for iv in st.intervals],
                    "level_starts_in_domain_m": [list(iv) for iv in domain.starts.intervals],
                    "outcomes": reasons,
                    "linear_theta0_level_starts_m": [list(iv) for iv in lin.intervals],
                    "region_of_attraction_tracked_fraction": {
                        f"sigma={sig:g}": float(ok.mean()) for sig, (ok, _) in roa(ctx).items()},
                    "region_of_attraction_grid": {"depth_error_m": [float(ROA_DEPTHS[0]),
                                                                    float(ROA_DEPTHS[-1])],
                                                  "pitch_deg": [float(np.degrees(ROA_PITCHES[0])),
                                                                float(np.degrees(ROA_PITCHES[-1]))],
                                                  "shape": [len(ROA_DEPTHS), len(ROA_PITCHES)]}},
        finding=finding,
        evidence={"counterexample": {"x0": [e1, 0.0, 0.0], "exit": ex.reason,
                                     "t_exit": ex.time, "state_at_exit": list(ex.state),
                                     "tail_max_abs_e1_m": tail,
                                     "theta": f"the parameters' d_q = {num(ctx.params.disturbance.amplitude)} "
                                              f"sin({num(ctx.params.disturbance.frequency)} t)",
                                     "rerun": "reproduce claim sim-global-solvable"},
                  "level_starts_tracked": tracked.to_json(),
                  "level_starts_in_domain": domain.to_json(),
                  "depth_error_limits_m": "the component of the tracked set that contains 0 "
                                          "(none when 0 itself does not track)",
                  "hypothesis": "tests/property/test_level_starts.py checks these sets against an "
                                "independent solve_ivp loop (tests/oracle/brute.py)",
                  "domain_exit_rule": "stop when |cos x2| < cos_min or cos x2 changes sign in a step",
                  "cross_check": {"linear_34b_theta0": [list(iv) for iv in lin.intervals],
                                  "note": "the exact linear closed loop (34b) with theta = 0 "
                                          "(claim no-small-pitch): a different method and no "
                                          "disturbance, so its edges differ from the simulated ones"}},
        figures=("sim_roa",))


def _accuracy(st) -> str:
    parts = []
    if not st.edges_verified:
        parts.append("an edge re-check disagreed")
    if not st.tolerance_met:
        parts.append(f"widest edge bracket {num(st.widest_bracket, 3)} m > {num(st.tol)} m")
    if st.step_verified is False:
        parts.append("half the step classifies an edge probe differently")
    return "; ".join(parts) or "accurate"


@claim(id="sim-pitch-unrestricted", equations=["61", "64b"],
       statement="The controller tracks without restricting the pitch angle.",
       printed="without restricting constraint on the small pitch angle")
def pitch(ctx):
    mc = montecarlo_or_none(ctx)
    maps = roa(ctx)
    ok, _ = maps[ctx.params.controller.sigma]
    zero = int(np.argmin(np.abs(ROA_DEPTHS)))
    level_ok = ok[zero]
    max_pitch_deg = float(np.degrees(np.abs(ROA_PITCHES[level_ok])).max()) if level_ok.any() else 0.0
    if mc is not None:
        s = mc.summary
        crossed = int((s.reason == S.REASONS.index("pitch_singular")).sum())
        guard = int((s.reason == S.REASONS.index("control_bound")).sum())
        where = f"{crossed} of {len(s.reason)} Monte-Carlo runs stop there" + (
            f", {guard} more at the command guard |u| > u_max first (simulation.u_max; which "
            "stop comes first depends on the integrator step)" if guard else "")
    else:
        stopped = ~ok
        crossed = guard = None
        where = f"{int(stopped.sum())} of {ok.size} starts of the region-of-attraction grid stop there within 30 s"
    if max_pitch_deg > 0 and not design(ctx).applies:   # no conditional verdict on such a loop
        raise Inapplicable(f"{applies_note(ctx)}from zero depth error, initial pitch up to "
                           f"{num(max_pitch_deg, 3)} deg stays in the domain for 30 s; {where}",
                           hypotheses=[{"name": h.name, "hypothesis": h.label, "margin": h.margin,
                                        "detail": h.detail} for h in design(ctx).failing()])
    return Verdict(
        Status.CONDITIONAL if max_pitch_deg > 0 else Status.REFUTED,
        recomputed={"max_initial_pitch_tracked_deg": max_pitch_deg,
                    "trajectories_stopped_at_cos_min": crossed,
                    "trajectories_stopped_by_the_command_guard": guard},
        finding=(f"{applies_note(ctx)}large pitch is fine inside |x2| < 90 deg (from zero depth "
                 f"error, initial pitch up to {max_pitch_deg:.0f} deg is tracked) but no trajectory "
                 f"can pass +-90 deg: {where}" if max_pitch_deg > 0 else
                 f"{applies_note(ctx)}no initial pitch is tracked even from zero depth error, and no "
                 f"trajectory can pass +-90 deg: {where}"),
        evidence={"condition": "|x2(t)| < pi/2 for all t (u_d = L_g L_f^2 h of (64b), a multiple of "
                               "cos x2, vanishes at +-pi/2)", "map": "sim_roa figure (depth error x pitch)",
                  "hypothesis": "tests/property/test_sim_global.py::"
                                "test_level_depth_starts_at_any_pitch_inside_the_domain_are_tracked",
                  "rerun": "reproduce claim sim-pitch-unrestricted"},
        figures=("sim_roa",))


def judge_attenuation(sw: dict) -> dict:
    """Facts of the sigma sweep: with delta maximising N2, do the measured tail error and
    the bound's disturbance term both fall as sigma falls, with the measurement within
    the bound and every run in the domain? ("ok"); and how the fixed-delta bound moves."""
    sig, rule = np.array(sw["sigma"]), np.array(sw["delta_rule"])
    meas = np.array(sw["measured_tail_e1"], float)   # None (a run that left) reads as nan
    bound = np.array(sw["bound_disturbance_term"])
    best, fixed = rule == "maximise_N2", rule != "maximise_N2"
    order = np.argsort(-sig[best])
    m_best, b_best = meas[best][order], bound[best][order]
    facts = {"measured_falls": bool(np.all(np.diff(m_best) < 0) and np.all(m_best > 0)),
             "bound_falls": bool(np.all(np.diff(b_best) < 0)),
             "within_bound": bool(np.all(meas <= bound)),
             "all_completed": bool(np.all(sw["completed"])),
             "fixed_delta_N2_max": float(np.array(sw["N2"])[fixed].max()),
             "fixed_delta_bound_range": [float(bound[fixed].min()), float(bound[fixed].max())]}
    facts["ok"] = all(facts[k] for k in ("measured_falls", "bound_falls", "within_bound",
                                         "all_completed"))
    facts["slope"] = (float(np.polyfit(np.log(sig[best]), np.log(m_best), 1)[0])
                      if facts["measured_falls"] else None)
    return facts


@claim(id="sim-attenuation-N2", equations=["22a", "47"],
       statement="The influence of disturbances on the tracking error can be arbitrarily attenuated "
                 "by adjusting N2.",
       printed="arbitrarily attenuated by adjusting N2")
def attenuation(ctx, sw=None):
    if sw is None:
        require(ctx, "hurwitz", "lyapunov_pd")
        if ctx.params.disturbance.bound == 0:
            raise Inapplicable("sup|theta| = 0: there is no disturbance to attenuate (the "
                               "bound's disturbance term is 0 and the measured tail is the "
                               "integrator's floor)",
                               hypotheses=[{"name": "disturbance", "hypothesis": "sup|theta| > 0",
                                            "margin": 0.0, "detail": "sup|theta_d + theta_u| = 0"}])
    sw = sweep(ctx) if sw is None else sw
    f, t_final = judge_attenuation(sw), ctx.params.simulation.t_final
    lo, hi = f["fixed_delta_bound_range"]
    return Verdict(
        Status.CONDITIONAL if f["ok"] else Status.REFUTED,
        recomputed={**{k: v for k, v in sw.items()}, "facts": f},
        finding=(f"as sigma falls {SWEEP_SIGMAS[0]} -> {SWEEP_SIGMAS[-1]} the measured worst tail |e1| "
                 f"falls as sigma^{f['slope']:.2f} and the bound's disturbance term falls with N2 when "
                 f"delta maximises N2; with delta fixed at 2, N2 <= {f['fixed_delta_N2_max']:.3g} and "
                 f"the bound's term stays in [{lo:.3g}, {hi:.3g}] m; the price: the level starts that "
                 f"track shrink from {union(sw['depth_limit_m'][0], unit='m')} at sigma = "
                 f"{num(sw['sigma'][0])} to {union(sw['depth_limit_m'][-1], unit='m')} at sigma = "
                 f"{num(sw['sigma'][-1])}") if f["ok"] else
                (f"attenuation not seen: measured falls {f['measured_falls']}, bound falls "
                 f"{f['bound_falls']}, measured within bound {f['within_bound']}, all completed "
                 f"{f['all_completed']}"),
        evidence={"condition": "N2 raised by lowering sigma with delta re-chosen (maximise_N2), "
                               "initial state inside the (shrinking) region of attraction",
                  "measured": f"max |e1| over t in [{num(t_final / 2)}, {num(t_final)}] s (the second "
                              f"half of simulation.t_final), the parameters' {disturbance_text(ctx.params)}, "
                              "x0 on the reference (e_bar(0) = 0); none for a run that leaves the domain",
                  "hypothesis": "tests/property/test_sim_global.py::"
                                "test_smaller_sigma_attenuates_the_disturbance (random sigma pairs)",
                  "rerun": "reproduce claim sim-attenuation-N2"},
        figures=("sim_attenuation",))
