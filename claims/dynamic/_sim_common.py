"""Simulation results shared by the dynamic claims and their figures (memoised per run).

Readings of the constants of (41)-(55):
- "printed": P_pd as printed in (63), N2 = m11 = 1.75 as printed after (63); the
  omegas from that P with the paper's sigma and the suite's delta (the paper states none).
- "suite": the exact P of (16) and the suite's N2 = m11(delta) (analysis.symbolic.constants).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from analysis.simulation import level_starts as LS
from analysis.simulation import measures as C
from analysis.simulation import scenarios as SC
from analysis.simulation import core as S
from analysis.symbolic.constants import vehicle_constants
from claims import Inapplicable
from claims._audit import THEOREM_CONSTANTS, comparable, design, require
from claims._format import num
from claims.model.eq62_lyapunov import P_PRINTED, _matrix

PRINTED_N2 = 1.75            # "m11 = 1.75, ..., N2 = 1.75" after (63)
SWEEP_SIGMAS = (0.2, 0.1, 0.05, 0.025)
SWEEP_DELTAS = (2.0, "maximise_N2")
FIG5_DEPTHS = (0.0, 0.05, 0.1, 0.2, 0.25)   # initial depth errors shown beside Fig. 5 [m]
ROA_SIGMAS = (0.2, 0.1, 0.05)
ROA_DEPTHS = np.linspace(-0.6, 0.6, 49)
ROA_PITCHES = np.radians(np.linspace(-85.0, 85.0, 35))


def vehicle(ctx, printed: bool = False):
    """vehicle_constants with the exact P of (16), or with the printed P (63); once per run."""
    return ctx.memo(f"sim.vehicle_constants.{'printed' if printed else 'exact'}",
                    lambda: vehicle_constants(ctx.params, P=_matrix(P_PRINTED) if printed else None))


def readings(ctx, sigma, bound=None):
    """(suite, printed) BoundConstants for per-trajectory sigma, shape (B,)."""
    p = ctx.params
    bound = p.disturbance.bound if bound is None else bound
    require(ctx)  # names the failing hypothesis of Theorem 4 with its margin
    suite = C.constants(p, sigma, bound, label="suite", vc=vehicle(ctx))
    if suite.lam_min <= 0 or (suite.N2 <= 0).any():
        raise Inapplicable(
            f"Theorem 4 does not apply: {'P_pd is not positive definite (A_pvc not Hurwitz)' if suite.lam_min <= 0 else ''}"
            f"{'; ' if suite.lam_min <= 0 and (suite.N2 <= 0).any() else ''}"
            f"{f'N2 = {float(suite.N2.min()):.4g} <= 0 at the chosen delta' if (suite.N2 <= 0).any() else ''}"
            "; the bounds (41)-(55) are undefined (see claims n2-22a, hurwitz-62)")
    return (suite, C.constants(p, sigma, bound, P=_matrix(P_PRINTED), N2=PRINTED_N2,
                               label="printed", vc=vehicle(ctx, printed=True)))


def printed_reading_comparable(ctx) -> bool:
    """Whether the "printed" reading (P of (63), N2 = 1.75) was printed for these inputs."""
    return comparable(ctx, THEOREM_CONSTANTS)


def why_inconclusive(ctx, mc, moved: str) -> str:
    """Why a Monte-Carlo verdict is not decided: the accuracy estimate (accuracy_line), else
    a deciding trajectory that changes side at half the step (`moved`); "" when decided."""
    return accuracy_line(ctx, mc) if not mc.accurate else moved


def accuracy_line(ctx, mc) -> str:
    """One line: why the Monte Carlo's fixed steps are not accurate enough here."""
    if mc.unchecked:
        part = mc.unchecked[0]
        return (f"not decided: no run of the first batch of Monte-Carlo part '{part}' (dt = "
                f"{mc.accuracy[part]['dt']:g} s) stays in the domain, so its step is unchecked, "
                "but other runs of that part completed and are judged")
    worst_part = max((n for n, a in mc.accuracy.items() if a["estimate"] is not None),
                     key=lambda n: mc.accuracy[n]["estimate"])
    a = mc.accuracy[worst_part]
    return (f"not decided: the Monte-Carlo steps are fixed (dt = {a['dt']:g} s in part "
            f"'{worst_part}') while the fastest closed-loop pole is {design(ctx).fastest_pole:.3g}/s "
            f"(|eig A_pvc| / sigma), so the integrator accuracy estimate {a['estimate']:.2g} exceeds "
            f"the tolerance {a['tolerance']:g} the bounds are granted")


def fig5_plain(ctx):
    """Fig. 5's run without the (47) envelopes: simulable whether or not Theorem 4 applies."""
    return ctx.memo("sim.fig5_plain", lambda: S.simulate(S.batch(ctx.params)))


def fig5(ctx):
    """Fig. 5's run (params' initial state, d_q of the paper), dense samples, both readings."""
    def compute():
        b = S.batch(ctx.params)
        rd = readings(ctx, b.sigma)
        return S.simulate(SC.with_envelopes(b, rd)), rd
    return ctx.memo("sim.fig5", compute)


def fig5_family(ctx):
    """Fig. 5's run from x0 = (e1, 0, 0) for each e1 in FIG5_DEPTHS (one batch)."""
    def compute():
        x0 = np.column_stack([FIG5_DEPTHS, np.zeros(len(FIG5_DEPTHS)), np.zeros(len(FIG5_DEPTHS))])
        return S.simulate(S.batch(ctx.params, x0=x0, save_every=10))
    return ctx.memo("sim.fig5_family", compute)


RECHECK = 8   # the worst trajectories per bound and reading re-run at half the step
HALF_STEP_RULE = (f"the {RECHECK} completed trajectories with the largest value of each bound and "
                  "reading, from every batch, re-run at half their step: one that changes side of "
                  "the limit (or stops) makes the verdict inconclusive; the change includes the "
                  "finer sampling of the maximum")


@dataclass(frozen=True)
class MonteCarlo:
    """The Monte-Carlo summary, which part each trajectory came from, each part's
    integrator accuracy estimate (analysis.simulation.scenarios.accuracy, on the part's
    first batch) and the half-step re-run of the trajectories that decide the bounds'
    verdicts, from every batch (`half_step_index` into the summary, `half_step` their
    summary at half the step)."""
    summary: C.Summary
    part: np.ndarray
    accuracy: dict
    half_step_index: np.ndarray
    half_step: C.Summary | None

    @property
    def accurate(self) -> bool:
        """Every part's estimate within the tolerance; a part without one (no run of its
        first batch stayed in the domain) only if none of its runs completed either, so
        no judged trajectory rests on an unchecked step."""
        return not self.unchecked and all(a["estimate"] is None or a["estimate"] <= C.STATE_TOL
                                          for a in self.accuracy.values())

    @property
    def unchecked(self) -> list[str]:
        """The parts without an estimate whose runs completed somewhere in the Monte Carlo."""
        return [name for name, a in self.accuracy.items() if a["estimate"] is None
                and (self.summary.completed & (self.part == name)).any()]


def mc_evidence(ctx) -> dict:
    """The Monte Carlo's size, seed and parts (boxes within the pitch domain), for evidence."""
    sim = ctx.params.simulation
    return {"size": sim.mc_size, "seed": sim.mc_seed, "parts": SC.mc_parts(ctx.params),
            "box_pitch": "each box's x2 range within |x2| <= domain.pitch_max, the domain the "
                         "parameters declare"}


def past_pitch(s: C.Summary, judged: np.ndarray, pitch_max: float) -> tuple[np.ndarray, str]:
    """The judged trajectories that pass |x2| = pitch_max at some step (they start in the
    domain the parameters declare and leave it, though not the controller's), and the
    clause saying how many ("" when none)."""
    beyond = judged & (s.max_x2 > pitch_max)
    return beyond, (f"; {int(beyond.sum())} of them pass the declared pitch limit |x2| = "
                    f"{num(np.degrees(pitch_max), 4)} deg (domain.pitch_max)" if beyond.any() else "")


def montecarlo(ctx) -> MonteCarlo:
    """params.simulation.mc_size trajectories (seed mc_seed, parts SC.mc_parts), both readings."""
    def compute():
        chunk = 1_000
        rd, parts, names, acc = None, [], [], {}
        sim = ctx.params.simulation
        steps = SC.montecarlo_steps(ctx.params, sim.mc_size, chunk, seed=sim.mc_seed)
        batches = SC.montecarlo_batches(ctx.params, sim.mc_size, chunk, seed=sim.mc_seed,
                                        steps={k: v["dt"] for k, v in steps.items()})
        for name, b in ctx.progress(batches, "monte carlo", total=-(-sim.mc_size // chunk)):
            if rd is None or len(rd[0].sigma) != b.size:
                rd = readings(ctx, b.sigma)
            parts.append(SC.run_and_summarise(b, rd))
            names += [name] * b.size
            if name not in acc:
                st = steps[name]
                acc[name] = {"dt": b.dt, "t_final": b.t_final, "estimate": st["estimate"],
                             "runs_used": st["runs_used"], "tolerance": C.STATE_TOL,
                             "step_halvings": st["halvings"]}
        s = C.Summary.concatenate(parts)
        index = deciding_trajectories(s, RECHECK)
        return MonteCarlo(s, np.array(names), acc, index,
                          _half_step(ctx, index, {k: v["dt"] for k, v in steps.items()}, chunk))
    mc = ctx.memo("sim.montecarlo", compute)
    if not mc.summary.completed.any():   # a bound judged on no trajectory is vacuous
        raise Inapplicable(f"none of the {mc.summary.completed.size} Monte-Carlo trajectories "
                           "stayed in the controller's domain (simulation.cos_min, u_max)")
    return mc


def deciding_trajectories(s: C.Summary, k: int) -> np.ndarray:
    """The indices (sorted) of the k completed trajectories with the largest value of each
    bound the claims judge ((47), (49), (46), (41)'s relative excess per reading; (55) on the
    starts outside B_r and the attractor's tail over r, suite's reading)."""
    picked = set()
    outside = s.starts_outside_ball
    for values, where in ((s.ratio_47, True), (s.ratio_49, True), (s.ratio_46, True), (s.relative_41, True),
                          (s.ratio_55[:, :1], outside), (tail_over_radius(s), True)):
        for j in range(values.shape[1]):
            v = np.where(s.completed & where & ~np.isnan(values[:, j]), values[:, j], -np.inf)
            picked.update(int(i) for i in np.argsort(-v, kind="stable")[:k] if v[i] > -np.inf)
    return np.array(sorted(picked), dtype=int)


def half_step_check(values: np.ndarray, rechecked, limit: float, labels) -> dict:
    """Per reading (label -> column j): the deciding trajectories re-run at half the step
    (rechecked = (indices, their values (n, J), completed (n,))), the largest change of
    their value and those whose side of the limit moves (or that stop at half the step)."""
    index, fine, done = rechecked
    out = {}
    for j, label in labels:
        coarse = values[index, j]
        moved = ~done | np.isnan(fine[:, j]) | ((coarse > limit) != (fine[:, j] > limit))
        change = np.abs(fine[:, j] - coarse)[~moved]
        out[label] = {"rerun_at_half_step": int(len(index)),
                      "max_change": float(change.max()) if change.size else None,
                      "crossing_the_limit": [int(k) for k in index[moved]]}
    return out


def half_step_words(crossing) -> str:
    """The inconclusive verdict's reason when deciding trajectories `crossing` changed side
    of the limit at half the step ("" for none)."""
    if not crossing:
        return ""
    return (f"re-run at half the step, deciding trajectory {min(crossing)} changes side of the limit or stops"
            + (f" ({len(crossing)} such trajectories)" if len(crossing) > 1 else ""))


def half_step_values(mc: MonteCarlo, measure, mask: np.ndarray | None = None):
    """(indices, measure at half the step, completed at half the step) of the deciding
    trajectories (only those in `mask`, over the summary, when given), for half_step_check;
    None when nothing was re-run."""
    if mc.half_step is None:
        return None
    keep = np.ones(len(mc.half_step_index), bool) if mask is None else mask[mc.half_step_index]
    return mc.half_step_index[keep], measure(mc.half_step)[keep], mc.half_step.completed[keep]


def suite_half_step(mc: MonteCarlo, measure, mask: np.ndarray | None = None, limit: float = 1.0):
    """(half_step_check of the suite's reading, column 0 of measure, or None; the
    inconclusive reason, "" when no deciding trajectory in `mask` changes side)."""
    fine = half_step_values(mc, measure, mask)
    if fine is None:
        return None, ""
    check = half_step_check(measure(mc.summary), fine, limit, [(0, "suite")])["suite"]
    return check, half_step_words(check["crossing_the_limit"])


def tail_over_radius(s: C.Summary) -> np.ndarray:
    """(B, 1) the tail max ||e_bar|| over r (over the integrator's tolerance where r = 0: no
    disturbance, B_r is the origin), the attractor's measure."""
    r = s.radius[:, :1]
    return s.tail_ebar[:, None] / np.where(r == 0, C.STATE_TOL, r)


def _half_step(ctx, index: np.ndarray, steps: dict, chunk: int) -> C.Summary | None:
    """The Monte-Carlo trajectories at `index` re-run at half their step, one batch per
    part: the batches are drawn again from the same seed (no simulation) and the selected
    starts taken from each, in the summary's order."""
    sim, picked, offset = ctx.params.simulation, {}, 0
    for name, b in SC.montecarlo_batches(ctx.params, sim.mc_size, chunk, seed=sim.mc_seed, steps=steps):
        local = index[(index >= offset) & (index < offset + b.size)] - offset
        offset += b.size
        if local.size:
            picked.setdefault(name, []).append(b.take(local))
    out = []
    for parts in picked.values():
        b = S.Batch.concatenate(parts)
        fine = b.take(np.arange(b.size), dt=b.dt / 2, save_every=2 * b.save_every,
                      monitor_every=2 * b.monitor_every)
        out.append(SC.run_and_summarise(fine, readings(ctx, fine.sigma)))
    return C.Summary.concatenate(out) if out else None


def on_reference(params) -> list[float]:
    """The state with e_bar(0) = 0: x1 = y_t(0), -c sin x2 = y_t'(0), x3 = 0 (y_t''(0) = 0)."""
    p = params
    return [0.0, float(-np.arcsin(p.reference.amplitude * p.reference.frequency
                                  / p.model.depth_coef)), 0.0]


def sweep(ctx):
    """Start on the reference (e_bar(0) = 0, inside every sigma's region of attraction),
    the parameters' d_q, over SWEEP_SIGMAS x SWEEP_DELTAS: dict of lists.

    dt scales with sigma (the closed-loop poles scale as 1/sigma), so every run has
    the accuracy of the default step at sigma = 0.1."""
    def compute():
        p = ctx.params
        x0 = on_reference(p)
        out = {"sigma": [], "delta_rule": [], "delta": [], "N2": [], "measured_tail_e1": [],
               "bound_disturbance_term": [], "completed": [], "dt": [], "depth_limit_m": []}
        for s in SWEEP_SIGMAS:
            dt = S.DEFAULT_DT * min(1.0, s / 0.1)
            b = S.batch(p, x0=x0, sigma=s, dt=dt, save_every=int(round(1.0 / dt)),
                        t_tail=0.5 * p.simulation.t_final)
            tr = S.simulate(b)
            limit = level_starts(ctx, "tracks", s).starts
            for rule in SWEEP_DELTAS:
                k = C.constants(p, b.sigma, p.disturbance.bound, delta=rule, vc=vehicle(ctx))
                sdl = k.sigma * k.delta * k.lam_min
                if k.lam_min <= 0 or k.N2[0] <= 0:
                    raise Inapplicable(f"N2 = {float(k.N2[0]):.4g} at sigma = {s}, delta = {rule} "
                                       f"(lambda_min = {k.lam_min:.4g}): (47) has no bound there")
                term = np.sqrt(k.omega2 / (2 * k.N2 * sdl)) * p.disturbance.bound
                out["sigma"].append(s)
                out["delta_rule"].append(str(rule))
                out["delta"].append(float(k.delta[0]))
                out["N2"].append(float(k.N2[0]))
                out["measured_tail_e1"].append(tr.completed_value("tail_max_abs_e1"))
                out["bound_disturbance_term"].append(float(term[0]))
                out["completed"].append(bool(tr.completed[0]))
                out["dt"].append(dt)
                out["depth_limit_m"].append([list(iv) for iv in limit.intervals])
        return out
    return ctx.memo("sim.sweep", compute)


def roa(ctx):
    """{sigma: (ok, t_exit)} on ROA_DEPTHS x ROA_PITCHES (x3 = 0), over 30 s, for ROA_SIGMAS
    and the parameters' own sigma."""
    def compute():
        sigmas = sorted(set(ROA_SIGMAS) | {ctx.params.controller.sigma}, reverse=True)
        return {s: ctx.shared(f"sim.roa.{s!r}", at_sigma(ctx.params, s),
                              lambda p, s=s: SC.roa_map(p, s, ROA_DEPTHS, ROA_PITCHES))
                for s in ctx.progress(sigmas, "region of attraction")}
    return ctx.memo("sim.roa", compute)


def at_sigma(params, sigma):
    """`params` with controller.sigma = sigma: what a computation at another sigma is
    given, so that its value depends on exactly the parameters it is keyed by
    (Context.shared)."""
    if float(sigma) == params.controller.sigma:
        return params
    # not Params.replace: its consistency checks speak of a user's file, and a computation
    # at a map's sigma must not be refused for a combination the user did not write
    return replace(params, controller=replace(params.controller, sigma=float(sigma)))


def level_starts(ctx, what: str = "tracks", sigma=None, include=()) -> LS.LevelStarts:
    """The set of level-start depth errors with property `what` ("tracks", "domain",
    "actuator": analysis.simulation.level_starts), computed once per run and cited by every
    record that speaks of it (one boundary, one method); `include`: depth errors the scan
    must probe besides its grid (a certified band narrower than the scan step)."""
    s = float(ctx.params.controller.sigma if sigma is None else sigma)
    include = tuple(float(x) for x in include)
    return ctx.shared(f"sim.level_starts.{what}.{s!r}" + (f".{include!r}" if include else ""),
                      at_sigma(ctx.params, s),
                      lambda p: LS.level_start_set(p, what, sigma=s, include=include))


def linear_starts(ctx):
    """The level starts whose linear closed loop (34b), theta = 0, keeps |xi2| < |c|
    (analysis.symbolic.linear_response.linear_start_set), once per run."""
    def compute():
        from analysis.symbolic.linear_response import linear_start_set
        from analysis.symbolic.lyapunov import companion
        p = ctx.params
        a = np.array(companion(list(p.controller.gains)).evalf(), dtype=float)
        return linear_start_set(a, p.controller.sigma, p.reference.amplitude,
                                p.reference.frequency, abs(p.model.depth_coef))
    return ctx.memo("linear.level_starts", compute)


def outside_start(starts) -> float:
    """The level start nearest 0 that is not in `starts` (a StartSet): 0 itself when 0 is
    not in it, else just beyond the nearer edge of the component around 0 (one edge
    tolerance out, where the edge check found the property false)."""
    around = starts.interval_around(0.0)
    if around is None:
        return 0.0
    lo, hi = around
    cands = [x for x, inside in ((hi + starts.tol, hi < starts.hi), (lo - starts.tol, lo > starts.lo))
             if inside]
    return min(cands, key=abs) if cands else hi + starts.tol


def run_start(ctx, e1: float):
    """The level start x0 = (e1, 0, 0) over the level-start horizon, its Exit and tail |e1|."""
    tr = LS.level_runs(ctx.params, [e1])
    return tr.exit(0), tr.completed_value("tail_max_abs_e1")


def rest_start(ctx) -> C.Summary:
    """x0 = (0, 0, 0), theta = 0, 20 s, every step sampled: the minimal counterexample
    hypothesis shrank (41) and (46) with the printed P to (tests/fixtures/sim_bound_counterexamples.json)."""
    def compute():
        from analysis.simulation.disturbances import sinusoids
        b = S.batch(ctx.params, x0=[0.0, 0.0, 0.0], t_final=20.0,
                    disturbance=sinusoids(np.zeros((1, 1)), np.ones((1, 1))))
        return SC.run_and_summarise(b, readings(ctx, b.sigma, 0.0))
    return ctx.memo("sim.rest_start", compute)


def worst(summary_array, mask):
    """(max, argmax) of summary_array over mask, as plain floats/ints ((None, -1) if empty:
    nothing measured, never a value of 0)."""
    if not mask.any():
        return None, -1
    idx = np.nonzero(mask)[0]
    k = int(idx[np.argmax(summary_array[idx])])
    return float(summary_array[k]), k


def montecarlo_or_none(ctx):
    """The Monte Carlo, or None where Theorem 4 does not apply (its bounds, which the Monte
    Carlo evaluates, are undefined); the simulations that need no bound still run."""
    try:
        return montecarlo(ctx)
    except Inapplicable:
        return None


def applies_note(ctx) -> str:
    failing = design(ctx).failing()
    return ("" if not failing else "Theorem 4 does not apply (" + "; ".join(
        f"{h.label} fails: {h.detail}" for h in failing) + "), so this reports what the "
        "simulation shows: ")
