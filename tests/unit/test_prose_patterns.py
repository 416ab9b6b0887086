"""Every record, as the report renders it, reads as mathematics a person can quote: no
computer-algebra output, no 30-digit rationals, no mangled code or flags, no invented
empty intervals, no Python None/NaN (claims._format, reproduce.notation).

The records are built once: the paper's defaults (the session's fresh report) and the
claims without simulation on two audit fixtures (another sigma and delta, gains that are
not Hurwitz)."""
import html as _html
import re
from pathlib import Path

import pytest

from claims import Context, all_claims, run
from reproduce import page, writers
from reproduce.compare import CHEAP_PACKAGES

FIXTURES = Path(__file__).parents[1] / "fixtures" / "audits"

from claims._format import NEVER_PRINTED as PATTERNS


def _records_on(path):
    from analysis.params import load
    ctx = Context(load(str(path)))
    return [run(c, ctx, contain=True) for c in all_claims() if c.module.startswith(CHEAP_PACKAGES)]


@pytest.fixture(scope="module")
def rendered(fresh_report):
    """{(source, claim id): the record's Markdown and its HTML as text}."""
    out = {}
    sources = {"paper": fresh_report.records}
    for name in ("sigma_0.3_best_delta.toml", "not_hurwitz.toml"):
        sources[name] = _records_on(FIXTURES / name)
    for source, records in sources.items():
        ids = [r.id for r in records]
        figures_of = {r.id: [] for r in records}
        for r in records:
            md = "\n".join(writers.claim_md(r, figures_of, ids))
            text = _html.unescape(re.sub(r"<[^>]+>", " ", page._claim(r, figures_of, ids)))
            out[(source, r.id)] = md + "\n" + text
    return out


@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_no_record_prints_the_pattern(rendered, name):
    pattern = re.compile(PATTERNS[name])
    hits = {key: m.group() for key, text in rendered.items() if (m := pattern.search(text))}
    assert not hits, f"{name}: {hits}"


@pytest.mark.parametrize("text, expected", [
    ("Ts* 0.104 s, k* = 0.67", "Ts* 0.104 s, k* = 0.67"),
    ("try --params FILE", "try --params FILE"),
    ("`reproduce claim x --out d`", "reproduce claim x --out d"),
    ("2*x + 3", "2·x + 3"),
])
def test_code_flags_and_starred_names_are_not_rewritten(text, expected):
    from reproduce.notation import unicode
    assert unicode(text) == expected
