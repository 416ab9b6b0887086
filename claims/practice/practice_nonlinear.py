"""(21) run the way a vehicle would run it: stern-plane saturation and rate limit, a plant
that differs from the model, sensor noise and a sampled-data controller (the compiled
kernel's practical options). None is claimed by the paper (kind = finding), except (47)
with a model uncertainty theta_u, which Theorem 4 claims."""
import dataclasses

import numpy as np

from analysis.practice import physics_coefficients
from analysis.practice import scenarios as P
from analysis.simulation import core as S
from analysis.simulation import disturbances as D
from analysis.simulation import measures as C
from claims import Inapplicable, Status, Verdict, claim, get, run
from claims import _format as fmt
from claims.practice.practice_linear import critical, margin_21
from claims.practice._practice_common import k21, stable_loop
from claims._audit import require, whose
from claims._format import num

DEPTHS = np.round(np.linspace(-0.6, 0.6, 25), 6)               # region maps: depth error [m]
PITCHES = np.radians(np.linspace(-60.0, 60.0, 25))              # and pitch offset [rad]
TRADEOFF_DEPTHS = np.round(np.linspace(-1.0, 1.0, 21), 6)       # level starts across sigma [m]
RATIOS = (0.25, 0.5, 0.6, 0.65, 0.7, 0.8, 1.0, 1.5, 2.0, 4.0)   # k_true / k_model
NOISE_SEEDS = 3
MC_SEED = 20261214
MC_HORIZON = 30.0   # [s] Monte Carlo over plants; the slowest mode (~1.2 1/s) decays e^-36
# A ratio is "near" the linear threshold within this relative band: there the growth or decay
# rate is slow (a pole near the imaginary axis) and a finite run cannot tell the two apart.
NEAR_THRESHOLD = 0.05
# A disturbance inside the paper's bound (0.5 sin t with its phase moved by 1 rad, sign flipped)
# under which the saturated map's tracked cells stop tracking; found and shrunk by hypothesis
# (tests/property/test_practice_props.py, kept in tests/fixtures/practice_counterexamples.json).
PHASE_COUNTEREXAMPLE = (-0.5, 1.0, 1.0)   # (amplitude, frequency [rad/s], phase [rad])


def _limit(ctx):
    return float(np.radians(ctx.params.simulation.actuator_limit_deg))


def _rate(ctx):
    return float(np.radians(ctx.params.practice.rate_limit_deg_s))


def maps(ctx):
    def build():
        tol = ctx.params.practice.track_tol
        out = {}
        for name, opts in ctx.progress([("unsaturated", {}), ("saturated", {"actuator_limit": _limit(ctx)}),
                                        ("saturated and rate-limited",
                                         {"actuator_limit": _limit(ctx), "actuator_rate": _rate(ctx)})],
                                       "region maps"):
            out[name] = P.region_map(ctx.params, DEPTHS, PITCHES, tol, level=bool(opts), **opts)
        # one boundary, one method: the unsaturated loop's level starts are the run's shared set
        from claims.dynamic._sim_common import level_starts
        out["unsaturated"] = dataclasses.replace(out["unsaturated"],
                                                 level_starts=level_starts(ctx).starts)
        return out
    return ctx.memo("practice.maps", build)


def fig5_runs(ctx):
    def build():
        return {"unsaturated": S.simulate(P.task(ctx.params)),
                "saturated": S.simulate(P.task(ctx.params, actuator_limit=_limit(ctx))),
                "saturated and rate-limited": S.simulate(P.task(ctx.params, actuator_limit=_limit(ctx),
                                                                actuator_rate=_rate(ctx)))}
    return ctx.memo("practice.fig5", build)


@claim(id="practice-saturation-fig5", equations=["61", "21", "64a"], kind="finding",
       statement="Not a claim of the paper: with the stern plane saturated at +-simulation.actuator_limit_deg "
                 "(and also rate-limited at practice.rate_limit_deg_s) the Figure 5 run still tracks.",
       printed={"claim_of_paper": False}, expect="refuted")
def saturation_fig5(ctx):
    stable_loop(ctx, "the unsaturated Figure 5 run has no tracking for the saturation to lose")
    runs = fig5_runs(ctx)
    tol = ctx.params.practice.track_tol
    ok = {k: bool(P.tracked(tr, tol)[0]) for k, tr in runs.items()}
    ex = {k: tr.exit(0) for k, tr in runs.items()}
    status = Status.HOLDS if ok["saturated"] and ok["saturated and rate-limited"] else Status.REFUTED
    sat = ex["saturated"]
    x0 = list(ctx.params.simulation.initial_state)
    return Verdict(
        status, recomputed={k: {"tracks": ok[k], "exit": ex[k].reason, "t_exit": ex[k].time} for k in runs},
        finding=(f"from x0 = {fmt.point(x0)}: unsaturated {'tracks' if ok['unsaturated'] else 'fails'}; saturated at "
                 f"+-{ctx.params.simulation.actuator_limit_deg:g} deg "
                 + ("it tracks" if ok["saturated"] else
                    f"the loop reaches {sat.reason} at t = {sat.time:.3g} s (pitch {np.degrees(sat.state[1]):.1f} deg)")
                 + f"; saturated and rate-limited ({ctx.params.practice.rate_limit_deg_s:g} deg/s) "
                 + ("it tracks" if ok["saturated and rate-limited"] else
                    f"{ex['saturated and rate-limited'].reason} at t = {ex['saturated and rate-limited'].time:.3g} s")),
        evidence={"counterexample": {"x0": x0, "actuator_limit_deg": ctx.params.simulation.actuator_limit_deg,
                                     "exit": sat.reason, "t_exit": sat.time, "state_at_exit": list(sat.state)},
                  "tracks_means": f"stays in the domain for {P.T_TASK:g} s and max |e1| <= {tol:g} m over "
                                  f"t >= {P.T_TASK / 2:g} s",
                  "why": "(21) cancels x3/a + sin(x2)/b and adds n1/sigma^3 e1: a saturated plane cannot "
                         "cancel the open-loop unstable pitch mode (practice-61-remus) once the demand "
                         "exceeds the limit",
                  "rerun": "reproduce claim practice-saturation-fig5"},
        figures=("practice_region_maps",))


@claim(id="practice-saturation-region", equations=["61", "21"], kind="finding",
       statement="Not a claim of the paper: the saturated loop tracks from the level starts and pitch "
                 "offsets from which the unsaturated loop tracks.",
       printed={"claim_of_paper": False}, expect="refuted")
def saturation_region(ctx):
    stable_loop(ctx, "the unsaturated loop tracks from no start and the comparison would be vacuous")
    m = maps(ctx)
    free, sat = m["unsaturated"], m["saturated"]
    lost = free.tracked & ~sat.tracked
    status = Status.HOLDS if not lost.any() else Status.REFUTED
    vacuous = {} if free.tracked.any() else {
        "vacuous": "the unsaturated loop tracks from none of the starts: nothing to lose, so 'holds' promises nothing"}
    where = np.argwhere(lost)
    pick = where[np.argmin(np.abs(DEPTHS[where[:, 0]]) + np.abs(PITCHES[where[:, 1]]))] if len(where) else None
    summary = {k: {"tracked_fraction": v.fraction,
                   "level_starts_m": [list(iv) for iv in v.level().intervals],
                   "level_starts_resolution_m": v.level().resolution} for k, v in m.items()}
    robust = _phase_check(ctx, sat)
    return Verdict(
        status, recomputed=summary,
        finding=("vacuous: " if vacuous else "") + (f"on {len(DEPTHS)} x {len(PITCHES)} starts (depth error x pitch), unsaturated tracks "
                 f"{100 * free.fraction:.1f}% (level starts {fmt.start_set(free.level())}), "
                 f"saturated {100 * sat.fraction:.1f}% (level starts {fmt.start_set(sat.level())}), "
                 f"saturated and rate-limited {100 * m['saturated and rate-limited'].fraction:.1f}%"
                 + (f"; {_phase_words(robust)}" if robust.get("disturbance") else "")),
        evidence={"maps": summary, "grid": {"depth_m": [float(DEPTHS[0]), float(DEPTHS[-1]), len(DEPTHS)],
                                            "pitch_deg": [-60.0, 60.0, len(PITCHES)]},
                  "counterexample": None if pick is None else
                  {"x0": [float(DEPTHS[pick[0]]), float(PITCHES[pick[1]]), 0.0],
                   "unsaturated": "tracks", "saturated": "does not track"},
                  "saturated_cells_under_other_disturbance": robust,
                  "level_starts_method": {
                      "unsaturated": "the run's shared tracked level-start set (sim-global-solvable: "
                                     "kernel, RK4, 30 s, scan of [-2, 2] m at 0.02 m)",
                      "saturated": f"analysis.practice.scenarios.level_set: scan of "
                                   f"{P.LEVEL_POINTS} starts on [-{P.LEVEL_SPAN:g}, {P.LEVEL_SPAN:g}] m, "
                                   f"edges bisected to {P.LEVEL_TOL:g} m, RK4 at {P.DT:g} s and half"},
                  "horizon_s": P.T_REGION, "rerun": "reproduce claim practice-saturation-region", **vacuous},
        figures=("practice_region_maps",))


def _phase_words(robust: dict) -> str:
    n, k = robust["tracked_cells"], robust["still_tracked"]
    return (f"of the saturated map's {fmt.count(n, 'tracked cell')}, {k} still "
            f"track{'s' if k == 1 else ''} under theta = {robust['disturbance']}")


def _tracks(n: int) -> str:
    return f"{n} track{'s' if n == 1 else ''}"


def _phase_check(ctx, sat):
    """The saturated map's tracked cells under PHASE_COUNTEREXAMPLE (scaled to the bound)."""
    idx = np.argwhere(sat.tracked)
    if not len(idx):
        return {"tracked_cells": 0}
    if ctx.params.disturbance.bound == 0:   # the scaled counterexample is the map's own runs
        return {"tracked_cells": int(len(idx)), "still_tracked": None, "disturbance": None,
                "note": "no disturbance: no other phase to try"}
    x0 = np.column_stack([DEPTHS[idx[:, 0]], PITCHES[idx[:, 1]], np.zeros(len(idx))])
    amp, freq, phase = PHASE_COUNTEREXAMPLE
    amp = amp / 0.5 * ctx.params.disturbance.bound
    dist = D.sinusoids(np.full((len(idx), 1), amp), [[freq]], [[phase]])
    b = S.batch(ctx.params, x0=x0, disturbance=dist, t_final=P.T_REGION, dt=P.DT,
                save_every=int(round(P.T_REGION / P.DT)), t_tail=P.T_REGION / 2,
                actuator_limit=_limit(ctx))
    ok = P.tracked(S.simulate(b), ctx.params.practice.track_tol)
    return {"tracked_cells": int(len(idx)), "still_tracked": int(ok.sum()),
            "disturbance": f"{amp:g} sin({freq:g} t + {phase:g})"}


def n2_end(ctx):
    """The sigma where N2 > 0 ends at the chosen delta (claim sigma-example's exact limit)."""
    limits = run(get("sigma-example"), ctx).evidence.get("sigma_limit_chosen_delta") or []
    positive = [v for v in limits if v > 0]
    return min(positive) if positive else None


def tradeoff(ctx):
    return ctx.memo("practice.tradeoff", lambda: P.sigma_tradeoff(
        ctx.params, ctx.params.practice.sigma_grid, TRADEOFF_DEPTHS, _limit(ctx),
        ctx.params.practice.track_tol, ctx.progress))


@claim(id="practice-sigma-tradeoff", equations=["11", "22a", "21"], kind="finding",
       statement="Not a claim of the paper: some sigma with Theorem 4's N2 > 0 makes the saturated loop "
                 "track the Figure 5 task (the trade-off tail error / peak command / region across sigma).",
       printed={"claim_of_paper": False})
def sigma_tradeoff(ctx):
    stable_loop(ctx, "no sigma helps: the poles are eig(A_pvc)/sigma, unstable for every sigma > 0")
    rows = tradeoff(ctx)
    usable = [r for r in rows if r.tracks_saturated and r.n2_positive]
    end = n2_end(ctx)
    table = [{"sigma": r.sigma, "tail_saturated_m": None if not r.tracks_saturated else r.tail_saturated,
              "peak_command_deg": float(np.degrees(r.peak_command)),
              "unsaturated_run_completed": r.unsaturated_completed,
              "level_starts_saturated_m": [list(iv) for iv in r.level_starts.intervals],
              "N2_positive": r.n2_positive} for r in rows]
    if not usable:
        return Verdict(Status.REFUTED, recomputed=table,
                       finding=f"no sigma of {list(ctx.params.practice.sigma_grid)} with N2 > 0 tracks the "
                               "saturated Figure 5 task",
                       evidence={"table": table, "N2_positive_ends_at_sigma": end},
                       figures=("practice_sigma_tradeoff",))
    best = max(usable, key=lambda r: r.level_starts.measure)
    return Verdict(
        Status.CONDITIONAL, recomputed=table,
        finding=(f"saturated, the task is tracked only for sigma in {[r.sigma for r in usable]} with N2 > 0 "
                 f"(N2 > 0 ends at sigma = {num(end)}); best sigma = {best.sigma:g}: tail "
                 f"{best.tail_saturated:.2g} m, peak command {np.degrees(best.peak_command):.3g} deg"
                 f"{'' if best.unsaturated_completed else ' (before its unsaturated run leaves the domain)'}, level starts "
                 f"{fmt.start_set(best.level_starts)}; {whose(ctx, ('controller.sigma',))} sigma = "
                 f"{ctx.params.controller.sigma:g} does not track saturated"
                 if not any(r.sigma == ctx.params.controller.sigma for r in usable) else
                 f"saturated, sigma in {[r.sigma for r in usable]} track with N2 > 0; best {best.sigma:g}"),
        evidence={"table": table, "N2_positive_ends_at_sigma": end,
                  "N2_limit": "see sigma-example (N2 > 0 needs sigma below its exact limit)",
                  "peak_command": "of the unsaturated task: what (21) asks for; where "
                                  "unsaturated_run_completed is false that run leaves the domain, "
                                  "where u is undefined, and the peak is over the part before",
                  "rerun": "reproduce claim practice-sigma-tradeoff"},
        figures=("practice_sigma_tradeoff",))


def gain_runs(ctx):
    def build():
        sweep = P.gain_sweep(ctx.params, RATIOS, ctx.params.practice.track_tol)
        phys = physics_coefficients(ctx.params)
        plant = [float(v) for v in (phys.c, phys.a, phys.b, phys.k)]
        tr = S.simulate(P.task(ctx.params, plant=plant))
        return sweep, tr
    return ctx.memo("practice.gains", build)


@claim(id="practice-gain-nonlinear", equations=["61c", "21", "60c"], kind="finding",
       statement="Not a claim of the paper: the nonlinear loop across input-gain ratios k agrees with the "
                 "exact linear threshold: it tracks the Figure 5 task above it and fails below it; the "
                 "plant (60)'s values imply is on the failing side.",
       printed={"claim_of_paper": False})
def gain_nonlinear(ctx):
    stable_loop(ctx, "the linear threshold in k does not exist (the stable set of k is empty)")
    sweep, phys = gain_runs(ctx)
    k_star = float(margin_21(ctx).lower)
    above = sweep.values > k_star * (1 + NEAR_THRESHOLD)
    below = sweep.values < k_star * (1 - NEAR_THRESHOLD)
    agree = bool(np.all(sweep.tracked[above]) and not np.any(sweep.tracked[below]))
    vacuous = {} if above.any() and below.any() else {
        "vacuous": "the sweep's ratios lie on one side of the threshold only: one side is not tested"}
    phys_ok = bool(P.tracked(phys, ctx.params.practice.track_tol)[0])
    rows = [{"k": float(v), "tracks": bool(t), "tail_m": None if np.isnan(e) else float(e),
             "exit": S.REASONS[int(r)]} for v, t, e, r in zip(sweep.values, sweep.tracked, sweep.tail, sweep.reason)]
    ex = phys.exit(0)
    return Verdict(
        Status.HOLDS if agree else Status.REFUTED, recomputed=rows,
        finding=(f"{'agrees' if agree else 'disagrees'} with the linear threshold k* = {k_star:.4g}: tracks for "
                 f"k in {fmt.values_set(sweep.values[sweep.tracked])}, fails for "
                 f"{fmt.values_set(sweep.values[~sweep.tracked])}; the (60)-physics plant "
                 + ("tracks" if phys_ok else f"fails ({ex.reason} at t = {ex.time:.3g} s)"
                    if ex.reason != "completed" else "does not track (tail error above the tolerance)")),
        evidence={"sweep": rows, "threshold": k_star, "near_band": NEAR_THRESHOLD,
                  "physics_plant": {"tracks": phys_ok, "exit": ex.reason, "t_exit": ex.time,
                                    "tail_max_abs_e1": phys.completed_value("tail_max_abs_e1")},
                  "rerun": "reproduce claim practice-gain-nonlinear", **vacuous},
        figures=("practice_gain_ratio",))


def montecarlo(ctx):
    def build():
        p = ctx.params
        runs = {}
        for matched in ctx.progress((True, False), "Monte Carlo over plants"):
            plants = P.uncertain_plants(p, p.practice.mc_plants, p.practice.uncertainty, MC_SEED, matched)
            b = S.batch(p, t_final=MC_HORIZON, dt=P.DT, t_tail=MC_HORIZON / 2, plant=plants)
            runs[matched] = S.simulate(b)
        return runs
    return ctx.memo("practice.mc", build)


@claim(id="practice-47-uncertain", equations=["47", "1a", "34b"],
       statement="(47) holds with a model uncertainty theta_u != 0 (Delta f = q* theta_u): here plants whose "
                 "a, b, k differ from the model by up to +-practice.uncertainty.",
       printed="sqrt(omega2 / (2 N2 sigma delta lambda_min)) sup ||theta_d + theta_u||")
def uncertain_47(ctx, disturbance_gain=1.0):
    require(ctx, also="(47) does not exist")
    runs = montecarlo(ctx)
    tr = runs[True]
    k = C.constants(ctx.params, tr.batch.sigma, ctx.params.disturbance.bound)
    if (k.N2 <= 0).any() or k.lam_min <= 0:
        raise Inapplicable("N2 <= 0 or A_pvc not Hurwitz: (47) does not exist")
    ratio = P.ratio_47_with_uncertainty(tr, k, gain=disturbance_gain)
    without = P.ratio_47_with_uncertainty(tr, k, with_theta_u=False)
    done = tr.completed
    tol = ctx.params.practice.track_tol
    ok = P.tracked(tr, tol)
    unmatched = P.tracked(runs[False], tol)
    worst = float(ratio[done].max()) if done.any() else None
    theta_u = np.abs(P.matched_theta_u(tr)).max(axis=1)
    held = worst is not None and worst <= 1.0
    status = (Status.REFUTED if worst is not None and worst > 1.0 else
              Status.CONDITIONAL if done.any() else Status.INCONCLUSIVE)
    spread = ctx.params.practice.uncertainty
    kr = tr.batch.true_plant[:, 3] / tr.batch.model[:, 3]
    return Verdict(
        status, recomputed={"worst_ratio_47": worst, "completed": int(done.sum()), "tracked": int(ok.sum())},
        finding=(f"over {fmt.count(tr.batch.size, 'plant')} with a, b, k within +-{100 * spread:g}% (matched theta_u, sup "
                 f"|theta_u| median {np.median(theta_u):.3g}, max {theta_u.max():.3g}), (47) with its uncertainty "
                 f"term {'holds' if held else 'fails'} on the {fmt.count(int(done.sum()), 'run')} in the domain (worst |e1| / bound "
                 f"{worst:.3g}); {_tracks(int(ok.sum()))}; with c also uncertain (not matched, outside the theorem) "
                 f"{int(unmatched.sum())} of {runs[False].batch.size} track"),
        evidence={"plants": f"each of a, b, k times U(1 - {spread:g}, 1 + {spread:g}), seed {MC_SEED}",
                  "theta_u": "(1/a_t - 1/a_m) x3 + (1/b_t - 1/b_m) sin x2 + (k_t - k_m) u, measured along each "
                             "run; sup_{s<=t} |theta_d + theta_u| on every integration step",
                  "input_gain_ratio_range": [float(kr.min()), float(kr.max())],
                  "linear_threshold": float(margin_21(ctx).lower),
                  "worst_ratio_without_theta_u": float(without[done].max()) if done.any() else None,
                  "looseness": "the disturbance term sqrt(omega2/(2 N2 sigma delta lam_min)) sup|theta| is "
                               "large against the measured errors: (47) would hold here even with theta_u "
                               "left out (worst ratio above)",
                  "tolerance": f"bound + STATE_TOL = {C.STATE_TOL:g} m (the kernel's accuracy)",
                  "rerun": "reproduce claim practice-47-uncertain"})


def noise_runs(ctx):
    p = ctx.params.practice
    return ctx.memo("practice.noise", lambda: P.noise_sweep(ctx.params, p.noise_scales, p.noise_std,
                                                            p.sensor_period, NOISE_SEEDS, p.track_tol))


@claim(id="practice-noise", equations=["21", "61c"], kind="finding",
       statement="Not a claim of the paper: with sensor noise of the stated size (practice.noise_std, sampled "
                 "at practice.sensor_period) the stern-plane command stays within the actuator limit (RMS) "
                 "and the loop tracks.",
       printed={"claim_of_paper": False}, expect="refuted")
def noise(ctx):
    stable_loop(ctx, "the command under noise has no steady RMS to compare with the limit")
    s = noise_runs(ctx)
    p = ctx.params.practice
    limit = ctx.params.simulation.actuator_limit_deg
    nominal = int(np.argmin(np.abs(s.values - 1.0)))
    rms = np.degrees(s.rms)
    ok = bool(s.tracked[nominal] and rms[nominal] <= limit)
    rows = [{"scale": float(v), "tracks_all_seeds": bool(t), "worst_tail_m": None if np.isnan(e) else float(e),
             "peak_command_deg": float(np.degrees(u)), "rms_applied_deg": float(r)}
            for v, t, e, u, r in zip(s.values, s.tracked, s.tail, s.peak, rms)]
    rows = [{k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in r.items()} for r in rows]
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED, recomputed=rows,
        finding=(f"at {s.values[nominal]:g} x noise_std = {list(p.noise_std)} (depth m, pitch rad, rate rad/s) "
                 f"sampled every {p.sensor_period:g} s, the command's RMS is {_rms_words(rms[nominal])} and its "
                 f"peak {num(np.degrees(s.peak[nominal]), 3)} deg (limit +-{limit:g}); {_rms_span(s.values, rms)}; "
                 f"worst tail error {num(np.nanmax(s.tail) if np.isfinite(s.tail).any() else None, 3)} m"
                 + (" where every seed completes" if not np.isfinite(s.tail).all() else "")),
        evidence={"rows": rows, "seeds_per_level": NOISE_SEEDS,
                  "noise": "white Gaussian on (x1, x2, x3), drawn once per sample (band-limited to the "
                           "sample rate), ZOH controller at the same period",
                  "instantaneous_gain_and_peak": "practice-noise-gain", "rerun": "reproduce claim practice-noise"},
        figures=("practice_noise",))


def _rms_words(rms_deg: float) -> str:
    return f"{num(rms_deg, 3)} deg" if np.isfinite(rms_deg) else "undefined (a seed leaves the domain)"


def _rms_span(scales, rms_deg) -> str:
    """The RMS over the noise scales where every seed completes, and the scales where one
    does not (no steady RMS there: never a 0)."""
    ok = np.isfinite(rms_deg)
    left = [f"{v:g}" for v in scales[~ok]]
    span = (f"RMS {num(rms_deg[ok][0], 3)} deg at noise scale {scales[ok][0]:g} to {num(rms_deg[ok][-1], 3)} "
            f"deg at {scales[ok][-1]:g}" if ok.sum() > 1 else
            f"RMS {num(rms_deg[ok][0], 3)} deg at noise scale {scales[ok][0]:g} only" if ok.any() else
            "no steady RMS at any noise scale")
    return span + (f"; at noise scale{'s' if len(left) > 1 else ''} {', '.join(left)} a seed leaves the "
                   "domain (no steady RMS)" if left else "")


def period_runs(ctx):
    p = ctx.params.practice
    return ctx.memo("practice.periods", lambda: P.period_sweep(ctx.params, p.sample_periods, p.track_tol))


@claim(id="practice-sampled-nonlinear", equations=["21", "61"], kind="finding",
       statement="Not a claim of the paper: the nonlinear loop under a zero-order-hold controller tracks the "
                 "Figure 5 task for every period below the linear critical period.",
       printed={"claim_of_paper": False}, expect="refuted")
def sampled(ctx):
    stable_loop(ctx, "no sample period keeps it stable (there is no critical period)")
    s = period_runs(ctx)
    cp = critical(ctx, k21(ctx), "21")
    ts = cp.ts if cp.verified else None
    if ts is None:
        return Verdict(Status.INCONCLUSIVE, recomputed=None, finding="no verified linear critical period",
                       evidence={})
    below = s.values < ts
    ok = bool(np.all(s.tracked[below]))
    vacuous = {} if below.any() else {"vacuous": f"no sample period of the sweep lies below the critical {ts:.4g} s"}
    fails = [float(v) for v in s.values[below & ~s.tracked]]
    last = max((float(v) for v in s.values[s.tracked]), default=None)
    rows = [{"Ts": float(v), "tracks": bool(t), "exit": S.REASONS[int(r)]} for v, t, r in zip(s.values, s.tracked, s.reason)]
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED, recomputed=rows,
        finding=(f"linear critical Ts = {ts:.4g} s; the nonlinear task tracks up to Ts = {last} s "
                 + (f"but fails at Ts = {fmt.choice(fails, unit='s')}, below it: the transient's large commands need a margin the "
                    "linear test does not see" if fails else "and every period below the critical one tracks")),
        evidence={"rows": rows, "linear_critical_ts": ts, "rerun": "reproduce claim practice-sampled-nonlinear",
                  **vacuous},
        figures=("practice_ts",))
