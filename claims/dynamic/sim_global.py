"""Theorem 4's global statements checked on simulated trajectories: the final
attractor B_r (50)-(51), the rate (55), "globally solvable", "without restricting
the pitch angle", and attenuation by N2; plus the actuator finding (not a claim of
the paper)."""
from __future__ import annotations

import numpy as np

from analysis.simulation import core as S
from analysis.simulation.scenarios import MC_PARTS
from claims import Status, Verdict, claim
from claims.dynamic._sim_common import (ROA_DEPTHS, ROA_PITCHES,
                                SWEEP_SIGMAS, depth_limits, fig5, montecarlo, readings, roa,
                                sweep, worst)


def _counterexample(ctx, e1):
    """The level start x0 = (e1, 0, 0) just beyond the depth limit, simulated."""
    tr = S.simulate(S.batch(ctx.params, x0=[e1, 0.0, 0.0], save_every=100))
    return tr.exit(0)


def _limits(ctx):
    lo, hi = depth_limits(ctx)
    step = 2 * 2.0 / 400**2   # resolution of analysis.simulation.scenarios.depth_limits
    return lo, hi, step


@claim(id="sim-attractor-50-51", equations=["50", "51", "23e"],
       statement="The ball B_r, r = sqrt(N1/N2), is a global final attractor: every trajectory "
                 "ends in ||e_bar|| <= r.",
       printed={"N1": 0.125, "N2": 1.75}, expect="refuted")
def attractor(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    r = s.radius[:, 0]
    done = s.completed
    tail, k = worst(s.tail_ebar / r, done)
    lo, hi, step = _limits(ctx)
    ex = _counterexample(ctx, hi + step)
    ebar0 = float(np.hypot(hi + step, ctx.params.controller.sigma * ctx.params.reference.amplitude
                           * ctx.params.reference.frequency))
    inside = bool(ebar0 <= r[0])
    refuted = bool(ex.reason != "completed" or tail > 1.0)
    return Verdict(
        Status.REFUTED if refuted else Status.HOLDS,
        recomputed={"r": float(r[0]), "worst_tail_ebar_over_r_completed": tail,
                    "exited_fraction": float(1 - done.mean())},
        finding=(f"trajectories that stay in the domain end deep inside B_r (worst tail ||e_bar||/r = "
                 f"{tail:.3g}), but {int((~done).sum())} of {len(done)} leave the domain first; "
                 f"from x0 = ({hi + step:.5g}, 0, 0), ||e_bar(0)|| = {ebar0:.3g} "
                 f"{'<' if inside else '>'} r = {r[0]:.3g}, the loop reaches "
                 f"{ex.reason} at t = {ex.time:.3g} s") if refuted else
                f"every trajectory ends in B_r (worst tail ||e_bar||/r = {tail:.3g})",
        evidence={"counterexample": {"x0": [hi + step, 0.0, 0.0], "exit": ex.reason,
                                     "t_exit": ex.time, "state_at_exit": list(ex.state),
                                     "ebar0_norm": ebar0, "starts_inside_B_r": inside,
                                     "rerun": "reproduce claim sim-attractor-50-51"},
                  "tail": "max ||e_bar|| over the second half of each run's horizon",
                  "monte_carlo": {"size": ctx.params.simulation.mc_size, "seed": ctx.params.simulation.mc_seed, "parts": MC_PARTS,
                                  "integrator_accuracy": mc.accuracy},
                  "worst_tail_trajectory": k},
        figures=("sim_roa",))


@claim(id="sim-55-rate", equations=["55", "52", "53", "23d"],
       statement="Outside B_r, ||e_bar(t)|| <= sqrt(omega2/omega1) ||e_bar(t0)|| exp(-alpha* t/2): "
                 "the convergence rate toward B_r is alpha*/2.",
       printed={"alpha_star": "(23d) with r = sqrt(N1/N2)"})
def rate_55(ctx):
    from analysis.simulation.measures import STATE_TOL
    mc = montecarlo(ctx)
    s = mc.summary
    outside = (s.ebar0 > s.radius[:, 0]) & s.completed
    alpha = float(readings(ctx, np.array([ctx.params.controller.sigma]))[0].alpha_star[0])
    value, k = worst(s.ratio_55[:, 0], outside)
    ok = value <= 1.0
    status = Status.INCONCLUSIVE if not mc.accurate else Status.HOLDS if ok else Status.REFUTED
    return Verdict(
        status,
        recomputed={"alpha_star": alpha, "worst_ratio": value,
                    "completed_trajectories_starting_outside_B_r": int(outside.sum())},
        finding=(f"holds on the {int(outside.sum())} completed trajectories starting outside B_r "
                 f"(worst ||e_bar|| / bound = {value:.3g}), but alpha* = {alpha:.3g}: with r = "
                 f"sqrt(N1/N2), (23d) is identically 0, so (55) promises no decay at all")
                if ok and abs(alpha) < 1e-12 else
                (f"worst ||e_bar|| / bound = {value:.3g} with alpha* = {alpha:.3g} on "
                 f"{int(outside.sum())} completed starts outside B_r"),
        evidence={"worst_trajectory": k, "x0": [float(v) for v in s.x0[k]] if k >= 0 else None,
                  "alpha_star_note": "N2/omega2 - N1/(omega2 r^2) = 0 at r^2 = N1/N2; (52) also "
                                     "divides N1 by omega2 ||y||^2 where V <= omega2 ||y||^2 "
                                     "needs omega1, so its direction is unsupported",
                  "checked_while": "||e_bar|| > r, from t = 0 to the first entry into B_r",
                  "hypothesis": "tests/property/test_sim_global.py::test_55_holds_while_outside_B_r",
                  "tolerance": f"bound + {STATE_TOL}", "integrator_accuracy": mc.accuracy,
                  "rerun": "reproduce claim sim-55-rate"})


@claim(id="sim-global-solvable", equations=["21", "47", "49"],
       statement="Theorem 4: the tracking problem is globally solvable by (21) for the vehicle "
                 "(every initial state, every bounded disturbance).",
       printed="globally solvable", expect="refuted")
def global_solvable(ctx):
    s = montecarlo(ctx).summary
    lo, hi, step = _limits(ctx)
    ex = _counterexample(ctx, hi + step)
    reasons = {S.REASONS[i]: int((s.reason == i).sum()) for i in range(len(S.REASONS))}
    refuted = ex.reason != "completed" or not s.completed.all()
    linear = _linear_threshold(ctx)
    return Verdict(
        Status.REFUTED if refuted else Status.HOLDS,
        recomputed={"depth_error_limits_m": [lo, hi], "outcomes": reasons,
                    "linear_theta0_threshold_m": linear,
                    "region_of_attraction_tracked_fraction": {
                        f"sigma={sig:g}": float(ok.mean()) for sig, (ok, _) in roa(ctx).items()},
                    "region_of_attraction_grid": {"depth_error_m": [float(ROA_DEPTHS[0]),
                                                                    float(ROA_DEPTHS[-1])],
                                                  "pitch_deg": [float(np.degrees(ROA_PITCHES[0])),
                                                                float(np.degrees(ROA_PITCHES[-1]))],
                                                  "shape": [len(ROA_DEPTHS), len(ROA_PITCHES)]}},
        finding=(f"from a level start the loop tracks only for initial depth errors in "
                 f"[{lo:.3g}, {hi:.3g}] m (sigma = {ctx.params.controller.sigma}); x0 = "
                 f"({hi + step:.5g}, 0, 0) reaches {ex.reason} at t = {ex.time:.3g} s; "
                 f"{reasons.get('pitch_singular', 0)} of {len(s.reason)} Monte-Carlo "
                 f"trajectories hit |cos x2| < {ctx.params.simulation.cos_min}")
                if refuted else "every simulated trajectory completes",
        evidence={"counterexample": {"x0": [hi + step, 0.0, 0.0], "exit": ex.reason,
                                     "t_exit": ex.time, "state_at_exit": list(ex.state),
                                     "theta": "paper's d_q = 0.5 sin t",
                                     "rerun": "reproduce claim sim-global-solvable"},
                  "limits_method": "level starts x0 = (e1, 0, 0) on a 400-point grid over [0, 2] m "
                                   "each way, refined once inside the first failing bracket; 30 s",
                  "hypothesis": "tests/property/test_sim_global.py shrinks to the same boundary; "
                                "kept counterexamples in tests/fixtures/sim_global_counterexamples.json",
                  "domain_exit_rule": "stop when |cos x2| < cos_min or cos x2 changes sign in a step",
                  "cross_check": "the upper limit agrees with the threshold of the exact linear "
                                 "closed loop (34b) with theta = 0 (analysis.symbolic.linear_response, claim "
                                 "no-small-pitch), found independently of this integrator"},
        figures=("sim_roa",))


def _linear_threshold(ctx):
    """The depth threshold of the linear closed loop (34b), theta = 0 (claim no-small-pitch)."""
    from analysis.symbolic.linear_response import depth_threshold
    from analysis.symbolic.lyapunov import companion
    p = ctx.params
    a = np.array(companion(list(p.controller.gains)).evalf(), dtype=float)
    value = depth_threshold(a, p.controller.sigma, p.reference.amplitude, p.reference.frequency,
                            abs(p.model.depth_coef))
    return None if value is None else float(value)


@claim(id="sim-pitch-unrestricted", equations=["61", "64b"],
       statement="The controller tracks without restricting the pitch angle.",
       printed="without restricting constraint on the small pitch angle")
def pitch(ctx):
    s = montecarlo(ctx).summary
    maps = roa(ctx)
    ok, _ = maps[ctx.params.controller.sigma]
    zero = int(np.argmin(np.abs(ROA_DEPTHS)))
    level_ok = ok[zero]
    max_pitch_deg = float(np.degrees(np.abs(ROA_PITCHES[level_ok])).max()) if level_ok.any() else 0.0
    crossed = int((s.reason == S.REASONS.index("pitch_singular")).sum())
    return Verdict(
        Status.CONDITIONAL,
        recomputed={"max_initial_pitch_tracked_deg": max_pitch_deg,
                    "trajectories_reaching_cos_x2_0": crossed},
        finding=(f"large pitch is fine inside |x2| < 90 deg (from zero depth error, initial pitch up to "
                 f"{max_pitch_deg:.0f} deg is tracked) but no trajectory can pass +-90 deg: "
                 f"{crossed} of {len(s.reason)} Monte-Carlo runs stop there"),
        evidence={"condition": "|x2(t)| < pi/2 for all t (u_d = -23.889 cos x2 of (64b) vanishes at "
                               "+-pi/2)", "map": "sim_roa figure (depth error x pitch)",
                  "hypothesis": "tests/property/test_sim_global.py::"
                                "test_level_depth_starts_at_any_pitch_inside_the_domain_are_tracked",
                  "rerun": "reproduce claim sim-pitch-unrestricted"},
        figures=("sim_roa",))


def judge_attenuation(sw: dict) -> dict:
    """Facts of the sigma sweep: with delta maximising N2, do the measured tail error and
    the bound's disturbance term both fall as sigma falls, with the measurement within
    the bound and every run in the domain? ("ok"); and how the fixed-delta bound moves."""
    sig, rule = np.array(sw["sigma"]), np.array(sw["delta_rule"])
    meas, bound = np.array(sw["measured_tail_e1"]), np.array(sw["bound_disturbance_term"])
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
    sw = sweep(ctx) if sw is None else sw
    f = judge_attenuation(sw)
    lo, hi = f["fixed_delta_bound_range"]
    return Verdict(
        Status.CONDITIONAL if f["ok"] else Status.REFUTED,
        recomputed={**{k: v for k, v in sw.items()}, "facts": f},
        finding=(f"as sigma falls {SWEEP_SIGMAS[0]} -> {SWEEP_SIGMAS[-1]} the measured worst tail |e1| "
                 f"falls as sigma^{f['slope']:.2f} and the bound's disturbance term falls with N2 when "
                 f"delta maximises N2; with delta fixed at 2, N2 <= {f['fixed_delta_N2_max']:.3g} and "
                 f"the bound's term stays in [{lo:.3g}, {hi:.3g}] m; the price: the largest trackable "
                 f"initial depth error falls {sw['depth_limit_m'][0]:.3g} -> "
                 f"{sw['depth_limit_m'][-1]:.3g} m") if f["ok"] else
                (f"attenuation not seen: measured falls {f['measured_falls']}, bound falls "
                 f"{f['bound_falls']}, measured within bound {f['within_bound']}, all completed "
                 f"{f['all_completed']}"),
        evidence={"condition": "N2 raised by lowering sigma with delta re-chosen (maximise_N2), "
                               "initial state inside the (shrinking) region of attraction",
                  "measured": "max |e1| over t in [50, 100] s, paper's d_q, x0 on the reference "
                              "(e_bar(0) = 0)",
                  "hypothesis": "tests/property/test_sim_global.py::"
                                "test_smaller_sigma_attenuates_the_disturbance (random sigma pairs)",
                  "rerun": "reproduce claim sim-attenuation-N2"},
        figures=("sim_attenuation",))


@claim(id="finding-actuator-limit", equations=["61c", "64a"], kind="finding",
       statement="Not a claim of the paper: the commanded stern-plane angle u = delta_q stays within "
                 "+-simulation.actuator_limit_deg (default 20 deg), a typical limit for vehicles of this class.",
       printed={"claim_of_paper": False})
def actuator(ctx):
    limit = ctx.params.simulation.actuator_limit_deg
    tr, _ = fig5(ctx)
    s = montecarlo(ctx).summary
    peak = float(np.degrees(tr.monitor("max_abs_u")[0]))
    done = s.completed
    deg = np.degrees(s.max_u)
    within = int((deg[done] <= limit).sum())
    late = np.degrees(np.abs(tr.u[0][tr.times >= 10.0])).max()
    gain = ctx.params.controller.gains[0] / ctx.params.controller.sigma**3
    e_lim = float(np.radians(limit) * abs(ctx.params.model.depth_coef
                                                        * ctx.params.model.input_gain) / gain)
    return Verdict(
        Status.CONDITIONAL,
        recomputed={"fig5_peak_deg": peak, "fig5_peak_after_10s_deg": float(late),
                    "mc_completed_within_limit": within, "mc_completed": int(done.sum()),
                    "mc_median_peak_deg": float(np.median(deg[done]))},
        finding=(f"the Fig. 5 run commands {peak:.0f} deg at t = 0 ({late:.2g} deg after 10 s); only "
                 f"{within} of {int(done.sum())} completed Monte-Carlo runs stay within "
                 f"+-{limit:g} deg: the limit holds only for depth errors below about "
                 f"{e_lim:.2g} m (n1/sigma^3 e1 alone saturates it)"),
        evidence={"condition": f"|e1(0)| <~ {e_lim:.2g} m, level start", "not_a_claim_of_the_paper": True,
                  "limit_deg": limit,
                  "u_units": "u of (61c) is the stern-plane command delta_q in rad; shown in degrees",
                  "rerun": "reproduce claim finding-actuator-limit"},
        figures=("sim_fig5_panels",))


@claim(id="sim-fig5-tracking", equations=["61", "64a"],
       statement="Figure 5: under u the depth x1 tracks y_t = sin 0.1t with d_q = 0.5 sin t.",
       printed={"figure": 5, "y_t": "sin 0.1t", "d_q": "0.5 sin t", "initial_state": None})
def fig5_tracking(ctx):
    from claims.dynamic._sim_common import FIG5_DEPTHS, fig5_family
    tr, rd = fig5(ctx)
    fam = fig5_family(ctx)
    late = tr.times >= 0.5 * tr.batch.t_final
    tail = float(np.abs(tr.errors()[0, late, 0]).max()) if tr.completed[0] else None
    suite = rd[0]
    sdl = suite.sigma * suite.delta * suite.lam_min
    ultimate = float((np.sqrt(suite.omega2 / (2 * suite.N2 * sdl)) * ctx.params.disturbance.bound)[0])
    fam_late = fam.times >= 0.5 * fam.batch.t_final
    family = {f"{d:g}": ({"tail_max_abs_e1": float(np.abs(fam.errors()[i, fam_late, 0]).max())}
                         if fam.completed[i] else {"exit": fam.exit(i).reason,
                                                   "t_exit": fam.exit(i).time})
              for i, d in enumerate(FIG5_DEPTHS)}
    ok = tail is not None and tail <= ultimate
    x0 = [float(v) for v in tr.batch.x0[0]]
    tails = [v["tail_max_abs_e1"] for v in family.values() if "tail_max_abs_e1" in v]
    spread = max(tails) / min(tails) - 1 if tails and min(tails) > 0 else 0.0
    exits = [d for d, v in family.items() if "exit" in v]
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED,
        recomputed={"x0": x0, "tail_max_abs_e1_m": tail, "ultimate_bound_47_m": ultimate,
                    "dependence_on_initial_depth_error": family},
        finding=(f"from x0 = {tuple(x0)} the error settles to {tail:.2g} m (t >= 50 s), inside (47)'s "
                 f"ultimate bound {ultimate:.2g} m; level starts e1(0) in {{{', '.join(family)}}} m: "
                 f"tails within {spread:.1%} of each other where the run stays in the domain, "
                 f"domain exits from {exits or 'none'}") if ok else
                f"the Figure 5 run does not track: {tr.exit(0)}",
        evidence={"initial_state_choice": "the paper gives none; params.simulation.initial_state "
                                          "= (0.1 m, 0, 0): a small level depth offset, inside the "
                                          "region of attraction, that shows the transient; "
                                          "overridable with --params",
                  "tolerance": "tail compared with the disturbance term of (47) (suite constants)",
                  "rerun": "reproduce claim sim-fig5-tracking"},
        figures=("sim_fig5_tracking", "sim_fig5_panels"))


@claim(id="finding-tightness", equations=["41", "46", "47", "49", "51", "55"], kind="finding",
       statement="Not a claim of the paper: how tight each bound is along the Monte-Carlo "
                 "trajectories (worst observed value / bound, suite's constants).",
       printed={"claim_of_paper": False})
def tightness(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    done = s.completed
    outside = (s.ebar0 > s.radius[:, 0]) & done
    ratios = {"(47) |e1| / bound": worst(s.ratio_47[:, 0], done)[0],
              "(49) int e1^2 / bound": worst(s.ratio_49[:, 0], done)[0],
              "(46) V / bound (= 1 at t = 0)": worst(s.ratio_46[:, 0], done)[0],
              "(55) ||e_bar|| / bound outside B_r": worst(s.ratio_55[:, 0], outside)[0],
              "(51) tail ||e_bar|| / r": worst(s.tail_ebar / s.radius[:, 0], done)[0]}
    tr, rd = fig5(ctx)
    k = rd[0]
    sdl = k.sigma * k.delta * k.lam_min
    term = float((np.sqrt(k.omega2 / (2 * k.N2 * sdl)) * ctx.params.disturbance.bound)[0])
    late = tr.times >= 0.5 * tr.batch.t_final
    tail = float(np.abs(tr.errors()[0, late, 0]).max())
    valid = all(v <= 1.0 for v in ratios.values())
    return Verdict(
        Status.HOLDS if valid else Status.REFUTED,
        recomputed={**ratios, "fig5_tail_abs_e1_m": tail, "fig5_disturbance_term_47_m": term},
        finding=("; ".join(f"{name} {v:.2g}" for name, v in ratios.items())
                 + f"; on Fig. 5 the disturbance term of (47) is {term:.2g} m against a measured "
                   f"tail |e1| of {tail:.2g} m ({term / tail:.0f}x)"),
        evidence={"not_a_claim_of_the_paper": True,
                  "note": "(46)'s ratio is 1 at t = 0 by construction (V(0) on both sides)",
                  "monte_carlo_completed": int(done.sum()),
                  "rerun": "reproduce claim finding-tightness"})
