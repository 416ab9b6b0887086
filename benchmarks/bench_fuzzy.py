"""Batch Mamdani inference (exact centroid, numpy) against scikit-fuzzy per evaluation.

One run prints the time per evaluation of each and their ratio (target >= 1e4),
plus the largest difference on the points both evaluated and its a-priori bound.
Run: python benchmarks/bench_fuzzy.py [batch] [skfuzzy_evaluations]
"""
from __future__ import annotations

import sys
from pathlib import Path
import time
import warnings

import numpy as np

from analysis.fuzzy import inference as F

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root, for tests/
from tests.skfuzzy_oracle import simulation as skfuzzy_simulation  # noqa: E402

POINTS = 601  # scikit-fuzzy universe: spacing 1/300, the term peaks are samples


def main(batch: int = 100_000, evaluations: int = 100) -> float:
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1.0, 1.0, (batch, 2))
    rules = F.default_rules()
    F.infer_normalised(pts[:100, 0], pts[:100, 1], rules)  # warm-up
    times = []
    for _ in range(3):  # best of 3, as timeit reports: the first pass also pays page faults
        t0 = time.perf_counter()
        exact = F.infer_normalised(pts[:, 0], pts[:, 1], rules)
        times.append(time.perf_counter() - t0)
    ours = min(times) / batch

    sim = skfuzzy_simulation(POINTS)
    sampled = np.empty(evaluations)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # scikit-fuzzy's own np.maximum call
        t0 = time.perf_counter()
        for k in range(evaluations):
            sim.input["e"], sim.input["edot"] = pts[k]
            sim.compute()
            sampled[k] = sim.output["u"]
        theirs = (time.perf_counter() - t0) / evaluations

    ratio = theirs / ours
    diff = float(np.max(np.abs(sampled - exact[:evaluations])))
    print(f"exact batch inference : {ours * 1e6:9.3f} us/evaluation  (batch {batch})")
    print(f"scikit-fuzzy          : {theirs * 1e6:9.1f} us/evaluation  "
          f"(ControlSystemSimulation, {POINTS}-point universe, {evaluations} evaluations)")
    print(f"ratio                 : {ratio:9.0f} x  (target >= 1e4: "
          f"{'met' if ratio >= 1e4 else 'NOT met'})")
    print(f"max |difference|      : {diff:.2e}  (a-priori sampling bound "
          f"{F.sampled_centroid_bound(2.0 / (POINTS - 1)):.2e})")
    return ratio


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(*args)
