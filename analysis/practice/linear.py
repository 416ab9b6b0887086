"""The small-angle linearisation of the closed loop (61) + (21), in exact arithmetic.

The plant (61) at the level equilibrium x = 0 is x' = A x + B u with
A = [[0, -c, 0], [0, 0, 1], [0, 1/b, 1/a]], B = [0, 0, k]^T. The controller (21)
linearised at x = 0 with y_t = 0 is the state feedback u = -K x; it is exactly the
"same gains applied to the small-angle model" (sin x2 -> x2, cos x2 -> 1), so every
linear quantity here belongs to both controllers. With the plant's coefficients
different from the model's (the controller keeps the model's), the closed loop is
A_plant - B_plant K_model: its characteristic polynomial, Hurwitz minors (Routh-Hurwitz)
and the set of input-gain ratios k = k_true / k_model that keep it Hurwitz are exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from analysis.params import Params
from analysis.roots import value
from analysis.symbolic.lie import controller
from analysis.symbolic.model import X1, X2, X3, System, exact

S = sp.Symbol("s")
RATIO = sp.Symbol("k", positive=True)
OMEGA = sp.Symbol("omega", positive=True)


@dataclass(frozen=True)
class Coefficients:
    """(c, a, b, k) of (61): x1' = -c sin x2, x3' = x3/a + sin(x2)/b + k u (exact)."""
    c: sp.Expr
    a: sp.Expr
    b: sp.Expr
    k: sp.Expr

    def scaled(self, *, c=1, a=1, b=1, k=1) -> "Coefficients":
        """Each coefficient times a factor (a plant that differs from the model)."""
        return Coefficients(self.c * c, self.a * a, self.b * b, self.k * k)


def model_coefficients(params: Params) -> Coefficients:
    """(61) as printed (params.model), the coefficients the controller (21) uses."""
    m = params.model
    return Coefficients(*(exact(v) for v in (m.depth_coef, m.x3_divisor, m.sin_divisor,
                                             m.input_gain)))


def physics_coefficients(params: Params) -> Coefficients:
    """The plant (60)'s physical values imply: c = u0, a = m_q/theta1, b = m_q/theta7,
    k = F_q u0^2/m_q (the restoring regressor read as sin theta, as (61c) does)."""
    p = params.physical
    mq, fq, u0, t1, t7 = (exact(v) for v in (p.m_q, p.F_q, p.u0, p.theta1, p.theta7))
    return Coefficients(u0, mq / t1, mq / t7, fq * u0**2 / mq)


def plant(co: Coefficients) -> tuple[sp.Matrix, sp.Matrix]:
    """(A, B) of (61) linearised at x = 0, shapes (3, 3) and (3, 1)."""
    a = sp.Matrix([[0, -co.c, 0], [0, 0, 1], [0, 1 / co.b, 1 / co.a]])
    return a, sp.Matrix([0, 0, co.k])


def gain_21(model: Coefficients, gains, sigma) -> sp.Matrix:
    """K (1, 3) with u = -K x: the Jacobian at x = 0, y_t = 0 of (21) built on `model`
    (sigma a number, or a sympy symbol for K as a function of sigma)."""
    y = sp.symbols("y0:4", real=True)
    sigma = sigma if isinstance(sigma, sp.Basic) else exact(sigma)
    u = controller(vehicle_like(model), [exact(g) for g in gains], sigma, y)
    at = {X1: 0, X2: 0, X3: 0, **{v: 0 for v in y}}
    return sp.Matrix([[-sp.simplify(sp.diff(u, x).subs(at)) for x in (X1, X2, X3)]])


def vehicle_like(co: Coefficients) -> System:
    """The symbolic vehicle (61) with the coefficients `co`."""
    return System(name="vehicle (61)", states=(X1, X2, X3),
                  f=sp.ImmutableMatrix([-co.c * sp.sin(X2), X3, X3 / co.a + sp.sin(X2) / co.b]),
                  g=sp.ImmutableMatrix([0, 0, co.k]), h=X1, q=sp.ImmutableMatrix([0, 0, 1]))


def closed_loop(plant_co: Coefficients, k_row: sp.Matrix) -> sp.Matrix:
    """A_plant - B_plant K, shape (3, 3)."""
    a, b = plant(plant_co)
    return a - b * k_row


def charpoly(m: sp.Matrix) -> list[sp.Expr]:
    """Monic characteristic polynomial coefficients [1, p_{n-1}, ..., p_0] (exact)."""
    return [sp.expand(c) for c in sp.Poly(m.charpoly(S).as_expr(), S).all_coeffs()]


def hurwitz(coeffs) -> list[sp.Expr]:
    """Leading principal minors of the Hurwitz matrix of a_0 s^n + a_1 s^{n-1} + ... + a_n
    (a_0 > 0): the polynomial is Hurwitz iff every minor is > 0. Symbolic entries allowed."""
    n = len(coeffs) - 1

    def a(i):
        return coeffs[i] if 0 <= i <= n else sp.Integer(0)

    h = sp.Matrix(n, n, lambda i, j: a(2 * j - i + 1))
    return [sp.factor(sp.expand(h[:m, :m].det())) for m in range(1, n + 1)]


def is_hurwitz(m: sp.Matrix) -> bool:
    """Exact Routh-Hurwitz test of a numeric matrix."""
    return all(sp.nsimplify(v) > 0 for v in hurwitz(charpoly(m)))


@dataclass(frozen=True)
class GainMargin:
    """The input-gain ratios k = k_true / k_model > 0 for which the linearised loop is Hurwitz.

    minors : the Hurwitz minors as polynomials in k
    stable : the exact set {k > 0 : every minor > 0} (a sympy Set)
    lower, upper : its infimum and supremum (upper = oo when unbounded)
    """
    minors: tuple[sp.Expr, ...]
    stable: sp.Set
    lower: sp.Expr
    upper: sp.Expr

    def contains(self, ratio) -> bool:
        return bool(self.stable.contains(sp.nsimplify(ratio)))


def positive_set(poly: sp.Expr, var: sp.Symbol = RATIO) -> sp.Set:
    """{v > 0 : poly(v) > 0} exactly: the real roots are isolated in rational intervals and the
    sign is tested at a rational point between consecutive isolating intervals."""
    p = sp.Poly(sp.expand(poly), var)
    if p.degree() <= 0:
        return sp.Interval.open(0, sp.oo) if p.as_expr() > 0 else sp.S.EmptySet
    isolated = [(lo, hi) for (lo, hi), _ in p.intervals() if hi > 0]
    roots = [r for r in p.real_roots() if r > 0]
    roots = sorted(set(roots), key=lambda r: sp.N(r, 30))
    cuts = [sp.Integer(0)] + roots + [sp.oo]
    bounds = [(sp.Integer(0), sp.Integer(0))] + [(max(lo, 0), hi) for lo, hi in isolated]
    pieces = []
    for i in range(len(cuts) - 1):
        left = bounds[i][1]
        right = bounds[i + 1][0] if i + 1 < len(bounds) else left + 1
        test = (left + right) / 2 if right > left else left + sp.Rational(1, 10**12)
        if p.eval(test) > 0:
            pieces.append(sp.Interval.open(cuts[i], cuts[i + 1]))
    return sp.Union(*pieces) if pieces else sp.S.EmptySet


def gain_margin(model: Coefficients, k_row: sp.Matrix) -> GainMargin:
    """Routh-Hurwitz in the ratio k: the plant is `model` with its input gain times k."""
    minors = tuple(hurwitz(charpoly(closed_loop(model.scaled(k=RATIO), k_row))))
    stable = sp.Interval.open(0, sp.oo)
    for m in minors:
        stable = stable.intersect(positive_set(m))
    return GainMargin(minors, stable, sp.simplify(stable.inf) if stable != sp.S.EmptySet else sp.oo,
                      stable.sup if stable != sp.S.EmptySet else sp.Integer(0))


@dataclass(frozen=True)
class Character:
    """Closed-loop poles, the damping ratio of the least damped pair and the -3 dB bandwidth
    of the complementary sensitivity T(s) from a depth measurement to the depth.

    poles : exact roots (sympy CRootOf or radicals); poles_float : complex values
    damping : min over poles of -Re/|.|; natural : |.| of that pole [rad/s]
    bandwidth : smallest omega > 0 with |T(j omega)|^2 = 1/2 |T(0)|^2 [rad/s], exact (a root of
        a polynomial with rational coefficients) where sympy isolates it cheaply
    """
    charpoly: tuple[sp.Expr, ...]
    poles: tuple[sp.Expr, ...]
    poles_float: tuple[complex, ...]
    damping: float
    natural: float
    bandwidth: sp.Expr
    bandwidth_float: float


def character(plant_co: Coefficients, k_row: sp.Matrix) -> Character:
    """Poles, damping and bandwidth of A_plant - B_plant K (exact where sympy can)."""
    acl = closed_loop(plant_co, k_row)
    coeffs = charpoly(acl)
    poly = sp.Poly(sum(c * S**(len(coeffs) - 1 - i) for i, c in enumerate(coeffs)), S)
    poles = tuple(poly.all_roots())
    # numeric values from the exact roots at 15 digits (a repeated or imaginary-axis root
    # keeps its exact position; np.roots would split a triple root by ~eps^(1/3)), np.roots
    # only should the evaluation fail
    try:
        raw = [value(z, 15) for z in poles]
    except Exception:   # any sympy failure: the always-defined numeric answer
        raw = list(np.roots([float(c) for c in coeffs]))
    values = tuple(sorted(raw, key=lambda z: (z.real, z.imag)))
    least = min(values, key=lambda z: -z.real / abs(z))
    a, b = plant(plant_co)
    # T(s) = C (sI - A_cl)^-1 B K e1: depth response to an offset in the depth measurement;
    # C adj(sI - A_cl) B is the numerator over the characteristic polynomial
    num = sp.expand(((sp.eye(3) * S - acl).adjugate() * b)[0] * k_row[0, 0])
    den = poly.as_expr()
    mag = lambda e: sp.expand(e.subs(S, sp.I * OMEGA) * e.subs(S, -sp.I * OMEGA))  # noqa: E731
    dc = sp.Rational(1, 2) * (num.subs(S, 0) / den.subs(S, 0))**2
    eq = sp.Poly(sp.expand(mag(num) - dc * mag(den)), OMEGA)
    roots = [r for r in np.roots([float(c) for c in eq.all_coeffs()])
             if abs(r.imag) < 1e-9 * abs(r) and r.real > 0]
    bw_float = float(min(r.real for r in roots)) if roots else float("inf")
    exact_bw = [r for r in eq.real_roots() if r > 0] if len(str(eq)) < 2000 else []
    bw = exact_bw[0] if len(exact_bw) == 1 else sp.Float(bw_float)  # one positive root: it is exact
    return Character(tuple(coeffs), poles, values, -least.real / abs(least), abs(least),
                     bw, bw_float)


@dataclass(frozen=True)
class NoiseGain:
    """The controller's instantaneous gain from measurement errors to the stern-plane
    command at x = 0: u = -K (x + n) passes a measurement error n to the fin at once with
    gain -K, the limit of the closed-loop transfer at high frequency. Closed-loop, the
    depth error's transfer is 0 at DC and peaks above -K[0] near the bandwidth
    (analysis.practice.noise).

    depth_rad_per_m : exact -K[0] [rad/m]; depth_deg_per_cm : exact, with pi
    pitch_deg_per_deg : -K[1] [-]; rate_deg_per_deg_s : -K[2] [s]
    """
    depth_rad_per_m: sp.Expr
    depth_deg_per_cm: sp.Expr
    pitch_deg_per_deg: sp.Expr
    rate_deg_per_deg_s: sp.Expr


def noise_gain(k_row: sp.Matrix) -> NoiseGain:
    k0, k1, k2 = (-k_row[0, i] for i in range(3))
    return NoiseGain(k0, k0 * 180 / sp.pi / 100, k1, k2)
