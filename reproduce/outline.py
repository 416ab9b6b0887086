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
    out, anchors = [], [section_of(r) for r in records]
    for anchor, title in (*SECTIONS, SYSTEMS):
        mine = [r for r, a in zip(records, anchors) if a == anchor]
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


# the record's own words for why a verdict is not a plain "holds": keys in order of precedence
REASON_KEYS = {
    "conditional": ("not_applicable", "vacuous", "conditional_on", "condition", "valid_domain", "domain"),
    "corrected": ("corrected", "correction"),
    "inconclusive": ("not_applicable", "why", "reason"),
}


def _words(value) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, dict):
        return ", ".join(f"{k} in [{v[0]}, {v[1]}]" if isinstance(v, (list, tuple)) and len(v) == 2
                         else f"{k} = {_words(v)}" for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return "; ".join(_words(v) for v in value)
    return str(value)


def reason(record) -> str:
    """Why the verdict is what it is, in the record's own words: the condition a conditional
    rests on (its chosen constant, its domain), the correction of a corrected claim; "" for
    a verdict whose finding says it all."""
    status = record.status.value
    ev = record.evidence
    for key in REASON_KEYS.get(status, ()):
        if ev.get(key):
            value = ev[key]
            if key == "not_applicable" and isinstance(value, dict):
                value = value.get("reason", "")   # the failing hypotheses and margins are evidence
            text = _words(value)
            if key in ("domain", "valid_domain"):
                return f"holds only on {text}"
            return text
    if status == "conditional":
        if isinstance(ev.get("identification"), dict):
            return "reads the symbols the paper leaves undefined as " + _words(ev["identification"])
        if "stay in the domain" in record.finding:
            return "holds only along the trajectories that stay in the controller's domain (|x2| < pi/2)"
    return ""


def printed_is_a_reference(record) -> bool:
    """The paper printed no value, only the equation the claim is about ("(38)", "(52)-(55)")."""
    return isinstance(record.printed, str) and bool(
        re.fullmatch(r"\(\d+[a-z]?\)(?:\s*[-–]\s*\(\d+[a-z]?\))?", record.printed.strip()))


def verdict_line(record, max_reason: int | None = None) -> str:
    """The finding with the verdict's reason: a condition first ('holds only on ...: '), a
    correction after ('...; correction: ...'); a reason longer than `max_reason` is left to
    the record."""
    why = reason(record).rstrip(".")
    text = record.finding
    if not why or why in text or (max_reason and len(why) > max_reason):
        return text
    if record.status.value == "corrected":
        return f"{text}; correction: {why}"
    return f"{why}. {text[:1].upper()}{text[1:]}"


# Key findings: which records answer the three questions a reader brings, in the order they
# are asked. The selection is editorial; every sentence is generated from the record (its
# status, title and finding), and a record whose verdict does not answer its question under
# the parameters in force (e.g. a "wrong in the paper" claim that holds for an audited
# design) is left out.
KEY_FINDINGS = (
    ("wrong", "sim-global-solvable"), ("wrong", "global-thm4-vehicle"), ("wrong", "lyapunov-63"),
    ("wrong", "rate-23d"),
    ("instead", "region-certified-vs-simulated"), ("instead", "sim-47-pointwise"),
    ("building", "practice-saturation-fig5"), ("building", "practice-noise-gain"),
    ("building", "practice-intro-linear"),
)
KEY_ROLES = {"wrong": ("In the paper", ("refuted", "corrected")),
             "instead": ("What holds instead", ("holds", "conditional")),
             "building": ("For whoever builds the controller", ("refuted", "conditional", "holds", "corrected"))}
KEY_MAX = 8
_KEY_CLAUSE = 260    # characters of a finding's first clause kept in a key sentence


def clauses(text: str) -> list[str]:
    """`text` split at '; ' outside parentheses and brackets."""
    out, depth, start = [], 0, 0
    for i, c in enumerate(text):
        depth += {"(": 1, "[": 1, "{": 1, ")": -1, "]": -1, "}": -1}.get(c, 0)
        if depth == 0 and text.startswith("; ", i):
            out.append(text[start:i])
            start = i + 2
    return out + [text[start:]]


def _headline(text: str) -> str:
    """The finding's leading clauses, as many as fit in about _KEY_CLAUSE characters (at
    least one, whole)."""
    parts = clauses(text)
    kept = [parts[0]]
    for part in parts[1:]:
        if len("; ".join(kept + [part])) > _KEY_CLAUSE:
            break
        kept.append(part)
    return "; ".join(kept).rstrip(".")


@dataclass(frozen=True)
class KeyFinding:
    role: str          # the question's heading
    id: str
    title: str
    status: str
    text: str          # ASCII mathematics, rendered by the writers


def key_findings(records) -> list[KeyFinding]:
    """Five to eight sentences from the records: what is wrong with the paper, what holds
    instead, what it means for someone building the controller."""
    from claims._titles import title
    by_id = {r.id: r for r in records}
    out, seen_roles = [], {}
    for role, cid in KEY_FINDINGS:
        r = by_id.get(cid)
        heading, statuses = KEY_ROLES[role]
        if r is None or r.status.value not in statuses or r.not_applicable:
            continue
        if role == "wrong" and cid == "global-thm4-vehicle" and "sim-global-solvable" in seen_roles:
            continue   # the same failure twice: keep the simulated one
        seen_roles[cid] = role
        name = title(r.id) or r.id
        if r.kind.value == "paper":
            word = {"refuted": "refuted", "corrected": "wrong as printed", "conditional": "conditional",
                    "holds": "holds"}[r.status.value]
            name = f"“{name}”: {word}"
        out.append(KeyFinding(heading, r.id, title(r.id) or r.id, r.status.value,
                              f"{name} — {_headline(verdict_line(r, 100))}."))
    return out[:KEY_MAX]


# The paper's numbered equations as it prints them ((16) is the Lyapunov equation, printed
# without its own tag), its table, definitions and unnumbered sections: the rows of the
# equation index.
PAPER_EQUATIONS = (
    "Introduction", "1a", "1b", "2a", "2b", *map(str, range(3, 13)), "13a", "13b", "13c",
    "14", "15", "16", "17", "18a", "18b", "19", "Definition 2", "20a", "Definition 3", "20b",
    "20c", "21", "22a", "22b", "22c", "22d", "22e", "23a", "23b", "23c", "23d", "23e",
    *map(str, range(24, 34)), "34a", "34b", *map(str, range(35, 56)), "Table 1",
    *map(str, range(56, 60)), "60a", "60b", "60c", "60d", "60e", "61a", "61b", "61c", "62", "63",
    "64a", "64b", "64c", "64d", "64e", "64f", "Conclusion")


def _cites(record, label: str) -> bool:
    """Whether `record` cites the paper's `label` ('61' cites 61a-61c; '61c' only 61c)."""
    low = label.lower()
    for e in record.equations:
        e = e.lower()
        if e == low or (e.isdigit() and re.fullmatch(re.escape(e) + r"[a-z]", low)):
            return True
    return False


def equation_index(records) -> list[tuple[str, list]]:
    """[(label, records citing it)] for every equation of the paper, in the paper's order
    (an equation no claim cites keeps an empty list: the index shows what is unchecked)."""
    ordered_records = ordered([r for r in records if r.kind is not Kind.SYSTEM])
    return [(label, [r for r in ordered_records if _cites(r, label)]) for label in PAPER_EQUATIONS]
