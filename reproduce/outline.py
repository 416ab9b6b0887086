"""The report's reading order: the paper's sections, the claims in each, the summary.

A claim's section is read off its equation numbers: (1)-(55) are Section 2.1 (the
feedback-linearization design, Theorem 4 and its proof), Table 1 and (56) Section 2.2
(the fuzzy controller), (57)-(64) Section 3 (the vehicle). A claim citing equations of
several sections belongs to the latest of them (a check of (21) on the vehicle's numbers
is a claim about the application). Within a section claims follow their first equation;
claims on the suite's other systems (kind = system) come last, in registry order. The
registry's own order (by module file name) is left as it is.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from claims import Kind, Status

STATUSES = tuple(s.value for s in Status)
KINDS = ((Kind.PAPER, "the paper's claims"), (Kind.FINDING, "the suite's findings (not claimed by the paper)"),
         (Kind.SYSTEM, "Theorem 4 on the suite's other systems"))

KINDS_SHORT = ((Kind.PAPER, "the paper's claims"), (Kind.FINDING, "the suite's findings"),
               (Kind.SYSTEM, "other systems"))


@dataclass(frozen=True)
class Section:
    anchor: str
    title: str
    records: tuple


SECTIONS = (
    ("section-1", "Section 1: introduction (what linear control and backstepping cannot do)",
     lambda n: False),
    ("section-2-1", "Section 2.1: the feedback-linearization controller, Theorem 4 and its proof",
     lambda n: n <= 55),
    ("section-2-2", "Section 2.2: the fuzzy controller (Table 1, (56))", lambda n: 55 < n <= 56),
    ("section-3", "Section 3: the unmanned underwater vehicle ((57)-(64))", lambda n: 56 < n <= 64),
    ("section-4", "Section 4: conclusion", lambda n: n > 64),
)
SYSTEMS = ("systems", "Theorem 4 on the suite's other systems (with zero dynamics)")
TABLE_1 = 55.5   # Table 1 is printed between (55) and (56)


DEFINITIONS = 20.5   # Definitions 2 and 3 are printed with (20a)-(20c)
TEXT_PLACES = {"introduction": "section-1", "conclusion": "section-4"}


def equation_key(equation: str) -> tuple[float, str]:
    """'22a' -> (22, 'a'); 'Table 1' -> (55.5, ''); 'Definition 2' -> (20.5, '');
    'Introduction' -> (0, ''); other forms ('Conclusion') sort last."""
    low = equation.lower()
    if low.startswith("table"):
        return (TABLE_1, "")
    if low.startswith("definition"):
        return (DEFINITIONS, "")
    if low == "introduction":
        return (0.0, "")
    m = re.fullmatch(r"(\d+)([a-z]*)", equation)
    return (float(m.group(1)), m.group(2)) if m else (float("inf"), equation)


def section_of(record) -> str:
    if record.kind is Kind.SYSTEM:
        return SYSTEMS[0]
    for e in record.equations:   # a claim about the paper's prose sits where the prose is
        if e.lower() in TEXT_PLACES:
            return TEXT_PLACES[e.lower()]
    latest = max(equation_key(e)[0] for e in record.equations)
    return next(anchor for anchor, _, inside in SECTIONS if inside(latest))


def sections(records) -> list[Section]:
    """The non-empty sections in paper order, each with its records in reading order."""
    out = []
    for anchor, title, _ in (*SECTIONS, (*SYSTEMS, None)):
        mine = [r for r in records if section_of(r) == anchor]
        if anchor != SYSTEMS[0]:
            mine.sort(key=lambda r: equation_key(r.equations[0]))
        if mine:
            out.append(Section(anchor, title, tuple(mine)))
    return out


def ordered(records) -> list:
    return [r for s in sections(records) for r in s.records]


def lead(records) -> str:
    """One sentence: what became of the paper's claims."""
    paper = counts(records)[Kind.PAPER]
    words = {"holds": "hold", "conditional": "hold only on a stated domain or for a chosen constant",
             "corrected": "are wrong as printed but hold after a stated correction",
             "refuted": "are refuted by a counterexample", "inconclusive": "are undecided"}
    parts = [f"{paper[s]} {words[s]}" for s in ("holds", "conditional", "corrected", "refuted",
                                                 "inconclusive") if paper[s]]
    return (f"Of the paper's {sum(paper.values())} claims checked, " + ", ".join(parts[:-1])
            + f" and {parts[-1]}." if len(parts) > 1 else f"All {sum(paper.values())} claims: {parts[0]}.")


def counts(records) -> dict[Kind, dict[str, int]]:
    """Verdicts by status, kept apart for each kind of record."""
    out = {kind: {s: 0 for s in STATUSES} for kind, _ in KINDS}
    for r in records:
        out[r.kind][r.status.value] += 1
    return out


SUMMARY_GROUPS = (
    ("refuted", "Fails (refuted, with a counterexample)"),
    ("corrected", "Wrong as printed, holds after a stated correction"),
    ("conditional", "Holds only on a stated domain or for a chosen constant"),
    ("inconclusive", "Undecided (the paper underdetermines it)"),
    ("holds", "Holds"),
)


def summary_groups(records, kind: Kind = Kind.PAPER) -> list[tuple[str, str, list[tuple[Section, list]]]]:
    """[(status, heading, [(section, records)])] for the records of `kind`, paper order."""
    secs = sections([r for r in records if r.kind is kind])
    out = []
    for status, heading in SUMMARY_GROUPS:
        by_section = [(s, [r for r in s.records if r.status.value == status]) for s in secs]
        by_section = [(s, rs) for s, rs in by_section if rs]
        if by_section:
            out.append((status, heading, by_section))
    return out


def figure_links(records, figures) -> tuple[dict[str, list[str]], dict[str, list[str]]]:
    """({claim id: figure names}, {figure name: claim ids}): a figure belongs to a claim
    when the claim's verdict names it or the figure's registry entry names the claim."""
    names = [f.name for f in figures]
    ids = {r.id for r in records}
    by_claim = {r.id: [n for n in r.evidence.get("figures", []) if n in names] for r in records}
    for f in figures:
        for cid in f.claims:
            if cid in ids and f.name not in by_claim[cid]:
                by_claim[cid].append(f.name)
    by_figure = {n: [r.id for r in ordered(records) if n in by_claim[r.id]] for n in names}
    return by_claim, by_figure
