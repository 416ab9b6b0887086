"""Theorem 4's "globally solvable" on level starts x0 = (e1, 0, 0), by hypothesis.

The paper's claim is refuted: hypothesis, drawing e1 in whole millimetres, shrinks a
failure to the smallest failing |e1|, kept in tests/fixtures/sim_global_counterexamples.json
(rerun with `reproduce claim sim-global-solvable`). What holds is tracking inside the
depth limits that analysis.sim_scenarios.depth_limits finds.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from analysis import sim_scenarios as SC
from analysis import simulation as S
from analysis.params import paper
from tests.property.strategies import level_depths

P = paper()
FIXTURE = json.loads((Path(__file__).parents[1] / "fixtures" / "sim_global_counterexamples.json")
                     .read_text())
KEPT = FIXTURE["cases"][0]["e1"]
T_FINAL = 30.0  # exits happen within the first second; 30 s covers the slowest transient


def _tracked(e1: float) -> bool:
    b = S.batch(P, x0=[e1, 0.0, 0.0], t_final=T_FINAL, save_every=int(T_FINAL / S.DEFAULT_DT))
    return bool(S.simulate(b).completed[0])


@pytest.mark.xfail(strict=True, reason="Theorem 4 'globally solvable' is refuted for the vehicle")
@example(KEPT)
@given(level_depths)
def test_every_level_start_is_tracked(e1):
    assert _tracked(e1)


@pytest.mark.parametrize("case", FIXTURE["cases"], ids=[c["id"] for c in FIXTURE["cases"]])
def test_kept_counterexample_leaves_the_domain(case):
    b = S.batch(P, x0=[case["e1"], 0.0, 0.0], t_final=T_FINAL, save_every=int(T_FINAL / S.DEFAULT_DT))
    assert S.simulate(b).exit(0).reason == case["exit"]


LIMITS = SC.depth_limits(P, P.controller.sigma, t_final=T_FINAL, points=100)


@given(st.floats(0.0, 0.95, allow_nan=False), st.sampled_from([0, 1]))
def test_starts_inside_the_depth_limits_are_tracked(fraction, side):
    assert _tracked(fraction * LIMITS[side])
