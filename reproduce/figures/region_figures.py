"""The certified region (claim region-certified) drawn on the region-of-attraction map."""
from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from analysis.certify import level_start_section
from claims.dynamic._sim_common import ROA_DEPTHS, ROA_PITCHES, roa
from claims._format import start_set, union
from claims.dynamic.region_certified import region, simulated
from reproduce.figures import figure
from reproduce.figures._style import OKABE_ITO

BLUE, VERMILLION, GREEN = OKABE_ITO[:3]
EXITS, TRACKED = "#8c8c8c", "#f2f2f2"


@figure("region_certified", caption="Certified region on the region-of-attraction map: starts x0 = "
        "(e1(0), x2(0), 0) that (21) tracks for 30 s (light) or that reach |cos x2| -> 0 (grey), "
        "d_q of the parameters; the section x3 = 0 of the certified invariant ellipsoid (claim "
        "region-certified, every |theta| <= the disturbance bound) mapped to the state (curve), "
        "its level-start interval (thick segment at x2 = 0) and the simulated level-start limits "
        "(diamonds), for each sigma of the map.",
        alt="Three maps, one per sigma, of initial depth error (metres, vertical) against "
            "initial pitch (degrees, horizontal): light cells are starts the loop tracks in "
            "simulation, grey cells leave the domain; on each, a red closed curve is the "
            "certified ellipsoid's section, a thick blue segment at zero pitch the "
            "certified level-start interval, and green diamonds the simulated limits at "
            "zero pitch.",
        claims=("region-certified", "sim-global-solvable"))
def certified_map(ctx, panels) -> Figure:
    maps = roa(ctx)
    fig, axes = panels.figure(len(maps), size=(12, 4.0), extra=1.6)
    extent = [np.degrees(ROA_PITCHES[0]), np.degrees(ROA_PITCHES[-1]), ROA_DEPTHS[0], ROA_DEPTHS[-1]]
    cmap = ListedColormap([EXITS, TRACKED])
    for i, (sigma, (ok, _)) in enumerate(maps.items()):
        ax = axes[i]
        ax.imshow(ok.astype(float), origin="lower", aspect="auto", extent=extent, cmap=cmap,
                  vmin=0.0, vmax=1.0, interpolation="nearest")
        r = region(ctx, sigma)
        sim = simulated(ctx, sigma)
        edges = [e for iv in sim.intervals for e in iv]
        ax.plot([0.0] * len(edges), edges, "D", color=GREEN, ms=5)
        if r.verified:
            sec = level_start_section(r)
            if len(sec):
                ax.plot(np.degrees(sec[:, 1]), sec[:, 0], color=VERMILLION, lw=1.4)
            if r.contains_level_starts:
                lo, hi = r.level_interval
                ax.plot([0.0, 0.0], [lo, hi], color=BLUE, lw=3.0, solid_capstyle="butt")
            cert = union([r.level_interval] if r.contains_level_starts else [], unit="m")
            title = (f"({chr(97 + i)}) σ = {sigma:g}: certified {cert},\n"
                     f"simulated {start_set(sim)}")
        else:
            title = f"({chr(97 + i)}) σ = {sigma:g}: no certificate\n({r.reason[:60]})"
        ax.set_title(title, fontsize=9)
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.set_xlabel("initial pitch x2(0) [deg]")
        if i == 0 or panels.narrow:
            ax.set_ylabel("initial depth error e1(0) [m]")
    handles = [Patch(facecolor=TRACKED, edgecolor="k", lw=0.5, label="tracked (simulated)"),
               Patch(facecolor=EXITS, label="leaves the domain (simulated)"),
               Line2D([], [], color=VERMILLION, lw=1.4, label="certified set, section x3 = 0"),
               Line2D([], [], color=BLUE, lw=3.0, label="certified level-start interval"),
               Line2D([], [], color=GREEN, marker="D", ls="", label="simulated level-start limits")]
    fig.legend(handles=handles, loc="outside lower center", ncol=panels.ncol(5), fontsize=8)
    fig.suptitle("Where the tracking guarantee is certified (invariant ellipsoid of (34b)) "
                 "and where the loop tracks in simulation", fontsize=10)
    return fig
