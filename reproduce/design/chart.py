"""The Pareto chart of a design search: both controllers on the same axes (SVG, deterministic)."""
from __future__ import annotations

import io
import math

import matplotlib
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from reproduce.figures._style import GREY, OKABE_ITO, STYLE, Panels

SVG_RC = {"svg.hashsalt": "uuv-design", "svg.fonttype": "path"}
COLOURS = {"(21)": OKABE_ITO[0], "LQR": OKABE_ITO[1]}
MARKERS = {"(21)": "o", "LQR": "s"}


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def pareto_figure(rows: list[dict], front: list[int], title: str = "", panels=None) -> Figure:
    """(a) tail tracking error against RMS stern-plane use, (b) certified level-start width
    against the robustness margin; feasible designs hollow, the Pareto set filled,
    infeasible ones small and grey in their controller's marker (where their numbers exist),
    so both controllers stay apart on the certificate axis even when no design is feasible.
    panels: the layout of reproduce.figures._style (default: the two panels in a row)."""
    layout = panels or Panels()
    with matplotlib.rc_context(STYLE):
        fig, axes = layout.figure(2, size=(10, 4.2), extra=1.4)
        panels = (("mc_rms_u_deg", "mc_tail_error_m", "RMS stern-plane angle [deg]",
                   "worst tail |e1| over the Monte Carlo [m]"),
                  ("robust_margin", "cert_width_m", "robustness margin (gain range, ZOH period) [-]",
                   "certified level-start width, limit binding [m]"))
        on_front = set(front)
        for ax, (xc, yc, xl, yl) in zip(axes, panels):
            if not any(_finite(r.get(xc)) and _finite(r.get(yc)) for r in rows):   # an empty panel says why
                ax.text(0.5, 0.5, "no candidate has finite values on both axes", ha="center",
                        va="center", transform=ax.transAxes, fontsize=8, color=GREY)
            for i, r in enumerate(rows):
                x, y = r.get(xc), r.get(yc)
                if not (_finite(x) and _finite(y)):
                    continue
                name = r.get("controller", "(21)")
                if not r.get("feasible"):
                    ax.plot(x, y, MARKERS.get(name, "o"), mfc="none", color=GREY, ms=4, alpha=0.8)
                elif i in on_front:
                    ax.plot(x, y, MARKERS.get(name, "o"), color=COLOURS.get(name), ms=7)
                else:
                    ax.plot(x, y, MARKERS.get(name, "o"), mfc="none", color=COLOURS.get(name), ms=5)
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
        axes[0].set_title("(a) tracking against actuator use", loc="left")
        axes[1].set_title("(b) certificate against robustness", loc="left")
        handles = [Line2D([], [], marker=MARKERS[n], color=COLOURS[n], ls="", label=f"{n}, Pareto set")
                   for n in COLOURS]
        handles += [Line2D([], [], marker=MARKERS[n], mfc="none", color=COLOURS[n], ls="",
                           label=f"{n}, feasible") for n in COLOURS]
        handles += [Line2D([], [], marker=MARKERS[n], mfc="none", color=GREY, ls="",
                           label=f"{n}, infeasible") for n in COLOURS]
        fig.legend(handles=handles, loc="outside lower center", ncol=layout.ncol(3), fontsize=8)
        if title:
            fig.suptitle(title, fontsize=10)
    return fig


def svg_bytes(fig: Figure) -> bytes:
    buf = io.BytesIO()
    with matplotlib.rc_context(SVG_RC):
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    return buf.getvalue()
