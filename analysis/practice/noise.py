"""The transfer from a depth-measurement error to the stern-plane command of the linearised
loop (61) + (21), exact.

With u = -K (x + n) and n = (n_depth, 0, 0), the command is u = -K0 S(s) n_depth, where
S(s) = 1 / (1 + K (sI - A)^-1 B) = det(sI - A) / det(sI - A + B K) is the loop's
sensitivity (single input). The plant's integrator x1' = -c x2 makes det(sI - A) vanish
at s = 0, so the transfer is 0 at DC; both determinants are monic of degree 3, so it
tends to |K0| (the instantaneous, high-frequency gain) as omega -> oo, and its peak
|K0| max|S| lies above that, near the loop's bandwidth.

The peak is exact: |S(j omega)|^2 = N(w) / D(w) with w = omega^2 and N, D polynomials with
rational coefficients, so its stationary points are the real roots of N' D - N D' (isolated
exactly by sympy); a dense logarithmic grid re-checks that no sampled value exceeds it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from analysis.practice.linear import S, charpoly, closed_loop, is_hurwitz, plant

W = sp.Symbol("w", nonnegative=True)   # omega^2
GRID_POINTS = 4000                      # log grid of the re-check, 1e-4..1e4 x the peak's omega
GRID_TOL = 1e-9                         # relative: float evaluation of the exact |S| on the grid


@dataclass(frozen=True)
class NoiseTransfer:
    """|u / n_depth|(j omega) of the linearised loop [rad of stern plane per m of depth error].

    instantaneous : |K0|, the limit omega -> oo (and the value at t = 0+ of a step in n)
    peak : max over omega of the transfer; peak_omega : where [rad/s] (None: the sup is the
        limit at oo, i.e. |S| <= 1 everywhere); sensitivity_peak : peak / instantaneous
    dc : the value at omega = 0 (exactly 0 with the plant's depth integrator)
    grid_max_excess : max over the re-check grid of (sampled value / peak - 1); <= GRID_TOL
        when the exact peak holds up
    """
    instantaneous: float
    peak: float
    peak_omega: float | None
    sensitivity_peak: float
    dc: float
    grid_max_excess: float

    @property
    def verified(self) -> bool:
        return self.grid_max_excess <= GRID_TOL


def _mag2(coeffs) -> sp.Poly:
    """|p(j omega)|^2 as a polynomial in w = omega^2 (p with real coefficients)."""
    p = sp.Poly(coeffs, S)
    om = sp.Symbol("om", real=True)
    value = sp.expand(p.as_expr().subs(S, sp.I * om) * p.as_expr().subs(S, -sp.I * om))
    return sp.Poly(sp.expand(value).subs(om, sp.sqrt(W)), W)


def noise_transfer(model_co, k_row: sp.Matrix) -> NoiseTransfer:
    """The depth-noise-to-command transfer of the loop A - B K (exact peak, grid re-check).

    Requires a stable closed loop (otherwise the transfer has no steady state): raises
    ValueError when A - B K is not Hurwitz."""
    acl = closed_loop(model_co, k_row)
    if not is_hurwitz(acl):
        raise ValueError("the closed loop is not Hurwitz: the noise transfer has no finite peak")
    a, _ = plant(model_co)
    num, den = _mag2(charpoly(a)), _mag2(charpoly(acl))
    k0 = abs(float(k_row[0, 0]))
    crit = sp.Poly(num.diff(W) * den - num * den.diff(W), W)
    candidates = [r for r in crit.real_roots() if r > 0] if crit.degree() > 0 else []
    ratio = lambda w: num.eval(w) / den.eval(w)   # noqa: E731  |S|^2 at w, exact
    best_w, best = None, sp.Integer(1)            # the limit at omega -> oo
    for r in candidates:
        value = ratio(r)
        if value > best:
            best_w, best = r, value
    ms = float(sp.sqrt(best).evalf(30))
    omega = None if best_w is None else float(sp.sqrt(best_w).evalf(30))
    centre = omega if omega is not None else 1.0
    grid = centre * np.logspace(-4, 4, GRID_POINTS)
    nf = np.array([float(c) for c in num.all_coeffs()])
    df = np.array([float(c) for c in den.all_coeffs()])
    sampled = np.sqrt(np.polyval(nf, grid**2) / np.polyval(df, grid**2))
    excess = float(sampled.max() / ms - 1.0)
    return NoiseTransfer(instantaneous=k0, peak=k0 * ms, peak_omega=omega, sensitivity_peak=ms,
                         dc=k0 * float(sp.sqrt(ratio(sp.Integer(0)))), grid_max_excess=excess)
