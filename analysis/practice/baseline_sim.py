"""The nonlinear plant (61) under a baseline control law, with the kernel's practical options.

The compiled kernel (`analysis.simulation`) integrates (21) only. The baselines (the same
gains on the small-angle model, an LQR) are linear laws u = u_ref(t) - K (x_m - x_ref(t))
with the model's small-angle reference x_ref = (y_t, -y_t'/c, -y_t''/c) and feedforward
u_ref = (x3_ref' - x3_ref/a - x2_ref/b) / k. They run here: classical RK4 at a fixed step,
vectorised over the trajectories of a `Batch` that describes the scenario exactly as for the
kernel (initial states, true plant, disturbance, actuator limit, sample period, noise). The
semantics follow the kernel's (see `analysis/simulation/core.py`): the law is evaluated at
every stage (continuous control) or held over each sample period (zero-order hold); the
applied angle is the command clipped to +-actuator_limit; the measurement noise is the
kernel's own draws (`measurement_noise`), held over a step or a sample. The rate limit
(`actuator_rate`) is modelled with a sample period only: the applied angle moves towards the
clipped command by at most rate x dt per step (held over the step; the kernel ramps it
inside the step), starting at the clipped initial command as the kernel's default does. `law_21` is (21) written for this integrator: the tests run it against
the kernel to show that both integrate the same scenario.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numba import njit

from analysis.simulation._kernel import gaussian3
from analysis.simulation.core import Batch, noise_keys

# A state beyond this is a divergence (the plant itself never leaves a bounded set under
# a stabilising law; 1e6 m or rad is far past every scenario's scale).
DIVERGED = 1e6


@dataclass(frozen=True)
class BaselineRun:
    """Monitors of a baseline run, each (B,).

    diverged : the state passed DIVERGED or stopped being finite (the run stops there)
    max_abs_x2 : over the run [rad]; tail_max_abs_e1 : max |x1 - y_t| over t >= t_tail [m]
    max_abs_u : the command; max_abs_u_applied, rms_u (applied, t >= t_tail) [rad]
    e1 : (B, S) |x1 - y_t| at the saved samples (every save_every steps); times : (S,)
    """
    diverged: np.ndarray
    max_abs_x2: np.ndarray
    tail_max_abs_e1: np.ndarray
    max_abs_u: np.ndarray
    max_abs_u_applied: np.ndarray
    rms_u: np.ndarray
    e1: np.ndarray
    times: np.ndarray

    def tracks(self, tolerance: float) -> np.ndarray:
        """Completed without divergence, pitch inside (-90, 90) deg, tail |e1| <= tolerance."""
        return (~self.diverged) & (self.max_abs_x2 < np.pi / 2) & (self.tail_max_abs_e1 <= tolerance)


def _reference(ref: np.ndarray, t: float):
    amp, w = ref[:, 0], ref[:, 1]
    s, c = np.sin(w * t), np.cos(w * t)
    return amp * s, amp * w * c, -amp * w**2 * s, -amp * w**3 * c


def linear_law(k_row, model: np.ndarray) -> Callable:
    """u = u_ref(t) - K (x_m - x_ref(t)); model (B, 4) = (c, a, b, k) the law is built on."""
    k_row = np.asarray(k_row, dtype=float).reshape(3)
    c, a, b, kk = (model[:, i] for i in range(4))

    def law(t, xm, ref):
        y0, y1, y2, y3 = _reference(ref, t)
        x2r, x3r = -y1 / c, -y2 / c
        uref = (-y3 / c - x3r / a - x2r / b) / kk
        return uref - (k_row[0] * (xm[:, 0] - y0) + k_row[1] * (xm[:, 1] - x2r)
                       + k_row[2] * (xm[:, 2] - x3r))
    return law


def law_21(b: Batch) -> Callable:
    """(21) on the batch's model and gains, vectorised (the kernel's law, for cross-checks)."""
    c, a, bb, k = (b.model[:, i] for i in range(4))
    n1, n2, n3, sig = (b.ctrl[:, i] for i in range(4))
    g1, g2, g3 = n1 / sig**3, n2 / sig**2, n3 / sig

    def law(t, xm, ref):
        y0, y1, y2, y3 = _reference(ref, t)
        s2, c2 = np.sin(xm[:, 1]), np.cos(xm[:, 1])
        e1, e2, e3 = xm[:, 0] - y0, -c * s2 - y1, -c * xm[:, 2] * c2 - y2
        lf3 = c * xm[:, 2] ** 2 * s2 - c * c2 * (xm[:, 2] / a + s2 / bb)
        return (-lf3 + y3 - g1 * e1 - g2 * e2 - g3 * e3) / (-c * k * c2)
    return law


@njit(cache=True)
def _normals(keys, count):
    out = np.empty((keys.shape[0], count, 3))
    for i in range(keys.shape[0]):
        for k in range(count):
            out[i, k, 0], out[i, k, 1], out[i, k, 2] = gaussian3(keys[i], k)
    return out


def noise_draws(b: Batch) -> np.ndarray:
    """(B, samples, 3) the kernel's measurement noise for every control sample of the run:
    `measurement_noise`'s draws (the same counter-based normals), in one compiled loop."""
    msamp = int(b.sample_steps[0])
    count = b.nsteps + 1 if msamp == 0 else b.nsteps // msamp + 1
    std = np.zeros((b.size, 3)) if b.noise_std is None else np.asarray(b.noise_std, float)
    return _normals(noise_keys(b), count) * std[:, None, :]


def simulate(b: Batch, law: Callable, progress=None, noise=None) -> BaselineRun:
    """Integrate the batch's scenario under `law(t, x_measured, ref) -> u (B,)` (RK4, b.dt).

    noise : `noise_draws(b)`, computed here if None (pass it to share it between laws)."""
    n, h = b.size, b.dt
    cp, ap, bp, kp = (b.true_plant[:, i] for i in range(4))
    lim = np.full(n, np.inf) if b.actuator_limit is None else np.asarray(b.actuator_limit, float)
    steps_per = b.sample_steps
    if len(set(steps_per.tolist())) > 1:
        raise ValueError("baseline runs need one sample period per batch")
    msamp = int(steps_per[0])
    rate = None if b.actuator_rate is None else np.asarray(b.actuator_rate, float) * h
    if rate is not None and msamp == 0:
        raise ValueError("baseline runs model the rate limit only with a sample period")
    delta = None
    noisy = b.noise_std is not None and np.any(np.asarray(b.noise_std) != 0)
    x = np.array(b.x0, dtype=float)
    alive = np.ones(n, dtype=bool)
    out = {k: np.zeros(n) for k in ("x2", "tail", "u", "ua", "sq")}
    tail_n = 0
    nsave = b.nsteps // b.save_every + 1
    e1s, isave = np.zeros((n, nsave)), 0
    hold = np.zeros(n)
    draws = (noise_draws(b) if noise is None else noise) if noisy else None
    noise = np.zeros((n, 3))
    # the disturbance at every stage time, evaluated once: t_n, t_n + h/2 (columns 2n, 2n+1)
    # (stored one row per stage time: a contiguous row per use, not a strided column)
    theta = np.ascontiguousarray(b.disturbance(b.t0 + 0.5 * h * np.arange(2 * b.nsteps + 1)).T)
    amp, freq = b.ref[:, 0], b.ref[:, 1]

    def rhs(t, y, u, col):
        # the same operations in the same order as one np.stack of the three rows, without
        # its per-call overhead (the loop runs once per step and stage in Python)
        out = np.empty_like(y)
        s2 = np.sin(y[:, 1])
        out[:, 0] = -cp * s2
        out[:, 1] = y[:, 2]
        out[:, 2] = y[:, 2] / ap + s2 / bp + kp * u + theta[col]
        return out

    steps = range(b.nsteps + 1)
    for step in (steps if progress is None else progress(steps, "baseline run")):
        t = b.t0 + step * h
        sample = msamp == 0 or step % msamp == 0
        if noisy and sample:
            noise = draws[:, step if msamp == 0 else step // msamp, :]
        if msamp == 0 or sample:
            hold = law(t, x + noise, b.ref)
        ua = np.clip(hold, -lim, lim)
        if rate is not None:
            delta = ua if delta is None else delta + np.clip(ua - delta, -rate, rate)
            ua = delta
        e1 = np.abs(x[:, 0] - amp * np.sin(freq * t))
        out["x2"] = np.where(alive, np.maximum(out["x2"], np.abs(x[:, 1])), out["x2"])
        out["u"] = np.where(alive, np.maximum(out["u"], np.abs(hold)), out["u"])
        out["ua"] = np.where(alive, np.maximum(out["ua"], np.abs(ua)), out["ua"])
        if t >= b.t_tail:
            out["tail"] = np.where(alive, np.maximum(out["tail"], e1), out["tail"])
            out["sq"] += np.where(alive, ua * ua, 0.0)
            tail_n += 1
        if step % b.save_every == 0:
            e1s[:, isave] = e1
            isave += 1
        if step == b.nsteps:
            break

        def control(tt, y):
            if msamp:
                return ua
            return np.clip(law(tt, y + noise, b.ref), -lim, lim)

        k1 = rhs(t, x, ua, 2 * step)
        y2 = x + 0.5 * h * k1
        k2 = rhs(t + 0.5 * h, y2, control(t + 0.5 * h, y2), 2 * step + 1)
        y3 = x + 0.5 * h * k2
        k3 = rhs(t + 0.5 * h, y3, control(t + 0.5 * h, y3), 2 * step + 1)
        y4 = x + h * k3
        k4 = rhs(t + h, y4, control(t + h, y4), 2 * step + 2)
        new = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        bad = ~(np.abs(new).max(axis=1) <= DIVERGED)   # beyond DIVERGED, infinite or NaN
        alive &= ~bad
        x = np.where(alive[:, None], new, x)
    rms = np.sqrt(out["sq"] / max(tail_n, 1))
    return BaselineRun(~alive, out["x2"], np.where(alive, out["tail"], np.inf), out["u"],
                       out["ua"], rms, e1s, b.t0 + np.arange(nsave) * h * b.save_every)
