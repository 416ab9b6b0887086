"""Figure 5 rebuilt, its companions, the region of attraction and the sigma sweep."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from claims.dynamic._sim_common import (FIG5_DEPTHS, ROA_DEPTHS, ROA_PITCHES,
                                fig5, fig5_family, roa, sweep)
from claims._format import point
from reproduce.figures import figure
from reproduce.figures._style import BLACK, OKABE_ITO, letter, log_ticks

FLOOR = 1e-16  # plotted floor for log axes (V reaches the integrator's noise floor)


@figure("sim_fig5_tracking", caption="Figure 5 rebuilt. The paper's image is lost (only its caption "
        "survives: the tracking error x1 - sin 0.1t driven by u); the suite chose the inputs it does "
        "not state: the initial state simulation.initial_state (default 0.1 m depth offset, level), "
        "the horizon simulation.t_final and (21) without the fuzzy term (whose universes are lost "
        "too); sigma and the disturbance are the parameters' (paper: sigma = 0.1, d_q = 0.5 sin t). "
        "(a) the run, with the tail t >= 5 s enlarged; (b) level starts with other initial depth "
        "errors over the first 5 s; a cross marks a run stopped where |cos x2| -> 0.",
        alt="Two line plots of the depth tracking error in metres against time: (a) from "
            "the chosen initial state, (b) the first seconds from level starts with several "
            "initial depth errors; a run that leaves the domain ends where it stops.",
        claims=("sim-fig5-tracking", "sim-47-pointwise", "global-thm4-vehicle"))
def tracking(ctx, panels) -> Figure:
    tr, _ = fig5(ctx)
    fam = fig5_family(ctx)
    fig, (ax, ax2) = panels.figure(2, size=(10, 3.6))
    e1 = tr.errors()[0, :, 0]
    ax.plot(tr.times, e1, lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tracking error x1 − sin 0.1t [m]")
    ax.set_title(f"x0 = {point(tr.batch.x0[0])}", loc="right")
    inset = ax.inset_axes([0.45, 0.45, 0.5, 0.45])
    late = tr.times >= 5.0
    inset.plot(tr.times[late], e1[late], lw=0.6)
    inset.set_title("t ≥ 5 s", fontsize=8)
    inset.tick_params(labelsize=7)
    e = fam.errors()[..., 0]
    for i, d in enumerate(FIG5_DEPTHS):
        ok = fam.valid[i]
        line, = ax2.plot(fam.times[ok], e[i, ok], lw=0.8, label=f"e1(0) = {d:g} m")
        if not fam.completed[i]:
            ax2.plot(fam.times[ok][-1], e[i, ok][-1], "x", color=line.get_color(), ms=9)
    ax2.set_xlim(0, 5)
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("tracking error x1 − sin 0.1t [m]")
    ax2.set_title("level starts, first 5 s", loc="right")
    ax2.legend(fontsize=8)
    letter([ax, ax2])
    return fig


@figure("sim_fig5_panels", caption="Beside Figure 5: (a) pitch angle, (b) commanded stern-plane "
        "angle (log time axis; dashed: the actuator limit simulation.actuator_limit_deg, not from "
        "the paper), (c) V(t) of (37) against the bound (46), for the exact P of (16) and the "
        "printed P of (63).",
        alt="Three line plots of the Figure 5 run against time: (a) the pitch angle, (b) "
            "the commanded stern-plane angle with the actuator limit dashed, (c) V(t) on a "
            "log scale against the bound (46) for the exact P and for the printed P.",
        claims=("sim-46-lyapunov", "finding-actuator-limit", "sim-fig5-tracking"))
def fig5_panels(ctx, panels) -> Figure:
    tr, rd = fig5(ctx)
    fig, axes = panels.figure(3, size=(12, 3.4))
    ax = axes[0]
    ax.plot(tr.times, np.degrees(tr.x[0, :, 1]), lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("pitch x2 [deg]")
    ax.set_title("pitch", loc="right")
    ax = axes[1]
    ax.semilogx(tr.times[1:], np.degrees(tr.u[0, 1:]), lw=0.8)
    for sgn in (-1, 1):
        ax.axhline(sgn * ctx.params.simulation.actuator_limit_deg, ls="--", color=BLACK, lw=0.7)
    ax.set_title(f"stern plane, u(0) = {np.degrees(tr.u[0, 0]):.0f}°", loc="right")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("stern-plane angle δq [deg]")
    ax = axes[2]
    sup = np.maximum.accumulate(np.abs(tr.theta[0]))
    crossings = {}
    for k, style in zip(rd, ("-", ":")):
        v, _ = tr.lyapunov(k.P, k.delta)
        beta = float(k.N2[0] / k.omega2[0])
        bound = v[0, 0] * np.exp(-beta * tr.times) + float(k.omega2[0] / (2 * k.N2[0])) * sup**2
        over = np.flatnonzero(v[0] > bound * (1 + 1e-9))
        crossings[k.label] = float(tr.times[over[0]]) if over.size else None
        line, = ax.semilogy(tr.times, np.maximum(v[0], FLOOR), style, lw=0.8, label=f"V ({k.label} P)")
        ax.semilogy(tr.times, np.maximum(bound, FLOOR), "--", color=line.get_color(), lw=0.8,
                    label=f"(46) ({k.label})")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("V = σδ ēᵀPē [m²·s] (log scale)")
    ax.set_title("V against (46)", loc="right")
    pitch = float(np.degrees(np.max(np.abs(tr.x[0, :, 1]))))
    settle = np.flatnonzero(np.abs(np.degrees(tr.u[0])) > ctx.params.simulation.actuator_limit_deg)
    v_words = "; ".join(
        f"with the {label + chr(39) + 's' if label == 'suite' else label} P, V {'crosses its bound (46) at t = %.3g s' % t if t is not None else 'stays below its bound (46) on this run'}"
        for label, t in crossings.items())
    fig.alt_text = (f"Three line plots of the Figure 5 run against time. (a) The pitch angle, at most "
                    f"{pitch:.0f} degrees in magnitude. (b) The stern-plane angle, {np.degrees(tr.u[0, 0]):.0f} "
                    f"degrees at t = 0, outside the ±{ctx.params.simulation.actuator_limit_deg:g} degree limit "
                    f"until t = {float(tr.times[settle[-1]]) if settle.size else 0:.2g} s. (c) V(t) on a log "
                    f"scale against the bound (46): {v_words}.")
    ax.legend(fontsize=7)
    letter(axes)
    return fig


@figure("sim_roa", caption="Region of attraction: starts x0 = (e1(0), x2(0), 0) from which (21) "
        "tracks for 30 s (blue) or reaches |cos x2| -> 0 (orange), one panel per sigma; the parameters' d_q (the paper's 0.5 sin t by default). "
        "Not a question the paper asks; it shows how far from “global” the tracking is.",
        alt="Three maps of initial depth error (metres, vertical) against initial pitch "
            "(degrees, horizontal), one per sigma: cells whose start tracks, and cells "
            "where cos x2 reaches zero and the controller is undefined.",
        claims=("sim-global-solvable", "sim-attractor-50-51", "sim-pitch-unrestricted",
                "global-thm4-vehicle", "no-small-pitch"))
def region(ctx, panels) -> Figure:
    maps = roa(ctx)
    fig, axes = panels.figure(len(maps), size=(12, 3.6), extra=0.6)
    extent = [np.degrees(ROA_PITCHES[0]), np.degrees(ROA_PITCHES[-1]), ROA_DEPTHS[0], ROA_DEPTHS[-1]]
    from matplotlib.colors import ListedColormap
    cmap = ListedColormap([OKABE_ITO[1], OKABE_ITO[0]])
    for ax, (sigma, (ok, _)) in zip(axes, maps.items()):
        ax.imshow(ok.astype(float), origin="lower", aspect="auto", extent=extent, cmap=cmap,
                  vmin=0.0, vmax=1.0, interpolation="nearest")
        ax.set_title(f"σ = {sigma:g}: {ok.mean():.0%} tracked", loc="right")
        ax.set_xlabel("initial pitch x2(0) [deg]")
        ax.set_ylabel("initial depth error e1(0) [m]")
        ax.grid(False)
    letter(axes)
    fig.legend(handles=[Patch(color=OKABE_ITO[0], label="tracks for 30 s"),
                        Patch(color=OKABE_ITO[1], label="reaches |cos x2| → 0 (u undefined)")],
               loc="outside lower center", ncols=panels.ncol(2))
    return fig


@figure("sim_attenuation", caption="Attenuation by N2: worst |e1| over the second half of simulation.t_final (t in [50, 100] s by default; measured) "
        "and the disturbance term of (47) against sigma, for delta = 2 and for the delta maximising N2.",
        alt="Log-log plot against sigma of the measured worst tail error and of the "
            "disturbance term of the bound (47), for delta = 2 and for the delta maximising "
            "N2.",
        claims=("sim-attenuation-N2", "attenuation-47-algebra"))
def attenuation(ctx, panels) -> Figure:
    sw = sweep(ctx)
    sig = np.array(sw["sigma"])
    rule = np.array(sw["delta_rule"])
    fig, (ax,) = panels.figure(1, size=(5.0, 3.8))
    for r, style in (("2.0", "o--"), ("maximise_N2", "s-")):
        m = rule == r
        ax.loglog(sig[m], np.array(sw["bound_disturbance_term"])[m], style, label=f"(47) term, delta: {r}")
    m = rule == "2.0"
    measured = np.array(sw["measured_tail_e1"], float)   # None (a run that left) reads as nan
    ax.loglog(sig[m], measured[m], "^-", color=BLACK, label="measured worst |e1|")
    log_ticks(ax, "x", sig)   # the default minor labels (3×10⁻², 4×10⁻², ...) collide
    ax.set_xlabel("σ (log scale)")
    ax.set_ylabel("tail |e1| and (47) term [m] (log scale)")
    ax.set_title("attenuation by N2 as σ falls", loc="right")
    ax.legend(fontsize=8)
    return fig
