"""Lie derivatives, relative degree (3), the normal-form map (5)-(8) and the
closed-loop error dynamics (34b) under the controller (21)."""
from __future__ import annotations

import functools

from dataclasses import dataclass

import sympy as sp

from analysis.symbolic.model import System


def lie(expr: sp.Expr, field: sp.MatrixBase, states: tuple[sp.Symbol, ...]) -> sp.Expr:
    """L_field expr = (d expr / dX) field."""
    return sp.expand(sum(sp.diff(expr, x) * field[i] for i, x in enumerate(states)))


def tower(system: System, k: int) -> list[sp.Expr]:
    """[L_f^0 h, ..., L_f^k h]."""
    out = [sp.sympify(system.h)]
    for _ in range(k):
        out.append(lie(out[-1], system.f, system.states))
    return out


@dataclass(frozen=True)
class RelativeDegree:
    """Result of (3).

    r : the first k+1 with L_g L_f^k h not identically zero (None if none up to n)
    decoupling : u_d = L_g L_f^{r-1} h, Eq. (18a)
    vanishing : L_g L_f^k h for k < r-1, each identically zero
    """
    r: int | None
    decoupling: sp.Expr | None
    vanishing: tuple[sp.Expr, ...]


@functools.lru_cache(maxsize=64)
def relative_degree(system: System) -> RelativeDegree:
    """The relative degree of `system` (a frozen value: remembered, so the design of every
    sigma and gains of one model reads it once)."""
    lf = tower(system, system.n)
    vanishing = []
    for k in range(system.n):
        lg = sp.simplify(lie(lf[k], system.g, system.states))
        if lg != 0:
            return RelativeDegree(r=k + 1, decoupling=lg, vanishing=tuple(vanishing))
        vanishing.append(lg)
    return RelativeDegree(r=None, decoupling=None, vanishing=tuple(vanishing))


def xi_map(system: System, r: int) -> sp.Matrix:
    """xi_i = L_f^{i-1} h, i = 1..r (Eq. (6)), shape (r, 1)."""
    return sp.Matrix(tower(system, r - 1))


def controller(system: System, gains, sigma, y: tuple[sp.Symbol, ...]) -> sp.Expr:
    """The tracking controller (21); y = (y_t, y_t', ..., y_t^(r)) as symbols."""
    rd = relative_degree(system)
    r = rd.r
    lf = tower(system, r)
    v = y[r] - sum(sigma ** (i - r) * gains[i] * (lf[i] - y[i]) for i in range(r))
    return (-lf[r] + v) / rd.decoupling


def phi_xi(system: System, sigma) -> sp.Matrix:
    """Eq. (22d): row i is sigma^i * d(L_f^{i-1} h)/dX q*_j, shape (r, p)."""
    r = relative_degree(system).r
    xi = xi_map(system, r)
    p = system.q.shape[1]
    return sp.Matrix(r, p, lambda i, j: sigma ** (i + 1) * lie(xi[i], system.q[:, j], system.states))


def error_dynamics_residual(system: System, gains, sigma) -> tuple[sp.Matrix, sp.Matrix]:
    """Residual of (34b): sigma * d(e_bar)/dt - A_pvc e_bar - Phi_xi theta.

    Computed by differentiating e_bar_i = sigma^{i-1} (L_f^{i-1} h - y^{(i-1)})
    along f + g u + q theta with u from (21). Returns (residual, Phi_xi) where
    Phi_xi is (22d) as derived; the residual is identically zero iff (34b) holds.
    """
    from analysis.symbolic.lyapunov import companion
    r = relative_degree(system).r
    y = sp.symbols(f"y0:{r + 1}", real=True)
    p = system.q.shape[1]
    theta = sp.Matrix(sp.symbols(f"theta1:{p + 1}", real=True))
    u = controller(system, gains, sigma, y)
    xdot = system.rhs(u, theta)
    xi = xi_map(system, r)
    ebar = sp.Matrix([sigma**i * (xi[i] - y[i]) for i in range(r)])
    # d/dt acts on X through xdot and on y_k through y_k' = y_{k+1}
    ydot = {y[k]: y[k + 1] for k in range(r)}
    dedt = sp.Matrix([lie(ebar[i], xdot, system.states)
                      + sum(sp.diff(ebar[i], yk) * ydot[yk] for yk in y[:r]) for i in range(r)])
    phi = phi_xi(system, sigma)
    a = companion([sp.sympify(n) for n in gains])
    residual = (sigma * dedt - a * ebar - phi * theta).applyfunc(sp.simplify)
    return residual, phi
