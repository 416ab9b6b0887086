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
            out[(source, r.id)] = md + "\n" + text + "\n" + writers.claim_terminal(r, ids)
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
    ("the (60)-physics plant", "the (60)-physics plant"),
    ("(x)-sin t, (51)-(55)", "(x)−sin t, (51)–(55)"),
])
def test_code_flags_and_starred_names_are_not_rewritten(text, expected):
    from reproduce.notation import unicode
    assert unicode(text) == expected


# each pattern added with the glitch it was found as: it must catch that glitch
@pytest.mark.parametrize("name, glitch", [
    ("sympy CRootOf", "poles exact: [5·CRootOf(x³ + 3·x² + 6·x + 12, 0)]"),
    ("Python complex repr", "poles −10.9+0j, −2.06-1.87j 1/s"),
    ("a state as a Python list or float repr", "from x₀ = [0.1, 0.0, 0.0]: unsaturated tracks"),
    ("a state as a Python list or float repr", "From x₀ = (0.1, 0.0, 0.0) the error settles"),
    ("a unit suffix left as a word of a label", "- level starts certified m: [−0.171066 0.181666]"),
    ("a unit suffix left as a word of a label", "- rate deg per deg per s: −0.9854"),
    ("a set of intervals as a matrix", "- level starts certified (m): [−0.171066 0.181666]"),
    ("a single value in list brackets after a word", "domain exits from [0.25]; x₀ is"),
    ("a state as a Python list or float repr", "counterexample: from X₀ = (1.0, 0, 0) the closed loop"),
    ("a Python float repr in a list, set or tuple", "tracks for k in [0.7, 0.8, 1.0, 1.5, 2.0, 4.0]"),
    ("a Python float repr in a list, set or tuple", "u_range 1.0, sign +1"),
    ("a Python float repr in a list, set or tuple", "on [t₁, t₁ + 8.0] s"),
    ("a hyphen after an equation number turned into a minus", "the (60)−physics plant fails"),
    ("an empty Python list for nothing", "  - disagree at σ: []"),
    ("a unit after a missing value", "level starts ∅, Ts* n/a s, k > 3.9"),
    ("evidence spelled out as key = value", "reason = Theorem 4 does not apply: (14) fails, "
     "failing_hypotheses in [(name = hurwitz, hypothesis = (14) A_pvc Hurwitz, margin = −0.26"),
    ("a count of one with a plural noun", "(55) holds on the 1 completed trajectories starting outside B_r"),
    ("a Python bool in prose", "solved exactly by P = [[−53/24, 1/4]]; positive definite: False (claim lambda-16)"),
])
def test_the_pattern_catches_the_glitch_it_was_added_for(name, glitch):
    assert re.search(PATTERNS[name], glitch)


@pytest.mark.parametrize("n, noun, expected", [
    (1, "completed trajectory", "1 completed trajectory"), (0, "completed trajectory", "0 completed trajectories"),
    (3, "run", "3 runs"), (1, "LQR weighting", "1 LQR weighting"), (2, "day", "2 days"),
    (2, "matrix", "2 matrices"), (1, "matrix", "1 matrix")])
def test_a_count_agrees_with_its_noun(n, noun, expected):
    from claims._format import count
    plural = "matrices" if noun == "matrix" else None
    text = count(n, noun, plural)
    assert text == expected and not re.search(PATTERNS["a count of one with a plural noun"], text)


def test_the_terminal_prints_the_verdict_line_of_the_report(fresh_report):
    """`reproduce claim ID` writes the record's verdict with the report's formatter."""
    ids = [r.id for r in fresh_report.records]
    differ = []
    for r in fresh_report.records:
        verdict = writers.claim_terminal(r, ids).splitlines()[1].removeprefix(f"Verdict, {r.status.value}: ")
        if f"**Verdict, {r.status.value}:** {verdict}" not in writers.claim_md(r, {r.id: []}, ids):
            differ.append(r.id)
    assert differ == []


@pytest.mark.parametrize("key, value, expected", [
    ("level_starts_certified_m", [[-0.171066, 0.181666]], ("level starts certified (m)", "[−0.171066, 0.181666]")),
    ("level_starts_certified_m", [], ("level starts certified (m)", "∅")),
    ("intervals", [[0.1, 0.2], [0.3, 0.4]], ("intervals", "[0.1, 0.2] ∪ [0.3, 0.4]")),
    ("rate_limit_deg_s", 40.0, ("rate limit (deg/s)", "40")),
    ("pitch_deg_per_deg", -9.688, ("pitch (deg/deg)", "-9.688")),
    ("rate_deg_per_deg_per_s", -0.9854, ("rate (deg per deg/s)", "-0.9854")),
])
def test_an_evidence_key_reads_as_a_phrase_with_its_unit_and_a_set_as_a_set(key, value, expected):
    from reproduce import evidence as E
    ((label, node),) = E.tree({key: value}).items
    assert (label, node.text) == expected


def test_a_claim_not_applicable_gives_its_reason_once_not_its_evidence():
    """The verdict line of a record whose claim is undefined for the parameters (N2 of (22a)
    with gains that are not Hurwitz) is its finding, "not applicable: <reason>", not the
    reason again with the failing hypotheses' evidence spelled out as key = value."""
    from analysis.params import load
    from claims import get
    from reproduce import outline
    record = run(get("n2-22a"), Context(load(str(FIXTURES / "not_hurwitz.toml"))), contain=True)
    assert record.evidence["not_applicable"]["failing_hypotheses"]   # the evidence keeps them
    assert outline.verdict_line(record) == record.finding
    assert record.finding.startswith("not applicable: Theorem 4 does not apply")
