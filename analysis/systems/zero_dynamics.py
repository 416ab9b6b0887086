"""The normal form (5)-(8), (34a) of a system with n > r, and its zero dynamics.

Supported, and what is not:
- eta (7)-(8): given in the system file (checked: L_g eta = 0 identically), or,
  when g is constant, chosen automatically as coordinate functions x_k with
  g_k = 0 (a linear complement); any other case raises ZeroDynamicsError.
- The diffeomorphism: the Jacobian of (xi, eta) is certified nonsingular on the
  domain box by interval arithmetic (or shown constant and nonzero).
- q22(eta, e_bar) of (34a): its Jacobian in e_bar is computed in x-coordinates
  as (dq/dx) (dPhi/dx)^{-1}, no inverse map needed; with e_i = sigma^{1-i} e_bar_i
  (11) the column for e_bar_i carries sigma^{1-i}.
- q22(eta, 0): the reading is regulation (y_t = 0), so e_bar = 0 is xi = 0; the
  paper's q22(eta, e_bar) = q(xi, eta) drops the reference (with y_t != 0, (23b)
  would be a time-varying condition). The manifold {xi = 0} is solved by sympy
  or given in the file; either way it is checked symbolically.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from analysis.symbolic.interval import excludes_zero
from analysis.symbolic.lie import lie, relative_degree, xi_map
from analysis.systems.files import SystemSpec, eta_symbols


class ZeroDynamicsError(ValueError):
    """The normal form of this system is outside what the suite supports."""


@dataclass(frozen=True)
class NormalForm:
    """Normal-form data of Theorem 4 for one system.

    xi : shape (r, 1), L_f^{i-1} h (6)
    eta : shape (n-r, 1), eta_k(x) (7)
    jacobian : shape (n, n), d(xi, eta)/dx
    q_x : shape (n-r, 1), L_f eta (13c), in x
    dq_debar : shape (n-r, r), d q22 / d e_bar, in x
    q22_zero : shape (n-r, 1), q22(eta, 0) in eta1.. (regulation reading)
    phi_xi : shape (r, p), (22d) with sigma; phi_eta : shape (n-r, p), (22e)
    """
    spec: SystemSpec
    r: int
    xi: sp.ImmutableMatrix
    eta: sp.ImmutableMatrix
    eta_symbols: tuple[sp.Symbol, ...]
    jacobian: sp.ImmutableMatrix
    q_x: sp.ImmutableMatrix
    dq_debar: sp.ImmutableMatrix
    q22_zero: sp.ImmutableMatrix
    manifold: tuple[sp.Expr, ...]
    phi_xi: sp.ImmutableMatrix
    phi_eta: sp.ImmutableMatrix

    @property
    def n_eta(self) -> int:
        return self.spec.system.n - self.r


def _auto_eta(spec: SystemSpec, r: int) -> tuple[sp.Expr, ...]:
    g, states = spec.system.g, spec.system.states
    if any(gi.free_symbols & set(states) for gi in g):
        raise ZeroDynamicsError(
            f"{spec.name}: g depends on the state; give [zero_dynamics] eta with L_g eta = 0")
    candidates = [x for x, gi in zip(states, g) if gi == 0]
    xi = xi_map(spec.system, r)
    for combo in _combinations(candidates, spec.system.n - r):
        jac = sp.Matrix(list(xi) + list(combo)).jacobian(states)
        if sp.simplify(jac.det()) != 0:
            return tuple(combo)
    raise ZeroDynamicsError(
        f"{spec.name}: no choice of coordinates x_k with g_k = 0 completes xi to a "
        f"diffeomorphism; give [zero_dynamics] eta")


def _combinations(items, k):
    import itertools
    return itertools.combinations(items, k)


def _manifold(spec: SystemSpec, xi, eta, syms) -> tuple[sp.Expr, ...]:
    states = spec.system.states
    if spec.manifold is not None:
        return spec.manifold
    eqs = list(xi) + [e - s for e, s in zip(eta, syms)]
    try:
        sols = sp.solve(eqs, states, dict=True)
    except NotImplementedError:
        sols = []
    if len(sols) != 1 or set(sols[0]) != set(states):
        raise ZeroDynamicsError(
            f"{spec.name}: sympy found {len(sols)} solutions of xi = 0, eta = eta1..; "
            f"give [zero_dynamics] manifold")
    return tuple(sols[0][x] for x in states)


def normal_form(spec: SystemSpec) -> NormalForm:
    """Relative degree, eta, the Jacobian, q22 and Phi_xi, Phi_eta (Eqs. (3)-(8), (22d)-(22e), (34a))."""
    system = spec.system
    rd = relative_degree(system)
    if rd.r is None:
        raise ZeroDynamicsError(f"{spec.name}: relative degree undefined (L_g L_f^k h = 0 for k < n)")
    r, n, states = rd.r, system.n, system.states
    if len(spec.gains) != r:
        raise ZeroDynamicsError(f"{spec.name}: controller.gains needs r = {r} entries, "
                                f"got {len(spec.gains)}")
    xi = xi_map(system, r)
    if r == n:
        eta = ()
    else:
        eta = spec.eta if spec.eta is not None else _auto_eta(spec, r)
        if len(eta) != n - r:
            raise ZeroDynamicsError(f"{spec.name}: zero_dynamics.eta needs n - r = {n - r} "
                                    f"entries, got {len(eta)}")
        for k, e in enumerate(eta):
            if sp.simplify(lie(e, system.g, states)) != 0:
                raise ZeroDynamicsError(f"{spec.name}: zero_dynamics.eta[{k}] = {e} has "
                                        f"L_g eta != 0, violating (8)")
    syms = eta_symbols(len(eta))
    etam = sp.Matrix(list(eta)) if eta else sp.zeros(0, 1)
    jac = sp.Matrix(list(xi) + list(eta)).jacobian(states)
    det = sp.simplify(jac.det())
    if det == 0:
        raise ZeroDynamicsError(f"{spec.name}: d(xi, eta)/dx is singular everywhere")
    sigma = spec.sigma
    p = system.q.shape[1]
    phi_xi = sp.Matrix(r, p, lambda i, j: sigma ** (i + 1) * lie(xi[i], system.q[:, j], states))
    phi_eta = sp.Matrix(len(eta), p, lambda i, j: lie(eta[i], system.q[:, j], states))
    if not eta:
        empty = sp.ImmutableMatrix(sp.zeros(0, 1))
        return NormalForm(spec, r, sp.ImmutableMatrix(xi), empty, (), sp.ImmutableMatrix(jac),
                          empty, sp.ImmutableMatrix(sp.zeros(0, r)), empty, (),
                          sp.ImmutableMatrix(phi_xi), sp.ImmutableMatrix(sp.zeros(0, p)))
    q_x = sp.Matrix([lie(e, system.f, states) for e in eta])
    grad = q_x.jacobian(states)                          # (n-r, n)
    dq = (jac.T.LUsolve(grad.T)).T                       # grad @ jac^{-1}, (n-r, n)
    scale = sp.diag(*[sigma ** (-i) for i in range(r)])
    dq_debar = (dq[:, :r] * scale).applyfunc(sp.cancel)
    manifold = _manifold(spec, xi, eta, syms)
    sub = dict(zip(states, manifold))
    for i, x in enumerate(xi):
        if sp.simplify(x.subs(sub)) != 0:
            raise ZeroDynamicsError(f"{spec.name}: zero_dynamics.manifold does not give "
                                    f"xi_{i + 1} = 0 (residual {sp.simplify(x.subs(sub))})")
    for k, (e, s) in enumerate(zip(eta, syms)):
        if sp.simplify(e.subs(sub) - s) != 0:
            raise ZeroDynamicsError(f"{spec.name}: zero_dynamics.manifold does not give eta{k + 1}")
    q22 = sp.Matrix([sp.cancel(sp.simplify(v.subs(sub))) for v in q_x])
    return NormalForm(spec, r, sp.ImmutableMatrix(xi), sp.ImmutableMatrix(etam), syms,
                      sp.ImmutableMatrix(jac), sp.ImmutableMatrix(q_x),
                      sp.ImmutableMatrix(dq_debar), sp.ImmutableMatrix(q22), tuple(manifold),
                      sp.ImmutableMatrix(phi_xi), sp.ImmutableMatrix(phi_eta))


def diffeomorphism_certified(nf: NormalForm, cells: int = 6) -> bool:
    """det d(xi, eta)/dx is nonzero on the whole domain box (interval arithmetic)."""
    det = sp.simplify(nf.jacobian.det())
    return excludes_zero(det, nf.spec.box, cells)


def rational_parts(q22: sp.MatrixBase, syms) -> tuple[sp.Matrix, sp.Expr]:
    """q22(eta, 0) = N(eta) / D(eta) with polynomial N (vector) and a common D, D(0) = 1.

    Raises ZeroDynamicsError if q22(eta, 0) is not rational in eta (e.g. trigonometric).
    """
    together = [sp.fraction(sp.cancel(sp.together(v))) for v in q22]
    den = sp.Integer(1)
    for _, d in together:
        den = sp.lcm(den, d)
    nums = sp.Matrix([sp.cancel(num * den / d) for num, d in together])
    for e in list(nums) + [den]:
        if not e.is_polynomial(*syms):
            raise ZeroDynamicsError(f"q22(eta, 0) is not rational in eta: {e}; the SOS "
                                    f"programs need a polynomial or rational vector field")
    d00 = den.subs({s: 0 for s in syms})
    if d00 == 0:
        raise ZeroDynamicsError(f"q22(eta, 0) has a pole at eta = 0: denominator {den}")
    # D(0) = 1: well-scaled coefficients for the solver, and D > 0 near 0
    return (nums / d00).applyfunc(sp.expand), sp.expand(den / d00)


def tracking_zero_dynamics(nf: NormalForm) -> tuple[sp.Matrix, tuple[sp.Symbol, ...]]:
    """q(xi, eta) at xi = c = (y_t, y_t', ..., y_t^(r-1)): the zero dynamics under tracking.

    The paper's q22(eta, e_bar) = q(xi, eta) hides the reference: at e_bar = 0 the
    eta-dynamics are q(c(t), eta), time-varying unless y_t = 0. Returns (q, c symbols);
    needs polynomial xi, eta and a unique sympy solution of xi(x) = c, eta(x) = eta,
    else ZeroDynamicsError.
    """
    states = nf.spec.system.states
    c = tuple(sp.symbols(f"c1:{nf.r + 1}", real=True))
    if not all(e.is_polynomial(*states) for e in list(nf.xi) + list(nf.eta)):
        raise ZeroDynamicsError(f"{nf.spec.name}: xi or eta is not polynomial in the states; "
                                "the tracking zero dynamics need xi(x) = c solved, unsupported here")
    eqs = [x - ci for x, ci in zip(nf.xi, c)] + [e - s for e, s in zip(nf.eta, nf.eta_symbols)]
    try:
        sols = sp.solve(eqs, states, dict=True)
    except NotImplementedError:
        sols = []
    if len(sols) != 1 or set(sols[0]) != set(states):
        raise ZeroDynamicsError(f"{nf.spec.name}: xi(x) = c, eta(x) = eta not solved uniquely by "
                                f"sympy ({len(sols)} solutions); tracking zero dynamics unsupported")
    return sp.Matrix([sp.simplify(v.subs(sols[0])) for v in nf.q_x]), c
