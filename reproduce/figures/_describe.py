"""What a drawing plots, in words read from its artists: the half of a figure's alt text
that is computed, so it is true for whatever parameters the figure was drawn for.

Per panel: its letter and title, what is plotted against what, and for each series the
range of its finite plotted values (a labelled line, a group of unlabelled ones, a
reference line, a histogram, bars with their category names, a colour map with the share
of each legend colour or its value range). Values are the plotted ones (a log axis's floor
included), at three significant figures (`claims._format.num`).
"""
from __future__ import annotations

import re

import numpy as np
from matplotlib.collections import LineCollection, PathCollection, QuadMesh
from matplotlib.colors import to_hex
from matplotlib.container import BarContainer
from matplotlib.contour import ContourSet
from matplotlib.image import AxesImage
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon, Rectangle

from claims._format import count, num

_SIG = 3
_MOST = 6          # series named per panel; the rest counted
_LETTER = re.compile(r"^\([a-z]\)$")


def describe(fig) -> str:
    """One sentence per panel of `fig` (colour bars are read with their map; an inset is
    not described)."""
    legend = _legend_colours(fig)
    sentences = [_panel(ax, legend) for ax in fig.axes if ax.get_label() != "<colorbar>"]
    return " ".join(s for s in sentences if s)


def _words(text: str) -> str:
    return " ".join(text.split())


def _span(lo: float, hi: float) -> str:
    a, b = num(lo, _SIG), num(hi, _SIG)
    return a if a == b else f"{a} to {b}"


def _extent(values) -> str | None:
    v = np.asarray(values, float).ravel()
    v = v[np.isfinite(v)]
    return _span(float(v.min()), float(v.max())) if v.size else None


def _legend_colours(fig) -> dict[str, str]:
    """{colour as hex: label} of the legend patches of the figure and its panels."""
    out = {}
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes)]
    for legend in (lg for lg in legends if lg is not None):
        for handle, text in zip(legend.legend_handles, legend.get_texts()):
            if isinstance(handle, Patch):
                out[to_hex(handle.get_facecolor(), keep_alpha=False)] = _words(text.get_text())
    return out


def _heading(ax) -> str:
    left = _words(ax.get_title(loc="left"))
    rest = "; ".join(t for t in (_words(ax.get_title()), _words(ax.get_title(loc="right"))) if t)
    if left and not _LETTER.match(left):
        rest, left = "; ".join(t for t in (left, rest) if t), ""
    axes = " against ".join(_words(t) for t in (ax.get_ylabel(), ax.get_xlabel()) if _words(t))
    head = ", ".join(t for t in (rest, axes) if t)
    return f"{left} {head}".strip()


def _panel(ax, legend: dict[str, str]) -> str:
    series = [s for s in (*_lines(ax), *_bars(ax), *_maps(ax, legend), *_segments(ax)) if s]
    head = _heading(ax)
    if not series:
        return f"{head}: nothing plotted." if head else ""
    shown = series[:_MOST] + ([f"{len(series) - _MOST} more series"] if len(series) > _MOST else [])
    return f"{head}: {'; '.join(shown)}." if head else f"{'; '.join(shown)}."


def _named(artist) -> str:
    """'label: ' before an artist's words, or nothing for an unlabelled one."""
    label = artist.get_label()
    return "" if label.startswith("_") else f"{_words(label)}: "


def _is_data(artist, ax) -> bool:
    return artist.get_transform() == ax.transData


def _lines(ax):
    unlabelled = []
    for line in ax.lines:
        label = line.get_label()
        x, y = (np.asarray(d, float).ravel() for d in line.get_data())
        if not _is_data(line, ax):   # axhline / axvline: a reference value
            if line.get_transform() == ax.get_yaxis_transform() and np.allclose(y, y[0]):
                yield f"a horizontal line at {num(y[0], _SIG)}"
            elif line.get_transform() == ax.get_xaxis_transform() and np.allclose(x, x[0]):
                yield f"a vertical line at {num(x[0], _SIG)}"
            continue
        x, y = _in_view(ax, x, y)
        if label.startswith("_"):
            unlabelled.append((x, y))
            continue
        yield _series(_words(label), x, y)
    yield from _patches(ax)
    if unlabelled:
        x = np.concatenate([u[0] for u in unlabelled])
        y = np.concatenate([u[1] for u in unlabelled])
        what = "point" if all(u[0].size == 1 for u in unlabelled) else "curve"
        yield _series(f"{len(unlabelled)} {what}s" if len(unlabelled) > 1 else f"the {what}", x, y)


def _patches(ax):
    """Labelled patches: a step histogram (Polygon), a band across the panel (axvspan)."""
    for patch in ax.patches:
        name = _words(patch.get_label())
        if name.startswith("_"):
            continue
        if isinstance(patch, Polygon):
            xy = patch.get_xy()
            yield f"{name}: over {_extent(xy[:, 0])}, peak {num(np.nanmax(xy[:, 1]), _SIG)}"
        elif isinstance(patch, Rectangle) and patch.get_data_transform() == ax.get_xaxis_transform():
            ends = sorted((patch.get_x(), patch.get_x() + patch.get_width()))
            yield f"{name}: a band from {_span(*ends)}"


def _in_view(ax, x, y):
    """The points of a line inside the panel's horizontal view (a panel may show the
    first seconds of a longer run)."""
    lo, hi = sorted(ax.get_xlim())
    keep = (x >= lo) & (x <= hi)
    return x[keep], y[keep]


def _series(name: str, x, y) -> str:
    ok = np.isfinite(x) & np.isfinite(y)
    if not ok.any():
        return f"{name}: no finite values"
    if ok.sum() == 1:
        return f"{name} at ({num(x[ok][0], _SIG)}, {num(y[ok][0], _SIG)})"
    return f"{name}: {_extent(y[ok])} over {_extent(x[ok])}"


def _bars(ax):
    for bars in ax.containers:
        if not isinstance(bars, BarContainer):
            continue
        flat = bars.orientation == "horizontal"
        ticks = ax.yaxis if flat else ax.xaxis
        names = {round(float(loc), 6): _words(t.get_text())
                 for loc, t in zip(ticks.get_ticklocs(), ticks.get_ticklabels())}
        notes = {} if flat else {round(float(t.get_position()[0]), 6): _words(t.get_text()) for t in ax.texts
                                 if t.get_transform() in (ax.get_xaxis_transform(), ax.transData)}
        items = []
        for rect in bars:
            centre = rect.get_y() + rect.get_height() / 2 if flat else rect.get_x() + rect.get_width() / 2
            where, value = round(centre, 6), rect.get_width() if flat else rect.get_height()
            note = notes.get(where)   # "fails", "n/a" for a bar not drawn; "run stops" beside one
            shown = note if value == 0 and note else f"{num(value, _SIG)} ({note})" if note else num(value, _SIG)
            items.append(f"{names.get(where, '')} {shown}".strip())
        label = "" if bars.get_label().startswith("_") else f"{_words(bars.get_label())} "
        yield f"{label}bars " + ", ".join(items)


def _maps(ax, legend: dict[str, str]):
    for art in [*ax.images, *ax.collections]:
        if isinstance(art, ContourSet):
            levels = _extent(art.levels)
            yield f"{'filled ' if art.filled else ''}contours, levels {levels}" if levels else None
        elif isinstance(art, (AxesImage, QuadMesh)):
            yield _map_words(art, np.ma.filled(np.ma.asarray(art.get_array(), float), np.nan), legend)
        elif isinstance(art, PathCollection) and art.get_offsets().size:
            xy = np.asarray(art.get_offsets(), float)
            yield f"{_named(art)}{count(len(xy), 'point')}, {_extent(xy[:, 1])} over {_extent(xy[:, 0])}"


def _map_words(art, values, legend: dict[str, str]) -> str:
    finite = values[np.isfinite(values)]
    if not finite.size:
        return "a map with no finite values"
    empty = values.size - finite.size
    cells = f"a map of {count(finite.size, 'cell')}" + (f" ({empty} more empty)" if empty else "")
    distinct = np.unique(finite)
    if distinct.size > 4:
        return f"{cells}, values {_extent(finite)}"
    shares = [(v, _share(np.mean(finite == v))) for v in distinct]
    labels = [legend.get(to_hex(art.to_rgba(v), keep_alpha=False)) for v in distinct]
    words = [f"{label} {share}" if all(labels) else f"value {num(v, _SIG)} {share}"
             for label, (v, share) in zip(labels, shares)]
    return f"{cells}: " + ", ".join(words)


def _share(p: float) -> str:
    """A share as a percentage that is 0 % or 100 % only when it is exactly that."""
    text = f"{p:.0%}"
    return f"{p:.1%}" if (text == "0%" and p > 0) or (text == "100%" and p < 1) else text


def _segments(ax):
    for art in ax.collections:
        if isinstance(art, LineCollection) and art.get_segments():
            segments = [np.asarray(s, float) for s in art.get_segments() if len(s)]
            seg = np.concatenate(segments)
            name = _named(art)
            if len(segments) == 1 and np.ptp(seg[:, 0]) == 0:
                yield f"{name}a vertical segment at {num(seg[0, 0], _SIG)} from {_extent(seg[:, 1])}"
            else:
                yield f"{name}{len(segments)} segments, {_extent(seg[:, 1])} over {_extent(seg[:, 0])}"
