"""Rigorous suprema of sympy expressions over boxes, by interval arithmetic.

mpmath's interval context rounds outward, so each cell's enclosure contains
the true range; the box is split into `cells` equal parts per variable that
the expression depends on, and the largest upper end over the cells bounds
the supremum. This is how the suite bounds sin/cos terms soundly (no Taylor
truncation, nothing dropped): the bound is loose by the cell width, never low.
"""
from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Callable, Mapping

import sympy as sp
from mpmath import iv

Box = Mapping[sp.Symbol, tuple[sp.Rational, sp.Rational]]


class DomainError(ValueError):
    """An expression depends on a state the domain box leaves unbounded."""


def _const(value: sp.Expr):
    if value.is_Rational:
        return iv.mpf(int(value.p)) / iv.mpf(int(value.q))
    if value is sp.pi:
        return iv.pi
    raise ValueError(f"no interval enclosure for the constant {value}")


def _compile(expr: sp.Expr) -> Callable[[dict], object]:
    """A closure evaluating `expr` on a dict {symbol: interval}."""
    if expr.is_Symbol:
        return lambda env: env[expr]
    if expr.is_Rational or expr is sp.pi:
        c = _const(expr)
        return lambda env: c
    if expr.is_Float:
        raise ValueError(f"float constant {expr} in an exact expression: give it as a rational")
    args = [_compile(a) for a in expr.args]
    if expr.is_Add:
        def add(env):
            out = args[0](env)
            for a in args[1:]:
                out = out + a(env)
            return out
        return add
    if expr.is_Mul:
        def mul(env):
            out = args[0](env)
            for a in args[1:]:
                out = out * a(env)
            return out
        return mul
    if expr.is_Pow:
        base, ex = args[0], expr.args[1]
        if ex.is_Integer:
            k = int(ex)
            return lambda env: base(env) ** k  # mpmath gives [0, .] for even powers of mixed signs
        if ex == sp.Rational(1, 2):
            return lambda env: iv.sqrt(base(env))
        if ex == -sp.Rational(1, 2):
            return lambda env: 1 / iv.sqrt(base(env))
        raise ValueError(f"unsupported power {expr}")
    funcs = {sp.sin: iv.sin, sp.cos: iv.cos, sp.exp: iv.exp, sp.tan: iv.tan}
    if expr.func in funcs:
        fn = funcs[expr.func]
        return lambda env: fn(args[0](env))
    if expr.func is sp.Abs:
        def absolute(env):
            v = args[0](env)
            lo, hi = v.a, v.b
            top = max(abs(lo), abs(hi))
            bottom = 0 if lo <= 0 <= hi else min(abs(lo), abs(hi))
            return iv.mpf([bottom, top])
        return absolute
    raise ValueError(f"no interval rule for {expr.func.__name__} in {expr}")


def _upper(x) -> Fraction:
    return Fraction(float(x.b)) if iv.prec <= 53 else Fraction(str(x.b))


def _lower(x) -> Fraction:
    return Fraction(float(x.a)) if iv.prec <= 53 else Fraction(str(x.a))


def enclose(expr: sp.Expr, box: Box, cells: int = 6) -> tuple[Fraction, Fraction]:
    """[lo, hi] containing expr(x) for every x in the box (rigorous).

    Raises DomainError if expr depends on a variable the box does not bound.
    """
    expr = sp.sympify(expr)
    free = sorted(expr.free_symbols, key=str)
    missing = [s for s in free if s not in box]
    if missing:
        raise DomainError(f"{expr} depends on {', '.join(map(str, missing))}, "
                          f"unbounded in the domain box")
    fn = _compile(expr)
    if not free:
        v = fn({})
        return _lower(v), _upper(v)
    grids = []
    for s in free:
        lo, hi = (Fraction(int(b.p), int(b.q)) for b in map(sp.Rational, box[s]))
        step = (hi - lo) / cells
        grids.append([(lo + k * step, lo + (k + 1) * step) for k in range(cells)])
    lo_best, hi_best = None, None
    for cell in itertools.product(*grids):
        env = {s: iv.mpf([iv.mpf(a.numerator) / a.denominator, iv.mpf(b.numerator) / b.denominator])
               for s, (a, b) in zip(free, cell)}
        v = fn(env)
        lo, hi = _lower(v), _upper(v)
        lo_best = lo if lo_best is None else min(lo_best, lo)
        hi_best = hi if hi_best is None else max(hi_best, hi)
    return lo_best, hi_best


def sup_abs(expr: sp.Expr, box: Box, cells: int = 6) -> Fraction:
    """An upper bound of |expr| on the box."""
    lo, hi = enclose(expr, box, cells)
    return max(abs(lo), abs(hi))


def sup_frobenius(matrix: sp.MatrixBase, box: Box, cells: int = 6) -> Fraction:
    """A rational upper bound of sup ||M(x)||_F >= sup ||M(x)||_2 on the box."""
    total = sum((sup_abs(m, box, cells) ** 2 for m in matrix), Fraction(0))
    return sqrt_upper(total)


def sqrt_upper(x: Fraction) -> Fraction:
    """A rational >= sqrt(x) (within a relative 1e-12), x >= 0."""
    if x == 0:
        return Fraction(0)
    guess = Fraction(float(x) ** 0.5).limit_denominator(10**12)
    while guess * guess < x:
        guess *= Fraction(1 + 10**12, 10**12)
    return guess


def excludes_zero(expr: sp.Expr, box: Box, cells: int = 6) -> bool:
    """Whether expr is certified nonzero on the whole box (one sign throughout)."""
    lo, hi = enclose(expr, box, cells)
    return lo > 0 or hi < 0
