"""A figure's alt text is true for the parameters it was drawn for: the registered text says
how the figure is built and never a result, and what the drawing plots is read from its
artists (reproduce.figures._describe), so other parameters give other words."""
from __future__ import annotations

import re

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from analysis.params import paper
from claims import Context
from reproduce.figures import all_figures
from reproduce.figures._describe import describe

# structural numerals a registered text may carry: equation numbers "(47)", symbols with
# digits (x2, e1(0), N2), "Figure 5", and the sweep's fixed delta of SWEEP_DELTAS
_STRUCTURAL = re.compile(r"\(\d+\)|\b[A-Za-z_]+\d+\b|Figure \d+|delta = 2\b")


def _drawn_alt(name: str, ctx: Context) -> str:
    fig = next(f for f in all_figures() if f.name == name)
    fig.draw(ctx)
    return fig.alt_text


def test_no_registered_alt_text_types_in_a_number():
    typed = {f.name: re.findall(r"\d[\d.]*", _STRUCTURAL.sub("", f.alt)) for f in all_figures()}
    assert {name: found for name, found in typed.items() if found} == {}


def test_the_plotted_half_of_an_alt_text_follows_the_parameters():
    fig = next(f for f in all_figures() if f.name == "fuzzy_fig2")
    default = _drawn_alt("fuzzy_fig2", Context(paper()))
    wider = _drawn_alt("fuzzy_fig2", Context(paper().replace({"fuzzy": {"e_range": 0.5}})))
    assert default.startswith(fig.alt) and wider.startswith(fig.alt)
    assert "over −0.25 to 0.25" in default and "over −0.25 to 0.25" not in wider
    assert "over −0.5 to 0.5" in wider


def _panels(n: int):
    fig = Figure(figsize=(8, 3))
    return fig, fig.subplots(1, n, squeeze=False).ravel()


def test_describe_reads_series_in_view_reference_lines_bars_and_maps():
    fig, (a, b, c, d) = _panels(4)
    t = np.linspace(0.0, 10.0, 101)
    a.plot(t, t ** 2, label="square")
    a.plot(t, np.full_like(t, np.nan), label="gone")
    a.axhline(20.0)
    a.axvspan(4.0, 5.0, label="band")
    a.set_xlim(0.0, 5.0)
    a.set_title("(a)", loc="left")
    a.set_title("growth", loc="right")
    a.set_xlabel("t [s]")
    a.set_ylabel("y [m]")
    bars = b.bar([0, 1, 2], [0.0, 3.0, 2.0])
    b.set_xticks([0, 1, 2], ["one", "two", "three"])
    b.text(0, 0.05, "fails", transform=b.get_xaxis_transform())
    b.text(2, 2.8, "run stops")   # a note beside a drawn bar, in data coordinates
    b.set_title("(b)", loc="left")
    from matplotlib.colors import ListedColormap
    c.imshow(np.array([[0.0, 1.0, 1.0, 1.0]]), cmap=ListedColormap(["#BBBBBB", "#0072B2"]), vmin=0, vmax=1)
    c.legend(handles=[Patch(color="#0072B2", label="tracks"), Patch(color="#BBBBBB", label="fails")])
    d.set_title("empty", loc="right")
    text = describe(fig)
    assert text == ("(a) growth, y [m] against t [s]: square: 0 to 25 over 0 to 5; gone: no finite "
                    "values; a horizontal line at 20; band: a band from 4 to 5. (b): bars one fails, two 3, three 2 (run stops). "
                    "a map of 4 cells: fails 25%, tracks 75%. empty: nothing plotted.")
    assert bars  # the bar container is what _describe reads


def test_a_share_is_zero_or_whole_only_when_exactly_so():
    fig, (ax,) = _panels(1)
    ax.imshow(np.r_[np.zeros(999), 1.0].reshape(1, -1))
    assert describe(fig) == "a map of 1000 cells: value 0 99.9%, value 1 0.1%."


def test_a_figure_not_drawn_for_a_design_says_so_in_its_alt_text():
    from reproduce import images
    from reproduce.figures import remember
    fig = next(f for f in all_figures() if f.name == "fuzzy_tracking")
    gains = Context(paper().replace({"controller": {"gains": [2.0, 0.5, 1.0]}}))   # not Hurwitz
    svg, narrow = images.drawings(fig, gains)
    remember(fig.name, svg, narrow)
    assert fig.alt_text.startswith("Not drawn for these parameters (") and "Hurwitz" in fig.alt_text


def test_the_narrow_rendering_carries_the_wide_alt_text():
    import re as _re
    from types import SimpleNamespace
    from reproduce import images

    def draw(ctx, narrow=False):   # the stacked rendering labels other axes, as label_outer does
        fig, (a, b) = _panels(2)
        fig.panels = 2
        a.plot([0.0, 1.0], [0.0, 1.0])
        b.set_ylabel("" if not narrow else "shown only stacked")
        fig.alt_text = describe(fig)
        return fig
    svg, narrow = images.drawings(SimpleNamespace(name="two", draw=draw), Context(paper()))
    alt = [_re.search(rb"<dc:description>(.*?)</dc:description>", s, _re.S) for s in (svg, narrow)]
    assert alt[0] is not None and alt[0].group(1) == alt[1].group(1)
