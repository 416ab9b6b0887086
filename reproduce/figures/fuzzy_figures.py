"""Figure 2 rebuilt, the control surface, (21) against (56), and the scaling sweep."""
from __future__ import annotations

from dataclasses import replace

import matplotlib

matplotlib.use("Agg")
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from analysis.fuzzy import composite as C
from analysis.fuzzy.inference import PEAKS, fuzzy_params, memberships
from analysis.fuzzy.rules import TERMS
from claims.fuzzy.fuzzy_composite import radius, sweep, table
from reproduce.figures import figure


@figure("fuzzy_fig2", caption="Figure 2 rebuilt: the seven triangular terms NB..PB of e, de/dt "
        "and u_fuzzy on the suite's universes (the paper's Figure 2 and its universes are lost; "
        "FuzzyParams defaults).")
def fig2(ctx):
    fp = fuzzy_params(ctx.params)
    fig = Figure(figsize=(10, 3))
    x = np.linspace(-1.0, 1.0, 601)
    grades = memberships(x)
    for ax, scale, label in zip(fig.subplots(1, 3), (fp.e_range, fp.edot_range, fp.u_range),
                                ("(a) e(t) [m]", "(b) de/dt(t) [m/s]", "(c) u_fuzzy")):
        for k, name in enumerate(TERMS):
            ax.plot(scale * x, grades[:, k], lw=1.2)
            ax.text(scale * PEAKS[k], 1.04, name, ha="center", fontsize=7)
        ax.set_xlabel(label)
        ax.set_ylim(0, 1.12)
    fig.axes[0].set_ylabel("membership grade")
    fig.tight_layout()
    return fig


@figure("fuzzy_surface", caption="Control surface u_fuzzy(e, de/dt) of the Mamdani controller "
        "(Table 1 with its lost cell read as NB, min/clip/max, exact centroid); inputs saturate at "
        "the universe's edges.")
def surface(ctx):
    fp = fuzzy_params(ctx.params)
    grid_map = table(ctx)
    fig = Figure(figsize=(5.5, 4.5))
    ax = fig.subplots()
    g = grid_map.grid
    cs = ax.contourf(fp.e_range * g, fp.edot_range * g, fp.u_range * grid_map.values.T, levels=29,
                     cmap="RdBu_r")
    ax.contour(fp.e_range * g, fp.edot_range * g, grid_map.values.T, levels=[0.0], colors="k",
               linewidths=0.8)
    fig.colorbar(cs, ax=ax, label="u_fuzzy")
    ax.set_xlabel("e(t) [m]")
    ax.set_ylabel("de/dt(t) [m/s]")
    fig.tight_layout()
    return fig


@figure("fuzzy_tracking", caption="Tracking error under (21) alone and under (56) with the default "
        "scaling (sign +1 as printed) and with the sweep's best scaling, from a state outside B_r; "
        "paper's disturbance d_q = 0.5 sin t.")
def tracking(ctx):
    res = sweep(ctx)
    r = radius(ctx)
    better = res.improves()
    best = res.configs[int(np.argmax(np.where(better, res.rate_ratio().min(axis=1), -1.0)))]
    x0 = res.states[3:4]
    runs = [("(21) alone", None), ("(56), default", fuzzy_params(ctx.params)),
            (f"(56), sign {best.sign:+d}, u_range {best.u_range:g}, e_range {best.e_range:g}, "
             f"edot_range {best.edot_range:g}", best)]
    fig = Figure(figsize=(9, 3.5))
    ax1, ax2 = fig.subplots(1, 2)
    for label, fp in runs:
        tr = C.simulate(ctx.params, fp, x0, r, table=table(ctx),
                        t_final=res.spec.t_final, dt=res.spec.dt)
        ax1.plot(tr.times, tr.errors()[0, :, 0], lw=1, label=label)
        ax2.semilogy(tr.times, np.maximum(np.linalg.norm(tr.ebar()[0], axis=-1), 1e-12), lw=1)
    ax2.axhline(r, color="k", ls="--", lw=0.8)
    ax2.text(res.spec.t_final, r, " r", va="center")
    ax1.set_xlabel("t [s]")
    ax1.set_ylabel("e1 = x1 - sin 0.1t [m]")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("||e_bar||")
    ax1.legend(fontsize=6)
    fig.tight_layout()
    return fig


@figure("fuzzy_sweep", caption="Worst-case (over the initial states) ratio of the decay rate of "
        "||e_bar|| under (56) to that under (21), over the scaling sweep; grey = some trajectory "
        "left the controller's domain; outlined = improves in the claim's sense.")
def sweep_figure(ctx):
    res = sweep(ctx)
    spec = res.spec
    ratio = res.rate_ratio().min(axis=1)
    done, better = res.completed(), res.improves()
    rows = [(ef, df) for ef in spec.e_factors for df in spec.edot_factors]
    base = fuzzy_params(ctx.params)
    fig = Figure(figsize=(10, 5))
    axes = fig.subplots(1, len(spec.signs), sharey=True)
    for ax, sign in zip(np.atleast_1d(axes), spec.signs):
        grid = np.zeros((len(rows), len(spec.u_ranges)))
        mask = np.ones_like(grid, dtype=bool)
        index = {fp: k for k, fp in enumerate(res.configs)}
        for j, u in enumerate(spec.u_ranges):
            for i, (ef, df) in enumerate(rows):
                fp = replace(base, sign=sign, u_range=u, e_range=base.e_range * ef,
                             edot_range=base.edot_range * ef * df)
                k = index[fp]
                grid[i, j], mask[i, j] = ratio[k], not done[k]
                if better[k]:
                    ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, lw=1.5, ec="k"))
        masked = np.ma.masked_array(grid, mask)
        cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.8")
        im = ax.imshow(masked, cmap=cmap, vmin=0, vmax=max(float(ratio.max()), 1.0),
                       aspect="auto", origin="lower")
        ax.set_xticks(range(len(spec.u_ranges)), [f"{u:g}" for u in spec.u_ranges])
        ax.set_yticks(range(len(rows)), [f"e x{ef:g}, de x{df:g}" for ef, df in rows], fontsize=6)
        ax.set_xlabel("u_range")
        ax.set_title(f"sign {sign:+d}" + (" (as printed in (56))" if sign == 1 else ""))
    fig.colorbar(im, ax=list(np.atleast_1d(axes)), label="min rate ratio (56)/(21)")
    return fig
