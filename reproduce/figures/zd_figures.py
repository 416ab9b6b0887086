"""Theorem 4 on the shipped systems with zero dynamics: |e1| against the bound (47)."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from claims.systems.zd_systems import analysed
from analysis.systems.files import shipped_system
from analysis.systems.check import bound_47, closed_loop, simulate
from reproduce.figures import figure
from reproduce.figures._style import letter

SYSTEMS = ("textbook", "heave_pitch")
X0_DEPTH = 0.01   # initial output error; the other states start at 0 (chosen, in the domain)


@figure("zd_bound47", caption="Shipped systems with zero dynamics (regulation, y_t = 0): "
        "|e1(t)| (solid) and the bound (47) with the certified constants (dashed); "
        "theta_i = bound_i sin t. Each panel's title gives N2 and the least value of the bound "
        "over the run; the records zd-*-47-49 compare the bound with the error.",
        alt="Two log-scale plots of the output error against time with the bound (47) "
            "dashed, for the textbook system and the heave-pitch vehicle.",
        claims=("zd-textbook-47-49", "zd-heave_pitch-47-49"))
def draw(ctx, panels) -> Figure:
    fig, axes = panels.figure(len(SYSTEMS), size=(9, 3.6))
    for ax, name in zip(axes, SYSTEMS):
        t, e1, b47, n2 = ctx.memo(f"zd.fig_bound47.{name}", lambda name=name: _run(ctx, name))
        ax.semilogy(t, np.maximum(np.abs(e1), 1e-12), label="|e1|")
        ax.semilogy(t, b47, "--", label="(47)")
        ax.set_title(f"{name}: N2 = {n2:.3g}, least bound {np.nanmin(b47):.3g}", loc="right")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("|e1| and bound (47) (log scale)")
        ax.legend(loc="best")
    letter(axes)
    return fig


def _run(ctx, name):
    """(t, e1, (47)'s bound, N2) of the figure's run of system `name`: once per build (the
    wide and the narrow rendering draw the same run)."""
    spec = ctx.memo(f"zd.spec.{name}", lambda: shipped_system(name))
    nf, gc = ctx.memo(f"zd.analysed.{name}", lambda: analysed(spec))
    cl = closed_loop(nf, gc)
    bound = np.array([float(b) for b in spec.theta_bound])
    x0 = np.zeros(spec.system.n)
    x0[0] = X0_DEPTH
    tr = simulate(cl, x0, lambda t: bound * np.sin(t), 10.0)
    return tr.t, tr.e1, bound_47(cl, tr, float(np.sqrt(bound @ bound))), float(gc.n2)
