"""Design charts of a sweep: heat maps over the two chart axes (spec `chart`).

- `verdicts`: each claim's status, one panel per claim (Okabe-Ito colours);
- `region`: the certified level-start interval (region-certified, where the spec selects
  it), the simulated depth-error interval a level start tracks from (sim-global-solvable)
  and the exact linear loop's threshold (no-small-pitch);
- `tail_vs_bound`: Fig. 5's measured tail |e1| over (47)'s ultimate bound;
- `peak_command`: Fig. 5's peak stern-plane command over the actuator limit.
Ratios use a diverging map centred on 1 on a log scale. The paper's own point is
marked where it lies on the chart. A chart whose columns the sweep did not compute
is left out. Further swept axes give one set of charts per slice (at most MAX_SLICES).
"""
from __future__ import annotations

import itertools
import io

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from analysis.params import paper
from reproduce.sweep import tables

STATUS_COLOURS = {   # Okabe-Ito: distinguishable under the common colour-vision deficiencies
    "holds": "#009E73", "conditional": "#56B4E9", "corrected": "#E69F00",
    "refuted": "#D55E00", "inconclusive": "#999999", "error": "#000000"}
MAX_SLICES = 12
MISSING = "#FFFFFF"
BLANK = "blank: not applicable here"


class Grid:
    """The rows of one slice laid on the chart axes' coordinates (y may be absent)."""

    def __init__(self, rows, spec, x: str, y: str | None):
        self.rows, self.x, self.y = rows, x, y
        self.xs = sorted({r[x] for r in rows})
        self.ys = sorted({r[y] for r in rows}) if y else [0.0]
        self.index = {(r[x], r[y] if y else 0.0): r for r in rows}
        axes = {a.name: a for a in spec.axes}
        p = paper()
        self.paper = tuple(axes[n].coordinate_of(getattr(getattr(p, axes[n].section), axes[n].key))
                           if n else 0.0 for n in (x, y))

    def values(self, read) -> np.ndarray:
        """read(row) -> float or None for each cell, shape (len(ys), len(xs)), NaN if none."""
        out = np.full((len(self.ys), len(self.xs)), np.nan)
        for i, yv in enumerate(self.ys):
            for j, xv in enumerate(self.xs):
                row = self.index.get((xv, yv))
                v = None if row is None else read(row)
                out[i, j] = np.nan if v is None else float(v)
        return out

    def frame(self, ax, title: str) -> None:
        step = max(1, len(self.xs) // 8)
        ax.set_xticks(range(0, len(self.xs), step), [f"{v:.3g}" for v in self.xs[::step]],
                      fontsize=7)
        ax.set_xlabel(self.x, fontsize=8)
        if self.y:
            step = max(1, len(self.ys) // 8)
            ax.set_yticks(range(0, len(self.ys), step), [f"{v:.3g}" for v in self.ys[::step]],
                          fontsize=7)
            ax.set_ylabel(self.y, fontsize=8)
        else:
            ax.set_yticks([])
        ax.set_title(title, fontsize=8)
        px, py = self.paper
        inside = (px is not None and self.xs[0] <= px <= self.xs[-1]
                  and (not self.y or (py is not None and self.ys[0] <= py <= self.ys[-1])))
        if inside:
            cx = np.interp(px, self.xs, range(len(self.xs)))
            cy = np.interp(py, self.ys, range(len(self.ys))) if self.y else 0.0
            ax.plot(cx, cy, marker="*", ms=12, mfc="white", mec="black", ls="none",
                    label="the paper's point")


def _number(column):
    def read(row):
        v = row.get(column)
        return v if isinstance(v, (int, float)) and not isinstance(v, bool) else None
    return read


def _panels(n: int, width: float = 3.4):
    cols = min(n, 4)
    rows = -(-n // cols)
    fig = Figure(figsize=(width * cols, 2.9 * rows + 0.6), layout="constrained")
    return fig, [fig.add_subplot(rows, cols, k + 1) for k in range(n)]


APPLIES = "Theorem 4 applies (design summary)"


def _applies(row) -> str | None:
    """'holds' where the design summary finds every hypothesis of Theorem 4 met for the
    point's parameters (A_pvc Hurwitz, P > 0, N2 > 0), 'refuted' where one fails."""
    applies = row.get("summary.applies")
    return None if applies is None else "holds" if applies else "refuted"


def verdicts(grid: Grid, claim_ids) -> Figure | None:
    names = list(STATUS_COLOURS)
    cmap = ListedColormap(list(STATUS_COLOURS.values())).with_extremes(bad=MISSING)
    norm = BoundaryNorm(np.arange(len(names) + 1) - 0.5, len(names))
    panels = list(claim_ids)
    panels.insert(0, APPLIES)
    fig, axes = _panels(len(panels))
    for ax, cid in zip(axes, panels):
        def read(row, cid=cid):
            status = "error" if row.get("error") else _applies(row) if cid == APPLIES else row.get(
                f"{cid}.status")
            return names.index(status) if status in names else None
        ax.imshow(grid.values(read), origin="lower", aspect="auto", cmap=cmap, norm=norm,
                  interpolation="nearest")
        grid.frame(ax, cid)
    fig.legend(handles=[Patch(color=c, label=s) for s, c in STATUS_COLOURS.items()]
               + [Patch(facecolor=MISSING, edgecolor="k", label="not computed")],
               loc="outside lower center", ncol=7, fontsize=7)
    fig.suptitle("verdict of each claim at each point (star: the paper's parameters)", fontsize=9)
    return fig


def _sequential(grid: Grid, panels, title: str) -> Figure | None:
    maps = [(t, grid.values(read)) for t, read in panels]
    maps = [(t, v) for t, v in maps if np.isfinite(v).any()]
    if not maps:
        return None
    fig, axes = _panels(len(maps), width=4.2)
    for ax, (t, v) in zip(axes, maps):
        im = ax.imshow(v, origin="lower", aspect="auto", cmap="cividis", interpolation="nearest")
        fig.colorbar(im, ax=ax, shrink=0.9)
        ax.text(0.01, 0.01, BLANK, transform=ax.transAxes, fontsize=7)
        grid.frame(ax, t)
    fig.suptitle(title, fontsize=9)
    return fig


def _ratio(grid: Grid, read, title: str) -> Figure | None:
    v = grid.values(read)
    v[~(v > 0)] = np.nan
    if not np.isfinite(v).any():
        return None
    span = float(np.nanmax(np.abs(np.log10(v))))
    span = max(span, 0.1)
    fig, (ax,) = _panels(1, width=5.2)
    im = ax.imshow(v, origin="lower", aspect="auto", cmap="PuOr_r", interpolation="nearest",
                   norm=LogNorm(10 ** -span, 10 ** span))
    fig.colorbar(im, ax=ax, label="ratio (1 = at the bound / limit)")
    ax.text(0.01, 0.01, BLANK, transform=ax.transAxes, fontsize=7)
    grid.frame(ax, title)
    return fig


def _combine(a: str, b: str, op):
    """read(row) -> op(row[a], row[b]) where both are numbers, else None."""
    first, second = _number(a), _number(b)

    def read(row):
        x, y = first(row), second(row)
        return None if x is None or y is None else op(x, y)
    return read


LIMITS = "sim-global-solvable.depth_error_limits_m"
CERTIFIED = "region-certified.depth_interval_m"   # the certified-region claim, where selected


def region(grid: Grid) -> Figure | None:
    return _sequential(grid, [
        ("certified (region-certified): width of the level-start interval [m]",
         _combine(f"{CERTIFIED}[1]", f"{CERTIFIED}[0]", lambda hi, lo: hi - lo)),
        ("simulated: width of the tracked depth-error interval [m]",
         _combine(f"{LIMITS}[1]", f"{LIMITS}[0]", lambda hi, lo: hi - lo)),
        ("simulated: largest tracked depth error [m]", _number(f"{LIMITS}[1]")),
        ("exact linear loop (34b), theta = 0: depth threshold [m]",
         _number("no-small-pitch.depth_offset_threshold_m"))],
        "region: level starts x0 = (e1, 0, 0) that the loop tracks")


def tail_vs_bound(grid: Grid) -> Figure | None:
    return _ratio(grid, _combine("sim-fig5-tracking.tail_max_abs_e1_m",
                                 "sim-fig5-tracking.ultimate_bound_47_m", lambda a, b: a / b),
                  "Fig. 5 run: tail |e1| (t >= t_final/2) / ultimate bound of (47)")


def peak_command(grid: Grid) -> Figure | None:
    return _ratio(grid, _combine("finding-actuator-limit.fig5_peak_deg",
                                 "simulation.actuator_limit_deg", lambda a, b: a / b),
                  "Fig. 5 run: peak |stern-plane command| / actuator limit")


def draw_all(rows, spec) -> dict[str, Figure]:
    """{name: Figure} for every chart the rows allow, per slice of the other swept axes."""
    x, y = (spec.chart + (None,))[:2]
    others = [a for a in spec.axes if a.name not in spec.chart]
    out = {}
    combos = list(itertools.product(*(a.coords for a in others)))[:MAX_SLICES]
    for combo in combos:
        part = [r for r in rows if all(r[a.name] == c for a, c in zip(others, combo))]
        suffix = "".join(f"_{a.name}={c:.4g}" for a, c in zip(others, combo))
        grid = Grid(part, spec, x, y)
        for name, fig in (("verdicts", verdicts(grid, spec.claims)), ("region", region(grid)),
                          ("tail_vs_bound", tail_vs_bound(grid)),
                          ("peak_command", peak_command(grid))):
            if fig is not None:
                out[name + suffix] = fig
    return out


def write_all(rows, spec, layout) -> list[str]:
    figures = draw_all(rows, spec)
    layout.figures.mkdir(parents=True, exist_ok=True)
    for name, fig in figures.items():
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
        tables.write_bytes(layout.figure(name), buf.getvalue())
    return sorted(figures)
