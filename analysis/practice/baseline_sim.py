"""The nonlinear plant (61) under a baseline control law, with the kernel's practical options.

The compiled kernel (`analysis.simulation`) integrates (21) only. The baselines (the same
gains on the small-angle model, an LQR) are linear laws u = u_ref(t) - K (x_m - x_ref(t))
with the model's small-angle reference x_ref = (y_t, -y_t'/c, -y_t''/c) and feedforward
u_ref = (x3_ref' - x3_ref/a - x2_ref/b) / k. They run here: classical RK4 at a fixed step,
compiled (numba, one trajectory at a time), on a `Batch` that describes the scenario exactly
as for the kernel (initial states, true plant, disturbance, actuator limit, sample period,
noise). The
semantics follow the kernel's (see `analysis/simulation/core.py`): the law is evaluated at
every stage (continuous control) or held over each sample period (zero-order hold); the
applied angle is the command clipped to +-actuator_limit; the measurement noise is the
kernel's own draws (`measurement_noise`), held over a step or a sample. The rate limit
(`actuator_rate`) is modelled with a sample period only: the applied angle moves towards the
clipped command by at most rate x dt per step (held over the step; the kernel ramps it
inside the step), starting at the clipped initial command as the kernel's default does.
`law_21` is (21) written for this integrator: the tests run it against the kernel to show
that both integrate the same scenario. A `Law` is also callable from Python (the tests
compare it with the symbolic controllers) through the same compiled formula.
"""
from __future__ import annotations

from dataclasses import dataclass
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

    @property
    def steady_rms(self) -> np.ndarray:
        """(B,) the RMS applied angle over the tail of each run that did not diverge, nan
        otherwise (a run stopped early has no steady RMS; scenarios.steady_rms for (21))."""
        return np.where(self.diverged, np.nan, self.rms_u)


LINEAR, LAW_21 = 0, 1   # Law.kind


@dataclass(frozen=True)
class Law:
    """A baseline control law, evaluated by `simulate`'s compiled loop and callable from
    Python: law(t, x_measured (B, 3), ref (B, 2)) -> u (B,).

    kind LINEAR: u = u_ref(t) - K (x_m - x_ref(t)), coefficients (B, 7) = (c, a, b, k) of
    the model the law is built on and K; kind LAW_21: (21), (B, 8) = (c, a, b, k, n1, n2,
    n3, sigma)."""
    kind: int
    coefficients: np.ndarray

    def __call__(self, t: float, xm, ref) -> np.ndarray:
        xm, ref = np.atleast_2d(np.asarray(xm, float)), np.atleast_2d(np.asarray(ref, float))
        n = max(len(xm), len(ref), len(self.coefficients))
        xm, ref = np.broadcast_to(xm, (n, 3)), np.broadcast_to(ref, (n, 2))
        co = np.broadcast_to(self.coefficients, (n, self.coefficients.shape[1]))
        return np.array([_law(self.kind, float(t), xm[i, 0], xm[i, 1], xm[i, 2], ref[i, 0], ref[i, 1],
                              np.ascontiguousarray(co[i])) for i in range(n)])


@njit(cache=True)
def _law(kind, t, x1, x2, x3, amp, w, co):
    """The command of `Law` kind `kind` for one trajectory (reference y_t = amp sin(w t))."""
    s, cs = np.sin(w * t), np.cos(w * t)
    y0, y1, y2, y3 = amp * s, amp * w * cs, -amp * w**2 * s, -amp * w**3 * cs
    c, a, b, k = co[0], co[1], co[2], co[3]
    if kind == LINEAR:
        x2r, x3r = -y1 / c, -y2 / c
        uref = (-y3 / c - x3r / a - x2r / b) / k
        return uref - (co[4] * (x1 - y0) + co[5] * (x2 - x2r) + co[6] * (x3 - x3r))
    sig = co[7]
    g1, g2, g3 = co[4] / sig**3, co[5] / sig**2, co[6] / sig
    s2, c2 = np.sin(x2), np.cos(x2)
    e1, e2, e3 = x1 - y0, -c * s2 - y1, -c * x3 * c2 - y2
    lf3 = c * x3**2 * s2 - c * c2 * (x3 / a + s2 / b)
    return (-lf3 + y3 - g1 * e1 - g2 * e2 - g3 * e3) / (-c * k * c2)


def linear_law(k_row, model: np.ndarray) -> Law:
    """u = u_ref(t) - K (x_m - x_ref(t)); model (B, 4) = (c, a, b, k) the law is built on."""
    k_row = np.asarray(k_row, dtype=float).reshape(3)
    model = np.atleast_2d(np.asarray(model, dtype=float))
    return Law(LINEAR, np.column_stack([model, np.broadcast_to(k_row, (len(model), 3))]))


def law_21(b: Batch) -> Law:
    """(21) on the batch's model and gains (the kernel's law, for cross-checks)."""
    return Law(LAW_21, np.column_stack([b.model, b.ctrl]).astype(float))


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


def simulate(b: Batch, law: Law, noise=None) -> BaselineRun:
    """Integrate the batch's scenario under `law` (RK4, b.dt; module docstring), compiled.

    noise : `noise_draws(b)`, computed here if None (pass it to share it between laws)."""
    n, h = b.size, b.dt
    lim = np.full(n, np.inf) if b.actuator_limit is None else np.broadcast_to(
        np.asarray(b.actuator_limit, float), (n,))
    steps_per = b.sample_steps
    if len(set(steps_per.tolist())) > 1:
        raise ValueError("baseline runs need one sample period per batch")
    msamp = int(steps_per[0])
    if b.actuator_rate is not None and msamp == 0:
        raise ValueError("baseline runs model the rate limit only with a sample period")
    rate = np.zeros(n) if b.actuator_rate is None else np.broadcast_to(
        np.asarray(b.actuator_rate, float) * h, (n,))
    noisy = b.noise_std is not None and bool(np.any(np.asarray(b.noise_std) != 0))
    draws = ((noise_draws(b) if noise is None else np.asarray(noise, float)) if noisy
             else np.zeros((n, 1, 3)))
    # the disturbance at every stage time, once: t_n, t_n + h/2 (rows 2n, 2n + 1)
    theta = np.ascontiguousarray(b.disturbance(b.t0 + 0.5 * h * np.arange(2 * b.nsteps + 1)).T)
    c = np.ascontiguousarray
    co = c(np.broadcast_to(law.coefficients, (n, law.coefficients.shape[1])), dtype=float)
    nsave = b.nsteps // b.save_every + 1
    monitors, e1s, alive = np.zeros((n, 5)), np.zeros((n, nsave)), np.ones(n, dtype=np.bool_)
    _run(law.kind, co, c(b.x0, dtype=float), c(b.true_plant, dtype=float), c(b.ref, dtype=float),
         c(lim), c(rate), b.actuator_rate is not None, msamp, c(draws), noisy, theta, float(b.t0),
         float(h), int(b.nsteps), float(b.t_tail), int(b.save_every), monitors, e1s, alive)
    x2, tail, u, ua, rms = monitors.T
    return BaselineRun(~alive, x2, np.where(alive, tail, np.inf), u, ua, rms, e1s,
                       b.t0 + np.arange(nsave) * h * b.save_every)


@njit(cache=True)
def _clip(x, lo, hi):
    return lo if x < lo else hi if x > hi else x   # NaN stays NaN, as np.clip


@njit(cache=True)
def _max(a, b):
    return b if (b > a or b != b) else a   # NaN wins, as np.maximum


@njit(cache=True)
def _plant(x2, x3, u, theta, c, a, b, k):
    """(61)'s right-hand side (x1', x2', x3') at pitch x2, rate x3, applied angle u."""
    s = np.sin(x2)
    return -c * s, x3, x3 / a + s / b + k * u + theta


@njit(cache=True)
def _run(kind, co, x0, plant, ref, lim, rate, rate_limited, msamp, draws, noisy, theta, t0, h,
         nsteps, t_tail, save_every, monitors, e1s, alive):
    """One trajectory at a time: the law at every stage (msamp 0) or held over each sample,
    clipped to +-lim, moved at most rate per step (rate_limited); a dead run (a state past
    DIVERGED or not finite) keeps its last state and stops its monitors. Outputs in place:
    monitors (B, 5) = max |x2|, tail max |e1|, max |u|, max |u applied|, tail RMS of u
    applied; e1s (B, S); alive (B,)."""
    for i in range(x0.shape[0]):
        cp, ap, bp, kp = plant[i, 0], plant[i, 1], plant[i, 2], plant[i, 3]
        amp, w, lo, hi, r = ref[i, 0], ref[i, 1], -lim[i], lim[i], rate[i]
        x1, x2, x3 = x0[i, 0], x0[i, 1], x0[i, 2]
        n1 = n2 = n3 = 0.0
        hold = ua = delta = mx2 = mu = mua = tail = sq = 0.0
        tail_n, isave, live = 0, 0, True
        for step in range(nsteps + 1):
            t = t0 + step * h
            sample = msamp == 0 or step % msamp == 0
            if live:
                if noisy and sample:
                    k = step if msamp == 0 else step // msamp
                    n1, n2, n3 = draws[i, k, 0], draws[i, k, 1], draws[i, k, 2]
                if sample:
                    hold = _law(kind, t, x1 + n1, x2 + n2, x3 + n3, amp, w, co[i])
                ua = _clip(hold, lo, hi)
                if rate_limited:
                    delta = ua if step == 0 else delta + _clip(ua - delta, -r, r)
                    ua = delta
                mx2, mu, mua = _max(mx2, abs(x2)), _max(mu, abs(hold)), _max(mua, abs(ua))
            e1 = abs(x1 - amp * np.sin(w * t))
            if t >= t_tail:
                if live:
                    tail = _max(tail, e1)
                    sq += ua * ua
                tail_n += 1
            if step % save_every == 0:
                e1s[i, isave] = e1
                isave += 1
            if step == nsteps or not live:
                continue
            th0, th1, th2 = theta[2 * step, i], theta[2 * step + 1, i], theta[2 * step + 2, i]
            tm = t + 0.5 * h
            # k1 at the step start with the applied angle; the other stages with the held
            # one (sampled) or the law at the stage (continuous)
            a1, b1, c1 = _plant(x2, x3, ua, th0, cp, ap, bp, kp)
            y1, y2, y3 = x1 + 0.5 * h * a1, x2 + 0.5 * h * b1, x3 + 0.5 * h * c1
            u = ua if msamp else _clip(_law(kind, tm, y1 + n1, y2 + n2, y3 + n3, amp, w, co[i]), lo, hi)
            a2, b2, c2 = _plant(y2, y3, u, th1, cp, ap, bp, kp)
            y1, y2, y3 = x1 + 0.5 * h * a2, x2 + 0.5 * h * b2, x3 + 0.5 * h * c2
            u = ua if msamp else _clip(_law(kind, tm, y1 + n1, y2 + n2, y3 + n3, amp, w, co[i]), lo, hi)
            a3, b3, c3 = _plant(y2, y3, u, th1, cp, ap, bp, kp)
            y1, y2, y3 = x1 + h * a3, x2 + h * b3, x3 + h * c3
            u = ua if msamp else _clip(_law(kind, t + h, y1 + n1, y2 + n2, y3 + n3, amp, w, co[i]), lo, hi)
            a4, b4, c4 = _plant(y2, y3, u, th2, cp, ap, bp, kp)
            z1 = x1 + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
            z2 = x2 + h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4)
            z3 = x3 + h / 6.0 * (c1 + 2 * c2 + 2 * c3 + c4)
            if abs(z1) <= DIVERGED and abs(z2) <= DIVERGED and abs(z3) <= DIVERGED:
                x1, x2, x3 = z1, z2, z3
            else:   # beyond DIVERGED, infinite or NaN
                live = False
        monitors[i, 0], monitors[i, 1], monitors[i, 2], monitors[i, 3] = mx2, tail, mu, mua
        monitors[i, 4] = np.sqrt(sq / max(tail_n, 1))
        alive[i] = live


def warmup() -> None:
    """Compile the baseline loop and its noise draws, or load them from numba's cache (a
    few seconds to compile, once per install and source change)."""
    from analysis.params import paper
    from analysis.simulation.core import batch
    b = batch(paper(), t_final=0.02, noise_std=[0.01, 0.002, 0.003], sample_period=0.01)
    simulate(b, linear_law(np.zeros(3), b.model))
