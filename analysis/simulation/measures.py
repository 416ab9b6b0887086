"""Theorem 4's dynamic bounds evaluated on simulated trajectories of the vehicle.

Eq. (41): dV/dt <= -N2 ||e_bar||^2 + (1/2) theta^2       (pointwise, every sample)
Eq. (46): V(t) <= V(0) e^{-(N2/w2) t} + w2/(2 N2) S(t)^2  (S(t) = sup_{s<=t} |theta|)
Eq. (47): |e1(t)| <= sqrt(V0/(s d lmin)) e^{-(N2/2w2) t} + sqrt(w2/(2 N2 s d lmin)) S(t)
Eq. (49): int e1^2 <= V0/N2 + (1/(2 N2)) int theta^2
Eqs. (50)-(51): B_r, r = sqrt(N1/N2), a final attractor of e_bar (no eta: n = r).
Eq. (55): ||e_bar(t)|| <= sqrt(w2/w1) ||e_bar(0)|| e^{-alpha* t/2} while outside B_r.

Each check returns a ratio (observed / bound; <= 1 means the bound holds), so
the same numbers give the verdict and the tightness. For the vehicle the
normal-form state is e_bar alone, so y_total = e_bar (42).

Tolerance: a simulated e_bar differs from the exact one by at most STATE_TOL, so
each bound is granted the slack that error can produce (added to the bound);
without it, states at the integrator's noise floor (|e1| ~ 1e-10 once the
transient has died out) would "violate" bounds that decay to 1e-20.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis.symbolic import bounds
from analysis.symbolic.constants import resolve_delta, vehicle_constants
from analysis.params import Params
from analysis.simulation import _kernel as K
from analysis.simulation.core import STATE_TOL, Batch
from analysis.simulation.trajectories import Trajectories


@dataclass(frozen=True)
class BoundConstants:
    """One reading of the constants of (41)-(55); arrays of shape (B,).

    P : (3, 3) the P_pd in V (37); N2 = m11 (22a) (no zero dynamics for the vehicle);
    omega1 = sigma delta lam_min, omega2 = sigma delta lam_max (43)-(44);
    N1 = (1/2) D^2 (23e) with D the declared sup |theta|; r = sqrt(N1/N2).
    """
    label: str
    P: np.ndarray
    sigma: np.ndarray
    delta: np.ndarray
    lam_min: float
    lam_max: float
    N2: np.ndarray
    N1: np.ndarray
    alpha_star: np.ndarray

    @property
    def omega1(self) -> np.ndarray:
        return self.sigma * self.delta * self.lam_min

    @property
    def omega2(self) -> np.ndarray:
        return self.sigma * self.delta * self.lam_max

    @property
    def r(self) -> np.ndarray:
        return np.sqrt(self.N1 / self.N2)

    def repeat(self, size: int) -> "BoundConstants":
        """The constants of a one-trajectory reading repeated for `size` trajectories."""
        rep = lambda a: np.repeat(np.asarray(a)[:1], size)  # noqa: E731
        return BoundConstants(self.label, self.P, rep(self.sigma), rep(self.delta), self.lam_min,
                              self.lam_max, rep(self.N2), rep(self.N1), rep(self.alpha_star))


def constants(params: Params, sigma, bound, *, P=None, N2=None, delta=None,
              label: str = "suite", vc=None) -> BoundConstants:
    """The constants for per-trajectory sigma (B,) and disturbance bound D (B,).

    P : sympy Matrix or None (the exact solution of (16) from analysis.symbolic.constants);
    N2 : a number to use instead of m11 (e.g. the printed 1.75), or None;
    delta : a number or a rule of params.proof.delta (default params.proof.delta),
    resolved per sigma. ||Phi_xi|| is sup over the domain = |c| sigma^3 (|cos x2| <= 1,
    attained at x2 = 0), the value analysis.symbolic.constants finds for the paper's sigma.
    vc : vehicle_constants(params, P=P) if already computed (it is exact and symbolic, the
    slow part), else computed here.
    """
    import sympy as sp
    vc = vehicle_constants(params, P=P) if vc is None else vc
    sigma = np.atleast_1d(np.asarray(sigma, float))
    bound = np.broadcast_to(np.asarray(bound, float), sigma.shape)
    rule = params.proof.delta if delta is None else delta
    c = abs(params.model.depth_coef)
    unique, inverse = np.unique(sigma, return_inverse=True)
    deltas, n2s = [], []
    for s in unique:
        phi = c * s**3
        d, _ = resolve_delta(rule, sp.Float(phi), sp.Float(vc.p_norm))
        deltas.append(float(d))
        n2s.append(float(bounds.m11(float(d), phi, vc.p_norm)) if N2 is None else float(N2))
    n1 = 0.5 * bound**2
    n2 = np.array(n2s)[inverse]
    delta_arr = np.array(deltas)[inverse]
    w2 = sigma * delta_arr * vc.lam_max
    r2 = n1 / n2
    alpha = np.where(r2 > 0, n2 / w2 - n1 / (w2 * np.where(r2 > 0, r2, 1.0)), n2 / w2)
    return BoundConstants(label, np.array(vc.P.evalf(), dtype=float), sigma, delta_arr,
                          vc.lam_min, vc.lam_max, n2, n1, alpha)


def initial_ebar(b: Batch) -> np.ndarray:
    """e_bar(0) of (11) from the batch's initial states, shape (B, 3)."""
    c = b.model[:, 0]
    amp, w, s = b.ref[:, 0], b.ref[:, 1], b.sigma
    x1, x2, x3 = b.x0.T
    e = np.column_stack([x1, -c * np.sin(x2) - amp * w, -c * x3 * np.cos(x2)])
    return e * np.column_stack([np.ones_like(s), s, s**2])


def initial_v(b: Batch, k: BoundConstants) -> np.ndarray:
    """V(0) = sigma delta e_bar(0)^T P e_bar(0) (37), shape (B,)."""
    e = initial_ebar(b)
    return k.sigma * k.delta * np.einsum("bi,ij,bj->b", e, k.P, e)


def envelope_47(b: Batch, k: BoundConstants) -> np.ndarray:
    """Rows (a, b, c, STATE_TOL) of (47) for the kernel's envelope monitor, shape (B, 4)."""
    sdl = k.sigma * k.delta * k.lam_min
    return np.column_stack([np.sqrt(initial_v(b, k) / sdl), k.N2 / (2 * k.omega2),
                            np.sqrt(k.omega2 / (2 * k.N2 * sdl)),
                            np.full(b.size, STATE_TOL)])


def lyapunov_rows(k: BoundConstants) -> np.ndarray:
    """One reading's rows for the kernel's (41), (46), (55) monitors, shape (B, N_LY):
    the entries of P, sigma delta, N2, omega2, sqrt(omega2/omega1), alpha*, r."""
    P = np.asarray(k.P, float)
    n = len(k.N2)
    rows = np.empty((n, K.N_LY))
    for col, (i, j) in zip((K.LY_P00, K.LY_P01, K.LY_P02, K.LY_P11, K.LY_P12, K.LY_P22),
                           ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))):
        rows[:, col] = P[i, j]
    rows[:, K.LY_SD] = k.sigma * k.delta
    rows[:, K.LY_N2] = k.N2
    rows[:, K.LY_W2] = k.omega2
    rows[:, K.LY_GROWTH55] = np.sqrt(k.omega2 / k.omega1)
    rows[:, K.LY_ALPHA] = k.alpha_star
    rows[:, K.LY_R] = k.r
    return rows


def ratio_49(tr: Trajectories, k: BoundConstants) -> np.ndarray:
    """int e1^2 / (V0/N2 + int theta^2 / (2 N2)) over [0, t_exit], shape (B,)."""
    v0 = initial_v(tr.batch, k)
    lhs, t = tr.integrals[:, 0], tr.t_exit
    slack = 2 * np.sqrt(lhs * t) * STATE_TOL + t * STATE_TOL**2  # (sqrt(lhs) + sqrt(t) tol)^2 - lhs
    return lhs / (v0 / k.N2 + tr.integrals[:, 1] / (2 * k.N2) + slack)


def _running_sup(tr: Trajectories) -> np.ndarray:
    return np.maximum.accumulate(np.abs(tr.theta), axis=1)


def ratio_46(tr: Trajectories, k: BoundConstants) -> np.ndarray:
    """max over valid samples of V(t) / ((46)'s right side), shape (B,)."""
    v, _ = tr.lyapunov(k.P, k.delta)
    v0 = v[:, :1]
    rhs = (v0 * np.exp(-(k.N2 / k.omega2)[:, None] * tr.times)
           + (k.omega2 / (2 * k.N2))[:, None] * _running_sup(tr) ** 2)
    slack = 2 * np.sqrt(k.omega2[:, None] * v) * STATE_TOL + k.omega2[:, None] * STATE_TOL**2
    return np.where(tr.valid, v / (rhs + slack), 0.0).max(axis=1)


def excess_41(tr: Trajectories, k: BoundConstants) -> tuple[np.ndarray, np.ndarray]:
    """(max_t [dV/dt - rhs(41)], scale) on valid samples, each shape (B,).

    scale = max_t (|dV/dt| + |rhs|) puts the excess against the size of the terms:
    V and dV/dt are evaluated in floating point, so an excess below ~1e-12 * scale
    is rounding, not a violation.
    """
    _, vdot = tr.lyapunov(k.P, k.delta)
    e2 = np.sum(tr.ebar() ** 2, axis=-1)
    rhs = -k.N2[:, None] * e2 + 0.5 * tr.theta**2
    gap = np.where(tr.valid, vdot - rhs, -np.inf).max(axis=1)
    scale = np.where(tr.valid, np.abs(vdot) + np.abs(rhs), 0.0).max(axis=1)
    return gap, scale


def ratio_55(tr: Trajectories, k: BoundConstants, alpha=None) -> np.ndarray:
    """max over valid samples outside B_r (before first entry) of ||e_bar(t)|| / (55), (B,)."""
    alpha = k.alpha_star if alpha is None else np.broadcast_to(alpha, k.N2.shape)
    norm = np.linalg.norm(tr.ebar(), axis=-1)
    outside = np.logical_and.accumulate(norm > k.r[:, None], axis=1) & tr.valid
    bound = (np.sqrt(k.omega2 / k.omega1) * norm[:, 0])[:, None] * \
        np.exp(-0.5 * alpha[:, None] * tr.times)
    return np.where(outside, norm / (bound + STATE_TOL), 0.0).max(axis=1)


def entry_time(tr: Trajectories, radius) -> np.ndarray:
    """First sample time with ||e_bar|| <= radius (-1 if never), shape (B,)."""
    inside = (np.linalg.norm(tr.ebar(), axis=-1) <= np.broadcast_to(radius, (tr.batch.size,))
              [:, None]) & tr.valid
    first = np.argmax(inside, axis=1)
    return np.where(inside.any(axis=1), tr.times[first], -1.0)


@dataclass(frozen=True)
class Summary:
    """Per-trajectory results, arrays of shape (B,) or (B, J) for J readings.

    ratio_* are observed / bound (<= 1: the bound holds); excess_41 is
    max_t (dV/dt - rhs(41)) with scale_41 the size of the terms.
    """
    labels: tuple[str, ...]
    x0: np.ndarray
    reason: np.ndarray
    t_exit: np.ndarray
    ebar0: np.ndarray
    radius: np.ndarray
    ratio_47: np.ndarray
    ratio_49: np.ndarray
    ratio_46: np.ndarray
    excess_41: np.ndarray
    scale_41: np.ndarray
    ratio_55: np.ndarray
    tail_ebar: np.ndarray
    tail_e1: np.ndarray
    max_u: np.ndarray
    sup_theta: np.ndarray
    max_x2: np.ndarray

    @property
    def completed(self) -> np.ndarray:
        return self.reason == 0

    @property
    def starts_outside_ball(self) -> np.ndarray:
        """||e_bar(0)|| > r of the suite's reading: the starts (55) speaks of."""
        return self.ebar0 > self.radius[:, 0]

    @property
    def relative_41(self) -> np.ndarray:
        """excess_41 relative to the size of its terms (> 0: a violation of (41))."""
        return self.excess_41 / np.maximum(self.scale_41, 1e-300)

    @staticmethod
    def concatenate(parts) -> "Summary":
        parts = list(parts)
        fields = Summary.__dataclass_fields__
        return Summary(parts[0].labels, *(np.concatenate([getattr(p, f) for p in parts])
                                          for f in fields if f != "labels"))


def summarise(tr: Trajectories, readings) -> Summary:
    """Every dynamic check on one simulated batch (readings as in the envelopes).

    (41), (46), (55) come from the kernel's monitors when the batch carries the readings'
    `lyapunov_rows` (scenarios.with_envelopes), else from the saved samples (ratio_46,
    excess_41, ratio_55 on the numpy path, which the tests keep as the oracle)."""
    stack = lambda f: np.stack([f(k) for k in readings], axis=1)  # noqa: E731
    common = dict(
        labels=tuple(k.label for k in readings), x0=tr.batch.x0, reason=tr.reason,
        t_exit=tr.t_exit, ebar0=np.linalg.norm(initial_ebar(tr.batch), axis=1),
        radius=stack(lambda k: k.r), ratio_47=tr.envelope_ratio,
        ratio_49=stack(lambda k: ratio_49(tr, k)), tail_ebar=tr.monitor("tail_max_ebar"),
        tail_e1=tr.monitor("tail_max_abs_e1"), max_u=tr.monitor("max_abs_u"),
        sup_theta=tr.monitor("sup_theta"), max_x2=tr.monitor("max_abs_x2"))
    lo = tr.lyapunov_monitors
    if lo.shape[1] == len(readings):
        return Summary(ratio_46=lo[:, :, K.LO_46].copy(), excess_41=lo[:, :, K.LO_41].copy(),
                       scale_41=lo[:, :, K.LO_41_SCALE].copy(), ratio_55=lo[:, :, K.LO_55].copy(),
                       **common)
    ex = [excess_41(tr, k) for k in readings]
    return Summary(ratio_46=stack(lambda k: ratio_46(tr, k)),
                   excess_41=np.stack([e for e, _ in ex], axis=1),
                   scale_41=np.stack([s for _, s in ex], axis=1),
                   ratio_55=stack(lambda k: ratio_55(tr, k)), **common)
