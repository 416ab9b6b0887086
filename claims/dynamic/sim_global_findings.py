"""Findings beside Theorem 4's global statements, on simulated trajectories: the
commanded stern-plane angle against a typical actuator limit (not a claim of the paper),
the tracking of Fig. 5, and how tight the bounds (41)-(55) are on the Monte Carlo. The
module sorts right after `sim_global`, so the claims keep their registry order."""
from __future__ import annotations

import numpy as np

from analysis.simulation.measures import STATE_TOL
from claims import Inapplicable, Status, Verdict, claim
from claims._audit import design, resting_on, suite_choices
from claims._format import choice, num, point
from claims.dynamic._sim_common import (applies_note, fig5, fig5_plain, montecarlo,
                                        montecarlo_or_none, tail_over_radius, worst)


def demand(ctx) -> dict:
    """The stern-plane demand of Fig. 5's run read off its trajectory: u(0), the peak |u|
    over the run and when it occurs, and after 10 s [deg]; one trajectory (memoised)."""
    def compute():
        tr = fig5_plain(ctx)
        u = np.degrees(np.where(tr.valid[0], tr.u[0], 0.0))
        k = int(np.argmax(np.abs(u)))
        late = np.abs(u[(tr.times >= 10.0) & tr.valid[0]])
        e = tr.exit(0)
        return {"u0_deg": float(u[0]), "peak_deg": float(np.degrees(tr.monitor("max_abs_u")[0])),
                "peak_sample_time_s": float(tr.times[k]),
                "peak_after_10s_deg": float(late.max()) if late.size and tr.completed[0] else None,
                "completed": bool(tr.completed[0]), "exit": e.reason, "t_exit": float(e.time),
                "x0": [float(v) for v in tr.batch.x0[0]], "t_final_s": float(tr.batch.t_final),
                "dt_s": float(tr.batch.dt),
                "method": "the kernel's Fig. 5 run (params' initial state and d_q); u of (21) "
                          "at every RK4 step end (monitor max_abs_u), no actuator limit"}
    return ctx.memo("sim.fig5_demand", compute)


@claim(id="finding-actuator-limit", equations=["61c", "64a"], kind="finding",
       statement="Not a claim of the paper: the commanded stern-plane angle u = delta_q stays within "
                 "+-simulation.actuator_limit_deg (default 20 deg), a typical limit for vehicles of this class.",
       printed={"claim_of_paper": False}, expect="refuted")
def actuator(ctx):
    from claims._format import num, start_set, union
    from claims.dynamic._sim_common import level_starts
    from claims.dynamic.region_certified import region
    limit = ctx.params.simulation.actuator_limit_deg
    d = demand(ctx)
    cert = None
    if design(ctx).hurwitz:
        act = region(ctx, actuator_limit=limit)
        cert = ({"certificate": "verified" if act.verified else f"inconclusive: {act.reason}",
                 "level_starts_m": [list(act.level_interval)] if act.contains_level_starts else [],
                 "u_bound_deg": (float(np.degrees(float(act.verification.actuator_bound)))
                                 if act.verified and act.verification.actuator_bound is not None else None)}
                if act is not None else None)
    # the simulated set also probes the middle of each certified band: a band narrower than
    # the scan step would otherwise print as "simulated: none" beside "certified: [a, b]"
    middles = [] if cert is None else [0.5 * (a + b) for a, b in cert["level_starts_m"]]
    sim = level_starts(ctx, "actuator", include=middles)
    mc = montecarlo_or_none(ctx)
    if mc is not None:
        done = mc.summary.completed
        deg = np.degrees(mc.summary.max_u)
        within = int((deg[done] <= limit).sum())
        mc_figures = {"mc_completed_within_limit": within, "mc_completed": int(done.sum()),
                      "mc_median_peak_deg": float(np.median(deg[done])) if done.any() else None}
        mc_part = f"; {within} of {int(done.sum())} completed Monte-Carlo runs stay within +-{num(limit)} deg"
    else:
        mc_figures, mc_part = {}, ""
    peak, u0 = d["peak_deg"], d["u0_deg"]
    over = peak > limit
    run_part = (f"the Fig. 5 run commands u(0) = {num(u0, 3, against=limit)} deg and a peak |u| of "
                f"{num(peak, 3, against=limit)} deg at t = {num(d['peak_sample_time_s'], 3)} s"
                + (f" ({num(d['peak_after_10s_deg'], 2)} deg after 10 s)" if d["peak_after_10s_deg"] is not None
                   else f" (it leaves the domain, {d['exit']}, at t = {num(d['t_exit'], 3)} s)"))
    cert_part = ("" if cert is None else
                 f"; certified (|u| bounded on an invariant ellipsoid): {union(cert['level_starts_m'], unit='m')}"
                 if cert["certificate"] == "verified" else f"; certified: none ({cert['certificate']})")
    sets = (f"level starts whose command stays within +-{num(limit)} deg while tracking: "
            f"{start_set(sim.starts)} simulated{cert_part}")
    status = Status.REFUTED if over else Status.CONDITIONAL
    if not over and not design(ctx).applies:
        raise Inapplicable(f"{applies_note(ctx)}{run_part}, within +-{num(limit)} deg; {sets}",
                           hypotheses=[{"name": h.name, "hypothesis": h.label, "margin": h.margin,
                                        "detail": h.detail} for h in design(ctx).failing()])
    return Verdict(
        status,
        recomputed={"fig5_u0_deg": u0, "fig5_peak_deg": peak, "fig5_peak_after_10s_deg": d["peak_after_10s_deg"],
                    "level_starts_within_limit_simulated_m": [list(iv) for iv in sim.starts.intervals],
                    "level_starts_within_limit_certified_m": None if cert is None else cert["level_starts_m"],
                    **mc_figures},
        finding=f"{applies_note(ctx)}{run_part}{' > ' if over else ' <= '}+-{num(limit)} deg{mc_part}; {sets}",
        evidence={"not_a_claim_of_the_paper": True, "limit_deg": limit, "fig5_demand": d,
                  "counterexample": ({"x0": d["x0"], "peak_deg": peak, "at_s": d["peak_sample_time_s"],
                                      "rerun": "reproduce claim finding-actuator-limit"} if over else None),
                  "level_starts_within_limit": sim.to_json(),
                  "certified_with_actuator_limit": cert,
                  "methods": {"simulated": sim.method(),
                              "certified": "region-certified's with_actuator_limit certificate: |u| "
                                           "of (21) bounded term by term on an exactly re-verified "
                                           "invariant ellipsoid, intersected with the level-start line"},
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
            raise Inapplicable(f"{applies_note(ctx)}from x0 = {point(x0)} the run completes with a "
                               f"tail |e1| of {tail:.2g} m (t >= {0.5 * tr.batch.t_final:g} s), with "
                               "no bound of (47) to compare it with",
                               hypotheses=[{"name": h.name, "hypothesis": h.label, "margin": h.margin,
                                            "detail": h.detail} for h in design(ctx).failing()])
        e = tr.exit(0)
        return Verdict(
            Status.REFUTED, recomputed={"x0": x0, "exit": e.reason, "t_exit": e.time,
                                        "dependence_on_initial_depth_error": family},
            finding=(f"{applies_note(ctx)}from x0 = {point(x0)} the run does not track: it leaves "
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
        finding=(f"from x0 = {point(x0)} the error settles to {tail:.2g} m (t >= {0.5 * tr.batch.t_final:g} s), "
                 "inside (47)'s "
                 + (f"ultimate bound {ultimate:.2g} m" if ultimate > 0 else
                    f"bound {bound_tail:.2g} m at t = {0.5 * tr.batch.t_final:g} s (no disturbance: the "
                    "ultimate bound is 0)")
                 + f"; level starts e1(0) in {{{', '.join(family)}}} m: {_family_words(family, spread)}"
                 + ("; x0 is the suite's choice (the paper gives none)" if chosen else "")) if ok else
                (f"the Figure 5 run does not track: {tr.exit(0)}" if tail is None else
                 f"the Figure 5 run's tail |e1| = {tail:.3g} m exceeds (47)'s bound {bound_tail:.3g} m "
                 f"at t = {0.5 * tr.batch.t_final:g} s"),
        evidence=evidence, figures=figures)


def _family_words(family: dict, spread: float) -> str:
    """How the level starts of the Fig. 5 family end: their tails compared where at least two
    stay in the domain (a spread needs two), and the starts that leave it."""
    stay = [d for d, v in family.items() if "tail_max_abs_e1" in v]
    exits = [float(d) for d, v in family.items() if "exit" in v]
    alike = "equal tails" if spread == 0 else f"tails within {num(100 * spread, 2)}% of each other"
    head = (f"{alike} where the run stays in the domain" if len(stay) > 1 else
            f"only e1(0) = {stay[0]} m stays in the domain" if stay else "none stays in the domain")
    return head + (f", domain exits from {choice(exits, unit='m')}" if exits and len(stay) > 1 else "")


@claim(id="finding-tightness", equations=["41", "46", "47", "49", "51", "55"], kind="finding",
       statement="Not a claim of the paper: how tight each bound is along the Monte-Carlo "
                 "trajectories (worst observed value / bound, suite's constants).",
       printed={"claim_of_paper": False})
def tightness(ctx):
    mc = montecarlo(ctx)
    s = mc.summary
    done = s.completed
    outside = s.starts_outside_ball & done
    r = s.radius[:, 0]
    ratios = {"(47) |e1| / bound": worst(s.ratio_47[:, 0], done)[0],
              "(49) int e1^2 / bound": worst(s.ratio_49[:, 0], done)[0],
              "(46) V / bound (= 1 at t = 0)": worst(s.ratio_46[:, 0], done)[0],
              # None where no completed start lies outside B_r: nothing measured
              "(55) ||e_bar|| / bound outside B_r": worst(s.ratio_55[:, 0], outside)[0]}
    # no disturbance: B_r is the origin, and the tail is judged against the integrator accuracy
    ratios["(51) tail ||e_bar|| / r" if r[0] > 0 else "(51) tail ||e_bar|| / integrator tolerance (r = 0)"] = \
        worst(tail_over_radius(s)[:, 0], done)[0]
    tr, rd = fig5(ctx)
    k = rd[0]
    sdl = k.sigma * k.delta * k.lam_min
    term = float((np.sqrt(k.omega2 / (2 * k.N2 * sdl)) * ctx.params.disturbance.bound)[0])
    late = tr.times >= 0.5 * tr.batch.t_final
    tail = float(np.abs(tr.errors()[0, late, 0]).max())
    valid = all(v <= 1.0 for v in ratios.values() if v is not None)
    left = int((~done).sum())
    factor = f" ({term / tail:.0f}x)" if tail > 0 and term > 0 else ""
    return Verdict(
        (Status.CONDITIONAL if left else Status.HOLDS) if valid else Status.REFUTED,
        recomputed={**ratios, "fig5_tail_abs_e1_m": tail, "fig5_disturbance_term_47_m": term},
        finding=("; ".join(f"{name} {v:.2g}" if v is not None else f"{name} n/a (no completed start outside B_r)"
                           for name, v in ratios.items())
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
