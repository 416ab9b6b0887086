"""Scenarios for the dynamic claims: Figure 5's run, the Monte-Carlo batch, the
sigma sweep and the region-of-attraction map; and the per-trajectory summary
every dynamic claim reads.

All random draws come from numpy Generators with explicit seeds.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis import sim_checks as C
from analysis import simulation as S
from analysis.disturbances import random_mix
from analysis.params import Params

# Monte-Carlo initial-state boxes (chosen): half near the reference (inside the
# depth region of attraction found for sigma = 0.1), half wide, so that starts
# outside B_r (needed by (55)) and domain exits are both represented.
NEAR_BOX = ((-0.15, 0.15), (-0.3, 0.3), (-0.5, 0.5))
WIDE_BOX = ((-0.6, 0.6), (-1.5, 1.5), (-15.0, 15.0))
MC_SEED = 20261213
MC_SAVE_DT = 0.1  # sample spacing for (41), (46), (55) on the Monte-Carlo runs [s]


def initial_states(rng: np.random.Generator, size: int, box, params: Params) -> np.ndarray:
    """Uniform in box = ((e1 lo, hi), (x2 lo, hi), (x3 lo, hi)), shape (size, 3).

    x1(0) = e1(0) since y_t(0) = A sin 0 = 0."""
    lo, hi = np.array(box).T
    return rng.uniform(lo, hi, (size, 3))


def with_envelopes(b: S.Batch, readings) -> S.Batch:
    """The batch with the (47) envelopes of each reading attached (J = len(readings))."""
    env = np.stack([C.envelope_47(b, k) for k in readings], axis=1)
    return S.Batch(**{**{f: getattr(b, f) for f in b.__dataclass_fields__}, "envelopes": env})


def montecarlo_batches(params: Params, size: int = 10_000, chunk: int = 1_000,
                       seed: int = MC_SEED, dt: float = S.DEFAULT_DT):
    """`size` trajectories over params.simulation.t_final in batches of `chunk`:
    initial states half NEAR_BOX, half WIDE_BOX; disturbances `random_mix` with
    sup |theta| <= params.disturbance.bound. Yields Batch objects (no envelopes)."""
    rng = np.random.default_rng(seed)
    t_final = params.simulation.t_final
    save_every = int(round(MC_SAVE_DT / dt))
    for start in range(0, size, chunk):
        n = min(chunk, size - start)
        near = initial_states(rng, n // 2, NEAR_BOX, params)
        wide = initial_states(rng, n - n // 2, WIDE_BOX, params)
        dist = random_mix(rng, n, params.disturbance.bound, t_final, dt)
        yield S.batch(params, x0=np.vstack([near, wide]), disturbance=dist, dt=dt,
                      save_every=save_every, t_tail=0.5 * t_final)


@dataclass(frozen=True)
class Summary:
    """Per-trajectory results, arrays of shape (B,) or (B, J) for J readings.

    ratio_* are observed / bound (<= 1: the bound holds); excess_41 is
    max_t (dV/dt - rhs(41)) with scale_41 the size of the terms.
    """
    labels: tuple[str, ...]
    x0: np.ndarray
    reason: np.ndarray
    t_exit: np.ndarray
    ebar0: np.ndarray
    radius: np.ndarray
    ratio_47: np.ndarray
    ratio_49: np.ndarray
    ratio_46: np.ndarray
    excess_41: np.ndarray
    scale_41: np.ndarray
    ratio_55: np.ndarray
    tail_ebar: np.ndarray
    tail_e1: np.ndarray
    max_u: np.ndarray
    sup_theta: np.ndarray

    @property
    def completed(self) -> np.ndarray:
        return self.reason == 0

    @staticmethod
    def concatenate(parts) -> "Summary":
        parts = list(parts)
        fields = Summary.__dataclass_fields__
        return Summary(parts[0].labels, *(np.concatenate([getattr(p, f) for p in parts])
                                          for f in fields if f != "labels"))


def summarise(tr: S.Trajectories, readings) -> Summary:
    """Every dynamic check on one simulated batch (readings as in the envelopes)."""
    stack = lambda f: np.stack([f(k) for k in readings], axis=1)  # noqa: E731
    ex = [C.excess_41(tr, k) for k in readings]
    return Summary(
        labels=tuple(k.label for k in readings), x0=tr.batch.x0, reason=tr.reason,
        t_exit=tr.t_exit, ebar0=np.linalg.norm(C.initial_ebar(tr.batch), axis=1),
        radius=stack(lambda k: k.r), ratio_47=tr.envelope_ratio,
        ratio_49=stack(lambda k: C.ratio_49(tr, k)), ratio_46=stack(lambda k: C.ratio_46(tr, k)),
        excess_41=np.stack([e for e, _ in ex], axis=1), scale_41=np.stack([s for _, s in ex], axis=1),
        ratio_55=stack(lambda k: C.ratio_55(tr, k)), tail_ebar=tr.monitor("tail_max_ebar"),
        tail_e1=tr.monitor("tail_max_abs_e1"), max_u=tr.monitor("max_abs_u"),
        sup_theta=tr.monitor("sup_theta"))


def run_and_summarise(b: S.Batch, readings) -> Summary:
    """Attach the (47) envelopes, simulate, summarise."""
    return summarise(S.simulate(with_envelopes(b, readings)), readings)


def roa_map(params: Params, sigma: float, depth_errors, pitches, t_final: float = 30.0):
    """Whether the closed loop tracks from x0 = (y_t(0) + e1, x2, 0) without leaving the
    domain over [0, t_final], on the grid depth_errors x pitches. Returns (ok, t_exit),
    each shape (len(depth_errors), len(pitches))."""
    e, th = np.meshgrid(np.asarray(depth_errors, float), np.asarray(pitches, float), indexing="ij")
    x0 = np.column_stack([e.ravel(), th.ravel(), np.zeros(e.size)])
    steps = int(round(t_final / S.DEFAULT_DT))
    tr = S.simulate(S.batch(params, x0=x0, sigma=sigma, t_final=t_final, save_every=steps))
    return tr.completed.reshape(e.shape), tr.t_exit.reshape(e.shape)


def depth_limits(params: Params, sigma: float, t_final: float = 30.0, span: float = 2.0,
                 points: int = 400) -> tuple[float, float]:
    """(most negative, most positive) initial depth error e1(0) from a level start
    (x2 = x3 = 0) for which the loop completes, to within 2 span / points^2 m:
    a grid, then a second grid inside the bracket of the first failure."""
    out = []
    for sign in (-1.0, 1.0):
        lo, hi = 0.0, span
        for _ in range(2):
            grid = np.linspace(lo, hi, points)
            ok, _ = roa_map(params, sigma, sign * grid, [0.0], t_final)
            bad = np.nonzero(~ok[:, 0])[0]
            if not len(bad):
                lo = hi
                break
            k = bad[0]
            lo, hi = grid[max(k - 1, 0)], grid[k]
        out.append(sign * lo)
    return out[0], out[1]
