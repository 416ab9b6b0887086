"""Nonlinear scenarios of the practical questions: (21) in the compiled kernel with its
practical options (true plant, actuator limit and rate, zero-order hold, sensor noise), read
into small value objects; `table_batch` is the baseline table's scenario, run by the kernel
for (21) and by `baseline_sim` for the linear laws.

"Tracks" means: the run stays in the controller's domain to t_final and its tail error
max |e1| over t >= t_tail is at most a tolerance (params.practice.track_tol).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis.params import PRACTICE_STEP, PRACTICE_TABLE_STEP, Params
from analysis.simulation import core as S
from analysis.simulation import measures as C
from analysis.startset import StartSet, start_set

# RK4 step for every scenario here: 0.005 s resolves the fastest closed-loop pole of (21)
# (|s| ~ 12.6 1/s at sigma = 0.1, dt |s| ~ 0.06) and of the LQR baseline (~11 1/s); the
# kernel's default 0.01 s is its accuracy reference at 1e-6 on the paper's scenario.
DT = PRACTICE_STEP
T_REGION = 30.0   # [s] region maps: by then the slowest mode (~1.2 1/s) has decayed e^-36
T_TASK = 60.0     # [s] the Fig. 5 task; the tail is t >= T_TASK / 2


def tracked(tr: S.Trajectories, tolerance: float) -> np.ndarray:
    """(B,) completed and tail max |e1| <= tolerance."""
    return tr.completed & (tr.monitor("tail_max_abs_e1") <= tolerance)


# The level starts of a scenario (analysis.startset.start_set): a scan of LEVEL_POINTS
# level starts on [-LEVEL_SPAN, LEVEL_SPAN] m (resolution 0.02 m), each edge bisected to
# LEVEL_TOL and re-found at half the step. A set, not an interval around 0.
LEVEL_SPAN = 1.0
LEVEL_POINTS = 101
LEVEL_TOL = 1e-4


def level_set(params: Params, tolerance: float, *, actuator_limit=None, actuator_rate=None,
              sigma=None, span: float = LEVEL_SPAN, points: int = LEVEL_POINTS,
              tol: float = LEVEL_TOL) -> StartSet:
    """The level-start depth errors e1(0) (x0 = (e1, 0, 0)) from which the scenario tracks
    over T_REGION, with the given practical options."""
    def predicate(dt):
        steps = int(round(T_REGION / dt))

        def ok(e1):
            e1 = np.atleast_1d(np.asarray(e1, float))
            x0 = np.column_stack([e1, np.zeros(len(e1)), np.zeros(len(e1))])
            return tracked(S.simulate(S.batch(params, x0=x0, sigma=sigma, t_final=T_REGION, dt=dt,
                                              save_every=steps, t_tail=T_REGION / 2,
                                              actuator_limit=actuator_limit,
                                              actuator_rate=actuator_rate)), tolerance)
        return ok
    return start_set(predicate(DT), -span, span, points, tol, unit="m", fine=predicate(DT / 2))


@dataclass(frozen=True)
class RegionMap:
    """tracked (len(depths), len(pitches)) from x0 = (e1, x2, 0); reason as the kernel's;
    level_starts: the level starts' set (level_set) under the same options, or None."""
    depths: np.ndarray
    pitches: np.ndarray
    tracked: np.ndarray
    reason: np.ndarray
    level_starts: StartSet | None = None

    @property
    def fraction(self) -> float:
        return float(self.tracked.mean())

    def level(self) -> StartSet | None:
        return self.level_starts


def region_map(params: Params, depths, pitches, tolerance: float, *, actuator_limit=None,
               actuator_rate=None, sigma=None, level: bool = True) -> RegionMap:
    e, th = np.meshgrid(np.asarray(depths, float), np.asarray(pitches, float), indexing="ij")
    x0 = np.column_stack([e.ravel(), th.ravel(), np.zeros(e.size)])
    steps = int(round(T_REGION / DT))
    tr = S.simulate(S.batch(params, x0=x0, sigma=sigma, t_final=T_REGION, dt=DT, save_every=steps,
                            t_tail=T_REGION / 2, actuator_limit=actuator_limit,
                            actuator_rate=actuator_rate))
    starts = (level_set(params, tolerance, actuator_limit=actuator_limit, actuator_rate=actuator_rate,
                        sigma=sigma) if level else None)
    return RegionMap(np.asarray(depths, float), np.asarray(pitches, float),
                     tracked(tr, tolerance).reshape(e.shape), tr.reason.reshape(e.shape), starts)


def task(params: Params, **options) -> S.Batch:
    """Fig. 5's task (params' initial state and d_q) over T_TASK s with the given options."""
    return S.batch(params, t_final=T_TASK, dt=DT, t_tail=T_TASK / 2,
                   save_every=int(round(0.05 / DT)), **options)


@dataclass(frozen=True)
class SigmaRow:
    """One sigma of the trade-off: the saturated task's tail error (inf when it does not
    track), the unsaturated task's peak command [rad] (over the part before its run leaves
    the domain, where u is undefined, when `unsaturated_completed` is False), the saturated
    level starts' set [m], and whether Theorem 4's N2 > 0 holds there."""
    sigma: float
    tail_saturated: float
    tracks_saturated: bool
    peak_command: float
    level_starts: StartSet
    n2_positive: bool
    unsaturated_completed: bool


def sigma_tradeoff(params: Params, sigmas, depths, limit: float, tolerance: float,
                   progress=None) -> list[SigmaRow]:
    """The sigma trade-off of (21) under saturation (one kernel batch per sigma)."""
    n2 = C.constants(params, np.asarray(sigmas, float), params.disturbance.bound).N2
    rows = []
    items = list(zip(sigmas, n2))
    for s, n in (items if progress is None else progress(items, "sigma trade-off")):
        free = S.simulate(task(params, sigma=s))
        sat = S.simulate(task(params, sigma=s, actuator_limit=limit))
        ok = bool(tracked(sat, tolerance)[0])
        starts = level_set(params, tolerance, actuator_limit=limit, sigma=s,
                           span=float(np.max(np.abs(depths))))
        rows.append(SigmaRow(float(s), float(sat.monitor("tail_max_abs_e1")[0]) if ok else float("inf"),
                             ok, float(free.monitor("max_abs_u")[0]), starts, bool(n > 0),
                             bool(free.completed[0])))
    return rows


@dataclass(frozen=True)
class Sweep:
    """One scenario per value: values, tracked (bool), tail error [m] (nan if not completed),
    peak command [rad], RMS applied angle over the tail [rad] (nan if not completed: a run
    that leaves the domain has no steady RMS, and the kernel's monitor reads 0 for one that
    stops before the tail starts), the kernel's exit reasons."""
    values: np.ndarray
    tracked: np.ndarray
    tail: np.ndarray
    peak: np.ndarray
    rms: np.ndarray
    reason: np.ndarray


def _sweep(values, tr: S.Trajectories, tolerance: float) -> Sweep:
    tail = tr.completed_monitor("tail_max_abs_e1")
    return Sweep(np.asarray(values, float), tracked(tr, tolerance), tail, tr.monitor("max_abs_u"),
                 steady_rms(tr), tr.reason)


def steady_rms(tr: S.Trajectories) -> np.ndarray:
    """(B,) RMS applied angle over the tail of each run that completed, nan otherwise."""
    return tr.completed_monitor("rms_u")


def gain_sweep(params: Params, ratios, tolerance: float) -> Sweep:
    """The task with the plant's input gain k_true = ratio * k_model (controller unchanged)."""
    m = params.model
    base = np.array([m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain])
    plants = np.tile(base, (len(ratios), 1))
    plants[:, 3] *= np.asarray(ratios, float)
    return _sweep(ratios, S.simulate(task(params, plant=plants)), tolerance)


def period_sweep(params: Params, periods, tolerance: float) -> Sweep:
    """The task under a zero-order-hold controller at each period (multiples of DT)."""
    return _sweep(periods, S.simulate(task(params, sample_period=np.asarray(periods, float))),
                  tolerance)


def noise_sweep(params: Params, scales, base_std, period: float, seeds: int,
                tolerance: float) -> Sweep:
    """The task with sensor noise scale * base_std, sampled (ZOH, noise drawn per sample) at
    `period`, `seeds` noise seeds per scale; per scale: tracked by every seed, the worst tail
    and the mean RMS over the seeds (each nan if a seed did not complete), the largest peak."""
    scales = np.asarray(scales, float)
    std = scales[:, None] * np.asarray(base_std, float)[None, :]
    runs = [S.simulate(task(params, noise_std=std, sample_period=period, noise_seed=seed))
            for seed in range(seeds)]
    tails = np.stack([r.completed_monitor("tail_max_abs_e1") for r in runs])
    return Sweep(scales, np.all([tracked(r, tolerance) for r in runs], axis=0), tails.max(axis=0),
                 np.max([r.monitor("max_abs_u") for r in runs], axis=0),
                 np.mean([steady_rms(r) for r in runs], axis=0),
                 np.max([r.reason for r in runs], axis=0))


def uncertain_plants(params: Params, size: int, spread: float, seed: int,
                     matched_only: bool = True) -> np.ndarray:
    """(size, 4) plants: each of a, b, k (and c unless matched_only) times U(1 - spread,
    1 + spread). a, b, k enter the x3 equation along q* (matched: Theorem 4's theta_u);
    c enters x1' = -c sin x2 (not along q*: the theorem does not allow it)."""
    m = params.model
    base = np.array([m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain])
    rng = np.random.default_rng(seed)
    factors = rng.uniform(1 - spread, 1 + spread, (size, 4))
    if matched_only:
        factors[:, 0] = 1.0
    return base * factors


def matched_theta_u(tr: S.Trajectories) -> np.ndarray:
    """theta_u(t) = (1/a_t - 1/a_m) x3 + (1/b_t - 1/b_m) sin x2 + (k_t - k_m) u_applied, (B, S):
    the plant's x3 equation is the model's plus q* theta_u (c_t = c_m required)."""
    m, p = tr.batch.model, tr.batch.true_plant
    x2, x3 = tr.x[..., 1], tr.x[..., 2]
    return ((1 / p[:, 2:3] - 1 / m[:, 2:3]) * np.sin(x2) + (1 / p[:, 1:2] - 1 / m[:, 1:2]) * x3
            + (p[:, 3:4] - m[:, 3:4]) * tr.u_applied)


def ratio_47_with_uncertainty(tr: S.Trajectories, k: C.BoundConstants,
                              with_theta_u: bool = True, gain: float = 1.0) -> np.ndarray:
    """max over valid samples of |e1| / (47)'s right side with S(t) = sup_{s<=t}
    |theta_d + theta_u| measured on the samples, (B,). Needs save_every = 1 (every step).
    with_theta_u=False drops the uncertainty from S (the bound as if theta_u = 0); gain scales
    the disturbance term (1 = (47); 0 = the decay term alone, a wrong bound)."""
    theta = np.abs(tr.theta + (matched_theta_u(tr) if with_theta_u else 0.0))
    sup = np.maximum.accumulate(np.where(tr.valid, theta, 0.0), axis=1)
    sdl = k.sigma * k.delta * k.lam_min
    v0 = C.initial_v(tr.batch, k)
    bound = (np.sqrt(v0 / sdl)[:, None] * np.exp(-(k.N2 / (2 * k.omega2))[:, None] * tr.times)
             + gain * np.sqrt(k.omega2 / (2 * k.N2 * sdl))[:, None] * sup + C.STATE_TOL)
    e1 = np.abs(tr.errors()[..., 0])
    return np.max(np.where(tr.valid, e1 / bound, 0.0), axis=1)


T_TABLE = 40.0   # [s] the baseline table's runs; tail t >= 20 s (slowest LQR mode ~2 1/s)
DT_TABLE = PRACTICE_TABLE_STEP  # [s] RK4 step of the table: |s| dt <= 0.13 for every fastest pole


def table_batch(params: Params, x0, limit: float, noise_std, period: float) -> S.Batch:
    """The baseline table's scenario: starts x0 (B, 3), the parameters' d_q, +-limit, sensor noise
    sampled with a ZOH controller at `period`; one batch for every controller."""
    return S.batch(params, x0=x0, t_final=T_TABLE, dt=DT_TABLE, t_tail=T_TABLE / 2,
                   save_every=int(round(T_TABLE / DT_TABLE)), actuator_limit=limit,
                   noise_std=noise_std, sample_period=period, noise_seed=0)
