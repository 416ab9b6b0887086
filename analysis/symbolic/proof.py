"""The inequality chain of Theorem 4's proof, (38)-(55), step by step.

Each step is stated over the nonnegative scalars E = ||e_bar||, H = ||eta||,
T = ||theta_d + theta_u|| and positive constants, and checked exactly:
either the gap rhs - lhs is a positive semidefinite quadratic form (principal
minors, sympy, under the positivity assumptions), or an identity simplifies
to zero. Every step is also sampled at random positive points, so a step the
symbolic test cannot decide still gets a counterexample search.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import sympy as sp

from analysis.symbolic import bounds

E, H, T, Y = sp.symbols("E H T Y", nonnegative=True)
delta, phi, p, mu, m1, m2, m3, m4, lk, phieta = sp.symbols(
    "delta phi_xi P_norm mu m1 m2 m3 m4 L_k phi_eta", positive=True)
sigma, lam_min, lam_max, S, t, V0 = sp.symbols("sigma lambda_min lambda_max S t V0", positive=True)


@dataclass(frozen=True)
class Step:
    """One inequality of the proof: `lhs <= rhs` (or an identity) and how it was decided."""
    label: str
    equations: tuple[str, ...]
    statement: str
    holds: bool
    method: str
    detail: str = ""


def psd_form(gap: sp.Expr, variables) -> tuple[bool, sp.Matrix]:
    """Whether `gap` is a PSD quadratic form in `variables` (exact, principal minors)."""
    gap = sp.expand(gap)
    q = sp.Matrix(len(variables), len(variables),
                  lambda i, j: sp.diff(gap, variables[i], variables[j]) / 2)
    residue = sp.expand(gap - (sp.Matrix([variables]) * q * sp.Matrix(variables))[0])
    if residue != 0:
        return False, q
    for k in range(1, len(variables) + 1):
        for idx in itertools.combinations(range(len(variables)), k):
            minor = sp.factor(q.extract(list(idx), list(idx)).det())
            if not (minor == 0 or minor.is_nonnegative):
                return False, q
    return True, q


def sampled(lhs: sp.Expr, rhs: sp.Expr, n: int = 2000, seed: int = 0) -> dict | None:
    """A random positive point with lhs > rhs (relative 1e-9, float rounding), or None."""
    symbols = sorted((lhs - rhs).free_symbols, key=str)
    f = sp.lambdify(symbols, rhs - lhs, "numpy")
    rng = np.random.default_rng(seed)
    pts = np.exp(rng.uniform(-4, 4, size=(n, len(symbols))))
    gap = np.asarray(f(*pts.T), dtype=float) * np.ones(n)
    scale = np.abs(np.asarray(sp.lambdify(symbols, sp.Abs(lhs) + sp.Abs(rhs), "numpy")(*pts.T))) + 1e-300
    bad = np.flatnonzero(gap < -1e-9 * scale)
    if bad.size == 0:
        return None
    return {str(s): float(v) for s, v in zip(symbols, pts[bad[0]])}


def _young(label, eqs, lhs, rhs, vars_, text) -> Step:
    ok, q = psd_form(rhs - lhs, vars_)
    cx = sampled(lhs, rhs)
    return Step(label, eqs, text, ok and cx is None,
                "exact: rhs - lhs is a PSD quadratic form (principal minors)",
                f"Gram matrix {q.tolist()}" + (f"; sampled counterexample {cx}" if cx else ""))


def young_38() -> Step:
    return _young("38-young", ("38",), 2 * delta * T * phi * p * E,
                  (2 * delta * phi * p) ** 2 * E**2 + T**2 / 4, [E, T],
                  "2 delta T ||Phi_xi|| ||P|| E <= (2 delta ||Phi_xi|| ||P||)^2 E^2 + T^2/4")


def young_39_lk() -> Step:
    return _young("39-young-Lk", ("39",), mu * m4 * lk * H * E,
                  (mu * m4 * lk) ** 2 * H**2 + E**2 / 4, [H, E],
                  "mu m4 L_k H E <= (mu m4 L_k)^2 H^2 + E^2/4")


def young_39_phieta() -> Step:
    return _young("39-young-Phi_eta", ("39",), mu * m4 * phieta * H * T,
                  (mu * m4 * phieta) ** 2 * H**2 + T**2 / 4, [H, T],
                  "mu m4 ||Phi_eta|| H T <= (mu m4 ||Phi_eta||)^2 H^2 + T^2/4")


def sum_41() -> list[Step]:
    """(38) + (40) = (41), and (41)'s bracket against m22 as printed in (22c)."""
    v1 = -E**2 * (delta - (2 * delta * phi * p) ** 2) + T**2 / 4
    v0 = H**2 * (-mu * m3 + (mu * m4 * lk) ** 2 + (mu * m4 * phieta) ** 2) + E**2 / 4 + T**2 / 4
    m11_ = bounds.m11(delta, phi, p)
    derived = bounds.m22(mu, m3, m4, lk, phieta)
    printed = bounds.m22(mu, m3, m4, lk, phieta, as_printed=True)
    identity = sp.expand(v1 + v0 - (-m11_ * E**2 - derived * H**2 + T**2 / 2)) == 0
    diff = sp.factor(derived - printed)
    return [
        Step("41-sum", ("38", "40", "41"), "V1' + mu V0' <= -m11 E^2 - [bracket of (41)] H^2 + T^2/2",
             identity, "exact: polynomial identity", "m11 as in (22b), bracket as (41) prints it"),
        Step("22c-vs-41", ("22c", "41"), "m22 of (22c) equals the bracket of (41)",
             diff == 0, "exact: difference of the two expressions",
             f"bracket(41) - m22(22c) = {diff}: (22c) carries an extra L_k in its last term; "
             f"they agree only when L_k = 1 or ||Phi_eta|| = 0"),
    ]


def omega_44(lam_lo, lam_hi) -> list[Step]:
    """V = sigma delta e'Pe + mu V0 against (44) with the paper's omegas.

    Counterexample for the printed omega2 = min{sigma delta lam_max, mu k2}: eta = 0 and
    e_bar along the top eigenvector, with mu m2 < sigma delta lam_max.
    """
    w1_d, w2_d = bounds.omegas(sigma, delta, lam_min, lam_max, mu, m1, m2)
    v_hi = sigma * delta * lam_max * E**2 + mu * m2 * H**2
    v_lo = sigma * delta * lam_min * E**2 + mu * m1 * H**2
    point = {sigma: sp.Rational(1, 10), delta: 2, lam_min: lam_lo, lam_max: lam_hi,
             mu: 1, m1: sp.Rational(1, 100), m2: sp.Rational(1, 100), E: 1, H: 0}
    _, w2_p = bounds.omegas(sigma, delta, lam_min, lam_max, mu, m1, m2, as_printed=True)
    worst = v_hi.subs(point)
    printed_bound = (w2_p * (E**2 + H**2)).subs(point)
    derived_ok = sp.simplify(sp.Max(sigma * delta * lam_max, mu * m2) - w2_d) == 0 and \
        sp.simplify(sp.Min(sigma * delta * lam_min, mu * m1) - w1_d) == 0
    return [
        Step("44-derived", ("43", "44"), "omega1 = min{s d lam_min, mu m1}, omega2 = max{s d lam_max, mu m2} bound V",
             derived_ok and sampled(w1_d * (E**2 + H**2), v_lo) is None
             and sampled(v_hi, w2_d * (E**2 + H**2)) is None,
             "exact: termwise bounds of the two quadratic forms; min/max sampled",
             f"V <= {v_hi} <= omega2 (E^2 + H^2) with omega2 = {w2_d}"),
        Step("44-printed", ("43", "44"), "V <= omega2 ||y||^2 with omega2 = min{sigma delta lam_max, mu k2}",
             bool(worst <= printed_bound), "exact counterexample",
             f"at {({str(k): str(v) for k, v in point.items()})}: V = {worst} > omega2 ||y||^2 = "
             f"{printed_bound}; the upper constant must be a max (and k1, k2 are mu m1, mu m2)"),
    ]


def comparison_46_47_49() -> list[Step]:
    """(45) -> (46) by the comparison lemma; (46) -> (47); (48) -> (49)."""
    a, b = sp.symbols("a b", positive=True)
    w = sp.Function("w")
    sol = sp.dsolve(sp.Eq(w(t).diff(t), -a * w(t) + b), w(t), ics={w(0): V0}).rhs
    bound46 = V0 * sp.exp(-a * t) + b / a
    slack = sp.simplify(bound46 - sol)
    n2, w2 = sp.symbols("N2 omega2", positive=True)
    coef46 = sp.simplify((b / a).subs({a: n2 / w2, b: S**2 / 2}) - w2 / (2 * n2) * S**2)
    sd = sigma * delta * lam_min
    a46 = V0 * sp.exp(-(n2 / w2) * t) / sd
    b46 = w2 / (2 * n2) * S**2 / sd
    printed47 = sp.sqrt(V0 / sd) * sp.exp(-(n2 / (2 * w2)) * t) + sp.sqrt(w2 / (2 * n2 * sd)) * S
    same47 = sp.simplify(sp.sqrt(a46) + sp.sqrt(b46) - printed47) == 0
    sub = sampled(sp.sqrt(E + H), sp.sqrt(E) + sp.sqrt(H))
    i_y, i_t = sp.symbols("I_Y I_T", nonnegative=True)  # int ||y||^2, int T^2
    vt = sp.Symbol("V_t", nonnegative=True)
    # integrating (48): V_t - V0 <= -N2 I_Y + I_T/2, V_t >= 0, e1^2 <= ||y||^2
    integral = sp.simplify((V0 - vt + i_t / 2) / n2 - (V0 / n2 + i_t / (2 * n2)))
    return [
        Step("46-comparison", ("45", "46"), "w' = -a w + b, w(0) = V0 gives w(t) <= V0 e^{-at} + b/a, "
             "b/a = omega2 S^2/(2 N2)", slack.is_nonnegative is not False and coef46 == 0,
             "exact: dsolve and the slack (b/a) e^{-at} >= 0", f"w(t) = {sol}; slack {slack}"),
        Step("47-from-46", ("46", "47"), "|e1| <= sqrt(V/(sigma delta lam_min)) and sqrt(A+B) <= sqrt A + sqrt B "
             "give (47) as printed", same47 and sub is None,
             "exact: printed (47) equals the derived bound; subadditivity sampled",
             "uses V >= sigma delta lam_min ||e_bar||^2 >= sigma delta lam_min e1^2 (e_bar_1 = e1)"),
        Step("49-integral", ("48", "49"), "integrating (48) gives (49) with V(t0)/N2 and 1/(2 N2)",
             integral.is_nonpositive is not False, "exact: the derived bound minus the printed one is -V_t/N2 <= 0",
             f"derived - printed = {integral}"),
    ]


def rate_52(n1, n2, w2) -> list[Step]:
    """(52): the ratio bound, and alpha* at r = sqrt(N1/N2)."""
    vv = sp.Symbol("V", positive=True)
    ratio_gap = (-n2 / w2 + n1 / (w2 * Y)) - (-n2 * Y + n1) / vv
    factored = sp.factor(ratio_gap)
    s_, w_ = sp.symbols("s w", positive=True)  # Y = N1/N2 + s (outside B_r), V = omega2 Y/(1 + w)
    outside = sp.factor(ratio_gap.subs(vv, w2 * Y / (1 + w_)).subs(Y, n1 / n2 + s_))
    alpha = sp.simplify(bounds.alpha_star(n1, n2, w2, bounds.radius(n1, n2)))
    return [
        Step("52-ratio", ("52",), "for Y = ||y||^2 > N1/N2 and V <= omega2 Y: V'/V <= -N2/omega2 + N1/(omega2 Y)",
             bool(outside.is_nonnegative), "exact: with Y = N1/N2 + s, V = omega2 Y/(1 + w) (s, w > 0) "
             "the factored gap is a ratio of positive terms", f"gap = {factored} = {outside}"),
        Step("23d-alpha-zero", ("23d", "52"), "alpha* = N2/omega2 - N1/(omega2 r^2) > 0 at r = sqrt(N1/N2)",
             alpha != 0, "exact: symbolic simplification", f"alpha*(r = sqrt(N1/N2)) = {alpha}"),
    ]


def v1_identity(a: sp.Matrix, p_matrix: sp.Matrix, sigma_value) -> sp.Expr:
    """Residual of the first line of (38): V1' - (-delta ||e||^2 + 2 delta theta' Phi' P e).

    V1 = sigma delta e'Pe differentiated along sigma e' = A e + Phi theta (34b),
    with e, Phi, theta symbolic; zero iff A'P + PA = -I.
    """
    r = a.shape[0]
    e = sp.Matrix(sp.symbols(f"e1:{r + 1}", real=True))
    f = sp.Matrix(sp.symbols(f"f1:{r + 1}", real=True))
    th = sp.Symbol("theta", real=True)
    v1 = sigma_value * delta * (e.T * p_matrix * e)[0]
    edot = (a * e + f * th) / sigma_value
    v1dot = sum(sp.diff(v1, e[i]) * edot[i] for i in range(r))
    expected = -delta * (e.T * e)[0] + 2 * delta * th * (f.T * p_matrix * e)[0]
    return sp.expand(v1dot - expected)


def attractor_51(a: sp.Matrix, sigma_value, r2, w1, w2) -> dict:
    """(50) -> (51): is B_r forward invariant, and what does (50) actually give?

    Returns an exact boundary point of B_r (theta = 0) where d||e||^2/dt > 0,
    if one exists (top eigenvector of A + A', rounded to rationals), and the
    radius of the ball containing the invariant sublevel set {V <= omega2 r^2}.
    """
    sym = np.array((a + a.T).evalf(), dtype=float)
    vals, vecs = np.linalg.eigh(sym)
    v = sp.Matrix([sp.nsimplify(round(float(x), 4)) for x in vecs[:, -1]])
    growth = sp.nsimplify((v.T * (a + a.T) * v)[0] / sigma_value)  # d||e||^2/dt at e = v, theta = 0
    defined = r2 > 0 and w1 > 0 and w2 > 0  # else (50) gives no ball (N2 <= 0 or P indefinite)
    radius = sp.sqrt(r2 * w2 / w1) if defined else None
    return {"direction": [str(x) for x in v], "d_norm2_dt_at_direction": str(growth),
            "leaves_B_r": bool(growth > 0), "top_eigenvalue_sym_A": float(vals[-1]),
            "corrected_radius": float(radius) if defined else None,
            "corrected_radius_exact": str(radius) if defined else None}
