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

from dataclasses import dataclass

from claims import Kind, Status
from claims._places import TEXT, equation_key, place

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
    ("section-1", "Section 1: introduction (what linear control and backstepping cannot do)"),
    ("section-2-1", "Section 2.1: the feedback-linearization controller, Theorem 4 and its proof"),
    ("section-2-2", "Section 2.2: the fuzzy controller (Table 1, (56))"),
    ("section-3", "Section 3: the unmanned underwater vehicle ((57)-(64))"),
    ("section-4", "Section 4: conclusion"),
)
SYSTEMS = ("systems", "Theorem 4 on the suite's other systems (with zero dynamics)")


def section_of(record) -> str:
    """The section's anchor: a claim about the paper's prose sits where the prose is,
    any other in the section of its latest equation (claims._places)."""
    if record.kind is Kind.SYSTEM:
        return SYSTEMS[0]
    for e in record.equations:
        if e.lower() in TEXT:
            return TEXT[e.lower()][0]
    found = place(max(record.equations, key=lambda e: equation_key(e)[0]))
    return found[0] if found else SECTIONS[-1][0]


def sections(records) -> list[Section]:
    """The non-empty sections in paper order, each with its records in reading order."""
    out = []
    for anchor, title in (*SECTIONS, SYSTEMS):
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
