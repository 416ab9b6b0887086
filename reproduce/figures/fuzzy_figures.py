"""Figure 2 rebuilt, the control surface, (21) against (56), and the scaling sweep."""
from __future__ import annotations

from dataclasses import replace

import matplotlib

matplotlib.use("Agg")
import numpy as np
from matplotlib.patches import Rectangle

from analysis.fuzzy import composite as C
from analysis.fuzzy.inference import PEAKS, fuzzy_params, memberships
from analysis.fuzzy.rules import TERMS
from claims.fuzzy.fuzzy_composite import radius, sweep, table
from reproduce.figures import figure
from reproduce.figures._style import BLACK, GREY, RATIO_CMAP, letter


@figure("fuzzy_fig2", caption="Figure 2 rebuilt: the seven triangular terms NB..PB of e, de/dt "
        "and u_fuzzy on the suite's universes (the paper's Figure 2 and its universes are lost; "
        "FuzzyParams defaults).",
        alt="Three panels of the seven overlapping triangular membership functions NB to "
            "PB, for the error e in metres, its rate in metres per second and the "
            "normalised fuzzy output.",
        claims=("fuzzy-table1-macvicar-whelan", "fuzzy-56-convergence"))
def fig2(ctx, panels):
    fp = fuzzy_params(ctx.params)
    fig, axes = panels.figure(3, size=(10, 3))
    x = np.linspace(-1.0, 1.0, 601)
    grades = memberships(x)
    for ax, scale, label, title in zip(axes, (fp.e_range, fp.edot_range, fp.u_range),
                                       ("e(t) [m]", "de/dt(t) [m/s]", "u_fuzzy (normalised)"),
                                       ("input e", "input de/dt", "output u_fuzzy")):
        for k, name in enumerate(TERMS):
            ax.plot(scale * x, grades[:, k], lw=1.2)
            ax.text(scale * PEAKS[k], 1.04, name, ha="center", fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylim(0, 1.14)
        ax.set_ylabel("membership grade (0 to 1)")
        ax.set_title(title, loc="right")
    letter(axes)
    return fig


@figure("fuzzy_surface", caption="Control surface u_fuzzy(e, de/dt) of the Mamdani controller "
        "(Table 1 with its lost cell read as NB, min/clip/max, exact centroid); inputs saturate at "
        "the universe's edges.",
        alt="Filled contour map of the fuzzy output over the error (metres, horizontal) and "
            "its rate (metres per second, vertical), with its zero contour in black.",
        claims=("fuzzy-table1-macvicar-whelan", "fuzzy-56-convergence"))
def surface(ctx, panels):
    fp = fuzzy_params(ctx.params)
    grid_map = table(ctx)
    fig, (ax,) = panels.figure(1, size=(5.0, 4.5))
    g = grid_map.grid
    cs = ax.contourf(fp.e_range * g, fp.edot_range * g, fp.u_range * grid_map.values.T, levels=29,
                     cmap="PuOr_r")
    cs.set_rasterized(True)   # 29 filled levels as vector paths would be over a megabyte
    ax.contour(fp.e_range * g, fp.edot_range * g, grid_map.values.T, levels=[0.0], colors=BLACK,
               linewidths=0.8)
    fig.colorbar(cs, ax=ax, label="u_fuzzy")
    ax.set_xlabel("e(t) [m]")
    ax.set_ylabel("de/dt(t) [m/s]")
    ax.set_title("Mamdani control surface (black: u_fuzzy = 0)", loc="right")
    return fig


@figure("fuzzy_tracking", caption="Tracking error under (21) alone and under (56) with the default "
        "scaling (sign +1 as printed) and with the sweep's best scaling, from a state outside B_r; "
        "the parameters' disturbance d_q (the paper's 0.5 sin t by default).",
        alt="Two line plots against time from a state outside the ball B_r: (a) the "
            "tracking error, (b) the norm of the error vector on a log scale with the "
            "radius r dashed; one curve each for (21) alone, (56) with the default scaling "
            "and (56) with the sweep's best scaling.",
        claims=("fuzzy-56-convergence", "fuzzy-56-ball"))
def tracking(ctx, panels):
    res = sweep(ctx)
    r = radius(ctx)
    better = res.improves()
    best = res.configs[int(np.argmax(np.where(better, res.rate_ratio().min(axis=1), -1.0)))]
    x0 = res.states[3:4]
    runs = [("(21) alone", None), ("(56), default", fuzzy_params(ctx.params)),
            (f"(56), sign {best.sign:+d}, u_range {best.u_range:g}, e_range {best.e_range:g}, "
             f"edot_range {best.edot_range:g}", best)]
    fig, (ax1, ax2) = panels.figure(2, size=(9, 3.5))
    for k, (label, fp) in enumerate(runs):   # memoised: the narrow rendering draws the same runs
        tr = ctx.memo(f"fig.fuzzy_tracking.{k}", lambda fp=fp: C.simulate(
            ctx.params, fp, x0, r, table=table(ctx), t_final=res.spec.t_final, dt=res.spec.dt))
        ax1.plot(tr.times, tr.errors()[0, :, 0], lw=1, label=label)
        ax2.semilogy(tr.times, np.maximum(np.linalg.norm(tr.ebar()[0], axis=-1), 1e-12), lw=1)
    ax2.axhline(r, color=BLACK, ls="--", lw=0.8)
    ax2.text(res.spec.t_final, r, " r", va="center")
    ax1.set_xlabel("t [s]")
    ax1.set_ylabel("e1 = x1 − sin 0.1t [m]")
    ax1.set_title("tracking error", loc="right")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("‖ē‖ [m] (log scale)")
    ax2.set_title("‖ē‖ against the radius r of B_r", loc="right")
    ax1.legend(fontsize=7)
    letter([ax1, ax2])
    return fig


@figure("fuzzy_sweep", caption="Worst-case (over the initial states) ratio of the decay rate of "
        "||e_bar|| under (56) to that under (21), over the scaling sweep (rows: the factors on "
        "e_range and edot_range; columns: u_range), with u_fuzzy added as printed (a) and "
        "subtracted (b). Colour is centred on 1 (no change): orange faster, purple slower; "
        "grey = some trajectory left the controller's domain; outlined = improves in the claim's sense.",
        alt="Two heat maps of the decay-rate ratio of (56) to (21) over a grid of input "
            "scalings by output scalings, (a) with the printed sign, (b) with the sign "
            "reversed; the diverging colour is centred on a ratio of one (no change).",
        claims=("fuzzy-56-convergence", "fuzzy-56-ball"))
def sweep_figure(ctx, panels):
    res = sweep(ctx)
    spec = res.spec
    ratio = res.rate_ratio().min(axis=1)
    done, better = res.completed(), res.improves()
    rows = [(ef, df) for ef in spec.e_factors for df in spec.edot_factors]
    base = fuzzy_params(ctx.params)
    fig, axes = panels.figure(len(spec.signs), size=(10, 6.5), sharey=True, extra=3.4)
    from matplotlib.colors import TwoSlopeNorm
    norm = TwoSlopeNorm(vcenter=1.0, vmin=min(float(ratio.min()), 0.5),
                        vmax=max(float(ratio.max()), 1.5))
    for ax, sign in zip(axes, spec.signs):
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
                    ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, lw=2, ec=BLACK))
        masked = np.ma.masked_array(grid, mask)
        cmap = matplotlib.colormaps[RATIO_CMAP].with_extremes(bad=GREY)
        im = ax.imshow(masked, cmap=cmap, norm=norm, aspect="auto", origin="lower")
        ax.set_xticks(range(len(spec.u_ranges)), [f"{u:g}" for u in spec.u_ranges])
        ax.set_yticks(range(len(rows)), [f"e ×{ef:g}, ė ×{df:g}" for ef, df in rows])
        ax.set_xlabel("u_range")
        ax.grid(False)
        ax.set_title(f"sign {sign:+d}" + (" (as printed in (56))" if sign == 1 else " (subtracted)"),
                     loc="right")
    for ax in axes[:1] if not panels.narrow else axes:
        ax.set_ylabel("input scaling: e_range ×, edot_range ×")
    letter(axes)
    fig.colorbar(im, ax=axes, label="worst rate ratio (56)/(21); 1 = no change", location=panels.colorbar)
    return fig
