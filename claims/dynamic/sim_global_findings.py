"""Findings beside Theorem 4's global statements, on simulated trajectories: the
commanded stern-plane angle against a typical actuator limit (not a claim of the paper),
the tracking of Fig. 5, and how tight the bounds (41)-(55) are on the Monte Carlo. The
module sorts right after `sim_global`, so the claims keep their registry order."""
from __future__ import annotations

import numpy as np

from analysis.simulation.measures import STATE_TOL
from claims import Inapplicable, Status, Verdict, claim
from claims._audit import design, resting_on, suite_choices
from claims.dynamic._sim_common import (applies_note, fig5, fig5_plain, montecarlo,
                                        montecarlo_or_none, worst)


@claim(id="finding-actuator-limit", equations=["61c", "64a"], kind="finding",
       statement="Not a claim of the paper: the commanded stern-plane angle u = delta_q stays within "
                 "+-simulation.actuator_limit_deg (default 20 deg), a typical limit for vehicles of this class.",
       printed={"claim_of_paper": False})
def actuator(ctx):
    limit = ctx.params.simulation.actuator_limit_deg
    tr = fig5_plain(ctx)
    mc = montecarlo_or_none(ctx)
    peak = float(np.degrees(tr.monitor("max_abs_u")[0]))
    late_u = np.abs(tr.u[0][tr.times >= 10.0])
    late = float(np.degrees(late_u).max()) if late_u.size else None
    gain = ctx.params.controller.gains[0] / ctx.params.controller.sigma**3
    e_lim = float(np.radians(limit) * abs(ctx.params.model.depth_coef
                                                        * ctx.params.model.input_gain) / gain)
    if mc is not None:
        done = mc.summary.completed
        deg = np.degrees(mc.summary.max_u)
        within = int((deg[done] <= limit).sum())
        mc_figures = {"mc_completed_within_limit": within, "mc_completed": int(done.sum()),
                      "mc_median_peak_deg": float(np.median(deg[done])) if done.any() else None}
        mc_part = f"only {within} of {int(done.sum())} completed Monte-Carlo runs stay within +-{limit:g} deg"
    else:
        mc_figures = {}
        mc_part = f"no Monte Carlo (Theorem 4's bounds are undefined here); limit +-{limit:g} deg"
    after = (f"{late:.2g} deg after 10 s" if tr.completed[0] else
             f"the run leaves the domain ({tr.exit(0).reason}) at t = {tr.exit(0).time:.3g} s")
    return Verdict(
        Status.CONDITIONAL,
        recomputed={"fig5_peak_deg": peak, "fig5_peak_after_10s_deg": late, **mc_figures},
        finding=(f"the Fig. 5 run commands {peak:.0f} deg at t = 0 ({after}); {mc_part}: the "
                 f"limit holds only for depth errors below about {e_lim:.2g} m "
                 "(n1/sigma^3 e1 alone saturates it)"),
        evidence={"condition": f"|e1(0)| <~ {e_lim:.2g} m, level start", "not_a_claim_of_the_paper": True,
                  "limit_deg": limit,
                  "u_units": "u of (61c) is the stern-plane command delta_q in rad; shown in degrees",
                  "rerun": "reproduce claim finding-actuator-limit"},
        figures=("sim_fig5_panels",))


@claim(id="sim-fig5-tracking", equations=["61", "64a"],
       statement="Figure 5: under u the depth x1 tracks y_t = sin 0.1t with d_q = 0.5 sin t.",
       printed={"figure": 5, "y_t": "sin 0.1t", "d_q": "0.5 sin t", "initial_state": None})
def fig5_tracking(ctx):
    from analysis.simulation.measures import initial_v
    from claims.dynamic._sim_common import FIG5_DEPTHS, fig5_family
    fam = fig5_family(ctx)
    fam_late = fam.times >= 0.5 * fam.batch.t_final
    family = {f"{d:g}": ({"tail_max_abs_e1": float(np.abs(fam.errors()[i, fam_late, 0]).max())}
                         if fam.completed[i] else {"exit": fam.exit(i).reason,
                                                   "t_exit": fam.exit(i).time})
              for i, d in enumerate(FIG5_DEPTHS)}
    tails = [v["tail_max_abs_e1"] for v in family.values() if "tail_max_abs_e1" in v]
    spread = max(tails) / min(tails) - 1 if tails and min(tails) > 0 else 0.0
    exits = [d for d, v in family.items() if "exit" in v]
    chosen = suite_choices(ctx, "simulation.initial_state")
    evidence = {"initial_state_choice": "the paper gives none; params.simulation.initial_state "
                                        "= (0.1 m, 0, 0): a small level depth offset, inside the "
                                        "region of attraction, that shows the transient; "
                                        "overridable with --params",
                "tolerance": f"tail compared with (47) at the start of the tail (suite constants) "
                             f"+ {STATE_TOL} (integrator accuracy)",
                "rerun": "reproduce claim sim-fig5-tracking"}
    if chosen:
        evidence["conditional_on"] = resting_on(chosen)
    figures = ("sim_fig5_tracking", "sim_fig5_panels")
    if not design(ctx).applies:   # no bound: report what the simulation shows
        tr = fig5_plain(ctx)
        x0 = [float(v) for v in tr.batch.x0[0]]
        late = tr.times >= 0.5 * tr.batch.t_final
        if tr.completed[0]:
            tail = float(np.abs(tr.errors()[0, late, 0]).max())
            raise Inapplicable(f"{applies_note(ctx)}from x0 = {tuple(x0)} the run completes with a "
                               f"tail |e1| of {tail:.2g} m (t >= {0.5 * tr.batch.t_final:g} s), with "
                               "no bound of (47) to compare it with",
                               hypotheses=[{"name": h.name, "hypothesis": h.label, "margin": h.margin,
                                            "detail": h.detail} for h in design(ctx).failing()])
        e = tr.exit(0)
        return Verdict(
            Status.REFUTED, recomputed={"x0": x0, "exit": e.reason, "t_exit": e.time,
                                        "dependence_on_initial_depth_error": family},
            finding=(f"{applies_note(ctx)}from x0 = {tuple(x0)} the run does not track: it leaves "
                     f"the domain ({e.reason}) at t = {e.time:.3g} s"),
            evidence={**evidence, "state_at_exit": list(e.state)}, figures=figures)
    tr, rd = fig5(ctx)
    late = tr.times >= 0.5 * tr.batch.t_final
    tail = float(np.abs(tr.errors()[0, late, 0]).max()) if tr.completed[0] else None
    suite = rd[0]
    sdl = suite.sigma * suite.delta * suite.lam_min
    ultimate = float((np.sqrt(suite.omega2 / (2 * suite.N2 * sdl)) * ctx.params.disturbance.bound)[0])
    transient = float((np.sqrt(initial_v(tr.batch, suite) / sdl)
                       * np.exp(-(suite.N2 / (2 * suite.omega2)) * 0.5 * tr.batch.t_final))[0])
    bound_tail = transient + ultimate + STATE_TOL
    ok = tail is not None and tail <= bound_tail
    x0 = [float(v) for v in tr.batch.x0[0]]
    status = (Status.CONDITIONAL if chosen else Status.HOLDS) if ok else Status.REFUTED
    return Verdict(
        status,
        recomputed={"x0": x0, "tail_max_abs_e1_m": tail, "ultimate_bound_47_m": ultimate,
                    "bound_47_at_tail_start_m": bound_tail,
                    "dependence_on_initial_depth_error": family},
        finding=(f"from x0 = {tuple(x0)} the error settles to {tail:.2g} m (t >= 50 s), inside (47)'s "
                 + (f"ultimate bound {ultimate:.2g} m" if ultimate > 0 else
                    f"bound {bound_tail:.2g} m at t = 50 s (no disturbance: the ultimate bound is 0)")
                 + f"; level starts e1(0) in {{{', '.join(family)}}} m: "
                 f"tails within {spread:.1%} of each other where the run stays in the domain, "
                 f"domain exits from {exits or 'none'}"
                 + ("; x0 is the suite's choice (the paper gives none)" if chosen else "")) if ok else
                (f"the Figure 5 run does not track: {tr.exit(0)}" if tail is None else
                 f"the Figure 5 run's tail |e1| = {tail:.3g} m exceeds (47)'s bound {bound_tail:.3g} m "
                 f"at t = {0.5 * tr.batch.t_final:g} s"),
        evidence=evidence, figures=figures)


@claim(id="finding-tightness", equations=["41", "46", "47", "49", "51", "55"], kind="finding",
       statement="Not a claim of the paper: how tight each bound is along the Monte-Carlo "
                 "trajectories (worst observed value / bound, suite's constants).",
       printed={"claim_of_paper": False})
def tightness(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    done = s.completed
    outside = (s.ebar0 > s.radius[:, 0]) & done
    r = s.radius[:, 0]
    ratios = {"(47) |e1| / bound": worst(s.ratio_47[:, 0], done)[0],
              "(49) int e1^2 / bound": worst(s.ratio_49[:, 0], done)[0],
              "(46) V / bound (= 1 at t = 0)": worst(s.ratio_46[:, 0], done)[0],
              "(55) ||e_bar|| / bound outside B_r": worst(s.ratio_55[:, 0], outside)[0]}
    if r[0] > 0:
        ratios["(51) tail ||e_bar|| / r"] = worst(s.tail_ebar / r, done)[0]
    else:   # no disturbance: B_r is the origin; the tail is judged against the integrator accuracy
        ratios["(51) tail ||e_bar|| / integrator tolerance (r = 0)"] = worst(s.tail_ebar / STATE_TOL, done)[0]
    tr, rd = fig5(ctx)
    k = rd[0]
    sdl = k.sigma * k.delta * k.lam_min
    term = float((np.sqrt(k.omega2 / (2 * k.N2 * sdl)) * ctx.params.disturbance.bound)[0])
    late = tr.times >= 0.5 * tr.batch.t_final
    tail = float(np.abs(tr.errors()[0, late, 0]).max())
    valid = all(v <= 1.0 for v in ratios.values())
    left = int((~done).sum())
    factor = f" ({term / tail:.0f}x)" if tail > 0 and term > 0 else ""
    return Verdict(
        (Status.CONDITIONAL if left else Status.HOLDS) if valid else Status.REFUTED,
        recomputed={**ratios, "fig5_tail_abs_e1_m": tail, "fig5_disturbance_term_47_m": term},
        finding=("; ".join(f"{name} {v:.2g}" for name, v in ratios.items())
                 + f"; on Fig. 5 the disturbance term of (47) is {term:.2g} m against a measured "
                   f"tail |e1| of {tail:.2g} m{factor}"
                 + (f"; over the {int(done.sum())} of {len(done)} Monte-Carlo trajectories that "
                    "stay in the domain" if left else "")),
        evidence={"not_a_claim_of_the_paper": True,
                  **({"conditional_on": f"the {left} Monte-Carlo trajectories that leave the "
                                        "domain are not measured"} if left else {}),
                  "note": "(46)'s ratio is 1 at t = 0 by construction (V(0) on both sides)",
                  "monte_carlo_completed": int(done.sum()),
                  "rerun": "reproduce claim finding-tightness"})
