"""The house style of the figures: Okabe-Ito colours (distinguishable with the common
colour-vision deficiencies), type large enough to read at the page's width, panel letters,
and the panel layout (`Panels`): a row at desktop width, one column at phone width."""
from __future__ import annotations

import re
from dataclasses import dataclass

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


# ---- panels in a row at desktop width, stacked in one column at phone width ----------

# A phone held upright shows an image about 360-370 CSS px wide (390 px less the page's
# margins); a figure's text is kept at PHONE_TEXT_PX or more there (reproduce.page serves
# the narrow rendering below PHONE_BREAK).
PHONE_PX, PHONE_TEXT_PX = 360, 10.0
PHONE_BREAK = "40rem"            # the page's phone breakpoint (reproduce.page's CSS)
NARROW_WIDTH = 4.0               # in: 288 pt shown at 360 px, so 8 pt text reads at 10 px
NARROW_PANEL = 2.7               # in: the height of one stacked panel


def phone_pt(fig) -> float:
    """The smallest type, in points, that shows at PHONE_TEXT_PX when `fig` fills a phone."""
    return PHONE_TEXT_PX * fig.get_figwidth() * 72.0 / PHONE_PX


@dataclass(frozen=True)
class Panels:
    """Where a figure's panels go: `figure(n, ...)` lays them out in a row (or the grid the
    figure asks for) at desktop width, or stacked in one column NARROW_WIDTH wide when
    `narrow`; the figure functions get their axes from it, so one drawing code makes both
    renderings from the same memoised data (reproduce.figures draws each twice)."""
    narrow: bool = False

    def figure(self, n: int, *, size: tuple[float, float], ncols: int | None = None,
               extra: float = 0.0, **subplots):
        """(Figure, [n axes]) in constrained layout. size: the desktop figure (inches);
        ncols: its columns (default n, one row); extra: inches added to the stacked
        column for what is not a panel (a figure legend, a suptitle, a colorbar)."""
        from matplotlib.figure import Figure
        if self.narrow:
            rows, cols = n, 1
            size = (NARROW_WIDTH, n * NARROW_PANEL + extra)
        else:
            cols = ncols or n
            rows = -(-n // cols)
        fig = Figure(figsize=size, layout="constrained")
        grid = fig.subplots(rows, cols, squeeze=False, **subplots).ravel()
        for ax in grid[n:]:
            ax.remove()
        fig.panels = n
        return fig, list(grid[:n])

    def ncol(self, k: int) -> int:
        """Columns of a legend of k entries: k across a desktop figure, one when stacked."""
        return 1 if self.narrow else k

    @property
    def colorbar(self) -> str:
        """Where a colorbar shared by all panels goes: right of a row, below a column."""
        return "bottom" if self.narrow else "right"


_SUPERSCRIPT = str.maketrans("0123456789-−+", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁻⁺")


def _plain_power(text: str) -> str:
    """matplotlib's mathtext tick label ('$\\mathdefault{2\\times10^{-3}}$') as plain text
    (2×10⁻³): one text element at the label's size, not a 70 % exponent beside it."""
    if "$" not in text:
        return text
    body = text.strip("$").replace("\\mathdefault", "").replace("\\times", "×")
    body = body.replace("{", "").replace("}", "").replace("\\;", " ")
    return re.sub(r"\^([−\-+]?\d+)", lambda m: m.group(1).translate(_SUPERSCRIPT), body)


def plain_log_ticks(fig) -> None:
    """Log axes labelled with the default power-of-ten labels get them as plain text
    (10⁻², searchable and at the tick labels' size); labels a figure set itself stay."""
    from matplotlib.ticker import LogFormatterSciNotation

    class Plain(LogFormatterSciNotation):
        def __call__(self, x, pos=None):
            return _plain_power(super().__call__(x, pos))

    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            for get, put in ((axis.get_major_formatter, axis.set_major_formatter),
                             (axis.get_minor_formatter, axis.set_minor_formatter)):
                old = get()
                if type(old) is LogFormatterSciNotation:
                    put(Plain(base=old._base, labelOnlyBase=old.labelOnlyBase,
                              minor_thresholds=old.minor_thresholds))


def fit_phone(fig) -> None:
    """Make a figure shown at phone width readable: every text (tick labels included) at
    least phone_pt(fig), then, with the panels placed, each title, label and legend entry
    longer than its panel wrapped onto more lines (with a margin: the reader's browser sets
    the type in its own sans-serif)."""
    from matplotlib.text import Text
    least = phone_pt(fig)
    for ax in fig.axes:
        for name, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            for which in ("major", "minor"):
                labels = axis.get_ticklabels(minor=which == "minor")
                if labels and min(t.get_fontsize() for t in labels) < least:
                    ax.tick_params(axis=name, which=which, labelsize=least)
    for t in fig.findobj(Text):
        if t.get_fontsize() < least:
            t.set_fontsize(least)
    fig.get_layout_engine().execute(fig)   # the panels placed (no drawing): their sizes known
    for text, room in _texts_and_room(fig):
        _wrap(text, room)


def _texts_and_room(fig):
    """(text, the length it may take in display units) for the titles, axis labels, legend
    entries and notes of a figure: a panel's width (its height for a vertical label), the
    figure's width for the suptitle and a figure legend."""
    width = fig.bbox.width
    for ax in fig.axes:
        box = ax.get_window_extent()
        titles = [ax.title, getattr(ax, "_left_title", None), getattr(ax, "_right_title", None)]
        shared = sum(bool(t and t.get_text()) for t in titles) > 1   # "(a)" beside a title
        for t in titles:
            if t is not None:
                yield t, box.width * (0.8 if shared else 1.0)
        yield ax.xaxis.label, box.width
        yield ax.yaxis.label, box.height
        legend = ax.get_legend()
        for t in legend.get_texts() if legend else ():
            yield t, box.width * 0.8   # less the legend's markers
        for t in ax.texts:
            yield t, box.width
    for legend in fig.legends:
        for t in legend.get_texts():
            yield t, width * 0.8
    for t in [getattr(fig, "_suptitle", None), *fig.texts]:
        if t is not None:
            yield t, width * 0.95


_BRACKETED = re.compile(r"(?:\[[^\]]*\]|\([^)]*\))(?: (?:m|s|deg|°|rad)\b)?")   # with its unit
_NBSP = "\u00a0"


def _wrap(text, room: float, margin: float = 0.9) -> None:
    """Wrap `text` so that its longest line takes at most margin * room, never inside
    brackets or parentheses (an interval stays on one line)."""
    import textwrap
    words = text.get_text()
    if len(words) < 12 or not room:
        return
    box = text.get_window_extent()
    length = box.height if abs(text.get_rotation() % 180 - 90) < 1 else box.width
    if length <= margin * room:
        return
    longest = max(len(line) for line in words.split("\n"))
    chars = max(10, int(longest * margin * room / length))
    held = _BRACKETED.sub(lambda m: m.group().replace(" ", _NBSP), words)
    lines = [textwrap.fill(line, chars, break_long_words=False, break_on_hyphens=False)
             for line in held.split("\n")]
    text.set_text("\n".join(lines).replace(_NBSP, " "))
