"""claims._format: numbers that keep a value and its limit apart, exact values abbreviated,
sets in mathematical notation (including sympy's), and n/a for what is missing."""
import math
from fractions import Fraction

import pytest
import sympy as sp

from analysis.roots import value
from claims import _format as fmt

X = sp.Symbol("x2", real=True)


def test_a_value_and_its_limit_never_print_alike():
    a, b = fmt.pair(0.230978, 0.231003)
    assert a != b and (a, b) == ("0.23098", "0.231")


@pytest.mark.parametrize("value", [None, math.nan, math.inf])
def test_missing_values_are_n_a(value):
    assert fmt.num(value) == "n/a"


def test_long_exact_values_are_abbreviated():
    assert fmt.exact(Fraction(10**20 + 1, 3 * 10**19)) == "≈ 3.333 (exact in claims.json)"
    assert fmt.exact(Fraction(3, 4)) == "3/4"


@pytest.mark.parametrize("s, expected", [
    (sp.solveset(sp.cos(X), X, sp.S.Reals), "{±π/2 + 2kπ : k ∈ ℤ}"),
    (sp.FiniteSet(-sp.pi / 2, sp.pi / 2), "{−π/2, π/2}"),
    (sp.EmptySet, "∅"),
    (sp.Union(sp.Interval(0, 1), sp.Interval.Lopen(2, sp.oo)), "[0, 1] ∪ (2, ∞)"),
    ("Interval.open(9087*sqrt(27681)/4489837 + 1512097/4489837, oo)", "(0.6735, ∞)"),
])
def test_sets_in_mathematical_notation(s, expected):
    assert fmt.math_set(s) == expected


@pytest.mark.parametrize("text, expected", [
    ("Abs(cos(x2))", "|cos(x2)|"),
    ("84490560819/50000000000000", "≈ 0.00169 (exact in claims.json)"),
    ("-1/4 + 1980704062856608439838598758400/(9661627398591862444647634673717089*sigma**6)",
     "-1/4 + 0.000205/sigma**6"),
    ("max |e1| over t >= 20 s", "max |e1| over t >= 20 s"),
])
def test_stored_values_in_prose_notation(text, expected):
    assert fmt.value_text(text) == expected


def test_one_value_is_not_a_list():
    assert (fmt.choice([0.095], unit="s"), fmt.choice([0.095, 0.1], unit="s"), fmt.choice([])) == \
        ("0.095 s", "{0.095, 0.1} s", "none")


def test_a_one_point_range_is_not_an_interval():
    assert (fmt.span(0.0, 0.0, unit="m"), fmt.span(-0.1, 0.2, unit="m")) == ("only 0 m", "−0.1..0.2 m")


ROOTS = ["5*CRootOf(x**3 + 3*x**2 + 6*x + 12, 2)", "5*CRootOf(x**3 + 3*x**2 + 6*x + 12, 0)",
         "CRootOf(x**6 - 3*x**4 - 36*x**2 - 144, 1)", "CRootOf(x**4 - 10*x**2 + 1, 2)",
         # two real roots 1e-3 apart (Mignotte-like): the box must pick the right one
         "CRootOf(x**5 - 2*(1000*x - 1)**2, 0)", "CRootOf(x**5 - 2*(1000*x - 1)**2, 1)",
         "CRootOf(x**5 - x + 1, 3) + CRootOf(x**5 - x + 1, 0)"]


@pytest.mark.parametrize("text", ROOTS)
def test_a_root_prints_the_value_sympys_refinement_gives(text, monkeypatch):
    """The root found inside the isolating interval (analysis.roots) equals sympy's
    certified refinement (to 1e-20), and when the secant method's first answer lies outside
    the interval (another root), the interval is refined and the same value printed."""
    import sympy.polys.rootoftools as rootoftools
    e = sp.sympify(text)
    fast = value(e, 30)
    exact = complex(sp.sympify(text).evalf(25))
    printed = fmt.root_text(text)
    secant, calls = rootoftools.findroot, []

    def astray(f, x0, **kw):   # the first answer: far outside every isolating interval
        calls.append(x0)
        return secant(f, x0, **kw) + 1000 if len(calls) == 1 else secant(f, x0, **kw)
    monkeypatch.setattr(rootoftools, "findroot", astray)
    again = fmt.root_text(sp.sympify(text))
    assert abs(fast - exact) <= 1e-20 * abs(exact) and again == printed and len(calls) > 1
