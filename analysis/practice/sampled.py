"""The linearised loop under a zero-order-hold controller at period Ts.

The plant x' = A x + B u is discretised exactly (the matrix exponential of the augmented
matrix; the re-check goes through scipy's `cont2discrete` with method "zoh"): x[n+1] = Phi x[n] + Gamma u[n], u[n] = -K x[n]. The
sampled loop is stable iff the spectral radius of Phi - Gamma K is below 1. The critical
period is the first Ts at which it reaches 1: located on a geometric scan, then bisected.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

# Bisection stops when the bracket is narrower than REL_TOL * Ts: the spectral radius of a
# 3x3 matrix is computed to ~1e-14 and crosses 1 with slope ~|pole| (order 1-10 per s),
# so 1e-9 is far above rounding and far below any digit reported.
REL_TOL = 1e-9
# The re-check brackets the crossing by +-CHECK_MARGIN relatively: a crossing that is not
# transversal (a pole touching the unit circle and returning) would show up there.
CHECK_MARGIN = 1e-3


# Above this condition number of A's eigenvectors the modal formula below loses more than
# ~1e-8 of accuracy; the augmented matrix exponential is used instead.
MODAL_COND = 1e8


def _zoh(a: np.ndarray, b: np.ndarray, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma) of the exact ZOH discretisation. Diagonalisable A (distinct eigenvalues):
    Phi = V e^{L ts} V^-1, Gamma = V diag(ts phi1(l ts)) V^-1 B with phi1(z) = (e^z - 1)/z;
    otherwise expm of the augmented matrix [[A, B], [0, 0]] ts."""
    w, v = np.linalg.eig(a)
    if np.linalg.cond(v) < MODAL_COND:
        vi = np.linalg.inv(v)
        z = w * ts
        small = np.abs(z) < 1e-8
        phi1 = np.where(small, 1 + z / 2, np.expm1(np.where(small, 1.0, z)) / np.where(small, 1.0, z))
        return ((v * np.exp(z)) @ vi).real, ((v * (ts * phi1)) @ (vi @ b)).real
    n = a.shape[0]
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n], aug[:n, n:] = a, b
    e = expm(aug * ts)
    return e[:n, :n], e[:n, n:]


def spectral_radius(a: np.ndarray, b: np.ndarray, k: np.ndarray, ts: float) -> float:
    """max |eig(Phi - Gamma K)| for the ZOH discretisation at period ts."""
    phi, gamma = _zoh(a, b, ts)
    return float(np.max(np.abs(np.linalg.eigvals(phi - gamma @ k))))


def spectral_radius_scipy(a: np.ndarray, b: np.ndarray, k: np.ndarray, ts: float) -> float:
    """The same through scipy.signal.cont2discrete (the re-check's independent route;
    imported here: scipy.signal costs about a second to import, which every command that
    imports analysis.practice would pay)."""
    from scipy.signal import cont2discrete
    phi, gamma, *_ = cont2discrete((a, b, np.eye(a.shape[0]), np.zeros((a.shape[0], 1))), ts,
                                   method="zoh")
    return float(np.max(np.abs(np.linalg.eigvals(phi - gamma @ k))))


@dataclass(frozen=True)
class CriticalPeriod:
    """The smallest Ts > 0 at which the sampled loop loses stability (None: none up to ts_max).

    bracket : (lo, hi) with radius(lo) < 1 <= radius(hi), hi - lo <= REL_TOL hi
    radius_below, radius_above : the spectral radius at (1 - CHECK_MARGIN) Ts and
        (1 + CHECK_MARGIN) Ts by cont2discrete (the re-check: below 1, then above 1)
    scan : the geometric grid (ts, radius) that located the crossing
    """
    ts: float | None
    bracket: tuple[float, float] | None
    radius_below: float | None
    radius_above: float | None
    scan: tuple[tuple[float, float], ...]

    @property
    def verified(self) -> bool:
        return self.ts is not None and self.radius_below < 1.0 < self.radius_above


def critical_period(a, b, k, *, ts_min: float = 1e-4, ts_max: float = 10.0,
                    points: int = 120) -> CriticalPeriod:
    """First loss of stability in Ts on [ts_min, ts_max] (geometric scan of `points`)."""
    a, b, k = (np.asarray(v, dtype=float) for v in (a, b, k))
    b = b.reshape(-1, 1)
    k = k.reshape(1, -1)
    grid = np.geomspace(ts_min, ts_max, points)
    radii = [spectral_radius(a, b, k, t) for t in grid]
    scan = tuple((float(t), float(r)) for t, r in zip(grid, radii))
    if radii[0] >= 1.0:
        return CriticalPeriod(None, None, None, None, scan)
    bad = [i for i, r in enumerate(radii) if r >= 1.0]
    if not bad:
        return CriticalPeriod(None, None, None, None, scan)
    lo, hi = float(grid[bad[0] - 1]), float(grid[bad[0]])
    while hi - lo > REL_TOL * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if spectral_radius(a, b, k, mid) < 1.0 else (lo, mid)
    ts = 0.5 * (lo + hi)
    return CriticalPeriod(ts, (lo, hi), spectral_radius_scipy(a, b, k, ts * (1 - CHECK_MARGIN)),
                          spectral_radius_scipy(a, b, k, ts * (1 + CHECK_MARGIN)), scan)
