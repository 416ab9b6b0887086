"""Where the paper states what a claim cites: one map from an equation number (or a
named place: Table 1, a Definition, the introduction, the conclusion) to the paper's
section, read by the records' `where` and by the report's sections alike.

Section 2.1 runs to the end of Theorem 4's proof at (55) (Theorem 4 itself is (21)-(23),
Definitions 2 and 3 are printed with (20a)-(20c)); Table 1 and (56) are Section 2.2,
the fuzzy controller; (57)-(64) are Section 3, the vehicle.
"""
from __future__ import annotations

import re

TABLE_1 = 55.5       # Table 1 is printed between (55) and (56)
DEFINITIONS = 20.5   # Definitions 2 and 3 are printed with (20a)-(20c)
TEXT = {"introduction": ("section-1", "Section 1"), "conclusion": ("section-4", "Section 4")}
NUMBERED = ((1, DEFINITIONS, "section-2-1", "Section 2.1"),
            (21, 23, "section-2-1", "Section 2.1, Theorem 4"),
            (24, 55, "section-2-1", "Section 2.1, proof of Theorem 4"),
            (TABLE_1, 56, "section-2-2", "Section 2.2"),
            (57, 64, "section-3", "Section 3"))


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


def place(equation: str) -> tuple[str, str] | None:
    """(section anchor, label) of `equation` in the paper, or None if it has no place."""
    if equation.lower() in TEXT:
        return TEXT[equation.lower()]
    number = equation_key(equation)[0]
    return next(((anchor, label) for lo, hi, anchor, label in NUMBERED if lo <= number <= hi), None)


def where_in_paper(equations) -> str:
    """'Section 3, (62); Section 2.1, (14)': each equation's place, in the claim's order;
    numbered equations in parentheses, named places (Table 1, Definition 2) as named."""
    places: dict[str, list[str]] = {}
    for eq in equations:
        found = place(eq)
        if found:
            places.setdefault(found[1], []).append(f"({eq})" if eq[0].isdigit() else eq)
    return "; ".join(f"{p}, {', '.join(eqs)}" for p, eqs in places.items())
