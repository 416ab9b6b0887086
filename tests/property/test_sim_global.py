"""Theorem 4's "globally solvable" on level starts x0 = (e1, 0, 0), by hypothesis.

The paper's claim is refuted: hypothesis, drawing e1 in whole millimetres, shrinks a
failure to the smallest failing |e1|, kept in tests/fixtures/sim_global_counterexamples.json
(rerun with `reproduce claim sim-global-solvable`). What holds is tracking inside the
set of level starts analysis.simulation.level_starts finds (a union of intervals).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

from analysis.simulation.level_starts import level_start_set
from analysis.simulation import core as S
from analysis.params import paper
from analysis.simulation import measures as C
from claims.dynamic._sim_common import on_reference
from tests.property.strategies import (level_depths, outside_ball_states, pitches_deg,
                                       sigma_pairs)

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


INSIDE = level_start_set(P, "domain", t_final=T_FINAL, points=101).starts


@given(st.floats(0.0, 1.0, allow_nan=False), st.integers(0, 8))
def test_starts_inside_the_domain_set_stay_in_the_domain(fraction, which):
    a, b = INSIDE.intervals[which % len(INSIDE.intervals)]
    slack = INSIDE.edge_error   # the set's stated edge accuracy
    assert _tracked(a + slack + fraction * max(b - a - 2 * slack, 0.0))


@given(st.lists(outside_ball_states, min_size=4, max_size=8))
def test_55_holds_while_outside_B_r(rows):
    # dt = 0.001: the wide-box step of the Monte Carlo (its Richardson estimate < 1e-6)
    b = S.batch(P, x0=np.array(rows), t_final=10.0, dt=0.001, save_every=10)
    k = C.constants(P, b.sigma, P.disturbance.bound)
    tr = S.simulate(b)
    use = tr.completed & (np.linalg.norm(C.initial_ebar(b), axis=1) > k.r)
    assume(use.any())
    assert C.ratio_55(tr, k)[use].max() <= 1.0


@given(pitches_deg)
def test_level_depth_starts_at_any_pitch_inside_the_domain_are_tracked(pitch):
    b = S.batch(P, x0=[0.0, float(np.radians(pitch)), 0.0], t_final=T_FINAL,
                dt=0.005, save_every=int(T_FINAL / 0.005))
    assert S.simulate(b).completed[0]


@given(sigma_pairs)
def test_smaller_sigma_attenuates_the_disturbance(pair):
    # from the reference (e_bar(0) = 0), d_q = 0.5 sin t; dt scaled with sigma (poles ~ 1/sigma)
    tails = []
    for sigma in pair:
        dt = 0.0025 if sigma < 0.05 else 0.005
        b = S.batch(P, x0=on_reference(P), sigma=sigma, t_final=40.0, dt=dt,
                    save_every=int(40.0 / dt), t_tail=20.0)
        tails.append(S.simulate(b).monitor("tail_max_abs_e1")[0])
    assert (tails[0] < tails[1]) == (pair[0] < pair[1])
