"""Theorem 4's constants for the vehicle (61), from the parameters.

P_pd is the exact solution of (16) unless another matrix (e.g. the printed (63))
is passed; its eigenvalues are enclosed in rational intervals of width 1e-15,
so every float below is exact to about that width.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp

from analysis.symbolic import bounds
from analysis.symbolic.lie import phi_xi
from analysis.symbolic.lyapunov import companion, eigen_bounds, lyapunov_exact
from analysis.symbolic.model import System, exact, vehicle
from analysis.params import Params

PRINTED_M11 = sp.Rational(7, 4)  # target of the "reproduce_m11" delta rule: (22b)'s printed 1.75


@dataclass(frozen=True)
class VehicleConstants:
    """Constants of (16), (22a)-(22d), (23d)-(23e), (43)-(44) for one parameter set.

    P : sympy ImmutableMatrix, shape (r, r), the P_pd used
    phi_xi : sympy ImmutableMatrix, shape (r, p), Eq. (22d) as a function of the state
    phi_xi_sup : sup over |x2| <= pitch_max of ||Phi_xi||_2 (exact sympy number)
    delta_rule : how delta was chosen ("given" or the rule name)
    """
    P: sp.ImmutableMatrix
    phi_xi: sp.ImmutableMatrix
    phi_xi_sup: sp.Expr
    lam_min: float
    lam_max: float
    p_norm: float
    delta: float
    delta_rule: str
    mu: float
    m11: float
    N1: float
    N2: float
    r: float
    omega1: float
    omega2: float
    alpha_star: float


def sup_norm_on_domain(matrix: sp.Matrix, system: System, pitch_max) -> sp.Expr:
    """Exact sup of the Frobenius (= 2-norm for one column) norm over |x2| <= pitch_max.

    Supported when the squared norm depends on x2 alone (the vehicle); other
    systems must bound their Phi_xi themselves.
    """
    if matrix.shape[1] != 1:
        raise NotImplementedError("sup of Phi_xi implemented for one disturbance channel")
    sq = sp.simplify(sum(e**2 for e in matrix))
    free = sq.free_symbols & set(system.states)
    if not free:
        return sp.sqrt(sq)
    (x2,) = system.states[1:2]
    if free != {x2}:
        raise NotImplementedError(f"||Phi_xi||^2 depends on {sorted(map(str, free))}, not x2 alone")
    scale, shape = sq.as_independent(x2, as_Add=False)
    if not (scale.is_number and scale.is_positive):
        scale, shape = sp.Integer(1), sq
    return sp.sqrt(scale * _maximum(shape, x2, sp.nsimplify(pitch_max)))


@functools.lru_cache(maxsize=256)
def _maximum(expr: sp.Expr, x: sp.Symbol, half_width: sp.Expr) -> sp.Expr:
    """Exact max of expr(x) on [-half_width, half_width], remembered: a sweep or a design
    search asks for the same shape (Phi_xi's x2-dependence; sigma and the model's scale
    factor out) at every point."""
    return sp.maximum(expr, x, sp.Interval(-half_width, half_width))


def resolve_delta(rule, phi_sup, p_norm) -> tuple[sp.Expr, str]:
    """delta as given, or by the rule of params.proof.delta."""
    if rule == "reproduce_m11":
        value = bounds.delta_for_m11(PRINTED_M11, phi_sup, p_norm)
        if value is None:
            raise ValueError("no delta gives m11 = 1.75 for these parameters")
        return value, rule
    if rule == "maximise_N2":
        return bounds.delta_maximising_m11(phi_sup, p_norm), rule
    return exact(rule), "given"


def vehicle_constants(params: Params, P: sp.Matrix | None = None) -> VehicleConstants:
    """All constants of Theorem 4 for the vehicle; P defaults to the exact solution of (16),
    and those constants are remembered per parameters (a frozen value of frozen parameters,
    its matrices immutable: a run's claims, the audit's summary, a sweep point and the
    design's judge ask for the same parameters' constants, each in a context of its own)."""
    if P is None:
        return _exact_p_constants(params)
    return _constants(params, P)


@functools.lru_cache(maxsize=16)
def _exact_p_constants(params: Params) -> VehicleConstants:
    return _constants(params, lyapunov_exact(companion([exact(n) for n in params.controller.gains])))


def _constants(params: Params, P: sp.Matrix) -> VehicleConstants:
    system = vehicle(params)
    sigma = exact(params.controller.sigma)
    eig = eigen_bounds(P)
    lam_min, lam_max = eig.mid(0), eig.mid(len(eig.intervals) - 1)
    phi = phi_xi(system, sigma)
    phi_sup = sup_norm_on_domain(phi, system, exact(params.domain.pitch_max))
    p_norm_f = max(abs(lam_min), abs(lam_max))  # spectral norm of a symmetric P (definite or not)
    p_norm = sp.Rational(p_norm_f)
    delta, rule = resolve_delta(params.proof.delta, phi_sup, p_norm)
    m11 = bounds.m11(delta, phi_sup, p_norm)
    n1 = bounds.n1(exact(params.disturbance.bound))
    n2 = bounds.n2(m11)
    w1, w2 = bounds.omegas(sigma, delta, sp.Rational(lam_min), p_norm)
    positive = bool(n2 > 0)
    r = bounds.radius(n1, n2) if positive else sp.Integer(0)
    alpha = bounds.alpha_star(n1, n2, w2, r) if (positive and r > 0) else n2 / w2
    return VehicleConstants(
        P=sp.ImmutableMatrix(P), phi_xi=sp.ImmutableMatrix(phi), phi_xi_sup=phi_sup,
        lam_min=lam_min, lam_max=lam_max, p_norm=p_norm_f, delta=float(delta), delta_rule=rule,
        mu=params.proof.mu, m11=float(m11), N1=float(n1), N2=float(n2), r=float(r),
        omega1=float(w1), omega2=float(w2), alpha_star=float(alpha))
