"""A baseline for (21) on the same task: the same gains on the small-angle model (a linear
law) and an LQR designed on the linearisation; one table, and the introduction's claim that
linear control cannot solve the problem decided by it."""
import numpy as np
import sympy as sp

from analysis.practice import baseline_sim as BS
from analysis.practice import character, gain_margin
from analysis.practice import scenarios as P
from analysis.practice.lqr import RICCATI_TOL
from analysis.simulation import core as S
from analysis.startset import start_set
from claims import Status, Verdict, claim
from claims._audit import design, disturbance_text, for_design
from claims import _format as fmt
from claims._format import num, union
from claims.practice._practice_common import NAMES, gains, k21, k_linear, lqr_design, model
from claims.practice.practice_linear import critical

# level starts of the table: a scan of LEVEL_POINTS starts on [-LEVEL_SPAN, LEVEL_SPAN] m
# (resolution 0.05 m; the LQR's set reaches metres, (21)'s a few tenths), each edge bisected
# to LEVEL_TOL (analysis.startset.start_set), one batch per controller and call
LEVEL_SPAN = 3.0
LEVEL_POINTS = 121
LEVEL_TOL = 1e-3


@claim(id="practice-lqr-design", equations=["61"], kind="finding",
       statement="Not a claim of the paper: an LQR on the small-angle linearisation of (61) with the "
                 "weights practice.lqr_q, practice.lqr_r; python-control's solution re-checked.",
       printed={"claim_of_paper": False})
def lqr_design_claim(ctx):
    d = lqr_design(ctx)
    ch = character(model(ctx), d.k_row)
    p = ctx.params.practice
    return Verdict(
        Status.HOLDS if d.certified else Status.INCONCLUSIVE,
        recomputed={"K": list(d.k_float), "poles": [[z.real, z.imag] for z in ch.poles_float]},
        finding=(f"Q = diag{fmt.point(p.lqr_q)}, R = {p.lqr_r:g}: K = [{', '.join(fmt.num(v) for v in d.k_float)}], "
                 f"poles {fmt.poles(ch.poles_float, 3)} 1/s (damping "
                 f"{ch.damping:.3g}, bandwidth {ch.bandwidth_float:.3g} rad/s); "
                 + ("certificate re-checked" if d.certified else "the certificate did not survive re-checking")),
        evidence={"riccati_relative_residual": d.residual, "tolerance": RICCATI_TOL,
                  "S_eigenvalues": list(d.s_eigs), "closed_loop_hurwitz_exact": d.hurwitz_exact,
                  "weights": "Bryson's rule, see analysis/paper.toml [practice]",
                  "rerun": "reproduce claim practice-lqr-design"})


def _lower(margin):
    """The lower end of the stable input-gain ratios; None when no ratio is stable (the
    nominal loop itself is unstable), never an infinite number."""
    return None if margin.stable == sp.S.EmptySet else float(margin.lower)


def _at_most(a, b):
    """a <= b for lower ends of stable sets, None (no stable ratio) counting as the worst."""
    return b is None or (a is not None and a <= b)


def _level_set(ctx, name, k_row):
    """The table scenario's level starts that `name` tracks (same limit, noise and period)."""
    p = ctx.params
    tol = p.practice.track_tol

    def ok(e1):
        e1 = np.atleast_1d(np.asarray(e1, float))
        x0 = np.column_stack([e1, np.zeros_like(e1), np.zeros_like(e1)])
        b = P.table_batch(p, x0, float(np.radians(p.simulation.actuator_limit_deg)),
                          p.practice.noise_std, p.practice.sensor_period)
        if name == "(21)":
            return P.tracked(S.simulate(b), tol)
        law = BS.linear_law(np.array(k_row.evalf(), dtype=float), b.model)
        return BS.simulate(b, law, noise=BS.noise_draws(b)).tracks(tol)
    return start_set(ok, -LEVEL_SPAN, LEVEL_SPAN, LEVEL_POINTS, LEVEL_TOL, unit="m")


def _width(row) -> float:
    return sum(b - a for a, b in row["level_region_m"])


def table(ctx):
    """{controller: row} of the baseline table (see practice-baseline-table)."""
    def build():
        p = ctx.params
        x0 = np.atleast_2d(np.asarray(p.simulation.initial_state, float))
        b = P.table_batch(p, x0, float(np.radians(p.simulation.actuator_limit_deg)), p.practice.noise_std,
                          p.practice.sensor_period)
        tol = p.practice.track_tol
        noise = BS.noise_draws(b)
        rows = {}
        for name, k_row in ctx.progress(list(gains(ctx).items()), "baseline table"):
            if name == "(21)":
                tr = S.simulate(b)
                ok, tail = P.tracked(tr, tol), tr.monitor("tail_max_abs_e1")
                peak, rms, done = tr.monitor("max_abs_u"), P.steady_rms(tr), tr.completed
            else:
                run = BS.simulate(b, BS.linear_law(np.array(k_row.evalf(), dtype=float), b.model),
                                  noise=noise)
                ok, tail, peak, rms = run.tracks(tol), run.tail_max_abs_e1, run.max_abs_u, run.steady_rms
                done = ~run.diverged
            cp = critical(ctx, k_row, name)
            rows[name] = {"tracks_task": bool(ok[0]),
                          "tail_error_m": float(tail[0]) if ok[0] else None,
                          "peak_command_deg": float(np.degrees(min(peak[0], 1e6))),
                          "run_completed": bool(done[0]),
                          "rms_command_deg": float(np.degrees(rms[0])) if np.isfinite(rms[0]) else None,
                          "level_region_m": [list(iv) for iv in _level_set(ctx, name, k_row).intervals],
                          "critical_ts_s": cp.ts if cp.verified else None,
                          "gain_ratio_lower": _lower(gain_margin(model(ctx), k_row))}
        return rows
    return ctx.memo("practice.table", build)


@claim(id="practice-baseline-table", equations=["21", "61"], kind="finding",
       statement="Not a claim of the paper: on the same task (Figure 5's start and level starts, the paper's "
                 "d_q, +-simulation.actuator_limit_deg, sensor noise practice.noise_std at practice.sensor_period) "
                 "(21) does at least as well as the linear baselines in every column of the table.",
       printed={"claim_of_paper": False}, expect="refuted",
       render=for_design(("disturbance",), lambda ctx: (
           "Not a claim of the paper: on the same task (Figure 5's start and level starts, the design's "
           f"{disturbance_text(ctx.params)}, +-simulation.actuator_limit_deg, sensor noise practice.noise_std at "
           "practice.sensor_period) (21) does at least as well as the linear baselines in every column of the table.")))
def baseline_table(ctx):
    rows = table(ctx)
    lin = k_linear(ctx)[0]
    same = (lin - k21(ctx)) == sp.zeros(1, 3)
    fl = rows["(21)"]
    worse = []
    for name in NAMES[1:]:
        r = rows[name]
        if r["tracks_task"] and not fl["tracks_task"]:
            worse.append(f"{name} tracks the task, (21) does not")
        if _width(r) > _width(fl):
            worse.append(f"{name} has the larger level region")
        if _at_most(r["gain_ratio_lower"], fl["gain_ratio_lower"]) and r["gain_ratio_lower"] != fl["gain_ratio_lower"]:
            worse.append(f"{name} tolerates a lower input gain")
        if (r["critical_ts_s"] or 0) > (fl["critical_ts_s"] or 0):
            worse.append(f"{name} tolerates a longer sample period")
    line = "; ".join(f"{n}: {'tracks' if r['tracks_task'] else 'fails'}"
                     + (f" (tail {num(r['tail_error_m'], 2)} m)" if r["tracks_task"] else "")
                     + f", peak {num(r['peak_command_deg'], 3)} deg{'' if r['run_completed'] else ' before the run stops'}"
                     + f", RMS {num(r['rms_command_deg'], 3, unit='deg')}"
                     + f", level starts {union(r['level_region_m'], unit='m')}, "
                     f"Ts* {num(r['critical_ts_s'], 3, unit='s')}, "
                     + (f"k > {num(r['gain_ratio_lower'], 3)}" if r["gain_ratio_lower"] is not None
                        else "unstable for every k") for n, r in rows.items())
    return Verdict(
        Status.REFUTED if worse else Status.HOLDS, recomputed=rows,
        finding=line,
        evidence={"table": rows, "where_21_is_worse": worse,
                  "linear_controller_gain_equals_linearised_21": same,
                  "columns": {"tail_error_m": "max |e1| over t >= 20 s from Fig. 5's start (none: not tracked)",
                              "peak/rms_command_deg": "command peak (over the part before the run stops "
                                                      "where run_completed is false); applied-angle RMS "
                                                      "over the tail",
                              "level_region_m": f"the set of level starts tracked (tolerance "
                                                f"{ctx.params.practice.track_tol:g} m, pitch inside +-90 deg): "
                                                f"scan of {LEVEL_POINTS} starts on [-{LEVEL_SPAN:g}, "
                                                f"{LEVEL_SPAN:g}] m (resolution "
                                                f"{2 * LEVEL_SPAN / (LEVEL_POINTS - 1):g} m), edges "
                                                f"bisected to {LEVEL_TOL:g} m; a union of intervals",
                              "critical_ts_s": "linearised loop, exact ZOH (practice-critical-ts)",
                              "gain_ratio_lower": "exact Routh-Hurwitz lower end of k = k_true / k_model"},
                  "simulation": "(21) in the compiled kernel; the linear laws in analysis.practice.baseline_sim "
                                "on the same batch (same noise draws, no rate limit)",
                  "rerun": "reproduce claim practice-baseline-table"},
        figures=("practice_baseline",))


@claim(id="practice-intro-linear", equations=["Introduction", "61"],
       statement="The traditional linear control approach cannot resolve the UUV appropriately after "
                 "linearising the UUV model for small range operation.",
       printed="the traditional linear control approach cannot resolve the UUV appropriately", expect="refuted")
def intro_linear(ctx):
    rows = table(ctx)
    fl = rows["(21)"]
    width = _width
    solves = [n for n in NAMES[1:] if rows[n]["tracks_task"] and width(rows[n]) >= width(fl)
              and _at_most(rows[n]["gain_ratio_lower"], fl["gain_ratio_lower"])]
    # no linear design solving the task: as far as the table goes the claim holds, against a
    # (21) that fails the task too (conditional); against an unstable (21) it decides nothing
    stable = design(ctx).hurwitz
    status = (Status.REFUTED if solves else Status.HOLDS if fl["tracks_task"] else
              Status.CONDITIONAL if stable else Status.INCONCLUSIVE)
    best = max(solves, key=lambda n: width(rows[n])) if solves else None
    return Verdict(
        status, recomputed={"linear_designs_that_solve": solves},
        finding=(f"the {best} design on the small-angle linearisation tracks the task with the actuator limit, "
                 f"disturbance and noise (tail {num(rows[best]['tail_error_m'], 2)} m, level starts "
                 f"{union(rows[best]['level_region_m'], unit='m')}, k > "
                 f"{num(rows[best]['gain_ratio_lower'], 3)}) where (21) "
                 + ("also tracks" if fl["tracks_task"] else "does not track")
                 if solves else "no linear baseline matches (21) on the table" if stable else
                 "no linear baseline tracks the task, and (21) with these gains is not Hurwitz (14): the "
                 "table decides nothing about linear control"),
        evidence={"decided_by": "practice-baseline-table",
                  "criterion": "a linear design solves the problem if it tracks the task and its level region "
                               "and tolerated input-gain range are at least those of (21)",
                  "table": rows, "rerun": "reproduce claim practice-intro-linear"})
