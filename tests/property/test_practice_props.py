"""Practical properties as "for all" statements.

- An LQR on the small-angle model tolerates every input gain above half the model's, for all
  diagonal weights (the classical 1/2 gain-reduction margin), decided by the exact Routh-Hurwitz
  set of the linearised loop.
- From the tracked cells of the saturated region map the saturated loop tracks for every
  disturbance with sup |theta| at most the declared bound, not only the paper's 0.5 sin t:
  refuted (strict xfail); the counterexample hypothesis shrank is kept in
  tests/fixtures/practice_counterexamples.json and rerun by practice-saturation-region.
- Inside the LQR baseline's tracked level starts the saturated LQR tracks for every bounded
  disturbance.
- The nonlinear loop tracks for input-gain ratios above the exact linear threshold (by 10 %).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given, settings

from analysis.params import paper
from analysis.practice import gain_21, gain_margin, lqr, model_coefficients
from analysis.practice import baseline_sim as BS
from analysis.practice import scenarios as P
from analysis.simulation import core as S
from analysis.simulation import disturbances as D
from claims import Context
from claims.practice._practice_common import lqr_design
from claims.practice.practice_nonlinear import DEPTHS, PITCHES
from tests.property.strategies import lqr_weights, ratio_fractions, sinusoid_sum

PARAMS = paper()
MODEL = model_coefficients(PARAMS)
LIMIT = float(np.radians(PARAMS.simulation.actuator_limit_deg))
TOL = PARAMS.practice.track_tol


@settings(max_examples=10)
@given(lqr_weights)
def test_lqr_tolerates_half_the_input_gain(weights):
    design = lqr(MODEL, weights[:3], weights[3])
    assert design.certified and gain_margin(MODEL, design.k_row).contains(sp.Rational(1, 2) + sp.Rational(1, 10**6))


@pytest.fixture(scope="module")
def saturated_cells():
    rmap = P.region_map(PARAMS, DEPTHS, PITCHES, TOL, actuator_limit=LIMIT)
    idx = np.argwhere(rmap.tracked)
    return np.column_stack([DEPTHS[idx[:, 0]], PITCHES[idx[:, 1]], np.zeros(len(idx))])


KEPT = json.loads((Path(__file__).parents[1] / "fixtures" / "practice_counterexamples.json")
                  .read_text())["cases"][0]
KEPT_DISTURBANCE = D.sinusoids([[KEPT["amplitude"]]], [[KEPT["frequency"]]], [[KEPT["phase"]]])


@pytest.mark.xfail(strict=True, reason="the saturated map's tracked cells track only for the paper's "
                   "phase of d_q (kept counterexample)")
@settings(max_examples=15)
@example(KEPT_DISTURBANCE)
@given(sinusoid_sum(PARAMS.disturbance.bound))
def test_saturated_tracked_cells_track_any_bounded_disturbance(saturated_cells, disturbance):
    n = len(saturated_cells)
    b = S.batch(PARAMS, x0=saturated_cells, disturbance=disturbance.take(np.zeros(n, dtype=int)),
                t_final=P.T_REGION, dt=P.DT, save_every=int(round(P.T_REGION / P.DT)),
                t_tail=P.T_REGION / 2, actuator_limit=LIMIT)
    assert n > 0 and P.tracked(S.simulate(b), TOL).all()


LQR_STARTS = np.array([[-1.0, 0.0, 0.0], [-0.5, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]])
LQR_HORIZON = 20.0  # [s] the LQR's slowest mode (~2 1/s) has decayed e^-40 by then


@settings(max_examples=6)
@given(sinusoid_sum(PARAMS.disturbance.bound))
def test_saturated_lqr_tracks_inside_its_level_region_for_any_bounded_disturbance(disturbance):
    n = len(LQR_STARTS)
    b = S.batch(PARAMS, x0=LQR_STARTS, disturbance=disturbance.take(np.zeros(n, dtype=int)),
                t_final=LQR_HORIZON, dt=P.DT_TABLE, save_every=int(round(LQR_HORIZON / P.DT_TABLE)),
                t_tail=LQR_HORIZON / 2, actuator_limit=LIMIT)
    k = np.array(lqr_design(Context(PARAMS)).k_row.evalf(), dtype=float)
    assert BS.simulate(b, BS.linear_law(k, b.model)).tracks(TOL).all()


K_STAR = float(gain_margin(MODEL, gain_21(MODEL, PARAMS.controller.gains, PARAMS.controller.sigma)).lower)


@settings(max_examples=10)
@given(ratio_fractions)
def test_loop_tracks_above_the_linear_threshold(fraction):
    ratio = 1.1 * K_STAR + fraction * (4.0 - 1.1 * K_STAR)
    assert P.gain_sweep(PARAMS, [ratio], TOL).tracked[0]
