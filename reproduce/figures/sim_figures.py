"""Figure 5 rebuilt, its companions, the region of attraction and the sigma sweep."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from claims.dynamic._sim_common import (FIG5_DEPTHS, ROA_DEPTHS, ROA_PITCHES,
                                fig5, fig5_family, roa, sweep)
from reproduce.figures import figure

FLOOR = 1e-16  # plotted floor for log axes (V reaches the integrator's noise floor)


@figure("sim_fig5_tracking", caption="Figure 5 rebuilt: tracking error x1 - sin 0.1t under (21) with "
        "the parameters' disturbance and sigma (paper: d_q = 0.5 sin t, sigma = 0.1), from x0 = "
        "simulation.initial_state (default 0.1 m depth offset, level; chosen: the paper gives none). Right: the same for level starts with other initial "
        "depth errors; a cross marks a run stopped where |cos x2| -> 0.")
def tracking(ctx) -> Figure:
    tr, _ = fig5(ctx)
    fam = fig5_family(ctx)
    fig = Figure(figsize=(10, 3.6))
    ax = fig.add_subplot(1, 2, 1)
    e1 = tr.errors()[0, :, 0]
    ax.plot(tr.times, e1, lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("x1 - sin 0.1t [m]")
    ax.set_title(f"x0 = {tuple(float(v) for v in tr.batch.x0[0])}")
    inset = ax.inset_axes([0.45, 0.45, 0.5, 0.45])
    late = tr.times >= 5.0
    inset.plot(tr.times[late], e1[late], lw=0.6)
    inset.set_title("t >= 5 s", fontsize=8)
    inset.tick_params(labelsize=7)
    ax2 = fig.add_subplot(1, 2, 2)
    e = fam.errors()[..., 0]
    for i, d in enumerate(FIG5_DEPTHS):
        ok = fam.valid[i]
        line, = ax2.plot(fam.times[ok], e[i, ok], lw=0.8, label=f"e1(0) = {d:g} m")
        if not fam.completed[i]:
            ax2.plot(fam.times[ok][-1], e[i, ok][-1], "x", color=line.get_color(), ms=9)
    ax2.set_xlim(0, 5)
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("x1 - sin 0.1t [m]")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    return fig


@figure("sim_fig5_panels", caption="Beside Figure 5: pitch angle, commanded stern-plane angle "
        "(degrees; dashed: the actuator limit simulation.actuator_limit_deg, not from the paper), and V(t) "
        "of (37) against the bound (46), for the exact P of (16) and the printed P of (63).")
def panels(ctx) -> Figure:
    tr, rd = fig5(ctx)
    fig = Figure(figsize=(12, 3.4))
    ax = fig.add_subplot(1, 3, 1)
    ax.plot(tr.times, np.degrees(tr.x[0, :, 1]), lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("pitch x2 [deg]")
    ax = fig.add_subplot(1, 3, 2)
    ax.semilogx(tr.times[1:], np.degrees(tr.u[0, 1:]), lw=0.8)
    for sgn in (-1, 1):
        ax.axhline(sgn * ctx.params.simulation.actuator_limit_deg, ls="--", color="k", lw=0.7)
    ax.set_title(f"u(0) = {np.degrees(tr.u[0, 0]):.0f} deg", fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("stern plane delta_q [deg]")
    ax = fig.add_subplot(1, 3, 3)
    sup = np.maximum.accumulate(np.abs(tr.theta[0]))
    for k, style in zip(rd, ("-", ":")):
        v, _ = tr.lyapunov(k.P, k.delta)
        beta = float(k.N2[0] / k.omega2[0])
        bound = v[0, 0] * np.exp(-beta * tr.times) + float(k.omega2[0] / (2 * k.N2[0])) * sup**2
        line, = ax.semilogy(tr.times, np.maximum(v[0], FLOOR), style, lw=0.8, label=f"V ({k.label} P)")
        ax.semilogy(tr.times, np.maximum(bound, FLOOR), "--", color=line.get_color(), lw=0.8,
                    label=f"(46) ({k.label})")
    ax.set_xlabel("t [s]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


@figure("sim_roa", caption="Region of attraction: starts x0 = (e1(0), x2(0), 0) from which (21) "
        "tracks for 30 s (white) or reaches |cos x2| -> 0 (black), for three sigma; d_q = 0.5 sin t. "
        "Not a question the paper asks.")
def region(ctx) -> Figure:
    maps = roa(ctx)
    fig = Figure(figsize=(12, 3.6), layout="constrained")
    extent = [np.degrees(ROA_PITCHES[0]), np.degrees(ROA_PITCHES[-1]), ROA_DEPTHS[0], ROA_DEPTHS[-1]]
    for i, (sigma, (ok, _)) in enumerate(maps.items()):
        ax = fig.add_subplot(1, len(maps), i + 1)
        ax.imshow(ok.astype(float), origin="lower", aspect="auto", extent=extent, cmap="gray",
                  vmin=0.0, vmax=1.0)
        ax.set_title(f"sigma = {sigma:g}: {ok.mean():.0%} of the grid tracked", fontsize=9)
        ax.set_xlabel("initial pitch [deg]")
        if i == 0:
            ax.set_ylabel("initial depth error [m]")
    return fig


@figure("sim_attenuation", caption="Attenuation by N2: worst |e1| over t in [50, 100] s (measured) "
        "and the disturbance term of (47) against sigma, for delta = 2 and for the delta maximising N2.")
def attenuation(ctx) -> Figure:
    sw = sweep(ctx)
    sig = np.array(sw["sigma"])
    rule = np.array(sw["delta_rule"])
    fig = Figure(figsize=(5.5, 3.8))
    ax = fig.add_subplot(1, 1, 1)
    for r, style in (("2.0", "o--"), ("maximise_N2", "s-")):
        m = rule == r
        ax.loglog(sig[m], np.array(sw["bound_disturbance_term"])[m], style, label=f"(47) term, delta: {r}")
    m = rule == "2.0"
    ax.loglog(sig[m], np.array(sw["measured_tail_e1"])[m], "k^-", label="measured worst |e1|")
    ax.set_xlabel("sigma")
    ax.set_ylabel("m")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
