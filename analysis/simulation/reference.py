"""The closed loop (61) + (21) as scalar Python, one trajectory at a time: the reference
the kernel is checked against (accuracy tests) and the benchmark's baseline.

- `control_law(batch, i)`: u(t, x) of (21) as the controller computes it;
- `closed_loop_rhs(batch, i)`: f(t, x) for solve_ivp (plant coefficients and the
  actuator limit honoured);
- `reference_solution(batch, i)`: trajectory i by solve_ivp (DOP853) at the batch's
  sample times;
- `measurement_noise(batch, samples)`: the noise the kernel adds at control samples.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from analysis.params import ParameterError
from analysis.simulation import _kernel as K

# `Batch` in the annotations is analysis.simulation.core.Batch, not imported: core imports
# this module (it re-exports its names), so importing core back would be a cycle.


def measurement_noise(b: Batch, samples) -> np.ndarray:  # noqa: F821
    """The noise the kernel adds to (x1, x2, x3) at control samples `samples` (ints),
    shape (B, len(samples), 3): noise_std times the counter-based normals of
    (noise_seed, trajectory start, sample index)."""
    samples = np.asarray(samples, dtype=np.int64)
    std = np.zeros((b.size, 3)) if b.noise_std is None else np.asarray(b.noise_std, float)
    g = np.array([[K.gaussian3(key, int(k)) for k in samples]
                  for key in K.noise_keys_of(b.noise_seed, b.x0)]).reshape(b.size, len(samples), 3)
    return g * std[:, None, :]


def control_law(b: Batch, i: int):  # noqa: F821
    """u(t, x) of (21) for trajectory i as the controller computes it from a (measured)
    state x, scalar Python, before any actuator limit (no lookup term)."""
    c, a, bb, k = (float(v) for v in b.model[i])
    n1, n2, n3, sig = (float(v) for v in b.ctrl[i])
    amp, w = (float(v) for v in b.ref[i])
    g1, g2, g3, w3 = n1 / sig**3, n2 / sig**2, n3 / sig, w**3

    def u(t, x):
        s2, c2 = math.sin(x[1]), math.cos(x[1])
        ys, yc = amp * math.sin(w * t), amp * math.cos(w * t)
        e1, e2, e3 = x[0] - ys, -c * s2 - w * yc, -c * x[2] * c2 + w * w * ys
        lf3 = c * x[2] ** 2 * s2 - c * c2 * (x[2] / a + s2 / bb)
        return (-lf3 - w3 * yc - g1 * e1 - g2 * e2 - g3 * e3) / (-c * k * c2)
    return u


def closed_loop_rhs(b: Batch, i: int):  # noqa: F821
    """f(t, x) of (61) under (21) for trajectory i, scalar Python (no lookup term), for
    solve_ivp: the reference of the accuracy tests and the benchmark's baseline. The
    plant's coefficients and the actuator limit are honoured; the other options raise."""
    if any(getattr(b, f) is not None for f in ("actuator_rate", "sample_period", "noise_std")):
        raise ParameterError("closed_loop_rhs covers plant and actuator_limit only (a rate limit, "
                             "sampled data and noise are not an ODE in x alone)")
    cp, ap, bp, kp = (float(v) for v in b.true_plant[i])
    lim = math.inf if b.actuator_limit is None else float(b.actuator_limit[i])
    control = control_law(b, i)
    d = b.disturbance
    terms = [(float(A), float(f), float(p)) for A, f, p in
             zip(d.sin_amp[i], d.sin_freq[i], d.sin_phase[i]) if A != 0.0]
    width = float(d.pc_width[i])
    values = [float(v) for v in d.pc_values[i]]

    def rhs(t, x):
        s2 = math.sin(x[1])
        u = min(max(control(t, x), -lim), lim)
        theta = sum(A * math.sin(f * t + p) for A, f, p in terms)
        if width > 0:
            theta += values[min(int(t / width), len(values) - 1)]
        return [-cp * s2, x[2], x[2] / ap + s2 / bp + kp * u + theta]
    return rhs


def reference_solution(b: Batch, i: int, *, rtol=1e-12, atol=1e-12):  # noqa: F821
    """Trajectory i by solve_ivp (DOP853) at the batch's sample times; x shape (S, 3)."""
    times = b.t0 + np.arange(b.nsteps // b.save_every + 1) * (b.dt * b.save_every)
    sol = solve_ivp(closed_loop_rhs(b, i), (b.t0, b.t0 + b.t_final), b.x0[i], method="DOP853",
                    t_eval=times, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed on trajectory {i}: {sol.message}")
    return sol.y.T
