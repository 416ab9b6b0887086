"""The Monte-Carlo ratios against the bounds of Theorem 4, and how tight the bounds are."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from claims import get, run
from claims.dynamic._sim_common import montecarlo
from reproduce.figures import figure
from reproduce.figures._style import BLACK, OKABE_ITO, letter
from reproduce.notation import unicode

BINS = 60
PANELS = (  # (bound, what is observed, summary field or None for (41), limit)
    ("(47)", "|e1(t)| / bound, max over t", "ratio_47", 1.0),
    ("(49)", "∫ e1² / bound, max over t", "ratio_49", 1.0),
    ("(46)", "V(t) / bound, max over t", "ratio_46", 1.0),
    ("(41)", "(dV/dt − rhs) / scale, max over t", None, 0.0),
)


@figure("sim_mc_ratios", caption="The Monte-Carlo trajectories (simulation.mc_size, seed "
        "simulation.mc_seed) that stay in the domain, against each bound: histograms of the worst "
        "observed/bound ratio per trajectory for (47), (49), (46), and of the worst relative excess "
        "of dV/dt over the right-hand side of (41); the dashed line is where the bound is met with "
        "equality (ratio 1, excess 0). Two readings of the constants: the suite's (exact P of (16)) "
        "and the printed (P of (63), N2 = 1.75).",
        alt="Four histograms of per-trajectory ratios over the Monte Carlo, counts on a log "
            "scale, for the bounds (47), (49), (46) and (41), each for the suite's "
            "constants and the printed ones, with a line where a trajectory meets its "
            "bound.",
        claims=("sim-47-pointwise", "sim-49-integral", "sim-46-lyapunov", "sim-41-derivative",
                "finding-tightness"))
def ratio_histograms(ctx, panels) -> Figure:
    s = montecarlo(ctx).summary
    done = s.completed
    fig, axes = panels.figure(len(PANELS), size=(10, 6.4), ncols=2, extra=0.4)
    for ax, (bound, what, field, limit) in zip(axes, PANELS):
        values = (getattr(s, field) if field else s.relative_41)[done]
        edges = np.histogram_bin_edges(values, bins=BINS)
        for j, label in enumerate(s.labels):
            ax.hist(values[:, j], bins=edges, histtype="step", lw=1.5, color=OKABE_ITO[j],
                    label=f"{label} constants (worst {values[:, j].max():.3g})")
        ax.axvline(limit, ls="--", color=BLACK, lw=1, label="bound met with equality")
        ax.set_yscale("log")
        ax.set_xlabel(what)
        ax.set_ylabel("trajectories (log scale)")
        ax.set_title(f"bound {bound}", loc="right")
        ax.legend(fontsize=7, loc="best")
    letter(axes)
    fig.suptitle(f"{int(done.sum())} of {len(done)} Monte-Carlo trajectories stay in the domain",
                 fontsize=10)
    return fig


@figure("sim_tightness", caption="How tight the bounds of Theorem 4 are on the vehicle: the worst "
        "observed/bound ratio over the Monte-Carlo trajectories that stay in the domain, for each "
        "bound (1 = the bound is met; (46) is 1 at t = 0 by construction), from the claim "
        "finding-tightness (not a claim of the paper).",
        alt="Horizontal bar chart on a log scale of the worst observed-to-bound ratio, one "
            "bar each for (47), (49), (46), (55) and the tail of (51), with the value "
            "printed beside each bar (n/a where nothing was measured) and a line where a "
            "bound is met with equality.",
        claims=("finding-tightness",))
def tightness(ctx, panels) -> Figure:
    record = run(get("finding-tightness"), ctx)
    ratios = {k: v for k, v in record.recomputed.items() if k.startswith("(")}
    fig, (ax,) = panels.figure(1, size=(5.0, 3.4))
    names = [unicode(k) for k in ratios]
    y = np.arange(len(names))[::-1]
    values = np.array([np.nan if v is None else v for v in ratios.values()], float)   # None: not measured
    ax.barh(y, values, color=OKABE_ITO[0])
    left = np.nanmin(values[values > 0]) / 2 if (values > 0).any() else 1e-3
    for yy, v in zip(y, values):
        ax.text(v if np.isfinite(v) else left, yy, f" {v:.2g}" if np.isfinite(v) else " n/a (none measured)",
                va="center", fontsize=9)
    ax.axvline(1.0, ls="--", color=BLACK, lw=1)
    ax.set_xscale("log")
    ax.set_xlim(left, 3)
    ax.set_yticks(y, names)
    ax.set_xlabel("worst observed / bound (log scale; 1 = bound met)")
    ax.set_title("tightness of the bounds", loc="right")
    return fig
