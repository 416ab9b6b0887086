"""One formatter for the numbers and sets that claim texts print.

Every sentence a claim writes (statement, finding, corrected, evidence notes) renders its
numbers through these functions, so that the same value prints the same way in every
record and writer:

- `num(x, sig=4, against=None, unit="")`: significant figures; with `against`, as many more
  digits as it takes for x and the value it is compared with to print differently whenever
  they differ (a counterexample beyond a boundary prints beyond it).
- `pair(x, y)`: both numbers at the precision that tells them apart.
- `interval(a, b)`, `union(intervals)`: closed intervals and unions; the empty set is "∅".
- `start_set(s)`: an `analysis.startset.StartSet` in words (union, "∅", the scan step).
- `exact(value, sig=4)`: an exact value (int, Fraction, sympy number) as its decimal,
  with "(exact in claims.json)" past about a dozen digits of exact form.
- `missing(x)`: "n/a" for None or a non-finite value.
"""
from __future__ import annotations

import math
from fractions import Fraction
from typing import Iterable

NA = "n/a"
EMPTY = "∅"
_MINUS = "−"
_EXACT_MAX = 12   # characters of exact form shown before abbreviating it


def _finite(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def _g(x: float, sig: int) -> str:
    text = f"{x:.{sig}g}"
    if "e" in text:
        mant, _, exp = text.partition("e")
        text = f"{mant}×10^{int(exp)}"
    if text.startswith("-"):
        text = _MINUS + text[1:]
    return "0" if text in ("0", _MINUS + "0") else text


def num(x, sig: int = 4, against=None, unit: str = "") -> str:
    """x to `sig` significant figures (more where needed to differ from `against`)."""
    if x is None or not _finite(x):
        return NA
    x = float(x)
    if against is not None and _finite(against) and float(against) != x:
        while sig < 17 and _g(x, sig) == _g(float(against), sig):
            sig += 1
    text = _g(x, sig)
    return f"{text} {unit}" if unit else text


def pair(x, y, sig: int = 4) -> tuple[str, str]:
    """(x, y) printed at the precision that keeps them apart."""
    return num(x, sig, against=y), num(y, sig, against=x)


def interval(a, b, sig: int = 4, unit: str = "") -> str:
    la, lb = pair(a, b, sig)
    text = f"[{la}, {lb}]"
    return f"{text} {unit}" if unit else text


def union(intervals: Iterable, sig: int = 4, unit: str = "") -> str:
    parts = [interval(a, b, sig) for a, b in intervals]
    if not parts:
        return EMPTY
    text = " ∪ ".join(parts)
    return f"{text} {unit}" if unit else text


def start_set(s, sig: int = 4) -> str:
    """A StartSet in words: its union (or ∅) and the unit."""
    return union(s.intervals, sig, s.unit)


def exact(value, sig: int = 4) -> str:
    """An exact number as a short decimal; the exact form itself when it is short."""
    if value is None:
        return NA
    text = str(value)
    if isinstance(value, (int, Fraction)) and len(text) <= _EXACT_MAX:
        return text.replace("-", _MINUS)
    try:
        approx = float(value)
    except (TypeError, ValueError):
        return text if len(text) <= _EXACT_MAX else f"{text[:_EXACT_MAX]}… (exact in claims.json)"
    if len(text) <= _EXACT_MAX and not any(c.isalpha() for c in text):
        return text.replace("-", _MINUS)
    return f"≈ {num(approx, sig)} (exact in claims.json)"


def missing(x, sig: int = 4, unit: str = "") -> str:
    return num(x, sig, unit=unit)
