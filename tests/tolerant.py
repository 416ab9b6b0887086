"""Comparing a build made on another floating-point platform with the committed report:
every word, verdict and key exactly, every number within a stated tolerance.

A platform (reproduce.provenance.floating_point_platform) with other BLAS kernels or SIMD
targets moves results in their last bits, and an SDP solved by an interior-point method a
little more (its margins near the solver's tolerance, about 1e-7 absolute). So:

- JSON: the same keys, list lengths, booleans and nulls; numbers, and the numbers inside
  strings (decimals, exponents, rationals "p/q"), within ATOL + RTOL·|a|; the text between
  them identical.
- Report text: the same, and a printed number may also differ by one unit of its last
  printed digit (a value that straddles a rounding boundary), never a whole-number count.
- SVG: ids drawn from content hashes renumbered in order of appearance, embedded images
  identical, the figure's description read as report text, coordinates within
  SVG_ATOL points (far below a pixel).

`json_differences`, `text_differences` and `svg_differences` return readable lines
("where: committed | fresh"), [] when the two agree.
"""
from __future__ import annotations

import re
from fractions import Fraction

ATOL = 1e-6
RTOL = 1e-6
SVG_ATOL = 1e-3   # points, in a figure some 900 points wide

SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")
NUMBER = re.compile(
    r"(?<![\w.])[-−]?\d+(?:\.\d+)?"                             # mantissa
    r"(?:[eE][-+]?\d+|×10(?:\^[-−]?\d+|[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+|<sup>[-−]?\d+</sup>))?"  # e-5, ×10^-5, ×10⁻⁵, ×10<sup>−5</sup>
    r"(?:/\d+(?![.\d]))?")                                     # a rational's denominator
DATA_URI = re.compile(r"data:[\w/+.-]+;base64,[A-Za-z0-9+/=\s]+")
HASHED_ID = re.compile(r'id="([a-z]+[0-9a-f]{10})"')
DESCRIPTION = re.compile(r"(<dc:(?:description|title)>)(.*?)(</dc:(?:description|title)>)", re.S)


def value(token: str) -> float:
    """The number a token prints."""
    text = token.replace("−", "-")
    if "×10" in text:
        mantissa, exponent = text.split("×10")
        exponent = exponent.lstrip("^").removeprefix("<sup>").removesuffix("</sup>")
        return float(mantissa) * 10.0 ** int(exponent.translate(SUPERSCRIPT))
    if "/" in text:
        return float(Fraction(text))
    return float(text)


def last_digit(token: str) -> float:
    """One unit of a printed decimal's last digit (0 for a whole number or a rational)."""
    text = token.replace("−", "-")
    mantissa = re.split(r"[eE×]", text)[0]
    if "." not in mantissa or ("/" in text and "×" not in text):
        return 0.0
    unit = 10.0 ** -len(mantissa.split(".")[1])
    return abs(value(token) / float(mantissa)) * unit if float(mantissa) else unit


def close(a: float, b: float, atol: float = ATOL, slack: float = 0.0) -> bool:
    return abs(a - b) <= max(atol + RTOL * max(abs(a), abs(b)), slack * (1 + 1e-9))


def _tokens(text: str) -> tuple[list[str], list[str]]:
    """The text between the numbers, and the numbers."""
    return NUMBER.split(text), NUMBER.findall(text)


def text_differences(a: str, b: str, where: str = "text", atol: float = ATOL,
                     printed: bool = True) -> list[str]:
    """Differences between two texts read as words and numbers (`printed`: allow one unit
    of a decimal's last digit)."""
    (words_a, nums_a), (words_b, nums_b) = _tokens(a), _tokens(b)
    if words_a != words_b:
        i = next((k for k, (u, v) in enumerate(zip(words_a, words_b)) if u != v), min(len(words_a), len(words_b)))
        u, v = (w[i] if i < len(w) else "<end>" for w in (words_a, words_b))
        at = next((k for k, (x, y) in enumerate(zip(u, v)) if x != y), min(len(u), len(v)))
        return [f"{where}: words differ after {i} numbers: {u[max(at - 40, 0):at + 60]!r} | {v[max(at - 40, 0):at + 60]!r}"]
    out = []
    for x, y in zip(nums_a, nums_b):
        slack = max(last_digit(x), last_digit(y)) if printed else 0.0
        if not close(value(x), value(y), atol, slack):
            out.append(f"{where}: {x} | {y}")
    return out


def json_differences(a, b, where: str = "") -> list[str]:
    """Differences between two JSON documents (see the module docstring)."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return [] if a is b or (a == b and type(a) is type(b)) else [f"{where}: {a!r} | {b!r}"]
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return [] if close(a, b) else [f"{where}: {a!r} | {b!r}"]
    if type(a) is not type(b):
        return [f"{where}: {type(a).__name__} | {type(b).__name__}"]
    if isinstance(a, str):
        return text_differences(a, b, where, printed=False)
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} items | {len(b)} items"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in json_differences(x, y, f"{where}[{i}]")]
    if set(a) != set(b):
        return [f"{where}: keys {sorted(set(a) ^ set(b))} in one only"]
    return [d for k in a for d in json_differences(a[k], b[k], f"{where}/{k}")]


def _renumber_ids(svg: str) -> str:
    for i, name in enumerate(dict.fromkeys(HASHED_ID.findall(svg))):
        svg = re.sub(rf"\b{name}\b", f"hashed-id-{i}", svg)
    return svg


def svg_differences(a: str, b: str, where: str = "svg") -> list[str]:
    """Differences between two SVG drawings (see the module docstring)."""
    a, b = _renumber_ids(a), _renumber_ids(b)
    if DATA_URI.findall(a) != DATA_URI.findall(b):
        return [f"{where}: an embedded image differs"]
    a, b = DATA_URI.sub("data:", a), DATA_URI.sub("data:", b)
    da, db = DESCRIPTION.findall(a), DESCRIPTION.findall(b)
    if len(da) != len(db):
        return [f"{where}: {len(da)} descriptions | {len(db)} descriptions"]
    out = [d for (_, x, _), (_, y, _) in zip(da, db) for d in text_differences(x, y, f"{where} description")]
    return out + text_differences(DESCRIPTION.sub(r"\1\3", a), DESCRIPTION.sub(r"\1\3", b),
                                  f"{where} drawing", atol=SVG_ATOL, printed=False)
