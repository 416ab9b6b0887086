"""The house style of the figures: Okabe-Ito colours (distinguishable with the common
colour-vision deficiencies), type large enough to read at the page's width, panel letters."""
from __future__ import annotations

from cycler import cycler

# Okabe & Ito (2008), without yellow (too light on white) and black (kept for bounds)
OKABE_ITO = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9")
BLACK, GREY = "#000000", "#999999"
RATIO_CMAP = "PuOr_r"    # diverging, colour-blind safe; centred on 1 with TwoSlopeNorm

STYLE = {
    "axes.prop_cycle": cycler(color=OKABE_ITO),
    "font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10,
    "xtick.labelsize": 9, "ytick.labelsize": 9, "legend.fontsize": 8,
    "axes.grid": True, "grid.alpha": 0.3, "lines.linewidth": 1.2,
}


def letter(axes) -> None:
    """Panel letters (a), (b), ... in the top-left corner of each axes, outside the plot."""
    for k, ax in enumerate(axes):
        ax.set_title(f"({chr(ord('a') + k)})", loc="left", fontweight="bold")


def log_ticks(ax, axis: str, values, most: int = 6) -> None:
    """Major ticks of a log axis on a 1-2-5 sequence inside the data's range, at most `most`
    of them, labelled in plain numbers; minor ticks unlabelled (their labels overlap)."""
    import numpy as np
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter
    v = np.asarray(values, float)
    v = v[np.isfinite(v) & (v > 0)]
    if not v.size:
        return
    lo, hi = np.floor(np.log10(v.min())), np.ceil(np.log10(v.max()))
    for subs in ((1, 2, 5), (1, 3), (1,)):
        ticks = [m * 10.0 ** e for e in np.arange(lo, hi + 1) for m in subs
                 if v.min() / 1.0001 <= m * 10.0 ** e <= v.max() * 1.0001]
        if len(ticks) <= most:
            break
    ticks = ticks if len(ticks) >= 2 else [v.min(), v.max()]
    target = ax.xaxis if axis == "x" else ax.yaxis
    target.set_major_locator(FixedLocator(ticks))
    target.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    target.set_minor_formatter(NullFormatter())
