"""A figure as deterministic SVG bytes (its own module: the result cache keys a figure's
image by the code that draws and renders it, and nothing else of the build)."""
from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")

# a fixed salt for the SVG element ids and no date: a rebuild is byte-identical
SVG_RC = {"svg.hashsalt": "uuv-diving-report", "svg.fonttype": "none"}   # text as text: searchable, selectable


def figure_bytes(fig) -> bytes:
    """The figure as SVG (text as SVG text, searchable and selectable; a browser without
    the font substitutes a sans-serif); artists marked rasterized (dense filled contours) are embedded at 200 dpi."""
    buf = io.BytesIO()
    with matplotlib.rc_context(SVG_RC):
        meta = {"Date": None, "Creator": None}
        if getattr(fig, "alt_text", None):   # the generated alt text travels with the image
            meta["Description"] = fig.alt_text   # (from a worker or the cache): figures.remember_alt
        fig.savefig(buf, format="svg", dpi=200, metadata=meta)
    return buf.getvalue()


def _image(fig, ctx) -> bytes:
    """The figure as SVG (its desktop rendering: drawings has both)."""
    return drawings(fig, ctx)[0]


def drawings(fig, ctx) -> tuple[bytes, bytes | None]:
    """The figure as SVG, and, when it has more than one panel, its narrow rendering (the
    panels stacked in one column, reproduce.figures) or None. In an audit of other
    parameters, a figure that cannot be drawn or rendered there (e.g. a raster overflow
    at extreme scales) is replaced by a panel that says why, with no narrow rendering (on
    the paper's defaults every figure must draw)."""
    try:
        wide = fig.draw(ctx)
        narrow = fig.draw(ctx, narrow=True) if getattr(wide, "panels", 1) > 1 else None
        if narrow is not None:   # one alt text for both: the stacked panels label their axes otherwise
            narrow.alt_text = wide.alt_text
        return figure_bytes(wide), None if narrow is None else figure_bytes(narrow)
    except Exception as exc:
        if ctx.is_default:
            raise
        from matplotlib.figure import Figure
        out = Figure(figsize=(8, 2))
        why = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
        out.text(0.02, 0.5, f"{fig.name}: not drawn for these parameters\n{why}", va="center", fontsize=9)
        out.alt_text = f"Not drawn for these parameters ({why})."   # not the registered text of a drawing
        return figure_bytes(out), None


