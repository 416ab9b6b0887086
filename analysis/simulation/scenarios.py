"""Scenarios for the dynamic claims: the Monte-Carlo batches, the region-of-attraction
map and the integrator accuracy estimate (the level-start sets are in `level_starts`). A scenario builds a batch,
simulates it once (`analysis.simulation.core.simulate`) and reads it with
`analysis.simulation.measures`; nothing here is read back by those modules.

All random draws come from numpy Generators with explicit seeds.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from analysis.simulation import measures as C
from analysis.simulation import core as S
from analysis.simulation.disturbances import random_mix
from analysis.params import Params

# Monte-Carlo parts (chosen): starts near the reference (inside the depth region of
# attraction found for sigma = 0.1) over the full horizon, and wide starts (exits, starts
# outside B_r for (55)) over 30 s, by which the slowest closed-loop mode (~1/s) has decayed
# to e^-30. RK4 steps: each part's accuracy estimate (`accuracy`, Richardson, every completed
# start of its first batch) must stay below measures.STATE_TOL = 1e-6, else `montecarlo_steps`
# halves the step. At the defaults: near 2.0e-7 at 0.005 s (1000 runs); wide 3.7e-6 at
# 0.001 s (one of its 237 completed runs above 1e-6, the 99th percentile 1e-7), so it runs at
# 0.0005 s (2.3e-7).
NEAR_BOX = ((-0.15, 0.15), (-0.3, 0.3), (-0.5, 0.5))
WIDE_BOX = ((-0.6, 0.6), (-1.5, 1.5), (-15.0, 15.0))
MC_PARTS = (  # (name, box, share of the trajectories, dt [s], horizon [s] or None = params)
    ("near", NEAR_BOX, 0.8, 0.005, None),
    ("wide", WIDE_BOX, 0.2, 0.001, 30.0),
)
MC_SEED = 20261213
MC_SAVE_DT = 0.1  # sample spacing for (41), (46), (55) on the Monte-Carlo runs [s]
# The steps of MC_PARTS were chosen at sigma = 0.1. The closed loop's time scale is
# sigma: the error dynamics' poles are eig(A_pvc) / sigma (11)-(14), so below this sigma
# the step shrinks in proportion (an audit at sigma = 0.05 gets half the step and the
# accuracy of the defaults, instead of an `inconclusive`); above it the step is kept.
MC_SIGMA = 0.1


def scaled_step(dt: float, sigma: float) -> float:
    """dt * min(1, sigma / MC_SIGMA), rounded down to MC_SAVE_DT / k (k integer) so the
    monitor samples stay on the step grid; dt itself at sigma >= MC_SIGMA."""
    raw = dt * min(1.0, float(sigma) / MC_SIGMA)
    return MC_SAVE_DT / int(np.ceil(MC_SAVE_DT / raw - 1e-9))


def mc_parts(params: Params) -> tuple:
    """MC_PARTS with each box's pitch range limited to the domain the parameters declare,
    |x2| <= params.domain.pitch_max (where Theorem 4's suprema are taken and the certified
    region must stay), so every start lies in it. The draws are the same numbers scaled into
    the box, so where the domain holds the box (the defaults: 1.5 < pitch_max) nothing changes."""
    cap = float(params.domain.pitch_max)
    return tuple((name, (e1, (max(lo, -cap), min(hi, cap)), x3), share, dt, horizon)
                 for name, (e1, (lo, hi), x3), share, dt, horizon in MC_PARTS)


def initial_states(rng: np.random.Generator, size: int, box, params: Params) -> np.ndarray:
    """Uniform in box = ((e1 lo, hi), (x2 lo, hi), (x3 lo, hi)), shape (size, 3).

    x1(0) = e1(0) since y_t(0) = A sin 0 = 0."""
    lo, hi = np.array(box).T
    return rng.uniform(lo, hi, (size, 3))


def with_envelopes(b: S.Batch, readings) -> S.Batch:
    """The batch with each reading's (47) envelope and (41), (46), (55) rows attached for
    the kernel's monitors (J = R = len(readings))."""
    env = np.stack([C.envelope_47(b, k) for k in readings], axis=1)
    ly = np.stack([C.lyapunov_rows(k) for k in readings], axis=1)
    return dataclasses.replace(b, envelopes=env, lyapunov=ly)


def montecarlo_batches(params: Params, size: int = 10_000, chunk: int = 1_000,
                       seed: int = MC_SEED, steps: dict | None = None):
    """`size` trajectories split over `mc_parts(params)`, in batches of at most `chunk`; disturbances
    `random_mix` with sup |theta| <= params.disturbance.bound; each part's step from
    `steps` (part name -> dt, e.g. from `montecarlo_steps`), default the part's step
    scaled to the parameters' sigma (`scaled_step`). Yields (part name, Batch). The
    batches save only the first and last state: the bounds are monitored in the kernel
    every MC_SAVE_DT (monitor_every), so memory stays flat whatever the size."""
    rng = np.random.default_rng(seed)
    for name, box, share, part_dt, horizon in mc_parts(params):
        dt = scaled_step(part_dt, params.controller.sigma) if steps is None else steps[name]
        t_final = params.simulation.t_final if horizon is None else horizon
        total = int(round(share * size))
        nsteps = int(round(t_final / dt))
        for start in range(0, total, chunk):
            n = min(chunk, total - start)
            x0 = initial_states(rng, n, box, params)
            dist = random_mix(rng, n, params.disturbance.bound, t_final, dt)
            yield name, S.batch(params, x0=x0, disturbance=dist, dt=dt, t_final=t_final,
                                save_every=nsteps, t_tail=0.5 * t_final,
                                monitor_every=int(round(MC_SAVE_DT / dt)))


EARLY_EXIT = 2.0   # [s] `accuracy` drops the starts that leave the domain by then before its full runs
MAX_HALVINGS = 4  # at most 16x the scaled step's work before the estimate is reported as is


def montecarlo_steps(params: Params, size: int = 10_000, chunk: int = 1_000,
                     seed: int = MC_SEED, tol: float = S.STATE_TOL) -> dict:
    """Each part's step: `scaled_step`, halved (at most MAX_HALVINGS times) while the
    `accuracy` estimate on the part's first batch exceeds tol, so the step follows the
    closed loop's own time scale where sigma alone does not predict it (the transients of
    the same starting box sharpen faster than 1/sigma). Returns {part: {"dt", "estimate",
    "runs_used", "halvings"}} (estimate None: no run of the part's first batch stays in the
    domain, so no step is judged)."""
    out = {}
    for name, _, _, part_dt, _ in MC_PARTS:
        dt = scaled_step(part_dt, params.controller.sigma)
        for halvings in range(MAX_HALVINGS + 1):
            steps = {n: dt for n, *_ in MC_PARTS}
            first = next(b for part, b in montecarlo_batches(params, size, chunk, seed, steps)
                         if part == name)
            est, used = accuracy(first)
            if est is None or est <= tol or halvings == MAX_HALVINGS:
                break
            dt /= 2
        out[name] = {"dt": dt, "estimate": est, "runs_used": used, "halvings": halvings}
    return out


def run_and_summarise(b: S.Batch, readings) -> C.Summary:
    """Attach the (47) envelopes, simulate (`simulate_packed`), summarise."""
    return C.summarise(simulate_packed(with_envelopes(b, readings)), readings)


def simulate_packed(b: S.Batch, probe: float = EARLY_EXIT) -> S.Trajectories:
    """S.simulate(b), the same numbers, with the starts that leave the domain within the first
    `probe` seconds given kernel chunks of their own (ordered by exit time), the others first.

    The kernel integrates S.LANES trajectories per chunk until every one has stopped, and
    each trajectory's numbers do not depend on its place in the batch (its noise key comes
    from its start); in the wide box most starts leave within a second or two, so a chunk
    of randomly drawn starts almost always holds one that runs the whole horizon. A probe
    run of `probe` seconds (no monitors, about probe / t_final of the cost) finds them;
    the runs are put back in b's order."""
    if b.size <= S.LANES or b.t_final <= probe:
        return S.simulate(b)
    steps = int(round(probe / b.dt))
    head = _unmonitored(b, np.arange(b.size), steps * b.dt, save_every=steps)
    if head.completed.all():
        return S.simulate(b)
    order = np.lexsort((np.where(head.completed, 0.0, head.t_exit), ~head.completed))
    return S.simulate(b.take(order)).take(np.argsort(order), b)


def _unmonitored(b: S.Batch, idx, t_end: float, **step) -> S.Trajectories:
    """The starts `idx` of b simulated to t_end without its (47) envelopes and (41), (46),
    (55) monitors (step: the step and sampling changed, as Batch.take takes them)."""
    none = dict(envelopes=np.zeros((len(idx), 0, 4)), lyapunov=np.zeros((len(idx), 0, S.N_LY)),
                monitor_every=None)
    return S.simulate(b.take(idx, t_final=t_end, **step, **none))


def roa_map(params: Params, sigma: float, depth_errors, pitches, t_final: float = 30.0):
    """Whether the closed loop tracks from x0 = (y_t(0) + e1, x2, 0) without leaving the
    domain over [0, t_final], on the grid depth_errors x pitches. Returns (ok, t_exit),
    each shape (len(depth_errors), len(pitches))."""
    e, th = np.meshgrid(np.asarray(depth_errors, float), np.asarray(pitches, float), indexing="ij")
    x0 = np.column_stack([e.ravel(), th.ravel(), np.zeros(e.size)])
    steps = int(round(t_final / S.DEFAULT_DT))
    tr = S.simulate(S.batch(params, x0=x0, sigma=sigma, t_final=t_final, save_every=steps))
    return tr.completed.reshape(e.shape), tr.t_exit.reshape(e.shape)


def accuracy(b: S.Batch, t_final: float = 20.0) -> tuple[float | None, int]:
    """Richardson estimate of max ||e_bar error|| of RK4 at b.dt on [0, t_final] over every
    start of b that stays in the domain in both runs: 2^p/(2^p - 1) max |e_bar(dt) -
    e_bar(dt/2)|. t_final = 20 s covers the transient (slowest closed-loop mode ~1/s);
    afterwards errors only shrink.

    Every start, not a selection: the largest ||e_bar(0)|| are not the largest errors (in
    the wide box at the defaults the 400 largest all leave the domain, and the worst error
    is at a start in the smallest fifth). Runs that leave the domain are left out: near
    |cos x2| = 0 the loop's rates grow without bound and no fixed step is accurate there,
    and the claims judge completed runs only. Returns (estimate, runs used); the estimate
    is None when no start of b stays in the domain in both runs (nothing to estimate on)."""
    every = int(round(MC_SAVE_DT / b.dt))
    # the starts that leave the domain within the first EARLY_EXIT s, dropped first: the same
    # steps as the coarse run's beginning, so exactly the coarse run's early exits (most of
    # the wide box's), and the full-length runs fill fewer kernel chunks
    head = min(EARLY_EXIT, t_final)
    early = _unmonitored(b, np.arange(b.size), head, save_every=int(round(head / b.dt)))
    stay = np.nonzero(early.completed)[0]
    if not len(stay):
        return None, 0
    coarse = _unmonitored(b, stay, t_final, save_every=every)
    if not coarse.completed.any():
        return None, 0
    fine = _unmonitored(b, stay[coarse.completed], t_final, dt=b.dt / 2, save_every=2 * every)
    keep = fine.completed
    if not keep.any():
        return None, 0
    diff = np.abs(coarse.ebar()[coarse.completed][keep] - fine.ebar()[keep])
    gain = 2.0 ** S.ORDERS[b.method] / (2.0 ** S.ORDERS[b.method] - 1)  # Richardson, order p
    return float(gain * diff.max()), int(keep.sum())
