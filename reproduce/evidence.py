"""A claim's printed value, recomputed value and evidence as labelled, readable items.

`tree(value)` turns the JSON values of a record into a small tree that both writers
render: numbers to six significant digits, rectangular nested lists as matrices, lists
of flat records as tables, and anything with more than `MAX_NUMBERS` numbers summarised
by its shape and range (the full values stay in claims.json). `rule_grid(record)` is
Table 1 as its 7x7 grid with the lost cell marked, where the record carries one.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Union

from claims import _format as fmt
from reproduce import notation

SIGNIFICANT = 6
MAX_NUMBERS = 20      # more numbers than this in one value: summarised, left to claims.json
MAX_ROWS = 12         # rows of a table of records shown; the rest left to claims.json
MAX_MATRIX = 10       # a matrix with more rows or columns than this is summarised
HIDDEN = ("finding", "figures", "rerun")   # shown elsewhere on the claim


@dataclass(frozen=True)
class Text:
    text: str


@dataclass(frozen=True)
class Summary:
    text: str


@dataclass(frozen=True)
class Matrix:
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Table:
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    more: int


@dataclass(frozen=True)
class Fields:
    items: tuple[tuple[str, "Node"], ...]


@dataclass(frozen=True)
class Items:
    items: tuple["Node", ...]
    more: int


@dataclass(frozen=True)
class Grid:
    """Table 1: rows de/dt, columns e, `lost` the (row, column) of the lost cell."""
    terms: tuple[str, ...]
    cells: tuple[tuple[str, ...], ...]
    lost: tuple[int, int] | None
    note: str


Node = Union[Text, Summary, Matrix, Table, Fields, Items, Grid]


def scalar(value: Any) -> str:
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return fmt.num(value, SIGNIFICANT).replace(fmt._MINUS, "-").replace("×10^", "e")
    if isinstance(value, str):
        return fmt.value_text(value, SIGNIFICANT)
    return str(value)


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _numbers(value: Any) -> list[float]:
    if isinstance(value, bool):
        return []
    if isinstance(value, (int, float)):
        return [float(value)]
    if isinstance(value, list):
        return [x for v in value for x in _numbers(v)]
    return []


def _shape(value: Any) -> tuple[int, ...]:
    if isinstance(value, list) and value:
        return (len(value), *_shape(value[0]))
    return (len(value),) if isinstance(value, list) else ()


def _summary(value: list) -> Summary:
    nums = _numbers(value)
    shape = " × ".join(map(str, _shape(value)))
    rng = f", from {scalar(min(nums))} to {scalar(max(nums))}" if nums else ""
    return Summary(f"{shape} values{rng} (in full in claims.json)")


# a key's unit suffix, longest first: level_starts_certified_m -> "level starts certified (m)"
UNIT_SUFFIXES = (("_rad_s", "rad/s"), ("_deg_s", "deg/s"), ("_m_s", "m/s"), ("_deg", "deg"),
                 ("_rad", "rad"), ("_hz", "Hz"), ("_m", "m"), ("_s", "s"))


_UNITS = {"m", "s", "deg", "rad"}
_RATIO = re.compile(r"_((?:m|s|deg|rad)(?:_per_(?:m|s|deg|rad))+)(?:_in_(m|s|deg|rad))?$")


def unit_of(key: str) -> tuple[str, str]:
    """(the key without its unit suffix, the unit) or (key, "") when it names none (a
    mathematical name such as u_s). A gain spelled out keeps its ratio: pitch_deg_per_deg
    -> ("pitch", "deg/deg"), rate_deg_per_deg_per_s -> ("rate", "deg per deg/s")."""
    if notation._ident(key) is not None:
        return key, ""
    ratio = _RATIO.search(key)
    if ratio and ratio.start() > 0:
        top, *below = ratio.group(1).split("_per_")
        unit = f"{top}/{below[0]}" if len(below) == 1 else f"{top} per {'/'.join(below)}"
        return key[:ratio.start()], unit + (f", in {ratio.group(2)}" if ratio.group(2) else "")
    for suffix, unit in UNIT_SUFFIXES:
        if key.endswith(suffix) and len(key) > len(suffix):
            return key[:-len(suffix)], unit
    return key, ""


def label(key: str) -> str:
    """An evidence key for people: mathematical names kept (N2, lambda_min), code-style
    names spaced out (printed_residual -> printed residual), a unit suffix as the phrase's
    unit (t_exit_s -> t exit (s))."""
    if notation._ident(key) is not None:
        return key
    stem, unit = unit_of(key)
    return stem.replace("_", " ") + (f" ({unit})" if unit else "")


_SET_WORDS = ("starts", "interval", "region", "limits")   # keys whose pairs are intervals


def _intervals(key: str | None, value: Any) -> bool:
    """Whether `value` is a union of intervals: a list of [lo, hi] pairs under a key that
    names a set of starts or intervals (a list of pairs elsewhere is a matrix)."""
    return (key is not None and any(w in key for w in _SET_WORDS) and isinstance(value, list)
            and all(isinstance(v, list) and len(v) == 2 and all(isinstance(x, (int, float))
                    and not isinstance(x, bool) for x in v) and v[0] <= v[1] for v in value))


def tree(value: Any, key: str | None = None) -> Node:
    """value as a node; `key`, the name it is stored under, tells a union of intervals
    (printed as [a, b] ∪ [c, d], ∅ when empty) from a matrix."""
    if _is_scalar(value):
        return Text(scalar(value))
    if isinstance(value, dict):
        return Fields(tuple((label(str(k)), tree(v, str(k))) for k, v in value.items()))
    if _intervals(key, value):
        return Text(fmt.union(value, SIGNIFICANT))
    if isinstance(value, list) and not value:
        return Text("none")   # an empty list: nothing of the kind, not the Python "[]"
    if len(_numbers(value)) > MAX_NUMBERS:
        return _summary(value)
    if all(_is_scalar(v) for v in value):
        return Text("[" + ", ".join(scalar(v) for v in value) + "]")
    if all(isinstance(v, list) and v and all(_is_scalar(x) for x in v) for v in value):
        width = {len(v) for v in value}
        if len(width) == 1 and len(value) <= MAX_MATRIX and width.pop() <= MAX_MATRIX:
            return Matrix(tuple(tuple(scalar(x) for x in row) for row in value))
        return _summary(value)
    if all(isinstance(v, dict) and all(_is_scalar(x) for x in v.values()) for v in value):
        columns = list(dict.fromkeys(k for v in value for k in v))
        rows = tuple(tuple(scalar(v.get(c, "")) for c in columns) for v in value[:MAX_ROWS])
        return Table(tuple(label(c) for c in columns), rows, max(0, len(value) - MAX_ROWS))
    return Items(tuple(tree(v) for v in value[:MAX_ROWS]), max(0, len(value) - MAX_ROWS))


def evidence(record) -> Fields:
    return Fields(tuple((label(k), tree(v, k)) for k, v in record.evidence.items() if k not in HIDDEN))


def rerun(record) -> list[str]:
    """The commands that rerun the claim: `reproduce claim ID`, and its own if it names one."""
    own = record.evidence.get("rerun")
    commands = [f"reproduce claim {record.id}"]
    if isinstance(own, str) and own not in commands:
        commands.append(own)
    return commands


def rule_grid(record) -> Grid | None:
    """Table 1 as printed (cells left-aligned, as the claim reads them), the lost cell
    filled with the suite's reading and marked; None for records without a rule table."""
    ev = record.evidence
    if "repaired_table" not in ev or "missing_cells" not in ev:
        return None
    from analysis.fuzzy.rules import TERMS
    cells = tuple(tuple(row) for row in ev["repaired_table"])
    lost = None
    if ev["missing_cells"]:
        row, col, _, held = ev["missing_cells"][0]
        lost = (TERMS.index(row), TERMS.index(col))
        note = (f"Rows de/dt, columns e. Row de/dt = {row} is printed one entry short; the "
                f"cell e = {col} is lost and shown as the suite reads it ({held}).")
    else:
        note = "Rows de/dt, columns e."
    return Grid(tuple(TERMS), cells, lost, note)
