"""The nominal closed loop in error coordinates, solved in closed form.

Where u_d != 0 the closed loop is exactly the linear system (34b); with
theta = 0, e_bar(t) = expm(A_pvc t / sigma) e_bar(0). Along it the normal-form
coordinate xi2 = y_t' + e2 must stay inside the image |xi2| < c of Phi
(c = depth coefficient, since xi2 = -c sin x2). A linear solution that
crosses |xi2| = c therefore proves the true solution leaves the domain
(x2 reaches +-pi/2, where u is undefined) before that time.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm


@dataclass(frozen=True)
class LinearExit:
    """First time t with |xi2(t)| >= c on the grid, or None; the peak of |xi2| on [0, t_max]."""
    time: float | None
    peak_xi2: float
    peak_time: float


BLOCK = 64   # grid steps per matrix product in `_propagate`


def _propagate(step: np.ndarray, x0: np.ndarray, n: int) -> np.ndarray:
    """Rows x0, step x0, ..., step^(n-1) x0, shape (n, d): BLOCK rows at a time, each block
    one product with the precomputed step^0 .. step^(BLOCK-1) applied to the block's first
    row (a few hundred products for a 30 s grid instead of one per grid step). Against the
    exact solution expm(A t / sigma) x0 the error is dominated by the rounding of `step`
    itself, raised to the k-th power (about k * 1e-16 at row k), as with one product per
    step (tests/unit/test_proof_steps.py compares both with mpmath)."""
    d = len(x0)
    powers = np.empty((BLOCK, d, d))
    powers[0] = np.eye(d)
    for j in range(1, BLOCK):
        powers[j] = step @ powers[j - 1]
    out = np.empty((n, d))
    x = np.asarray(x0, float)
    for q in range(0, n, BLOCK):
        m = min(BLOCK, n - q)
        out[q:q + m] = powers[:m] @ x
        x = step @ out[q + m - 1]
    return out


def xi2_path(a: np.ndarray, sigma: float, e0: np.ndarray, ref_amp: float, ref_freq: float,
             times: np.ndarray) -> np.ndarray:
    """xi2(t) = y_t'(t) + e2(t) for e_bar(0) = diag(1, sigma, sigma^2) e0 on the uniform grid
    `times` (from 0); shape (len(times),)."""
    scale = sigma ** np.arange(len(e0))
    step = expm(a * (times[1] - times[0]) / sigma)
    e2 = _propagate(step, scale * e0, len(times))[:, 1] / sigma
    return ref_amp * ref_freq * np.cos(ref_freq * times) + e2


def _affine(a, sigma, ref_amp, ref_freq, t_max, dt):
    """(b, phi) on the grid of step dt over [0, t_max]: xi2(t; z0) = b(t) + z0 phi(t) for
    the level start e1(0) = z0."""
    a = np.asarray(a, float)
    times = np.arange(0.0, t_max + dt / 2, dt)
    b = xi2_path(a, sigma, np.array([0.0, -ref_amp * ref_freq, 0.0]), ref_amp, ref_freq, times)
    phi = xi2_path(a, sigma, np.array([1.0, 0.0, 0.0]), 0.0, ref_freq, times)
    return b, phi


def first_exit(a, sigma, e0, ref_amp, ref_freq, c, t_max=30.0, dt=1e-3) -> LinearExit:
    """First grid time where the linear solution demands |xi2| >= c.

    The propagator is expm(A dt/sigma) raised to the grid index (`_propagate`): its
    rounding error is about 1e-16 per product, far below the margins reported.
    """
    times = np.arange(0.0, t_max + dt / 2, dt)
    xi2 = np.abs(xi2_path(np.asarray(a, float), sigma, np.asarray(e0, float), ref_amp, ref_freq, times))
    k = int(np.argmax(xi2))
    hit = np.flatnonzero(xi2 >= c)
    return LinearExit(time=float(times[hit[0]]) if hit.size else None,
                      peak_xi2=float(xi2[k]), peak_time=float(times[k]))


def linear_start_set(a, sigma, ref_amp, ref_freq, c, span=2.0, points=201, tol=1e-6,
                     t_max=30.0, dt=1e-3):
    """The level-start depth errors z0 in [-span, span] whose linear closed loop (34b),
    theta = 0, keeps |xi2| < c at every grid time on [0, t_max]: an
    analysis.startset.StartSet.

    xi2(t; z0) = b(t) + z0 phi(t) is affine in z0, so for each t the allowed z0 form an
    interval and the set is their intersection: one interval, possibly empty and possibly
    not containing 0 (a fast reference). It is found by the same scan and bisection as
    every other start set; `linear_interval` gives the intersection in closed form on
    the grid, which the scan must reproduce."""
    from analysis.startset import start_set
    b, phi = _affine(a, sigma, ref_amp, ref_freq, t_max, dt)

    def ok(z):
        z = np.atleast_1d(np.asarray(z, float))
        out = np.empty(len(z), bool)
        for i in range(0, len(z), 32):   # 32 starts x the grid per block: ~8 MB
            out[i:i + 32] = np.abs(b[None, :] + z[i:i + 32, None] * phi[None, :]).max(axis=1) < c
        return out
    return start_set(ok, -span, span, points, tol, unit="m",
                     notes=(f"linear (34b), theta = 0, grid dt = {dt:g} s on [0, {t_max:g}] s",))


def linear_interval(a, sigma, ref_amp, ref_freq, c, t_max=30.0, dt=1e-3):
    """(lo, hi) of {z0 : |b(t) + z0 phi(t)| < c on the grid} in closed form, or None if empty
    (the intersection over t of the intervals of z0 allowed at t)."""
    b, phi = _affine(a, sigma, ref_amp, ref_freq, t_max, dt)
    flat = np.abs(phi) <= 1e-300
    if np.any(np.abs(b[flat]) >= c):
        return None
    p, q = phi[~flat], b[~flat]
    ends = np.stack([(-c - q) / p, (c - q) / p])
    lo, hi = float(ends.min(axis=0).max()), float(ends.max(axis=0).min())
    return (lo, hi) if lo < hi else None


def depth_threshold(a, sigma, ref_amp, ref_freq, c, t_max=30.0, dt=1e-3) -> float | None:
    """Smallest initial depth offset z0 > 0 (level, no pitch rate) whose linear
    closed loop demands |xi2| >= c on the grid, or None if none does.

    xi2(t; z0) = b(t) + z0 phi(t) is affine in z0, so the threshold is the
    smallest positive root of |b + z0 phi| = c over the grid times.
    """
    b, phi = _affine(a, sigma, ref_amp, ref_freq, t_max, dt)
    with np.errstate(divide="ignore", invalid="ignore"):
        roots = np.concatenate([(c - b) / phi, (-c - b) / phi])
    roots = roots[np.isfinite(roots) & (roots > 0)]
    return float(roots.min()) if roots.size else None
