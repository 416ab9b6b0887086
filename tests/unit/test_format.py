"""claims._format: numbers that keep a value and its limit apart, exact values abbreviated,
sets in mathematical notation (including sympy's), and n/a for what is missing."""
import math
from fractions import Fraction

import pytest
import sympy as sp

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
