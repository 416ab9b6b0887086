"""Table 1: the printed rule base, its readings, and the Macvicar-Whelan structure.

A linguistic term is coded by its index k = -3..3 (NB, NM, NS, ZE, PS, PM, PB).
A rule table is a 7x7 tuple of tuples: row i is de/dt = term i - 3, column j is
e = term j - 3 (the layout of Table 1); a cell holds the consequent's code, or
None where the table has no rule.

The printed row ZE has six entries for seven columns. A `Reading` says which
column lost its cell and what the cell held; the six printed entries fill the
other columns in their printed order.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources

TERMS = ("NB", "NM", "NS", "ZE", "PS", "PM", "PB")
HALF = 3  # codes run -HALF..HALF

Table = tuple[tuple[int | None, ...], ...]


def code(term: str) -> int:
    """The code of a linguistic term: NB -> -3, ..., PB -> 3."""
    try:
        return TERMS.index(term) - HALF
    except ValueError:
        raise ValueError(f"term must be one of {TERMS}, got {term!r}") from None


def term(k: int | None) -> str:
    """The linguistic term of a code (None -> 'no rule')."""
    return "no rule" if k is None else TERMS[k + HALF]


def printed() -> tuple[tuple[str, ...], ...]:
    """Table 1 exactly as printed (rows de/dt = NB..PB); row ZE has six entries."""
    data = tomllib.loads(resources.files("analysis.fuzzy").joinpath("table1.toml").read_text())
    if tuple(data["terms"]) != TERMS:
        raise ValueError(f"fuzzy_table1.toml terms must be {TERMS}, got {data['terms']}")
    return tuple(tuple(data["rows"][name]) for name in TERMS)


def printed_codes() -> tuple[tuple[int, ...], ...]:
    """`printed()` coded; rows keep their printed (possibly short) length."""
    return tuple(tuple(code(t) for t in row) for row in printed())


def macvicar_whelan() -> Table:
    """The Macvicar-Whelan rule base [33]: u = sat(-(e + de/dt)) on the term codes."""
    return tuple(tuple(max(-HALF, min(HALF, -(i + j))) for j in range(-HALF, HALF + 1))
                 for i in range(-HALF, HALF + 1))


@dataclass(frozen=True)
class Reading:
    """One way to complete a printed row that lacks a cell.

    gap : column (0..6, e = NB..PB) whose cell was lost
    fill : the code that cell held, or None (no rule there)
    """
    gap: int
    fill: int | None

    def __post_init__(self):
        if not 0 <= self.gap <= 2 * HALF:
            raise ValueError(f"gap must be a column 0..{2 * HALF}, got {self.gap!r}")
        if self.fill is not None and not -HALF <= self.fill <= HALF:
            raise ValueError(f"fill must be a code -{HALF}..{HALF} or None, got {self.fill!r}")

    @property
    def name(self) -> str:
        return f"cell e={TERMS[self.gap]} lost, held {term(self.fill)}"


def short_rows(rows: tuple[tuple[int, ...], ...] | None = None) -> tuple[int, ...]:
    """Indices of the rows with fewer than seven entries (printed Table 1 by default)."""
    rows = printed_codes() if rows is None else rows
    return tuple(i for i, row in enumerate(rows) if len(row) != 2 * HALF + 1)


def complete(reading: Reading, rows: tuple[tuple[int, ...], ...] | None = None) -> Table:
    """The 7x7 table under `reading` of the (single) short row."""
    rows = printed_codes() if rows is None else rows
    short = short_rows(rows)
    if len(short) != 1 or len(rows[short[0]]) != 2 * HALF:
        raise ValueError(f"expected exactly one row with six entries, got rows {short}")
    row = list(rows[short[0]])
    row.insert(reading.gap, reading.fill)
    return tuple(tuple(row) if i == short[0] else tuple(r) for i, r in enumerate(rows))


def readings() -> tuple[Reading, ...]:
    """Every reading: each of seven lost columns, holding each term or no rule (56)."""
    fills = tuple(range(-HALF, HALF + 1)) + (None,)
    return tuple(Reading(gap, fill) for gap in range(2 * HALF + 1) for fill in fills)


def pattern_reading(rows: tuple[tuple[int, ...], ...] | None = None) -> Reading:
    """The reading the Macvicar-Whelan pattern suggests: the printed entries are
    left-aligned (the last cell lost) and the lost cell holds the pattern's value."""
    rows = printed_codes() if rows is None else rows
    (i,) = short_rows(rows)
    return Reading(gap=2 * HALF, fill=macvicar_whelan()[i][2 * HALF])


@dataclass(frozen=True)
class Structure:
    """The structural properties of a Macvicar-Whelan rule base, checked on a table.

    complete : every cell holds a rule
    antisymmetric : u(-e, -de) = -u(e, de) cell by cell (None pairs with None)
    rows_monotone : along each row (e increasing) the defined consequents do not increase
    columns_monotone : along each column (de/dt increasing) they do not increase
    zero_diagonal : ZE exactly on the cells e + de/dt = 0 (the anti-diagonal of the layout)
    violations : (row term, column term, property) for every failing cell
    """
    complete: bool
    antisymmetric: bool
    rows_monotone: bool
    columns_monotone: bool
    zero_diagonal: bool
    violations: tuple[tuple[str, str, str], ...]

    @property
    def macvicar_whelan(self) -> bool:
        return (self.complete and self.antisymmetric and self.rows_monotone
                and self.columns_monotone and self.zero_diagonal)


def _increases(line: list[int | None]) -> list[int]:
    """Positions p where the defined entry at p exceeds the previous defined entry."""
    out, last = [], None
    for p, v in enumerate(line):
        if v is None:
            continue
        if last is not None and v > last:
            out.append(p)
        last = v
    return out


def structure(table: Table) -> Structure:
    """Check the Macvicar-Whelan structure of a 7x7 table (rows de/dt, columns e)."""
    n = 2 * HALF + 1
    if len(table) != n or any(len(row) != n for row in table):
        raise ValueError(f"table must be {n}x{n}, got rows of lengths {[len(r) for r in table]}")
    bad: list[tuple[str, str, str]] = []
    for i in range(n):
        for j in range(n):
            v, w = table[i][j], table[n - 1 - i][n - 1 - j]
            if v is None:
                bad.append((TERMS[i], TERMS[j], "complete"))
            if (v is None) != (w is None) or (v is not None and w != -v):
                bad.append((TERMS[i], TERMS[j], "antisymmetric"))
            if (v == 0) != (i + j == n - 1):
                bad.append((TERMS[i], TERMS[j], "zero_diagonal"))
    for i in range(n):
        bad += [(TERMS[i], TERMS[j], "rows_monotone") for j in _increases(list(table[i]))]
    for j in range(n):
        bad += [(TERMS[i], TERMS[j], "columns_monotone")
                for i in _increases([table[i][j] for i in range(n)])]
    failed = {p for _, _, p in bad}
    return Structure(complete="complete" not in failed, antisymmetric="antisymmetric" not in failed,
                     rows_monotone="rows_monotone" not in failed,
                     columns_monotone="columns_monotone" not in failed,
                     zero_diagonal="zero_diagonal" not in failed, violations=tuple(bad))


def printed_mismatches(rows: tuple[tuple[int, ...], ...] | None = None,
                       reference: Table | None = None) -> tuple[tuple[str, str, str, str], ...]:
    """Cells where the table as printed (entries at their printed positions) differs
    from `reference` (Macvicar-Whelan by default): (row, column, printed, reference);
    a cell beyond a short row's end is reported as printed 'missing'."""
    rows = printed_codes() if rows is None else rows
    reference = macvicar_whelan() if reference is None else reference
    out = []
    for i, ref_row in enumerate(reference):
        for j, ref in enumerate(ref_row):
            got = rows[i][j] if j < len(rows[i]) else "missing"
            if got != ref:
                shown = got if got == "missing" else term(got)
                out.append((TERMS[i], TERMS[j], shown, term(ref)))
    return tuple(out)
