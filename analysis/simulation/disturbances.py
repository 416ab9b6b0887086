"""Batches of bounded disturbances theta(t) = theta_d + theta_u entering (61c).

theta_b(t) = sum_k A_bk sin(w_bk t + phi_bk) + pc_b[floor(t / width_b)]

covers the paper's d_q = 0.5 sin t, sums of sinusoids, steps and random
piecewise-constant signals in one array layout the compiled kernel reads. The
piecewise-constant part is read at the integrator step's midpoint, so its jumps
should lie on the step grid (width a multiple of dt) to be integrated exactly.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis.params import ParameterError, Params


@dataclass(frozen=True)
class Disturbances:
    """A batch of disturbance signals.

    sin_amp, sin_freq, sin_phase : ndarray, shape (B, K)
    pc_values : ndarray, shape (B, M); value on [i width, (i+1) width), last one held
    pc_width : ndarray, shape (B,); <= 0 means no piecewise-constant part
    """
    sin_amp: np.ndarray
    sin_freq: np.ndarray
    sin_phase: np.ndarray
    pc_values: np.ndarray
    pc_width: np.ndarray

    def __post_init__(self):
        b, k = np.shape(self.sin_amp)
        for name in ("sin_freq", "sin_phase"):
            if np.shape(getattr(self, name)) != (b, k):
                raise ParameterError(f"{name} must have shape {(b, k)}, got "
                                     f"{np.shape(getattr(self, name))}")
        if np.ndim(self.pc_values) != 2 or np.shape(self.pc_values)[0] != b:
            raise ParameterError(f"pc_values must have shape ({b}, M), got {np.shape(self.pc_values)}")
        if np.shape(self.pc_width) != (b,):
            raise ParameterError(f"pc_width must have shape ({b},), got {np.shape(self.pc_width)}")
        for name in ("sin_amp", "sin_freq", "sin_phase", "pc_values", "pc_width"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ParameterError(f"{name} must be finite")

    @property
    def size(self) -> int:
        return self.sin_amp.shape[0]

    @property
    def declared_bound(self) -> np.ndarray:
        """An upper bound of sup_t |theta_b(t)|, shape (B,): sum |A_k| + max |pc|."""
        pc = np.where(self.pc_width > 0, np.abs(self.pc_values).max(axis=1, initial=0.0), 0.0)
        return np.abs(self.sin_amp).sum(axis=1) + pc

    def __call__(self, t) -> np.ndarray:
        """theta at times t (scalar or shape (T,)), shape (B,) or (B, T)."""
        t = np.asarray(t, dtype=float)
        tt = np.atleast_1d(t)
        s = (self.sin_amp[:, None, :]
             * np.sin(self.sin_freq[:, None, :] * tt[None, :, None]
                      + self.sin_phase[:, None, :])).sum(axis=-1)
        on = self.pc_width > 0
        width = np.where(on, self.pc_width, 1.0)
        idx = np.minimum((tt[None, :] / width[:, None]).astype(int), self.pc_values.shape[1] - 1)
        pc = np.where(on[:, None], np.take_along_axis(self.pc_values, idx, axis=1), 0.0)
        out = s + pc
        return out if t.ndim else out[:, 0]

    def take(self, index) -> "Disturbances":
        """The sub-batch at `index` (array of ints or a slice)."""
        return Disturbances(*(np.atleast_1d(getattr(self, f))[index]
                              for f in ("sin_amp", "sin_freq", "sin_phase", "pc_values",
                                        "pc_width")))


def sinusoids(amp, freq, phase=None) -> Disturbances:
    """Sums of sinusoids only; amp, freq (and phase) of shape (B, K)."""
    amp = np.atleast_2d(np.asarray(amp, dtype=float))
    freq = np.broadcast_to(np.asarray(freq, dtype=float), amp.shape).copy()
    phase = np.zeros_like(amp) if phase is None else \
        np.broadcast_to(np.asarray(phase, dtype=float), amp.shape).copy()
    b = amp.shape[0]
    return Disturbances(amp, freq, phase, np.zeros((b, 1)), np.zeros(b))


def piecewise_constant(values, width) -> Disturbances:
    """Piecewise-constant signals only: values (B, M) held for `width` (B,) each."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    b = values.shape[0]
    width = np.broadcast_to(np.asarray(width, dtype=float), (b,)).copy()
    if np.any(width <= 0):
        raise ParameterError(f"width must be > 0, got {width.min()!r}")
    z = np.zeros((b, 1))
    return Disturbances(z, z.copy(), z.copy(), values, width)


def step(level, t_step) -> Disturbances:
    """theta = level for t >= t_step, 0 before; level, t_step of shape (B,)."""
    level, t_step = np.broadcast_arrays(np.atleast_1d(np.asarray(level, float)),
                                        np.atleast_1d(np.asarray(t_step, float)))
    if np.any(t_step <= 0):
        return piecewise_constant(np.stack([level, level], axis=1), 1.0)
    return piecewise_constant(np.stack([np.zeros_like(level), level], axis=1), t_step)


def of_params(params: Params, size: int = 1) -> Disturbances:
    """The paper's d_q = amplitude sin(frequency t) (text after (61)), repeated `size` times."""
    d = params.disturbance
    return sinusoids(np.full((size, 1), d.amplitude), np.full((size, 1), d.frequency))


def concatenate(parts) -> Disturbances:
    """Stack batches along B, padding K and M with zero terms."""
    parts = list(parts)
    k = max(p.sin_amp.shape[1] for p in parts)
    m = max(p.pc_values.shape[1] for p in parts)

    def pad(a, width, edge):
        extra = width - a.shape[1]
        return np.pad(a, ((0, 0), (0, extra)), mode="edge" if edge else "constant")
    return Disturbances(
        np.concatenate([pad(p.sin_amp, k, False) for p in parts]),
        np.concatenate([pad(p.sin_freq, k, False) for p in parts]),
        np.concatenate([pad(p.sin_phase, k, False) for p in parts]),
        np.concatenate([pad(p.pc_values, m, True) for p in parts]),
        np.concatenate([p.pc_width for p in parts]))


def random_mix(rng: np.random.Generator, size: int, bound: float, t_final: float,
               dt: float) -> Disturbances:
    """`size` disturbances cycling through four shapes, each with sup |theta| <= bound:
    the paper's sinusoid shape at a random amplitude and phase, a random sum of three
    sinusoids, a step, and a random piecewise-constant signal. Jump times are
    multiples of dt (integrated exactly by the kernel)."""
    kinds = np.arange(size) % 4
    amp = np.zeros((size, 3))
    freq = rng.uniform(0.05, 5.0, (size, 3))
    phase = rng.uniform(0, 2 * np.pi, (size, 3))
    one = kinds == 0
    amp[one, 0] = bound * rng.uniform(0.5, 1.0, one.sum())
    freq[one, 0] = 1.0
    many = kinds == 1
    w = rng.dirichlet(np.ones(3), many.sum())
    amp[many] = bound * w * rng.choice([-1.0, 1.0], (many.sum(), 3))
    m = 64
    pc = np.zeros((size, m))
    width = np.zeros(size)
    steps = kinds == 2
    t_step = dt * np.maximum(1, np.round(rng.uniform(0, 0.5 * t_final, steps.sum()) / dt))
    pc[steps, 1:] = (bound * rng.uniform(-1, 1, steps.sum()))[:, None]
    width[steps] = t_step
    rand = kinds == 3
    width[rand] = dt * np.maximum(1, np.round(rng.uniform(0.5, 10.0, rand.sum()) / dt))
    pc[rand] = bound * rng.uniform(-1, 1, (rand.sum(), m))
    return Disturbances(amp, freq, phase, pc, width)
