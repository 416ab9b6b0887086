"""Theorem 4's bounds on hypothesis-drawn batches of simulated trajectories.

Each example is a batch of strategies.BATCH trajectories (one sigma, one declared
disturbance bound, mixed disturbance shapes, starts inside the region of
attraction), so 30 examples cover ~360 trajectories. The bounds that fail with the
printed P (63) are asserted to fail on kept counterexamples (fixtures).
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given

from analysis.simulation import disturbances as D
from analysis.simulation import measures as C
from analysis.simulation import scenarios as SC
from analysis.simulation import core as S
from analysis.params import paper
from claims.dynamic._sim_common import PRINTED_N2
from claims.model.eq62_lyapunov import P_PRINTED, _matrix
from claims.dynamic.sim_bounds import REL_TOL_41
from tests.property.strategies import SIM_DT, SIM_T_FINAL, sim_examples

P = paper()
FIXTURES = Path(__file__).parents[1] / "fixtures" / "sim_bound_counterexamples.json"


@lru_cache(maxsize=None)
def _readings(sigma: float, bound: float):
    return (C.constants(P, [sigma], bound, label="suite"),
            C.constants(P, [sigma], bound, P=_matrix(P_PRINTED), N2=PRINTED_N2, label="printed"))


def _summary(example, save_every=10) -> C.Summary:
    sigma, bound, x0, dist = example
    rd = tuple(k.repeat(len(x0)) for k in _readings(sigma, bound))
    b = S.batch(P, x0=x0, sigma=sigma, disturbance=dist, t_final=SIM_T_FINAL, dt=SIM_DT,
                save_every=save_every, t_tail=0.5 * SIM_T_FINAL)
    return SC.run_and_summarise(b, rd)


@given(sim_examples())
def test_47_holds_in_both_readings(example):
    assert _summary(example).ratio_47.max() <= 1.0


@given(sim_examples())
def test_49_holds_in_both_readings(example):
    assert _summary(example).ratio_49.max() <= 1.0


@given(sim_examples())
def test_41_holds_with_the_exact_P(example):
    s = _summary(example)
    assert (s.excess_41[:, 0] / s.scale_41[:, 0]).max() <= REL_TOL_41


@given(sim_examples())
def test_46_holds_with_the_exact_P(example):
    assert _summary(example).ratio_46[:, 0].max() <= 1.0


@given(sim_examples())
def test_completed_trajectories_end_inside_B_r(example):
    assume(example[1] > 0)  # D = 0 makes B_r = {0}, reached only as t -> oo: no finite run shows it
    s = _summary(example)
    assert np.all(s.tail_ebar[s.completed] <= s.radius[s.completed, 0])


def _fixture_cases():
    data = json.loads(FIXTURES.read_text())
    return [pytest.param(case, id=case["id"]) for case in data["cases"]]


def _fixture_example(case):
    d = case["disturbance"]
    dist = D.Disturbances(*(np.array(d[k], float) for k in
                            ("sin_amp", "sin_freq", "sin_phase", "pc_values", "pc_width")))
    return case["sigma"], case["bound"], np.array(case["x0"], float), dist


@pytest.mark.parametrize("case", _fixture_cases())
def test_kept_counterexample_still_violates_the_printed_reading(case):
    s = _summary(_fixture_example(case), save_every=1)
    value = {"41": (s.excess_41[:, 1] / s.scale_41[:, 1]).max() / REL_TOL_41,
             "46": s.ratio_46[:, 1].max()}[case["equation"]]
    assert value > 1.0


def regenerate(path: Path = FIXTURES, max_examples: int = 2000) -> None:
    """Re-find and shrink the printed-reading counterexamples into `path` (not a test).

    python -c "from tests.property.test_sim_bounds import regenerate; regenerate()"
    """
    from hypothesis import HealthCheck, find, settings
    checks = {"41": lambda s: (s.excess_41[:, 1] / s.scale_41[:, 1]).max() > REL_TOL_41,
              "46": lambda s: s.ratio_46[:, 1].max() > 1.0}
    cases = []
    for eq, violated in checks.items():
        ex = find(sim_examples(size=1), lambda e: violated(_summary(e, save_every=1)),
                  settings=settings(max_examples=max_examples, database=None, deadline=None,
                                    suppress_health_check=list(HealthCheck)))
        sigma, bound, x0, d = ex
        cases.append({"id": f"printed-{eq}-minimal", "equation": eq, "sigma": sigma, "bound": bound,
                      "x0": x0.tolist(),
                      "disturbance": {k: np.asarray(getattr(d, k)).tolist() for k in
                                      ("sin_amp", "sin_freq", "sin_phase", "pc_values", "pc_width")}})
    path.write_text(json.dumps({
        "about": "Minimal counterexamples hypothesis found (find + shrink, regenerate() in "
                 "tests/property/test_sim_bounds.py) for (41) and (46) with the printed P (63) and "
                 "N2 = 1.75: single trajectories of 20 s at dt = 0.01. Rerun: pytest "
                 "tests/property/test_sim_bounds.py -k kept, or reproduce claim sim-41-derivative.",
        "cases": cases}, indent=1))
