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
- `point(xs)`: a state or any point as (a, b, c), every coordinate by `num`.
- `complex_num(z)`, `poles(zs)`: a complex number as a + bj (a − bj), real ones bare.
"""
from __future__ import annotations

import math
import re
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


def count(n: int, noun: str, plural: str | None = None) -> str:
    """n and the noun agreeing with it: "1 completed trajectory", "0 runs", "3 cells"
    (plural: the noun + s, a consonant's y as ies, unless given)."""
    if plural is None:
        plural = noun[:-1] + "ies" if noun.endswith("y") and noun[-2:-1] not in "aeiou" else noun + "s"
    return f"{n} {noun if n == 1 else plural}"


def missing(x, sig: int = 4, unit: str = "") -> str:
    return num(x, sig, unit=unit)


def complex_num(z, sig: int = 4) -> str:
    """z as '−2.06 + 1.87j' (the real part alone when z is real to rounding), every part by
    `num`: never Python's repr ('(-2.06+1.87j)', '-10.9+0j')."""
    z = complex(z)
    if abs(z.imag) <= 1e-12 * max(1.0, abs(z)):
        return num(z.real, sig)
    sign = "+" if z.imag > 0 else _MINUS
    return f"{num(z.real, sig)} {sign} {num(abs(z.imag), sig)}j"


def poles(zs, sig: int = 4) -> str:
    """A list of poles (or any complex numbers) as 'a, b + cj, b − cj'."""
    return ", ".join(complex_num(z, sig) for z in zs)


def point(xs, sig: int = 4) -> str:
    """A state (an initial state x0, a state at exit) as (a, b, c): the one notation of a
    point in every record, never a Python list or tuple repr ([0.1, 0.0, 0.0])."""
    return "(" + ", ".join(num(x, sig) for x in xs) + ")"


# --- mathematics: sympy sets and expressions, and the strings claims store them as ----------

_CAS_WORDS = ("ImageSet", "Lambda(", "Union(", "Interval", "FiniteSet", "EmptySet", "Complement(",
              "Intersection(", "Abs(", "Integers", "Reals", "CRootOf(")
_LONG_DIGITS = 12    # an integer with more digits than this is abbreviated in prose


def _sympy():
    import sympy
    return sympy


def _short_expr(e, sig: int = 4) -> str:
    """A sympy expression as ASCII mathematics for prose: rationals and floats with more than
    `_LONG_DIGITS` digits become `sig`-figure decimals, Abs(x) becomes |x|."""
    sp = _sympy()
    e = sp.sympify(e)
    long = {a: sp.Float(a, sig) for a in e.atoms(sp.Rational, sp.Float)
            if len(str(abs(a)).replace("/", "").replace(".", "")) > _LONG_DIGITS}
    if long:
        e = e.xreplace(long)
    if e.is_number and not e.free_symbols and not e.is_Rational:
        try:
            if long or len(str(e)) > _EXACT_MAX:
                return num(float(e), sig)
        except TypeError:
            pass
    text = sp.sstr(e, full_prec=False)
    text = re.sub(r"(\d+\.\d*?)0+(?=\D|$)", r"\1", text)      # 0.2050 -> 0.205
    text = re.sub(r"(\d+)\.(?=\D|$)", r"\1", text)
    while "Abs(" in text:
        text = _abs_bars(text)
    return text.replace("oo", "∞") if text in ("oo", "-oo") else text


def _abs_bars(text: str) -> str:
    i = text.index("Abs(")
    depth, j = 0, i + 3
    for j in range(i + 3, len(text)):
        depth += {"(": 1, ")": -1}.get(text[j], 0)
        if depth == 0:
            break
    return text[:i] + "|" + text[i + 4:j] + "|" + text[j + 1:]


def expression(e, sig: int = 4) -> str:
    """A sympy expression (or its string) for prose: long numbers shortened, |x| for Abs."""
    if e is None:
        return NA
    try:
        return _short_expr(e, sig)
    except Exception:           # not a sympy expression: leave the words as they are
        return str(e)


def _end(x, sig: int) -> str:
    sp = _sympy()
    if x in (sp.oo, sp.S.Infinity):
        return "∞"
    if x in (-sp.oo, sp.S.NegativeInfinity):
        return _MINUS + "∞"
    if x.is_Rational and len(str(x)) <= _EXACT_MAX:
        return str(x).replace("-", _MINUS)
    if x.has(sp.pi) and len(str(x)) <= _EXACT_MAX:
        return _pi_text(x)
    return num(float(x), sig)


def _pi_text(x) -> str:
    sp = _sympy()
    c = sp.nsimplify(x / sp.pi)
    if c == 0:
        return "0"
    sign = _MINUS if c < 0 else ""
    c = abs(c)
    p, q = sp.fraction(c)
    top = "π" if p == 1 else f"{p}π"
    return sign + (top if q == 1 else f"{top}/{q}")


def _image_set(s):
    """(offset, period) of ImageSet(Lambda(n, a n + b), Integers), or None."""
    sp = _sympy()
    if not isinstance(s, sp.ImageSet):
        return None
    lam = s.lamda
    if len(lam.variables) != 1 or s.base_sets[0] != sp.S.Integers:
        return None
    n = lam.variables[0]
    poly = sp.Poly(sp.expand(lam.expr), n)
    if poly.degree() != 1:
        return None
    period, offset = poly.all_coeffs()
    return offset, abs(period)


def _period_text(period) -> str:
    sp = _sympy()
    if period.has(sp.pi):
        c = sp.nsimplify(period / sp.pi)
        return "kπ" if c == 1 else f"{c}kπ"
    return f"{period}k"


def _periodic(parts) -> str | None:
    """Lattices {b + k p} sharing one period p as {b₁, b₂, ... + kp}; ±b when two offsets
    are opposite."""
    found = [_image_set(p) for p in parts]
    if not found or any(f is None for f in found) or len({f[1] for f in found}) != 1:
        return None
    period = found[0][1]
    # each offset into (-p/2, p/2]: 3π/2 + 2kπ is -π/2 + 2kπ
    offsets = sorted({o - period * _sympy().ceiling(o / period - _sympy().Rational(1, 2))
                      for o, _ in found}, key=float)
    if len(offsets) == 2 and offsets[0] == -offsets[1]:
        head = "±" + _pi_text(offsets[1]) if offsets[1].has(_sympy().pi) else f"±{offsets[1]}"
    else:
        head = ", ".join(_pi_text(o) if o.has(_sympy().pi) else str(o) for o in offsets)
        if len(offsets) > 1:
            head = "{" + head + "}"
    return "{" + f"{head} + {_period_text(period)}" + " : k ∈ ℤ}"


def math_set(s, sig: int = 4, unit: str = "") -> str:
    """A sympy set (or its string) in mathematical notation: ∅, intervals with open and
    closed ends, unions with ∪, finite sets in braces, integer lattices as {±π/2 + 2kπ : k ∈ ℤ}."""
    sp = _sympy()
    if isinstance(s, str):
        s = sp.sympify(s)
    if s is sp.S.EmptySet or s == sp.S.EmptySet:
        text = EMPTY
    elif s == sp.S.Reals:
        text = "ℝ"
    elif s == sp.S.Integers:
        text = "ℤ"
    elif isinstance(s, sp.Interval):
        left = "(" if s.left_open else "["
        right = ")" if s.right_open else "]"
        text = f"{left}{_end(s.start, sig)}, {_end(s.end, sig)}{right}"
    elif isinstance(s, sp.FiniteSet):
        text = "{" + ", ".join(_end(x, sig) if x.is_number else expression(x, sig)
                               for x in sorted(s, key=lambda v: float(v) if v.is_number else 0)) + "}"
    elif isinstance(s, sp.ImageSet):
        text = _periodic([s]) or str(s)
    elif isinstance(s, sp.Union):
        text = _periodic(list(s.args)) or " ∪ ".join(math_set(a, sig) for a in s.args)
    else:
        text = str(s)
    return f"{text} {unit}" if unit and text != EMPTY else text


def root_text(e, sig: int = 4) -> str:
    """An algebraic number sympy keeps as CRootOf(p, k) (times a factor) as its value and the
    polynomial it solves: '≈ −12.56 (from a root of x³ + 3·x² + 6·x + 12; exact in claims.json)'."""
    from analysis.roots import value as exact_value   # sympy, imported on first use
    sp = _sympy()
    e = sp.sympify(e)
    roots = sorted(e.atoms(sp.CRootOf), key=str)
    polys = "; ".join(_short_expr(r.expr, sig) for r in roots)
    value = exact_value(e, 30)
    return f"≈ {complex_num(value, sig)} (from a root of {polys}; exact in claims.json)"


def _is_long_rational(text: str) -> bool:
    return bool(re.fullmatch(r"-?\d+(/\d+)?", text)) and len(text.lstrip("-")) > _EXACT_MAX


def value_text(text: str, sig: int = 4) -> str:
    """A string a claim stored as a value (a sympy repr, an exact rational, an expression)
    in the notation of the prose; anything else unchanged."""
    if not isinstance(text, str):
        return text
    stripped = text.strip()
    if re.fullmatch(r"-?\d+\.0", stripped):   # a float's repr kept as a label ("2.0")
        return stripped[:-2]
    if "CRootOf(" in stripped:
        try:
            return root_text(stripped, sig)
        except Exception:
            return stripped
    if _is_long_rational(stripped):
        return exact(Fraction(stripped), sig)
    if stripped.startswith(("Union(", "Interval", "ImageSet(", "FiniteSet(", "EmptySet",
                            "Complement(", "Intersection(")):
        try:
            return math_set(stripped, sig)
        except Exception:
            return stripped
    if "Abs(" in stripped or re.search(r"\d{%d,}" % (_LONG_DIGITS + 1), stripped):
        if re.fullmatch(r"[\w\s*/+\-().^|]+", stripped) and not re.search(r"[a-z]{4,}\s", stripped):
            try:
                return expression(stripped, sig)
            except Exception:
                return stripped
    return text


def plain_list(items, sig: int = 4) -> str:
    """A list of values as '[a, b, c]' with each value in prose notation (no Python reprs)."""
    return "[" + ", ".join(value_text(str(i), sig) if isinstance(i, str) else
                           (num(i, sig) if isinstance(i, float) else expression(i, sig))
                           for i in items) + "]"


def values_set(values, sig: int = 4, unit: str = "") -> str:
    """Finitely many values as a set, {a, b, c} (∅ when there are none): never a Python list
    ([0.7, 1.0])."""
    values = list(values)
    if not values:
        return EMPTY
    text = "{" + ", ".join(num(v, sig) for v in values) + "}"
    return f"{text} {unit}" if unit else text


def choice(values, sig: int = 4, unit: str = "") -> str:
    """One value or several: a single value bare ('0.095 s'), several as a set."""
    values = list(values)
    if not values:
        return "none"
    if len(values) == 1:
        return num(values[0], sig, unit=unit)
    text = "{" + ", ".join(num(v, sig) for v in values) + "}"
    return f"{text} {unit}" if unit else text


def span(lo, hi, sig: int = 3, unit: str = "") -> str:
    """A grid range lo..hi as prose; a one-point range says so ("only 0 m"), never "0..0"."""
    if lo is None or hi is None:
        return NA
    if float(lo) == float(hi):
        return f"only {num(lo, sig, unit=unit)}"
    a, b = pair(lo, hi, sig)
    return f"{a}..{b} {unit}" if unit else f"{a}..{b}"


# What no rendered sentence may contain (tests/unit/test_prose_patterns.py runs every record
# against it, tests/browser the rendered page): computer-algebra output, 16-digit integers,
# a single value in list brackets, interval brackets for a two-point set, a starred name or a
# flag typographically rewritten, a dash for a missing value, an empty set as [0, 0], Python
# None/NaN/inf and Python list reprs.
NEVER_PRINTED = {
    "sympy set": r"ImageSet|Lambda\(|Union\(|Interval(\.\w+)?\(|FiniteSet|EmptySet|Integers\b|Reals\b",
    "sympy Abs": r"\bAbs\(",
    "sympy CRootOf": r"CRootOf\(",
    "Python complex repr": r"\d[+\-−]\d[\d.]*j\b|[+\-]0j\b",
    "a state as a Python list or float repr": r"[xX][₀0] = \[|[xX][₀0] = \([^)]*\b\d+\.0\b",
    "a Python float repr in a list, set or tuple": r"(?<![\d.])\d+\.0(?=[,\])}])",
    "a hyphen after an equation number turned into a minus": r"\)−(?!sin|cos|tan|exp|log|sqrt)[a-z]{3,}",
    "a unit suffix left as a word of a label": r"\b[a-z]{2,} (?:m|s|deg|rad)(?=: )",
    "a set of intervals as a matrix": r"(?:starts|intervals?)[^:\n]*: \[[−\-]?\d[\d.]* [−\-]?\d",
    "a single value in list brackets after a word": r"\b(?:from|at|in) \[[−\-]?\d[\d.]*\](?![\d(])",
    "long integer": r"(?<![\w.])\d{16,}",
    "one-element brackets with a unit": r"\[[−\-]?\d[\d.]*\] ?(s|m|deg|°)\b",
    "interval brackets for a two-point set": r"\[[−\-]?π/2, π/2\] \(mod",
    "a star turned into a dot after a name": r"[A-Za-z]·(?=[\s,;)]|$)",
    "a flag turned into minus signs": r"−−[a-z]",
    "a dash for a missing value": r"(?:RMS|peak|tail) [−\-] (?:deg|m\b)",
    "a unit after a missing value": r"\bn/a (?:s|m|deg|rad|°)\b",
    "an empty set as [0, 0] m or 0..0 m": r"\[0, 0\] ?(?:m|s|deg|°)\b|(?<![\d.])0\.\.0 ",
    "Python None/NaN/inf": r"\bNone\b|\bnan\b|\bNaN\b|(?<![\w∞])inf\b",
    "a Python list of strings": r"\['[^']*'",
    "an empty Python list for nothing": r": \[\](?!\w)",
    "evidence spelled out as key = value": r"\(name = |\bfailing_hypotheses\b",
    "a Python bool in prose": r"(?<![\w'\"`])(?:True|False)(?![\w'\"`])",
    "a count of one with a plural noun": r"(?<![\d.,/−-])\b1 (?:completed |tracked |Monte-Carlo |LQR )?"
                                         r"(?:trajectories|starts|runs|cells|points|designs|plants|weightings)\b",
}
