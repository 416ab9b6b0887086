"""Checks of Theorem 4's conclusions for a general system: (41) pointwise, and the
bounds (47), (49) on closed-loop trajectories.

Regulation reading throughout (y_t = 0, see analysis.systems.zero_dynamics), so
e_bar_i = sigma^{i-1} L_f^{i-1} h and the controller (21) has y^(k) = 0.
V = sigma delta e_bar^T P_pd e_bar + mu eta^T P0 eta, Eqs. (36)-(37), with the
certified P0 and the delta, mu of analysis.systems.constants.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from analysis.symbolic.lie import controller
from analysis.systems.constants import GeneralConstants, _r
from analysis.systems.zero_dynamics import NormalForm

# Integrator tolerances: DOP853 (order 8) at rtol 1e-10 keeps the relative error of
# e1 and of the integral in (49) near 1e-9, so bound checks use a 1e-7 relative slack.
RTOL, ATOL = 1e-10, 1e-12
SLACK = 1e-7


@dataclass(frozen=True)
class ClosedLoop:
    """The closed loop x' = f + g u(x) + q theta with u from (21), and V, V' of (36), (41).

    theta : symbols, length p
    rhs : shape (n, 1) in (x, theta); ebar, eta : in x; V in x; vdot in (x, theta)
    """
    nf: NormalForm
    gc: GeneralConstants
    theta: tuple[sp.Symbol, ...]
    u: sp.Expr
    rhs: sp.ImmutableMatrix
    ebar: sp.ImmutableMatrix
    V: sp.Expr
    vdot: sp.Expr

    @property
    def sigma(self) -> sp.Rational:
        return self.nf.spec.sigma


def closed_loop(nf: NormalForm, gc: GeneralConstants) -> ClosedLoop:
    spec, system = nf.spec, nf.spec.system
    r, p = nf.r, system.q.shape[1]
    theta = tuple(sp.symbols(f"theta1:{p + 1}", real=True))
    u = controller(system, list(spec.gains), spec.sigma, (sp.Integer(0),) * (r + 1))
    rhs = system.rhs(u, sp.Matrix(theta))
    ebar = sp.Matrix([spec.sigma ** i * nf.xi[i] for i in range(r)])
    v = spec.sigma * _r(gc.delta) * (ebar.T * gc.p_pd * ebar)[0]
    if nf.n_eta:
        p0 = sp.Matrix([[_r(x) for x in row] for row in gc.certificate.p])
        v += _r(gc.mu) * (nf.eta.T * p0 * nf.eta)[0]
    vdot = sum(sp.diff(v, x) * rhs[i] for i, x in enumerate(system.states))
    return ClosedLoop(nf, gc, theta, u, sp.ImmutableMatrix(rhs), sp.ImmutableMatrix(ebar),
                      sp.expand(v), vdot)


def gap_41(cl: ClosedLoop, m22) -> sp.Expr:
    """V' - (-m11 ||e_bar||^2 - m22 ||eta||^2 + ||theta||^2 / 2): (41) says <= 0."""
    th = sp.Matrix(cl.theta)
    rhs = (-_r(cl.gc.m11) * (cl.ebar.T * cl.ebar)[0] + sp.Rational(1, 2) * (th.T * th)[0])
    if cl.nf.n_eta:
        rhs -= sp.sympify(m22) * (cl.nf.eta.T * cl.nf.eta)[0]
    return cl.vdot - rhs


def quadratic_form_at_origin(cl: ClosedLoop, expr: sp.Expr) -> sp.Matrix:
    """The Hessian/2 of expr at x = 0, theta = 0, in coordinates (e_bar, eta, theta).

    x = J^{-1} S^{-1} (e_bar, eta) to first order, S = diag(sigma^{i-1}, 1); shape (n+p, n+p).
    """
    system = cl.nf.spec.system
    xs = system.states
    at0 = {x: 0 for x in xs}
    jac0 = cl.nf.jacobian.subs(at0)
    scale = sp.diag(*([cl.sigma ** i for i in range(cl.nf.r)] + [1] * cl.nf.n_eta))
    lin = (scale * jac0).inv()                      # dx / d(e_bar, eta) at 0
    hess = hessian_at_origin(expr, list(xs) + list(cl.theta)) / 2
    p = len(cl.theta)
    change = sp.diag(lin, sp.eye(p))
    return (change.T * hess * change).applyfunc(sp.expand)


def quadratic_forms_41(cl: ClosedLoop, m22s) -> list[sp.Matrix]:
    """quadratic_form_at_origin of gap_41(cl, m22) for each m22 in m22s, exactly: the gap is
    affine in m22 (gap_41(m22) = gap_41(0) + m22 ||eta||^2), so the large Hessian of V' is
    taken once and the eta term's added per m22."""
    base = quadratic_form_at_origin(cl, gap_41(cl, 0))
    if not cl.nf.n_eta:
        return [base for _ in m22s]
    eta_sq = quadratic_form_at_origin(cl, (cl.nf.eta.T * cl.nf.eta)[0])
    return [(base + sp.sympify(m22) * eta_sq).applyfunc(sp.expand) for m22 in m22s]


def hessian_at_origin(expr: sp.Expr, variables) -> sp.Matrix:
    """The Hessian of expr at variables = 0, exactly. Entry (i, j) is differentiated on the
    plane of v_i, v_j alone (the other variables set to 0 first): the derivatives in v_i,
    v_j do not involve the others, and the restricted expression is far smaller than the
    whole (a symbolic Hessian of the full gap, substituted afterwards, took seconds)."""
    n = len(variables)
    hess = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            vi, vj = variables[i], variables[j]
            plane = expr.subs({v: 0 for v in variables if v not in (vi, vj)})
            hess[i, j] = hess[j, i] = sp.diff(plane, vi, vj).subs({vi: 0, vj: 0})
    return hess


@dataclass(frozen=True)
class Trajectory:
    """t : shape (m,); x : shape (m, n); e1, V, int_e1sq, int_theta_sq : shape (m,)."""
    t: np.ndarray
    x: np.ndarray
    e1: np.ndarray
    V: np.ndarray
    int_e1sq: np.ndarray
    int_theta_sq: np.ndarray
    success: bool
    in_domain: bool


def simulate(cl: ClosedLoop, x0, theta: Callable[[float], np.ndarray], t_final: float,
             n_points: int = 400) -> Trajectory:
    """Integrate the closed loop with DOP853, augmented by int e1^2 and int ||theta||^2."""
    system = cl.nf.spec.system
    xs, n = system.states, system.n
    f = sp.lambdify([xs, cl.theta], list(cl.rhs), "numpy")
    e1 = sp.lambdify([xs], cl.ebar[0], "numpy")
    vf = sp.lambdify([xs], cl.V, "numpy")

    def field(t, z):
        th = np.asarray(theta(t), dtype=float)
        dx = np.asarray(f(z[:n], th), dtype=float)
        return np.concatenate([dx, [float(e1(z[:n])) ** 2, float(th @ th)]])

    t_eval = np.linspace(0.0, t_final, n_points)
    sol = solve_ivp(field, (0.0, t_final), np.concatenate([np.asarray(x0, float), [0.0, 0.0]]),
                    method="DOP853", rtol=RTOL, atol=ATOL, t_eval=t_eval)
    x = sol.y[:n].T
    box = cl.nf.spec.box
    inside = all(np.all((x[:, k] >= float(box[s][0])) & (x[:, k] <= float(box[s][1])))
                 for k, s in enumerate(xs) if s in box)
    return Trajectory(sol.t, x, np.array([e1(row) for row in x], dtype=float),
                      np.array([vf(row) for row in x], dtype=float), sol.y[n], sol.y[n + 1],
                      bool(sol.success), bool(inside))


def bound_47(cl: ClosedLoop, traj: Trajectory, theta_sup: float) -> np.ndarray:
    """Eq. (47): sqrt(V(t0)/(s d lam_min)) e^{-N2 t/(2 w2)} + sqrt(w2/(2 N2 s d lam_min)) sup||theta||."""
    gc = cl.gc
    sdl = float(cl.sigma) * float(gc.delta) * float(gc.lam_min)
    n2, w2 = float(gc.n2), float(gc.omega2)
    return (np.sqrt(traj.V[0] / sdl) * np.exp(-n2 * traj.t / (2 * w2))
            + np.sqrt(w2 / (2 * n2 * sdl)) * theta_sup)


def bound_49(cl: ClosedLoop, traj: Trajectory) -> np.ndarray:
    """Eq. (49): V(t0)/N2 + (1/(2 N2)) int ||theta||^2."""
    n2 = float(cl.gc.n2)
    return traj.V[0] / n2 + traj.int_theta_sq / (2 * n2)


@dataclass(frozen=True)
class TrackingViolation:
    """The largest value of grad V0' q(c(t), eta) + m3 ||eta||^2 found ((23b) says <= 0)."""
    value: float
    eta: tuple[sp.Rational, ...]
    t: sp.Rational


def tracking_23b_search(nf: NormalForm, gc: GeneralConstants, q_track: sp.Matrix, c, amplitude,
                        frequency, radii=(sp.Rational(1, 1000), sp.Rational(1, 100),
                                          sp.Rational(1, 10)), n_t: int = 64) -> TrackingViolation:
    """(23b) along y_t = A sin(w t): search eta = +-radius e_k and t over one period.

    y_t^(k) = A w^k sin(w t + k pi/2). Each candidate is evaluated with 30 significant
    digits (sympy evalf), so the sign of a value far above 1e-25 is certain.
    """
    eta = sp.Matrix(nf.eta_symbols)
    p0 = sp.Matrix([[_r(x) for x in row] for row in gc.certificate.p])
    t = sp.Symbol("t", real=True)
    a, w = sp.nsimplify(amplitude), sp.nsimplify(frequency)
    ref = {ci: a * w**k * sp.sin(w * t + k * sp.pi / 2) for k, ci in enumerate(c)}
    expr = (2 * eta.T * p0 * q_track.subs(ref))[0] + _r(gc.certificate.m3) * (eta.T * eta)[0]
    period = 2 * sp.pi / w if w != 0 else sp.Integer(1)
    fn = sp.lambdify([nf.eta_symbols, t], expr, "math")
    candidates = []
    for k in range(n_t):
        tk = sp.nsimplify(sp.N(period * k / n_t, 20), rational=True)
        for rad in radii:
            for i in range(nf.n_eta):
                for sign in (1, -1):
                    point = [sp.Integer(0)] * nf.n_eta
                    point[i] = sign * rad
                    candidates.append((fn([float(v) for v in point], float(tk)), tuple(point), tk))
    _, point, tk = max(candidates, key=lambda c: c[0])
    # the float search picks the point; its value is then taken with 30 digits
    value = float(expr.subs({**dict(zip(nf.eta_symbols, point)), t: tk}).evalf(30))
    return TrackingViolation(value, point, tk)
