"""The kernel's monitors of (41), (46), (55) against the numpy post-processing of saved
samples (measures.ratio_46, excess_41, ratio_55: the oracle), the Monte Carlo's memory
and step, and the lane layout (every lane of a chunk is an independent trajectory)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analysis.simulation import core as S
from analysis.simulation import measures as C
from analysis.simulation import scenarios as SC
from analysis.simulation.disturbances import random_mix
from analysis.params import paper
from claims.model.eq62_lyapunov import P_PRINTED, _matrix

P = paper()
B = 24
RNG = np.random.default_rng(5)
X0 = SC.initial_states(RNG, B, SC.WIDE_BOX, P)
DIST = random_mix(RNG, B, P.disturbance.bound, 20.0, 0.001)
SIGMA = np.full(B, P.controller.sigma)
READINGS = (C.constants(P, SIGMA, P.disturbance.bound, label="suite"),
            C.constants(P, SIGMA, P.disturbance.bound, P=_matrix(P_PRINTED), N2=1.75,
                        label="printed"))


@pytest.fixture(scope="module")
def both():
    """The same trajectories summarised by the kernel's monitors and by the oracle."""
    b = SC.with_envelopes(S.batch(P, x0=X0, disturbance=DIST, t_final=20.0, dt=0.001,
                                  save_every=100), READINGS)
    kernel = C.summarise(S.simulate(b), READINGS)
    numpy = C.summarise(S.simulate(dataclasses.replace(b, lyapunov=np.zeros((B, 0, S.N_LY)))),
                        READINGS)
    return kernel, numpy


# Same formulas on the same samples; the kernel's trigonometry is rotated (drift below
# RESYNC * 1e-16 between exact re-evaluations) and its decaying exponentials are products
# of per-sample factors (<= 200 roundings): relative agreement 1e-9 leaves a wide margin.
REL = 1e-9


@pytest.mark.parametrize("field", ["ratio_46", "ratio_55"])
def test_kernel_ratio_matches_the_numpy_oracle(both, field):
    kernel, numpy = both
    a, b = getattr(kernel, field), getattr(numpy, field)
    assert np.allclose(a, b, rtol=REL, atol=0.0)


def test_kernel_excess_41_matches_the_numpy_oracle(both):
    # the excess is a difference of O(scale) terms: compared relative to the scale
    kernel, numpy = both
    assert np.abs(kernel.excess_41 - numpy.excess_41).max() <= REL * numpy.scale_41.max()


def test_kernel_scale_41_matches_the_numpy_oracle(both):
    kernel, numpy = both
    assert np.allclose(kernel.scale_41, numpy.scale_41, rtol=REL, atol=0.0)


def test_oracle_sees_a_violation_the_kernel_sees(both):
    # the printed P violates (41) on these starts: both paths must say so (not a vacuous match)
    kernel, numpy = both
    assert (kernel.excess_41[:, 1] > 0).any() and (numpy.excess_41[:, 1] > 0).any()


def test_montecarlo_batches_save_two_samples_only():
    _, b = next(SC.montecarlo_batches(P, size=10, chunk=10))
    assert b.nsteps // b.save_every + 1 == 2 and b.monitor_every * b.dt == pytest.approx(SC.MC_SAVE_DT)


@pytest.mark.parametrize("sigma,expected", [(0.1, 0.005), (0.2, 0.005), (0.05, 0.0025),
                                            (0.03, 0.1 / 67)])
def test_step_scales_with_sigma_below_the_tuned_one(sigma, expected):
    assert SC.scaled_step(0.005, sigma) == pytest.approx(expected, rel=1e-12)


def test_scaled_step_keeps_the_monitor_samples_on_the_grid():
    k = SC.MC_SAVE_DT / SC.scaled_step(0.001, 0.037)
    assert abs(k - round(k)) < 1e-9


def test_lanes_are_independent_of_their_chunk():
    # a trajectory gives the same result alone and as lane 37 of a 70-trajectory batch
    b = S.batch(P, x0=X0, disturbance=DIST, t_final=5.0, dt=0.001, save_every=50)
    many = S.simulate(b.take(np.arange(70) % B))
    one = S.simulate(b.take([37 % B]))
    assert np.array_equal(many.x[37], one.x[0]) and np.array_equal(many.monitors[37], one.monitors[0])
