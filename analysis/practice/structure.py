"""Structural questions about the paper's statements: strict-feedback form (backstepping),
the form of (47) and (49) against Definition 3, and the fuzzy term of (56) read as the
theorem's matched uncertainty theta_u.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.linalg import expm


@dataclass(frozen=True)
class StrictFeedback:
    """z_i' = F_i(z_1..z_i) + G_i(z_1..z_i) z_{i+1} (i < n), z_n' = F_n(z) + G_n(z) u.

    ok : the triangular, affine structure holds; failure : the first reason it does not
    couplings : G_1..G_n in the original coordinates; nonzero : each G_i != 0 on the domain
    """
    ok: bool
    failure: str | None
    couplings: tuple[sp.Expr, ...]
    nonzero: tuple[bool, ...]


def strict_feedback(f, g, states, transform, inverse, domain: dict) -> StrictFeedback:
    """Whether x' = f + g u is strict-feedback in z = transform(x) (x = inverse(z)).

    f, g : sequences of n expressions; transform, inverse : sequences of n expressions
    (inverse in symbols z1..zn); domain : {state symbol: sympy Interval} on which each
    coupling G_i must not vanish.
    """
    n = len(states)
    z = sp.symbols(f"z1:{n + 1}", real=True)
    u = sp.Symbol("u", real=True)
    back = dict(zip(states, inverse))
    zdot = [sp.simplify(sum(sp.diff(t, x) * (fx + gx * u) for x, fx, gx in zip(states, f, g))
                        .subs(back)) for t in transform]
    couplings, nonzero = [], []
    for i, e in enumerate(zdot):
        nxt = u if i == n - 1 else z[i + 1]
        allowed = set(z[:i + 1]) | {nxt}
        extra = e.free_symbols - allowed
        if extra:
            return StrictFeedback(False, f"z{i + 1}' depends on {sorted(map(str, extra))}",
                                  tuple(couplings), tuple(nonzero))
        if sp.simplify(sp.diff(e, nxt, 2)) != 0:
            return StrictFeedback(False, f"z{i + 1}' is not affine in {nxt}", tuple(couplings),
                                  tuple(nonzero))
        coupling = sp.simplify(sp.diff(e, nxt).subs(dict(zip(z, transform))))
        couplings.append(coupling)
        free = [x for x in states if x in coupling.free_symbols]
        if not free:
            nonzero.append(coupling != 0)
        elif len(free) == 1:
            zeros = sp.solveset(coupling, free[0], domain.get(free[0], sp.S.Reals))
            nonzero.append(zeros == sp.S.EmptySet)
        else:
            nonzero.append(False)
    return StrictFeedback(all(nonzero), None if all(nonzero) else "a coupling vanishes",
                          tuple(couplings), tuple(nonzero))


@dataclass(frozen=True)
class ZeroStateResponse:
    """e1(t) of (34b) from x(t0) = 0 with theta = 0: (20b) in ||x(t0)|| would force e1 = 0.

    ebar0 : e_bar(t0) for x(t0) = 0; peak : max |e1| on the grid, at peak_time
    """
    ebar0: tuple[float, ...]
    peak: float
    peak_time: float


def zero_state_response(a_pvc, sigma: float, ref, t0: float = 0.0, t_max: float = 20.0,
                        dt: float = 1e-3) -> ZeroStateResponse:
    """|e1| along sigma e_bar' = A_pvc e_bar from x(t0) = 0 (xi = 0, so e_i = -y_t^{(i-1)}).

    ref : (amplitude, frequency) of y_t = A sin(w t). Propagator expm(A dt/sigma) applied
    repeatedly (rounding ~1e-16 per step, far below the peak reported).
    """
    a = np.asarray(a_pvc, dtype=float)
    amp, w = ref
    y = [amp * np.sin(w * t0), amp * w * np.cos(w * t0), -amp * w * w * np.sin(w * t0)]
    ebar = np.array([-y[i] * sigma**i for i in range(a.shape[0])])
    step = expm(a * dt / sigma)
    state, peak, when = ebar.copy(), 0.0, t0
    for k in range(1, int(round(t_max / dt)) + 1):
        state = step @ state
        if abs(state[0]) > peak:
            peak, when = abs(state[0]), t0 + k * dt
    return ZeroStateResponse(tuple(float(v) for v in ebar), float(peak), float(when))


@dataclass(frozen=True)
class FuzzyAsUncertainty:
    """(56)'s fuzzy term read as Theorem 4's matched uncertainty theta_u = k u_fuzzy.

    For the vehicle g = k q* (both along x3), so u_fuzzy enters exactly like theta_u with
    sup|theta_u| = |k| sup|u_fuzzy|. Then N1 = (sup|theta_d| + |k| U)^2 / 2 (23e) and
    r = sqrt(N1 / N2); N2 is unchanged (Phi_xi does not depend on the input's size).
    """
    theta_u_bound: float
    N1: float
    r: float
    N1_without: float
    r_without: float


def fuzzy_as_uncertainty(theta_d: float, theta_u: float, input_gain: float, u_bound: float,
                         n2: float) -> FuzzyAsUncertainty:
    if n2 <= 0:
        raise ValueError(f"N2 must be > 0 for the ball B_r to exist, got {n2!r}")
    tu = theta_u + abs(input_gain) * u_bound
    n1 = 0.5 * (theta_d + tu) ** 2
    n1_0 = 0.5 * (theta_d + theta_u) ** 2
    return FuzzyAsUncertainty(tu, n1, float(np.sqrt(n1 / n2)), n1_0, float(np.sqrt(n1_0 / n2)))
