"""A figure's alt text is true for the parameters it was drawn for: the registered text
describes the paper's run, so under other parameters a drawing that generates none says
what is plotted (its caption), never the paper's shapes and numbers."""
from __future__ import annotations

from analysis.params import paper
from claims import Context
from reproduce.figures import all_figures


def _drawn_alt(name: str, ctx: Context) -> str:
    fig = next(f for f in all_figures() if f.name == name)
    fig.draw(ctx)
    return fig.alt_text


def test_under_other_parameters_a_registered_alt_gives_way_to_the_caption():
    fig = next(f for f in all_figures() if f.name == "fuzzy_fig2")
    other = Context(paper().replace({"controller": {"sigma": 0.2}}))
    text = _drawn_alt("fuzzy_fig2", other)
    assert text.startswith("Drawn for the parameters in force") and fig.caption in text
    assert fig.alt not in text


def test_on_the_paper_s_parameters_the_registered_alt_stays():
    fig = next(f for f in all_figures() if f.name == "fuzzy_fig2")
    assert _drawn_alt("fuzzy_fig2", Context(paper())) == fig.alt
