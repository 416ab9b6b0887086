"""The findings' plain-text mathematics, written for people.

The claims write their findings in ASCII (`sqrt(N1/N2)`, `||e_bar||`, `x2**2`, `+-`, `oo`,
`lambda_min`, Python list and dict reprs). `segments` reads such a string into text,
subscript, superscript, code and claim-id pieces; `unicode` renders them with Unicode
(σ, ‖·‖, ≤, √, ², ₂; for Markdown and plain text) and `html` with <sub>/<sup> markup and
links to the claims. Only identifiers that look like mathematics are touched: a single
letter or a Greek name, optionally with digits or a short subscript (`omega2`, `L_k`,
`lambda_min`); parameter names (`params.proof.delta`, `pitch_singular`, `u_range`),
paths, quoted TOML values and claim ids are kept verbatim.
"""
from __future__ import annotations

import html as _html
import functools
import re
from typing import Callable, Iterable

GREEK = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "eta": "η",
         "theta": "θ", "kappa": "κ", "lambda": "λ", "lam": "λ", "mu": "μ", "xi": "ξ", "pi": "π",
         "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ", "omega": "ω", "Phi": "Φ",
         "Theta": "Θ", "Delta": "Δ", "Omega": "Ω", "Sigma": "Σ"}
# subscripts that are mathematics (anything else after "_" marks a code name: u_range)
SUBSCRIPTS = {"min", "max", "total", "fuzzy", "feedback", "pd", "pvc", "bar"}
WORDS = {"oo": "∞", "int": "∫"}
SUP = dict(zip("0123456789+-−=()niTrtk", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁻⁼⁽⁾ⁿⁱᵀʳᵗᵏ"))
SUB = dict(zip("0123456789+-−=()aehijklmnoprstuvx", "₀₁₂₃₄₅₆₇₈₉₊₋₋₌₍₎ₐₑₕᵢⱼₖₗₘₙₒₚᵣₛₜᵤᵥₓ"))
RELATIONS = {"<=": "≤", ">=": "≥", "!=": "≠", "->": "→", "+-": "±", "+/-": "±", "||": "‖"}

_TOKEN = re.compile(r"""
    (?P<tick>`[^`]+`)
  | (?P<flag>(?<![\w-])--[a-z][\w-]*(?:=[^\s,;)]+)?)
  | (?P<code>'[A-Za-z_][\w.]*'|[a-z_][\w*]*(?:/[\w*]+)*\.(?:py|toml|json|md|html)\b
             |[a-z_][a-z0-9_]+(?:\.[a-z_]\w*)+)
  | (?P<deg>(?<=\d)\ deg\b)
  | (?P<cross>(?<![\w.])x(?=\d*\.\d)|(?<=\ )x(?=\ ))
  | (?P<exp>\d+(?:\.\d+)?e[+-]?\d+)
  | (?P<pow>(?:\*\*|\^)(?:\([^()]*\)|-?\d+(?:\.\d+)?|[A-Za-z]\w*))
  | (?P<rel>\+/-|<=|>=|!=|->|\+-|\|\|)
  | (?P<sqrt>sqrt(?=\())
  | (?P<ident>alpha\*(?!\*)|[A-Za-z]\w*)
  | (?P<num>\d+(?:\.\d+)?)
  | (?P<minus>-)
  | (?P<times>\*)
  | (?P<other>.)
""", re.X | re.S)
_QUOTED_LIST = re.compile(r"\[('[^'\[\]]*'(?:, '[^'\[\]]*')*)\]")
_DICT = re.compile(r"\{('[^'{}]*': [^{}]*)\}")

Segment = tuple[str, str]   # (kind, text), kind in text | sub | sup | code | id


def _unrepr(text: str) -> str:
    """Python list/dict reprs of strings as mathematics: ['a', 'b'] -> [a, b],
    {'k': 'v', ...} -> (k = v, ...)."""
    text = _QUOTED_LIST.sub(lambda m: "[" + m.group(1).replace("'", "") + "]", text)
    return _DICT.sub(lambda m: "(" + re.sub(r"'([^']*)': '?([^',]*)'?", r"\1 = \2",
                                           m.group(1)) + ")", text)


def _ident(word: str) -> list[Segment] | None:
    """A mathematical identifier's segments, or None if `word` is a code name or prose."""
    m = re.fullmatch(r"([A-Za-z]+?)(\d*)(?:_([A-Za-z0-9]+))?", word)
    if not m:
        return None
    base, digits, sub = m.groups()
    if base == "e" and sub == "bar" and not digits:
        return [("text", "ē")]
    if base in WORDS and not digits:
        return [("text", WORDS[base])] + ([("sub", sub)] if sub else [])
    if base not in GREEK and len(base) != 1:
        return None
    if not digits and not sub:
        return [("text", GREEK.get(base, base))]
    if sub and not (len(sub) == 1 or sub.isdigit() or sub in GREEK or sub in SUBSCRIPTS):
        return None
    out = [("text", GREEK.get(base, base))]
    if digits:
        out.append(("sub", digits))
    if sub:
        out.append(("sub", GREEK.get(sub, sub)))
    return out


def _minus(text: str, start: int) -> str:
    """A hyphen between letters stays, and after an equation number before a word
    ((60)-physics); a range (51)-(55) is an en dash; else a minus."""
    before = text[start - 1] if start else " "
    after = text[start + 1] if start + 1 < len(text) else " "
    if before.isalnum() and after.isalnum():
        return "-"
    word = re.match(r"[a-z]{3,}", text[start + 1:])
    if before == ")" and word and word.group() not in ("sin", "cos", "tan", "exp", "log", "sqrt"):
        return "-"
    if before == ")" and after == "(":
        return "–"
    return "−"


@functools.lru_cache(maxsize=8)
def _id_pattern(known: tuple[str, ...]) -> re.Pattern:
    """One pattern per id list (a report renders thousands of texts against the same ids)."""
    return re.compile(r"(?<![\w-])(" + "|".join(map(re.escape, known)) + r")(?![\w-])")


def segments(text: str, ids: Iterable[str] = ()) -> list[Segment]:
    """`text` as a list of (kind, piece); `ids` are claim ids to keep and mark."""
    return list(_segments(str(text), tuple(sorted(set(ids), key=lambda i: (-len(i), i)))))


@functools.lru_cache(maxsize=65536)
def _segments(text: str, known: tuple[str, ...]) -> tuple[Segment, ...]:
    """segments, remembered: a report renders the same texts (units, names, the same
    sentence in Markdown, HTML and the terminal) many times over."""
    text = _unrepr(text)
    out: list[Segment] = []
    if known:
        pieces = _id_pattern(known).split(text)
    else:
        pieces = [text]
    for k, piece in enumerate(pieces):
        if k % 2:
            out.append(("id", piece))
        else:
            out.extend(_math(piece))
    return tuple(_merge(out))


def _math(text: str) -> list[Segment]:
    out: list[Segment] = []
    for m in _TOKEN.finditer(text):
        kind, tok = m.lastgroup, m.group()
        if kind == "code":
            out.append(("code", tok))
        elif kind == "tick":
            out.append(("code", tok[1:-1]))
        elif kind == "flag":
            out.append(("code", tok))
        elif kind == "deg":
            out.append(("text", "°"))
        elif kind == "cross":
            out.append(("text", "×"))
        elif kind == "exp":
            mant, power = re.fullmatch(r"(.*)e([+-]?\d+)", tok).groups()
            power = str(int(power)).replace("-", "−")
            out += ([] if mant == "1" else [("text", mant + "×")]) + [("text", "10"), ("sup", power)]
        elif kind == "pow":
            body = tok.lstrip("*^")
            if body.startswith("(") and body.endswith(")"):
                body = body[1:-1]
            out.append(("sup", "".join(piece for _, piece in _math(body))))
        elif kind == "rel":
            out.append(("text", RELATIONS[tok]))
        elif kind == "sqrt":
            out.append(("text", "√"))
        elif kind == "ident":
            pieces = _ident(tok.rstrip("*"))
            if pieces is None:
                out.append(("code" if "_" in tok else "text", tok))
            else:
                out += pieces + ([("text", "*")] if tok.endswith("*") else [])
        elif kind == "minus":
            out.append(("text", _minus(text, m.start())))
        elif kind == "times":
            # a product between operands; a star after a name that ends it marks a name
            # (Ts*, k*: the critical value) and stays a star
            after = text[m.end():m.end() + 1]
            out.append(("text", "·" if after and (after.isalnum() or after in "([√|") else "*"))
        else:
            out.append(("text", tok))
    return out


def _merge(parts: list[Segment]) -> list[Segment]:
    out: list[Segment] = []
    for kind, piece in parts:
        if out and out[-1][0] == kind and kind in ("text", "sub", "sup"):
            out[-1] = (kind, out[-1][1] + piece)
        else:
            out.append((kind, piece))
    return out


def _scripted(piece: str, table: dict, mark: str) -> str:
    """Unicode sub/superscript characters, or `_pd` / `^(3.01)` where Unicode lacks one."""
    if all(c in table for c in piece):
        return "".join(table[c] for c in piece)
    return f"{mark}{piece}" if len(piece) == 1 or mark == "_" else f"{mark}({piece})"


def unicode(text: str, ids: Iterable[str] = ()) -> str:
    """Unicode rendering (Markdown, plain text): sub/superscripts where Unicode has them,
    `_x` / `^(x)` where it does not."""
    out = []
    for kind, piece in segments(text, ids):
        if kind == "sub":
            out.append(_scripted(piece, SUB, "_"))
        elif kind == "sup":
            out.append(_scripted(piece, SUP, "^"))
        else:
            out.append(piece)
    return "".join(out)


def html(text: str, ids: Iterable[str] = (), href: Callable[[str], str] = lambda i: f"#{i}") -> str:
    """Escaped HTML with <sub>, <sup>, <code> and a link for every claim id."""
    esc = _html.escape
    out = []
    for kind, piece in segments(text, ids):
        if kind in ("sub", "sup"):
            out.append(f"<{kind}>{esc(piece)}</{kind}>")
        elif kind == "code":
            out.append(f"<code>{esc(piece)}</code>")
        elif kind == "id":
            out.append(f"<a href='{esc(href(piece))}'><code>{esc(piece)}</code></a>")
        else:
            out.append(esc(piece))
    return "".join(out)


def number(value: float, digits: int = 6) -> str:
    """A float to `digits` significant digits, exponent as ×10ⁿ (Unicode)."""
    return unicode(f"{value:.{digits}g}")
