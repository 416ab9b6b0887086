"""Symbolic control-affine systems (1a)-(1b) and the vehicle (61).

A `System` holds f, g, h and the disturbance directions q*_i as exact sympy
objects; decimal parameters are converted to exact rationals by their printed
decimal expansion (3.495 -> 699/200), so identities can be checked exactly.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from analysis.params import Params


def exact(value: float) -> sp.Rational:
    """The rational with the decimal expansion Python prints for `value`."""
    return sp.Rational(repr(float(value)))


@dataclass(frozen=True)
class System:
    """x' = f(x) + g(x) u + q(x) theta,  y = h(x)  (Eq. (1a)-(1b)).

    states : tuple of sympy symbols, length n
    f, g : ImmutableMatrix, shape (n, 1)
    q : ImmutableMatrix, shape (n, p); column i is q*_i
    h : sympy expression
    """
    name: str
    states: tuple[sp.Symbol, ...]
    f: sp.ImmutableMatrix
    g: sp.ImmutableMatrix
    h: sp.Expr
    q: sp.ImmutableMatrix

    @property
    def n(self) -> int:
        return len(self.states)

    def rhs(self, u: sp.Expr, theta: sp.Matrix | sp.Expr = 0) -> sp.Matrix:
        """f + g u + q theta, shape (n, 1)."""
        theta = sp.Matrix([theta]) if not isinstance(theta, sp.MatrixBase) else theta
        dist = self.q * theta if self.q.shape[1] else sp.zeros(self.n, 1)
        return sp.Matrix(self.f) + sp.Matrix(self.g) * u + dist


X1, X2, X3 = sp.symbols("x1 x2 x3", real=True)


def vehicle(params: Params) -> System:
    """The diving model (61) with its coefficients as printed (params.model)."""
    m = params.model
    c, a, b, k = (exact(v) for v in (m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain))
    return System(
        name="vehicle (61)",
        states=(X1, X2, X3),
        f=sp.ImmutableMatrix([-c * sp.sin(X2), X3, X3 / a + sp.sin(X2) / b]),
        g=sp.ImmutableMatrix([0, 0, k]),
        h=X1,
        q=sp.ImmutableMatrix([0, 0, 1]),
    )


def vehicle_from_physical(params: Params) -> System:
    """The diving model derived from (58)-(60) and the physical values.

    m_q q' = theta1 q + theta7 sin(theta) + F_q u0^2 delta_q + d_q, divided by m_q.
    The restoring regressor is read as sin(theta) (pitch), the only reading under
    which (61c) has a sin x2 term; (60d) itself lists cos(phi) there.
    """
    p = params.physical
    mq, Fq, u0, t1, t7 = (exact(v) for v in (p.m_q, p.F_q, p.u0, p.theta1, p.theta7))
    return System(
        name="vehicle derived from (60)",
        states=(X1, X2, X3),
        f=sp.ImmutableMatrix([-u0 * sp.sin(X2), X3, t1 * X3 / mq + t7 * sp.sin(X2) / mq]),
        g=sp.ImmutableMatrix([0, 0, Fq * u0**2 / mq]),
        h=X1,
        q=sp.ImmutableMatrix([0, 0, 1 / mq]),
    )
