"""Evaluating candidates in this process, and the simulated saturated region.

`evaluate_candidate(spec_settings, base_params, controller, values)` is the whole work of
one candidate (the same function the Dask tasks of reproduce/design run): its Params, then
`judge`; a candidate whose parameters the validation refuses becomes a row with the error.
`simulated_saturated_starts` is the set of level starts the loop tracks under the
certificate's own assumptions (the limit, the ends of the gain range, the disturbance and
its sign; no rate limit, sampling or noise), as an analysis.startset.StartSet, the
simulated counterpart of the certified level-start interval.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from analysis.design.judge import DT, judge
from analysis.design.search import Candidate, candidate_params
from analysis.design.spec import DesignSpec
from analysis.params import ParameterError, Params
from analysis.practice import scenarios as PS
from analysis.simulation import core as S
from analysis.simulation.disturbances import sinusoids
from analysis.startset import StartSet, start_set


def evaluate_candidate(spec: DesignSpec, cand: Candidate) -> dict[str, Any]:
    values = cand.values(spec)
    row: dict[str, Any] = {"controller": cand.controller, **values, "u": list(cand.u)}
    try:
        params = candidate_params(spec, cand.controller, values)
    except ParameterError as exc:
        return {**row, "feasible": False, "error": str(exc)}
    out = judge(params, cand.controller, spec.settings())
    return {**row, **out, "controller_kind": cand.controller, "error": None}


def local_evaluator(spec: DesignSpec):
    """evaluate(cands) -> rows, in this process (tests, small searches)."""
    return lambda cands: [evaluate_candidate(spec, c) for c in cands]


def simulated_saturated_starts(params: Params, gain_ratio, lo: float, hi: float, n: int = 41,
                               t_final: float = 40.0, tol: float = 1e-3) -> StartSet:
    """Level starts e1(0) in [lo, hi] that track (tail |e1| <= practice.track_tol) for every
    end of the gain range and both signs of the disturbance, with the limit only."""
    ratios = sorted(set(float(k) for k in gain_ratio))
    m, d = params.model, params.disturbance
    limit = math.radians(params.simulation.actuator_limit_deg)

    def ok(depths: np.ndarray) -> np.ndarray:
        rows = [(e, k, s) for e in depths for k in ratios for s in (1.0, -1.0)]
        b = S.batch(params, x0=np.array([[e, 0.0, 0.0] for e, _, _ in rows]),
                    plant=np.array([[m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain * k]
                                    for _, k, _ in rows]),
                    disturbance=sinusoids(np.array([[s * d.amplitude] for *_, s in rows]),
                                          np.full((len(rows), 1), d.frequency)),
                    t_final=t_final, dt=DT, t_tail=t_final / 2,
                    save_every=int(round(t_final / DT)), actuator_limit=limit)
        good = PS.tracked(S.simulate(b), params.practice.track_tol)
        return good.reshape(len(depths), -1).all(axis=1)
    return start_set(ok, lo, hi, n, tol, unit="m")
