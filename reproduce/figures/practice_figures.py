"""Whether the controller can be built: region maps with and without saturation, the sigma
trade-off, model error, sensor noise, sampling, and the baseline comparison."""
from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

from claims.practice import practice_baseline as PB
from claims.practice import practice_linear as PL
from claims.practice import practice_nonlinear as PN
from reproduce.figures import figure

from reproduce.figures._style import OKABE_ITO as _PALETTE
from reproduce.figures._style import log_ticks

# Okabe-Ito by name (the house palette of reproduce.figures._style)
OKABE_ITO = dict(zip(("blue", "vermillion", "green", "purple", "orange", "sky"), _PALETTE),
                 yellow="#F0E442", black="#000000")
CONTROLLER_COLOURS = {"(21)": OKABE_ITO["vermillion"], "linear": OKABE_ITO["orange"],
                      "LQR": OKABE_ITO["blue"]}


def _tracks_or_fails(ax, values, tracked, tail, tolerance):
    """Tail error where a run tracks; where it fails, a cross at its tail error if it has one
    (it stayed in the domain above the tolerance) and a tick on the k axis, at its k, if it
    left the domain (no tail to draw: no height is invented)."""
    tail = np.asarray(tail, float)
    ax.semilogy(values[tracked], tail[tracked], "o", color=OKABE_ITO["blue"], label="tracks")
    above = ~tracked & np.isfinite(tail) & (tail > 0)
    if above.any():
        ax.semilogy(values[above], tail[above], "x", color=OKABE_ITO["vermillion"], ms=9,
                    label="fails (tail above tolerance)")
    left = ~tracked & ~above
    if left.any():
        ax.plot(values[left], np.zeros(left.sum()), "|", color=OKABE_ITO["vermillion"], ms=14, mew=2,
                transform=ax.get_xaxis_transform(), clip_on=False, label="fails (left the domain)")
    ax.axhline(tolerance, ls="-.", color=OKABE_ITO["black"], lw=0.6, label="tolerance")
    ax.set_ylabel("tail max |e1| [m]")
    return int(above.sum()), int(left.sum())


@figure("practice_region_maps", caption="Starts from which (21) tracks (blue) or fails (grey) over 30 s: "
        "depth error x pitch offset, pitch rate 0, the parameters' disturbance and sigma (the paper's by default). Left: unsaturated; "
        "middle: stern plane clipped to +-simulation.actuator_limit_deg; right: also rate-limited at "
        "practice.rate_limit_deg_s. 'Tracks': in the domain and tail |e1| <= practice.track_tol.",
        alt="Three maps of initial depth error (metres, vertical) against initial pitch "
            "offset (degrees, horizontal), blue cells the starts the loop tracks and grey "
            "cells those it fails: (a) unsaturated, (b) with the stern plane saturated, (c) "
            "saturated and rate-limited.",
        claims=('practice-saturation-region', 'practice-saturation-fig5'))
def region_maps(ctx, panels) -> Figure:
    maps = PN.maps(ctx)
    fig, axes = panels.figure(len(maps), size=(11, 3.8))
    cmap = ListedColormap(["#BBBBBB", OKABE_ITO["blue"]])
    for i, (name, m) in enumerate(maps.items()):
        ax = axes[i]
        ax.pcolormesh(np.degrees(m.pitches), m.depths, m.tracked.astype(float), cmap=cmap, vmin=0, vmax=1,
                      shading="nearest")
        ax.set_title(f"({chr(97 + i)}) {name}: {100 * m.fraction:.1f}% tracked", fontsize=9)
        ax.set_xlabel("initial pitch x2(0) [deg]")
        ax.set_ylabel("initial depth error e1(0) [m]")
    return fig


@figure("practice_sigma_tradeoff", caption="The sigma trade-off of (21) with the stern plane saturated: "
        "tail error of the Fig. 5 task (missing: not tracked), the peak command the unsaturated task asks "
        "for (cross: that run leaves the domain, where u is undefined; the peak is over the part "
        "before), and the range of level-start depth errors tracked saturated. Shaded: sigma where "
        "Theorem 4's N2 <= 0 (delta = proof.delta).",
        alt="Three panels against sigma (seconds, horizontal): (a) the tail depth error of "
            "the saturated Figure 5 task in metres, log scale, present only where it "
            "tracks; (b) the peak stern-plane command the unsaturated task asks for in "
            "degrees, with the actuator limit and a cross where that run leaves the domain; "
            "(c) the range of level-start depth errors the saturated loop tracks, in "
            "metres, a vertical segment per sigma. A shaded "
            "band marks the sigma where N2 is not positive, if any.",
        claims=('practice-sigma-tradeoff',))
def sigma_tradeoff(ctx, panels) -> Figure:
    rows = PN.tradeoff(ctx)
    s = np.array([r.sigma for r in rows])
    fig, axes = panels.figure(3, size=(11, 3.4))
    tail = np.array([r.tail_saturated if r.tracks_saturated else np.nan for r in rows])
    axes[0].semilogy(s, tail, "o-", color=OKABE_ITO["blue"])
    axes[0].set_ylabel("tail max |e1| [m]")
    axes[0].set_title("(a) tail error (saturated)")
    peak = np.degrees([r.peak_command for r in rows])
    axes[1].semilogy(s, peak, "s-", color=OKABE_ITO["vermillion"])
    left = np.array([not r.unsaturated_completed for r in rows])
    if left.any():   # a run that leaves the domain: its peak is over the part before it
        axes[1].plot(s[left], peak[left], "x", color=OKABE_ITO["black"], ms=8,
                     label="run leaves the domain (peak before)")
    axes[1].axhline(ctx.params.simulation.actuator_limit_deg, ls="--", color=OKABE_ITO["black"], lw=0.8,
                    label="actuator limit")
    axes[1].set_ylabel("peak command [deg]")
    axes[1].set_title("(b) what (21) asks for (unsaturated)")
    axes[1].legend(fontsize=7, loc="upper right")   # the curve falls to the lower right
    for r in rows:   # each row's set of level starts, interval by interval (it may be empty)
        for lo, hi in r.level_starts.intervals:
            axes[2].vlines(r.sigma, lo, hi, color=OKABE_ITO["green"], lw=6, alpha=0.6)
    axes[2].set_ylabel("tracked level-start e1(0) [m]")
    axes[2].set_title("(c) region (saturated)")
    end = PN.n2_end(ctx)
    for ax in axes:
        ax.set_xlabel("σ [s]")
        if end is not None and end < s.max():
            ax.axvspan(end, s.max(), color=OKABE_ITO["yellow"], alpha=0.4, lw=0, label="N₂ ≤ 0")
            ax.axvline(end, color=OKABE_ITO["black"], lw=0.6)
    axes[2].legend(fontsize=7)
    return fig


@figure("practice_gain_ratio", caption="Model error in the input gain: tail error of the Fig. 5 task when "
        "the plant's input gain is k times the model's (controller unchanged); crosses: not tracked. "
        "Dashed: the exact Routh-Hurwitz threshold of the linearised loop; dotted: the ratio (60)'s "
        "physical values imply.",
        alt="Tail depth error in metres (log scale, vertical) against the input-gain ratio "
            "k = true/model (horizontal): dots where the loop tracks, crosses where it "
            "fails, a dashed vertical line at the exact linear stability threshold and a "
            "dotted one at the ratio implied by the physical values of (60).",
        claims=('practice-gain-ratio', 'practice-gain-nonlinear', 'practice-60-physics-plant'))
def gain_ratio(ctx, panels) -> Figure:
    sweep, _ = PN.gain_runs(ctx)
    from analysis.practice import physics_coefficients
    from claims.practice._practice_common import model
    fig, (ax,) = panels.figure(1, size=(5.0, 3.6))
    above, left = _tracks_or_fails(ax, sweep.values, sweep.tracked, sweep.tail, ctx.params.practice.track_tol)
    threshold = float(PL.margin_21(ctx).lower)
    physics = float(physics_coefficients(ctx.params).k / model(ctx).k)
    ax.axvline(threshold, ls="--", color=OKABE_ITO["black"], label="linear threshold")
    ax.axvline(physics, ls=":", color=OKABE_ITO["purple"], label="(60) physics")
    ax.set_xscale("log")
    log_ticks(ax, "x", np.append(sweep.values, physics))
    ax.set_xlabel("k = k_true / k_model (dimensionless)")
    fig.alt_text = (f"Tail depth error in metres (log scale, vertical) against the input-gain ratio "
                    f"k = true/model (log scale, horizontal): dots where the loop tracks "
                    f"({int(sweep.tracked.sum())}), crosses where it stays in the domain but misses the "
                    f"tolerance ({above}), ticks on the k axis where it leaves the domain ({left}). Dashed: the linear "
                    f"threshold k = {threshold:.4g}; dotted: the ratio {physics:.4g} that (60)'s physical "
                    f"values imply.")
    ax.set_title("(21) under an input-gain error")
    ax.legend(fontsize=7)
    return fig


@figure("practice_noise", caption="Sensor noise: RMS and peak stern-plane command and tail error of the "
        "Fig. 5 task against the noise level (multiples of practice.noise_std, drawn once per sample at "
        "practice.sensor_period, ZOH controller, 3 seeds: worst tail, largest peak, mean RMS).",
        alt="Two log-log panels against the sensor-noise level: (a) the RMS applied stern-plane angle and the "
            "peak command in degrees against the actuator limit; (b) the tail depth error in metres.",
        claims=('practice-noise', 'practice-noise-gain'))
def noise(ctx, panels) -> Figure:
    s = PN.noise_runs(ctx)
    fig, (ax, ax2) = panels.figure(2, size=(10, 3.6))
    ax.loglog(s.values, np.degrees(s.rms), "o-", color=OKABE_ITO["blue"], label="RMS applied")
    ax.loglog(s.values, np.degrees(s.peak), "s-", color=OKABE_ITO["vermillion"], label="peak command")
    ax.axhline(ctx.params.simulation.actuator_limit_deg, ls="--", color=OKABE_ITO["black"], lw=0.8,
               label="actuator limit")
    ax.set_xlabel("noise level [× noise_std]")
    log_ticks(ax, "x", s.values)
    ax.set_ylabel("stern plane [deg]")
    ax.set_title("(a) command")
    ax.legend(fontsize=7)
    ax2.loglog(s.values, s.tail, "o-", color=OKABE_ITO["green"])
    ax2.axhline(ctx.params.practice.track_tol, ls="--", color=OKABE_ITO["black"], lw=0.8, label="track_tol")
    ax2.set_xlabel("noise level [× noise_std]")
    log_ticks(ax2, "x", s.values)
    ax2.set_ylabel("tail max |e1| [m]")
    log_ticks(ax2, "y", np.append(s.tail, ctx.params.practice.track_tol))
    ax2.set_title("(b) tail error")
    ax2.legend(fontsize=7)
    fig.alt_text = _noise_alt(s, ctx.params.simulation.actuator_limit_deg, ctx.params.practice.track_tol)
    return fig


def _noise_alt(s, limit: float, tol: float) -> str:
    """What the noise figure shows, from its data (a design's runs may leave the domain)."""
    rms, peak = np.degrees(s.rms), np.degrees(s.peak)
    nominal = int(np.argmin(np.abs(s.values - 1.0)))
    shown = np.isfinite(rms)
    where = (f"; no RMS point where a seed leaves the domain ({', '.join(f'{v:g}' for v in s.values[~shown])} ×)"
             if (~shown).any() else "")
    return (f"Two log-log panels against the sensor-noise level ({s.values[0]:g} to {s.values[-1]:g} × the "
            f"nominal noise): (a) the RMS applied stern-plane angle and the peak command in degrees against "
            f"the ±{limit:g} deg limit (at the nominal level RMS "
            + (f"{rms[nominal]:.3g}" if shown[nominal] else "undefined") + f", peak {peak[nominal]:.3g} deg)"
            + where + f"; (b) the tail depth error in metres against track_tol = {tol:g} m.")


@figure("practice_ts", caption="Sampled-data implementation. Left: critical zero-order-hold period of the "
        "linearised loop against sigma (exact discretisation, bisection). Right: the nonlinear Fig. 5 task "
        "under ZOH at each practice.sample_periods (tracks: blue; fails: cross), with the linear critical "
        "period at the parameters' sigma dashed.",
        alt="Two panels on the zero-order-hold period: (a) the critical period of the "
            "linearised loop in seconds against sigma, with the diagonal Ts = sigma; (b) "
            "the tail depth error of the Figure 5 task under each sample period (dots where "
            "it tracks, crosses where it fails), with the linear critical period dashed.",
        claims=('practice-critical-ts', 'practice-sampled-nonlinear'))
def sampling(ctx, panels) -> Figure:
    curve = PL.ts_curve(ctx)
    s = PN.period_runs(ctx)
    fig, (ax, ax2) = panels.figure(2, size=(10, 3.6))
    ax.plot([c for c, _ in curve], [r.ts if r.verified else np.nan for _, r in curve], "o-",
            color=OKABE_ITO["blue"], label="critical Ts")
    ax.plot([c for c, _ in curve], [c for c, _ in curve], ":", color=OKABE_ITO["black"], label="Ts = sigma")
    ax.set_xlabel("σ [s]")
    ax.set_ylabel("critical Ts [s]")
    ax.set_title("(a) linearised loop")
    ax.legend(fontsize=7)
    _tracks_or_fails(ax2, s.values, s.tracked, s.tail, ctx.params.practice.track_tol)
    ts = PL.critical(ctx, PL.k21(ctx), "21").ts
    if ts is not None:
        ax2.axvline(ts, ls="--", color=OKABE_ITO["black"], label="linear critical Ts")
    ax2.set_xlabel("sample period Ts [s]")
    ax2.set_title("(b) nonlinear task")
    ax2.legend(fontsize=7)
    return fig


@figure("practice_baseline", caption="Baseline comparison on one task (Fig. 5's start and level starts, the "
        "parameters' disturbance, +-actuator limit, sensor noise, ZOH at practice.sensor_period): (21), the same gains on the "
        "small-angle model (linear) and an LQR on the linearisation. Bars missing: the run did not track "
        "(tail) or did not complete (RMS); a peak marked 'run stops' is the peak before the run left "
        "the domain.",
        alt="Grouped bars comparing three controllers, the paper's (21), the same gains on "
            "the small-angle model (linear) and an LQR, on one task: tail error, peak and "
            "RMS command, level-start region width, critical sampling period and tolerated "
            "input-gain ratio; a bar that cannot be drawn is marked fails (did not track), "
            "n/a (did not complete) or none (an empty region), and the peak of a run that "
            "leaves the domain is marked run stops.",
        claims=('practice-baseline-table', 'practice-intro-linear', 'practice-lqr-design'))
def baseline(ctx, panels) -> Figure:
    rows = PB.table(ctx)
    names = list(rows)
    cols = [("tail_error_m", "tail max |e1| [m]", True), ("peak_command_deg", "peak command [deg]", True),
            ("rms_command_deg", "RMS applied angle [deg]", False), ("level_region_m", "level region width [m]", False),
            ("critical_ts_s", "critical Ts [s]", False),
            ("gain_ratio_lower", "lowest tolerated k = k_true / k_model", False)]
    fig, axes = panels.figure(len(cols), size=(11, 5.6), ncols=3)
    for i, (ax, (key, label, log)) in enumerate(zip(axes, cols)):
        vals = []
        for n in names:
            v = rows[n][key]
            # the level region is a union of intervals: its bar is the total length
            vals.append(np.nan if v is None else sum(hi - lo for lo, hi in v) if key == "level_region_m"
                        else v)
        x = np.arange(len(names))
        shown = [v if np.isfinite(v) else 0.0 for v in vals]
        ax.bar(x, shown, color=[CONTROLLER_COLOURS[n] for n in names])
        for j, v in enumerate(vals):
            word = ("fails" if key == "tail_error_m" else "n/a") if not np.isfinite(v) else \
                "none" if key == "level_region_m" and v == 0 else ""   # an empty region: no bar
            if word:
                ax.text(j, 0.05, word, ha="center", va="bottom",
                        fontsize=8, transform=ax.get_xaxis_transform())
        ax.set_xticks(x, names)
        if log:
            ax.set_yscale("log")
        if key == "peak_command_deg":
            stopped = [j for j, n in enumerate(names) if not rows[n]["run_completed"] and np.isfinite(vals[j])]
            _mark_stopped(ax, [vals[j] for j in stopped], stopped)
        ax.set_title(f"({chr(97 + i)}) {label}", fontsize=9)
        ax.set_xlabel("controller")
        ax.set_ylabel(label.split(" [")[-1].rstrip("]") if "[" in label else "")
    return fig


def _mark_stopped(ax, peaks, where) -> None:
    """'run stops' above each peak bar of a run that left the domain (its peak is the one
    before the stop, not what the law asks for over the task), with room kept for it."""
    for j, v in zip(where, peaks):
        ax.text(j, v * 1.4, "run stops", ha="center", va="bottom", fontsize=8)
    if peaks:
        ax.set_ylim(top=max(ax.get_ylim()[1], 12 * max(peaks)))
