"""Comparing a recomputed value with a number as the paper prints it.

A printed decimal is taken to carry its own precision: 1.75 means a value in
[1.745, 1.755]. The tolerance is half a unit of the last printed digit.
"""
from __future__ import annotations

from decimal import Decimal

import sympy as sp
from sympy.parsing.sympy_parser import rationalize, standard_transformations

from analysis.symbolic.model import X1, X2, X3


_EXACT = standard_transformations + (rationalize,)


def half_unit(printed: float) -> float:
    """Half a unit in the last decimal place of `printed` (as Python prints it)."""
    exponent = Decimal(repr(float(printed))).normalize().as_tuple().exponent
    return 0.5 * 10.0 ** min(int(exponent), 0)


def agrees(printed: float, value: float) -> bool:
    """Whether `value` rounds to `printed` at the printed precision."""
    return abs(float(value) - float(printed)) <= half_unit(printed) * (1 + 1e-12)


def parse(printed: str, **symbols: sp.Symbol) -> sp.Expr:
    """A printed formula (sympy syntax, states x1..x3) as an exact sympy expression.

    Decimals become exact rationals, so a comparison with a derived expression is exact.
    """
    local = {"x1": X1, "x2": X2, "x3": X3, "sin": sp.sin, "cos": sp.cos, **symbols}
    return sp.parse_expr(printed, local_dict=local, transformations=_EXACT)
