"""Batch simulation of the vehicle (61) under the tracking controller (21).

API (stable; other modules build on it)
---------------------------------------
- `batch(params, x0=..., sigma=..., gains=..., disturbance=..., ...) -> Batch`
  broadcasts per-trajectory inputs (initial states x disturbances x parameter
  sets) into one frozen `Batch` of plain arrays, so a sweep over sigma is one batch.
- `simulate(batch) -> Trajectories`: fixed-step explicit Runge-Kutta, classical RK4
  (order 4, the default) or DOP853's 8th-order weights (`method="dop853"`, for long
  smooth runs at large steps), in a numba kernel (`analysis/simulation/_kernel.py`:
  vectorised across trajectories, 64 SIMD lanes per chunk, chunks parallel over the
  cores, cached). Monitors are updated at every step end; the (41), (46), (55) monitors
  of `Batch.lyapunov` readings every `monitor_every` steps, so a batch that needs no
  figure saves only its first and last state (`save_every = nsteps`).
- `Trajectories` (`trajectories.py`): times, states, control, disturbance, the errors
  e (9), e_bar (11), V of (37), the integrals of (49), monitors and an `exit` per
  trajectory; `reference_solution(batch, i)` (`reference.py`): one trajectory by
  solve_ivp (DOP853) on the scalar Python right-hand side, for accuracy checks.

The composite controller (56): see `LookupTable`.

Practical-implementation options (per trajectory, broadcast like the other inputs;
each None = off, and off leaves every output bit for bit as without it):
- `plant` (B, 4) or (4,): the true plant's (c, a, b, k) of (61), same layout as `model`.
  The controller (21) always uses `model` (from params); the plant integrates `plant`.
  e and e_bar keep the controller's coordinates (9) (model coefficients, true state).
- `actuator_limit` [rad] (inf = none): the applied angle is clip(command, +-limit).
- `actuator_rate` [rad/s] (inf = none): the applied angle delta follows the clipped
  command with |d delta/dt| <= rate: one extra state, updated at the step ends as
  delta_n = delta_{n-1} + clip(target_n - delta_{n-1}, +-rate dt) and ramped inside a
  step (see `_kernel.integrate`); a limiter that never binds changes nothing.
  `actuator_initial` [rad] is delta(t0); default None = the clipped initial command
  (the actuator starts where the controller asks, so a rate limit acts on the transient,
  not on an arbitrary jump at t0); 0 models a plane starting level.
- `sample_period` Ts [s] (an integer multiple of dt): sampled-data zero-order hold,
  the command is computed at t0 + k Ts from the measured state and held to (k+1) Ts.
- `noise_std` (B, 3) or (3,): white Gaussian noise on (x1, x2, x3) added to the state the
  controller sees, drawn once per control sample (once per integration step without
  `sample_period`, held over the step's stages), from a counter-based generator of
  (`noise_seed`, the trajectory's start x0, sample index) (`noise_keys`; `measurement_noise`
  returns the draws), so results depend neither on thread scheduling nor on where a start
  sits in its batch: the same start draws the same noise in any batch (rows with the same
  start in one batch draw the same noise too: common random numbers). The switch rule of (56) reads the
  measured e_bar; the monitors read the true state.
`Trajectories.u_applied` is the applied angle beside the command `u`; monitors
`max_abs_u_applied`, `rms_u` (RMS of the applied angle over the step ends t >= t_tail; 0 for
a run that stops before t_tail and partial for one that stops after: read it on completed
runs, `Trajectories.completed_monitor`)
and `max_abs_rate` (max |delta_n - delta_{n-1}| / dt over step ends: a zero-order-hold
jump without a rate limit counts as jump / dt). The controller's singular set is where
the *measured* |cos x2| < cos_min; the true x2 is checked as before.
Domain exits are outcomes (see `trajectories.py`).
"""
from __future__ import annotations

import dataclasses
import functools
import warnings
from dataclasses import dataclass, field

import numpy as np

from analysis.params import ParameterError, Params
from analysis.simulation import _kernel as K
from analysis.simulation import disturbances as D
from analysis.simulation.disturbances import Disturbances, of_params
# what moved to trajectories and reference keeps its address here (re-exported)
from analysis.simulation.reference import (  # noqa: F401
    closed_loop_rhs, control_law, measurement_noise, reference_solution)
from analysis.simulation.trajectories import MONITORS, REASONS, Exit, Trajectories  # noqa: F401

N_LY = K.N_LY  # rows of one Lyapunov reading (measures.lyapunov_rows)
LANES = K.LANES  # trajectories per kernel chunk, integrated until every one of them has stopped

# ||e_bar_simulated - e_bar_exact|| <= STATE_TOL at the default step: the kernel's
# max |dx| against DOP853 (rtol = atol = 1e-12) is < 1e-6 per state
# (tests/unit/test_simulation.py), and e_bar = (e1, sigma e2, sigma^2 e3) scales
# the x2, x3 errors by sigma |c| <= 0.16 (sigma = 0.1); 1e-6 covers both. The bounds
# of measures (and the kernel's monitors of them) are granted this slack.
STATE_TOL = 1e-6

# RK4 step: 0.01 s keeps max |x1 - x1_DOP853| below 1e-6 on the paper's scenario
# (tests/unit/test_simulation.py); the closed-loop poles are |eig(A_pvc)|/sigma ~ 12 1/s.
DEFAULT_DT = 0.01


def _dop853():
    from scipy.integrate._ivp import dop853_coefficients as d
    n = d.N_STAGES
    return np.ascontiguousarray(d.A[:n, :n]), np.ascontiguousarray(d.B), np.ascontiguousarray(d.C[:n])


# explicit Runge-Kutta tableaus (A, b, c) and their orders. "dop853" is the 8th-order
# solution of Dormand-Prince 8(5,3) used at a fixed step (no error control).
METHODS = {
    "rk4": (np.array([[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1.0, 0]]),
            np.array([1, 2, 2, 1]) / 6.0, np.array([0, 0.5, 0.5, 1.0])),
    "dop853": _dop853(),
}
ORDERS = {"rk4": 4, "dop853": 8}
for _tableau in METHODS.values():
    for _a in _tableau:
        _a.setflags(write=False)


@dataclass(frozen=True)
class LookupTable:
    """u_table(e1, de1) of (56), bilinear on a grid; values shape (len(grid_e), len(grid_de)).

    The composite controller (56): option A was chosen. The
    kernel adds u_table(e1, de1) to (21), where u_table is bilinear interpolation on a
    2-D grid (`LookupTable`, clamped at the grid's edges) and de1 = L_f h - y_t' is
    the exact derivative of e1 (the disturbance does not enter (61a)). The term is
    switched on from the first step end t1 with ||e_bar(t1)|| <= switch_radius
    (per trajectory; negative = never), and stays on; `monitor("switch_time")` is t1
    (-1 if never). Build the table from the Mamdani rule base (Table 1) outside.
    """
    grid_e: np.ndarray
    grid_de: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        ge, gd, v = (np.asarray(a, dtype=float) for a in (self.grid_e, self.grid_de, self.values))
        if ge.ndim != 1 or gd.ndim != 1 or len(ge) < 2 or len(gd) < 2:
            raise ParameterError("grid_e and grid_de must be 1-D with >= 2 points")
        if np.any(np.diff(ge) <= 0) or np.any(np.diff(gd) <= 0):
            raise ParameterError("grid_e and grid_de must be strictly increasing")
        if v.shape != (len(ge), len(gd)):
            raise ParameterError(f"values must have shape {(len(ge), len(gd))}, got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ParameterError("lookup values must be finite")


PRACTICE = ("plant", "actuator_limit", "actuator_rate", "actuator_initial", "sample_period",
            "noise_std")  # the practical-implementation options of Batch (None = off)
_NO_TABLE = LookupTable(np.array([-1.0, 1.0]), np.array([-1.0, 1.0]), np.zeros((2, 2)))


@dataclass(frozen=True)
class Batch:
    """Inputs of one batch of B trajectories (plain arrays, validated).

    x0 : (B, 3) initial states (x1 depth [m], x2 pitch [rad], x3 pitch rate [rad/s])
    model : (B, 4) the coefficients (c, a, b, k) of (61): x1' = -c sin x2,
        x3' = x3/a + sin(x2)/b + k u + theta
    ctrl : (B, 4) (n1, n2, n3, sigma) of (14) and (11)
    ref : (B, 2) amplitude and frequency of y_t = A sin(w t)
    disturbance : Disturbances of size B
    t_final : the run's length; it covers [t0, t0 + t_final] (t0 = 0 unless restarted,
        e.g. a step schedule: the monitors, integrals and envelopes then count from t0)
    envelopes : (B, J, 4) rows (a, b, c, f) of bounds |e1(t)| <= a e^{-bt} + c S(t) + f,
        S(t) = sup_{s<=t} |theta(s)| over the evaluated stages; the ratio |e1| / bound
        is maximised at every step (`Trajectories.envelope_ratio`)
    """
    x0: np.ndarray
    model: np.ndarray
    ctrl: np.ndarray
    ref: np.ndarray
    disturbance: Disturbances
    t_final: float
    dt: float = DEFAULT_DT
    save_every: int = 1
    cos_min: float = 1e-3
    u_max: float = 1e6
    t_tail: float = 0.0
    envelopes: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4)))
    lookup: LookupTable = _NO_TABLE
    switch_radius: np.ndarray | None = None
    method: str = "rk4"
    t0: float = 0.0
    plant: np.ndarray | None = None
    actuator_limit: np.ndarray | None = None
    actuator_rate: np.ndarray | None = None
    actuator_initial: np.ndarray | None = None
    sample_period: np.ndarray | None = None
    noise_std: np.ndarray | None = None
    noise_seed: int = 0
    lookup_scale: np.ndarray | None = None
    lyapunov: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, K.N_LY)))
    monitor_every: int | None = None

    def __post_init__(self):
        if self.method not in METHODS:
            raise ParameterError(f"method must be one of {sorted(METHODS)}, got {self.method!r}")
        b = np.shape(self.x0)[0] if np.ndim(self.x0) == 2 else -1
        for name, shape in (("x0", (b, 3)), ("model", (b, 4)), ("ctrl", (b, 4)), ("ref", (b, 2))):
            value = getattr(self, name)
            if np.shape(value) != shape or not np.all(np.isfinite(value)):
                raise ParameterError(f"{name} must be finite with shape {shape}, got "
                                     f"{np.shape(value)}")
        if self.disturbance.size != b:
            raise ParameterError(f"disturbance has {self.disturbance.size} rows, batch has {b}")
        if np.any(self.ctrl[:, 3] <= 0):
            raise ParameterError(f"sigma must be > 0, got {self.ctrl[:, 3].min()!r}")
        if np.any(self.model[:, [0, 3]] == 0) or np.any(self.model[:, [1, 2]] == 0):
            raise ParameterError("model coefficients c, a, b, k must be nonzero")
        steps = self.t_final / self.dt
        if not (self.dt > 0 and self.t_final > 0 and abs(steps - round(steps)) < 1e-9 * steps):
            raise ParameterError(f"t_final / dt must be a positive integer, got "
                                 f"{self.t_final!r} / {self.dt!r}")
        if self.save_every < 1 or round(steps) % self.save_every:
            raise ParameterError(f"save_every must divide the {round(steps)} steps, got "
                                 f"{self.save_every!r}")
        env = np.asarray(self.envelopes)
        if env.size and (env.ndim != 3 or env.shape[0] != b or env.shape[2] != 4
                         or not np.all(np.isfinite(env))):
            raise ParameterError(f"envelopes must be finite with shape ({b}, J, 4), got {env.shape}")
        self._check_practice(b, steps)
        ly = np.asarray(self.lyapunov)
        if ly.size and (ly.ndim != 3 or ly.shape[0] != b or ly.shape[2] != K.N_LY
                        or not np.all(np.isfinite(ly))):
            raise ParameterError(f"lyapunov must be finite with shape ({b}, R, {K.N_LY}), got "
                                 f"{ly.shape}")
        if self.monitor_every is not None and not (isinstance(self.monitor_every, (int, np.integer))
                                                   and self.monitor_every >= 1):
            raise ParameterError(f"monitor_every must be an int >= 1, got {self.monitor_every!r}")
        scale = self.lookup_scale
        if scale is not None and (np.shape(scale) != (b, 3) or not np.all(np.isfinite(scale))
                                  or np.any(np.asarray(scale)[:, :2] <= 0)):
            raise ParameterError(f"lookup_scale must be finite with shape ({b}, 3) and positive "
                                 f"input scales, got {np.shape(scale)}")

    def _check_practice(self, b, steps):
        """The practical-implementation options (all None = off)."""
        def check(name, shape, ok, expected):
            value = getattr(self, name)
            if value is None:
                return
            if np.shape(value) != shape or not np.all(ok(np.asarray(value, float))):
                raise ParameterError(f"{name} must be {expected} with shape {shape}, got "
                                     f"{np.asarray(value).tolist() if np.size(value) < 7 else np.shape(value)}")
        check("plant", (b, 4), lambda v: np.isfinite(v) & (v != 0) | (np.arange(4) % 3 == 0)
              & np.isfinite(v), "finite, with a and b (the divisors) nonzero")
        check("actuator_limit", (b,), lambda v: v > 0, "> 0 (inf: none)")
        check("actuator_rate", (b,), lambda v: v > 0, "> 0 rad/s (inf: none)")
        check("actuator_initial", (b,), np.isfinite, "finite")
        check("noise_std", (b, 3), lambda v: np.isfinite(v) & (v >= 0), "finite and >= 0")
        if self.sample_period is not None:
            ts = np.asarray(self.sample_period, float)
            ratio = ts / self.dt
            if (np.shape(ts) != (b,) or not np.all(np.isfinite(ts) & (ts > 0))
                    or np.any(np.abs(ratio - np.round(ratio)) > 1e-9 * ratio) or np.any(ratio < 0.5)):
                raise ParameterError(f"sample_period must be a positive integer multiple of dt = "
                                     f"{self.dt!r} with shape ({b},), got "
                                     f"{ts.tolist() if ts.size < 7 else np.shape(ts)}")
        if not (isinstance(self.noise_seed, (int, np.integer)) and 0 <= self.noise_seed < 2**63):
            raise ParameterError(f"noise_seed must be an int in [0, 2^63), got {self.noise_seed!r}")

    @property
    def size(self) -> int:
        return self.x0.shape[0]

    def _row_fields(self) -> tuple[str, ...]:
        """The per-trajectory fields this batch carries (besides the disturbance)."""
        return (("x0", "model", "ctrl", "ref")
                + tuple(f for f in ("envelopes", "lyapunov") if getattr(self, f).size)
                + tuple(f for f in ("switch_radius", "lookup_scale") + PRACTICE if getattr(self, f) is not None))

    def take(self, index, **changes) -> "Batch":
        """The sub-batch at `index` (ints), with scalar fields optionally changed."""
        index = np.asarray(index, dtype=int)
        rows = {f: getattr(self, f)[index] for f in self._row_fields()}
        return dataclasses.replace(self, disturbance=self.disturbance.take(index),
                                   **{**rows, **changes})

    @staticmethod
    def concatenate(parts) -> "Batch":
        """Batches with the same step, horizon and sampling stacked along B."""
        parts = list(parts)
        first = parts[0]
        scalars = ("dt", "t_final", "save_every", "t_tail", "method", "monitor_every")
        if any(getattr(p, f) != getattr(first, f) for p in parts for f in scalars):
            raise ValueError(f"Batch.concatenate needs equal {', '.join(scalars)}")
        rows = {f: np.concatenate([getattr(p, f) for p in parts]) for f in first._row_fields()}
        return dataclasses.replace(first, disturbance=D.concatenate([p.disturbance for p in parts]), **rows)

    @property
    def sigma(self) -> np.ndarray:
        return self.ctrl[:, 3]

    @property
    def true_plant(self) -> np.ndarray:
        """(B, 4) the coefficients the plant is integrated with (the model if plant is None)."""
        return self.model if self.plant is None else self.plant

    @property
    def sample_steps(self) -> np.ndarray:
        """(B,) integration steps per control sample (0: continuous control)."""
        if self.sample_period is None:
            return np.zeros(self.size, dtype=np.int64)
        return np.round(np.asarray(self.sample_period, float) / self.dt).astype(np.int64)

    @property
    def nsteps(self) -> int:
        return int(round(self.t_final / self.dt))


def batch(params: Params, *, x0=None, sigma=None, gains=None, disturbance=None,
          t_final=None, dt=DEFAULT_DT, save_every=1, t_tail=0.0, envelopes=None,
          lookup=None, switch_radius=None, method="rk4", plant=None, actuator_limit=None,
          actuator_rate=None, actuator_initial=None, sample_period=None, noise_std=None,
          noise_seed=0, lookup_scale=None, monitor_every=None) -> Batch:
    """A batch from the parameters, broadcasting per-trajectory overrides.

    x0 : (B, 3) or (3,), default params.simulation.initial_state
    sigma : (B,) or scalar; gains : (B, 3) or (3,); disturbance : Disturbances of size
    B or 1, default the paper's d_q (of_params). B is the broadcast size of all.
    plant : (B, 4) or (4,); actuator_limit, actuator_rate, actuator_initial,
    sample_period : (B,) or scalar; noise_std : (B, 3) or (3,); each None = off (see
    the module docstring). inf for a limit or a rate means none.
    lookup_scale : (B, 3) or (3,) per-trajectory (e, de, u) scales of the lookup term;
    monitor_every : steps between the samples of the (41), (46), (55) monitors.
    """
    p = params
    x0 = np.atleast_2d(np.asarray(p.simulation.initial_state if x0 is None else x0, float))
    sigma = np.atleast_1d(np.asarray(p.controller.sigma if sigma is None else sigma, float))
    gains = np.atleast_2d(np.asarray(p.controller.gains if gains is None else gains, float))
    dist = of_params(p) if disturbance is None else disturbance
    rows = {"plant": (plant, 2), "actuator_limit": (actuator_limit, 1),
            "actuator_rate": (actuator_rate, 1), "actuator_initial": (actuator_initial, 1),
            "sample_period": (sample_period, 1), "noise_std": (noise_std, 2),
            "lookup_scale": (lookup_scale, 2)}
    rows = {k: (np.atleast_2d if nd == 2 else np.atleast_1d)(np.asarray(v, float))
            for k, (v, nd) in rows.items() if v is not None}
    b = max(len(x0), len(sigma), len(gains), dist.size,
            1 if envelopes is None else np.shape(envelopes)[0], *(len(v) for v in rows.values()))
    x0 = np.broadcast_to(x0, (b, 3)).copy()
    ctrl = np.column_stack([np.broadcast_to(gains, (b, 3)), np.broadcast_to(sigma, (b,))])
    m = p.model
    model = np.tile([m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain], (b, 1))
    ref = np.tile([p.reference.amplitude, p.reference.frequency], (b, 1))
    if dist.size == 1 and b > 1:
        dist = dist.take(np.zeros(b, dtype=int))
    env = np.zeros((b, 0, 4)) if envelopes is None else \
        np.broadcast_to(np.asarray(envelopes, float), (b,) + np.shape(envelopes)[1:]).copy()
    radius = None if switch_radius is None else \
        np.broadcast_to(np.asarray(switch_radius, float), (b,)).copy()
    try:
        rows = {k: np.broadcast_to(v, (b,) + v.shape[1:]).copy() for k, v in rows.items()}
    except ValueError as err:
        raise ParameterError(f"practical options must broadcast to {b} trajectories: {err}") from None
    return Batch(x0=x0, model=model, ctrl=ctrl, ref=ref, disturbance=dist,
                 t_final=float(p.simulation.t_final if t_final is None else t_final), dt=dt,
                 save_every=save_every, cos_min=p.simulation.cos_min, u_max=p.simulation.u_max,
                 t_tail=t_tail, envelopes=env, lookup=lookup or _NO_TABLE, switch_radius=radius,
                 method=method, noise_seed=noise_seed, monitor_every=monitor_every, **rows)


def _actuator(b: Batch) -> np.ndarray:
    """(B, 3) = (limit, rate, initial) for the kernel: inf = none, NaN = the clipped command."""
    n = b.size
    col = lambda v, fill: np.full(n, fill) if v is None else np.asarray(v, float)  # noqa: E731
    return np.column_stack([col(b.actuator_limit, np.inf), col(b.actuator_rate, np.inf),
                            col(b.actuator_initial, np.nan)])


def _options(b: Batch):
    """The kernel's `opts`: None when every practical option is off (the kernel's plain
    specialisation), else (plant, actuator, steps per sample, noise std, noise keys)."""
    if all(getattr(b, f) is None for f in PRACTICE):
        return None
    c = np.ascontiguousarray
    noise = np.zeros((b.size, 3)) if b.noise_std is None else b.noise_std
    return (c(b.true_plant, float), c(_actuator(b)), c(b.sample_steps), c(noise, float),
            noise_keys(b))


def noise_keys(b: Batch) -> np.ndarray:
    """(B,) uint64: each trajectory's measurement-noise key, from (noise_seed, its start
    x0) alone (-0.0 read as 0.0), so a start gets the same noise in any batch layout."""
    return K.noise_keys_of(b.noise_seed, b.x0)


def _table(b: Batch):
    """The kernel's `table`: None without a lookup term, else (grids, values, scales)."""
    if (b.switch_radius is None or not np.any(b.switch_radius >= 0)
            or (b.lookup is _NO_TABLE and b.lookup_scale is None)):
        return None  # the term never switches on: the kernel's plain specialisation
    c = np.ascontiguousarray
    lk = b.lookup
    scale = np.ones((b.size, 3)) if b.lookup_scale is None else b.lookup_scale
    return c(lk.grid_e, float), c(lk.grid_de, float), c(lk.values, float), c(scale, float)


def simulate(b: Batch) -> Trajectories:
    """Integrate every trajectory of `b` (b.method, step b.dt); see the module docstring.

    The first call of a process whose kernel is not in numba's cache warns
    (KernelCompiling) before compiling, so a caller can say why it waits."""
    announce_compile(_kind(b))
    n, nsave = b.size, b.nsteps // b.save_every + 1
    d = b.disturbance
    env = np.ascontiguousarray(b.envelopes if b.envelopes.size else np.zeros((n, 0, 4)))
    ly = np.ascontiguousarray(b.lyapunov if b.lyapunov.size else np.zeros((n, 0, K.N_LY)))
    radius = np.full(n, -1.0) if b.switch_radius is None else b.switch_radius
    xs, us, ds = np.empty((n, nsave, 3)), np.empty((n, nsave)), np.empty((n, nsave))
    uas = np.empty((n, nsave))
    integ, reason = np.empty((n, 2)), np.empty(n, dtype=np.int64)
    t_exit, x_exit, n_valid = np.empty(n), np.empty((n, 3)), np.empty(n, dtype=np.int64)
    mon, ratio = np.empty((n, K.N_MON)), np.empty((n, env.shape[1]))
    lyap_out = np.empty((n, ly.shape[1], K.N_LO))
    c = np.ascontiguousarray
    every = b.save_every if b.monitor_every is None else b.monitor_every
    K.integrate(c(b.x0, float), c(b.model, float), c(b.ctrl, float), c(b.ref, float),
                c(d.sin_amp, float), c(d.sin_freq, float), c(d.sin_phase, float),
                c(d.pc_values, float), c(d.pc_width, float), _table(b), c(radius, float), env,
                ly, _options(b), *(c(a, float) for a in METHODS[b.method]), float(b.t0),
                float(b.dt), b.nsteps, b.save_every, int(every), float(b.t_tail),
                float(b.cos_min), float(b.u_max), STATE_TOL, xs, us, uas, ds,
                integ, reason, t_exit, x_exit, n_valid, mon, ratio, lyap_out)
    times = b.t0 + np.arange(nsave) * (b.dt * b.save_every)
    valid = np.arange(nsave)[None, :] < n_valid[:, None]
    return Trajectories(b, times, xs, us, ds, valid, reason, t_exit, x_exit, integ, mon, ratio,
                        uas, lyap_out)


# the kernel compiles once per (lookup term or not) x (options or not); the suite runs
# three of them: the plain Monte Carlo, the practical options, the lookup term
SPECIALISATIONS = 3
KINDS = {(False, False): "plain", (False, True): "practical-options", (True, False): "lookup-term",
         (True, True): "lookup-term and practical-options"}
_TABLE_ARG, _OPTS_ARG = 9, 13   # positions of `table` and `opts` in K.integrate's signature


class KernelCompiling(UserWarning):
    """The kernel is about to be compiled (about a minute, once per install and source)."""


def _kind(b: Batch) -> tuple[bool, bool]:
    return (_table(b) is not None, _options(b) is not None)


def _cached_kinds() -> set[tuple[bool, bool]] | None:
    """The specialisations in numba's on-disk cache for the current source (None when it
    cannot tell)."""
    try:
        index = K.integrate._cache._cache_file._load_index()
        return {(str(sig[_TABLE_ARG]) != "none", str(sig[_OPTS_ARG]) != "none")
                for sig, *_ in index}
    except Exception:  # noqa: BLE001 - numba internals; unknown means "not cached"
        return None


@functools.lru_cache(maxsize=None)
def announce_compile(kind: tuple[bool, bool] = (False, False)) -> None:
    """Warn once per process and specialisation, before its first simulation, when numba
    must compile it (each compiles on first use; `warmup` compiles them ahead)."""
    cached = _cached_kinds()
    if cached is not None and kind in cached:
        return
    warnings.warn(f"compiling the simulation kernel ({KINDS[kind]} specialisation; once, numba "
                  "caches it) ...", KernelCompiling, stacklevel=3)


def kernel_cached(kinds=None) -> bool:
    """Whether numba's on-disk cache holds the kernel's specialisations `kinds` (default:
    every one the suite runs) for the current source (False when it cannot tell: then
    warmup may announce a compilation that turns out to be a cache load)."""
    cached = _cached_kinds()
    wanted = set(KINDS) - {(True, True)} if kinds is None else set(kinds)
    return cached is not None and wanted <= cached


WARMUP_KINDS = ((False, False), (False, True), (True, False))   # plain first: every=False


def _asked(every: bool) -> tuple[tuple[bool, bool], ...]:
    return WARMUP_KINDS if every else WARMUP_KINDS[:1]


def due_kinds(every: bool = True) -> list[tuple[bool, bool]]:
    """The specialisations `warmup(every=every)` would compile: those not in numba's cache
    (every one asked for when the cache cannot tell)."""
    cached = _cached_kinds() or set()
    return [k for k in _asked(every) if k not in cached]


def compile_kind(kind: tuple[bool, bool]) -> None:
    """Compile one specialisation (or load it from numba's cache): a 0.02 s run of its kind."""
    from analysis.params import paper
    extra = {}
    if kind[0]:
        extra = {"lookup": LookupTable(np.array([-1.0, 1.0]), np.array([-1.0, 1.0]), np.zeros((2, 2))),
                 "switch_radius": 0.0}
    if kind[1]:
        extra["actuator_limit"] = 1.0
    with warnings.catch_warnings():   # the caller announces a compilation
        warnings.simplefilter("ignore", KernelCompiling)
        simulate(batch(paper(), t_final=0.02, **extra))


def serialised_cache_saves(lock_path: str) -> bool:
    """Make this process's numba cache writes take a file lock at lock_path, so processes
    compiling specialisations of the same function side by side take turns at its cache
    index (one file per function, which each save reads, extends and rewrites: two saves
    at once could lose an entry or give two the same data file). False, changing nothing,
    when numba's cache file class is not the one this knows (then compile one at a time)."""
    try:
        import fcntl

        from numba.core.caching import IndexDataCacheFile
        save = IndexDataCacheFile.save
    except (ImportError, AttributeError):
        return False

    def locked(self, key, data):
        with open(lock_path, "a") as f:
            fcntl.flock(f, fcntl.LOCK_EX)
            save(self, key, data)
    IndexDataCacheFile.save = locked
    return True


def warmup(notify=None, every: bool = True) -> bool:
    """Compile the kernel's specialisations, or load them from numba's cache (about a
    second): every one the suite runs, or with every=False only the plain Monte Carlo's
    (the others compile on first use, announced by `simulate`). notify(message) is called
    first when a compilation is due (tens of seconds per specialisation, once per install
    and source change), so a caller can say so instead of a claim stalling silently
    (`reproduce.compile` compiles them side by side first). Returns whether a compilation
    was due."""
    due = due_kinds(every)
    if due and notify is not None:
        notify(f"compiling the simulation kernel ({', '.join(KINDS[k] for k in due)}; once, "
               "numba caches it) ...")
    for kind in _asked(every):
        compile_kind(kind)
    K.gaussian3(np.uint64(0), 0)
    K.start_keys(np.uint64(0), np.zeros((1, 3), np.uint64))
    return bool(due)
