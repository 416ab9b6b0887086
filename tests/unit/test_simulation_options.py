"""The kernel's practical-implementation options: plant mismatch, actuator saturation and
rate limit, sampled-data zero-order hold, measurement noise."""
from __future__ import annotations

import numpy as np
import pytest

from analysis.simulation import core as S
from analysis.params import ParameterError, paper

P = paper()
T = 10.0
X0 = np.array([[0.1, 0.2, -0.3], [-0.1, -0.2, 0.4], [0.05, 0.0, 0.0]])
PLAIN = S.simulate(S.batch(P, x0=X0, t_final=T))
MODEL = S.batch(P).model[0]
U0 = float(np.abs(PLAIN.u).max())  # the largest command of the plain runs [rad]

# Each option at its "off" value goes through the options kernel, a second compiled
# specialisation: its multiply-adds fuse differently from the plain kernel's, so the two
# agree to rounding (~1e-13 over 1000 RK4 steps), not bit for bit; 1e-10 leaves room.
ROUNDING = 1e-10
OFF = {"plant": MODEL, "actuator_limit": np.inf, "actuator_rate": np.inf,
       "noise_std": np.zeros(3)}


def _run(**options):
    return S.simulate(S.batch(P, x0=X0, t_final=T, **options))


def test_no_option_is_the_plain_kernel():
    again = _run(**{k: None for k in OFF})
    assert np.array_equal(again.x, PLAIN.x) and np.array_equal(again.u_applied, PLAIN.u)


@pytest.mark.parametrize("name", OFF)
def test_option_at_its_off_value_changes_nothing(name):
    tr = _run(**{name: OFF[name]})
    assert np.abs(tr.x - PLAIN.x).max() <= ROUNDING


def test_without_options_the_applied_angle_is_the_command():
    assert np.array_equal(PLAIN.u_applied, PLAIN.u)


def test_saturation_bounds_the_applied_angle():
    limit = 0.25 * U0
    tr = _run(actuator_limit=limit)
    assert np.abs(tr.u_applied[tr.valid]).max() <= limit < np.abs(tr.u[tr.valid]).max()


def test_saturation_monitor_is_the_applied_maximum():
    tr = _run(actuator_limit=0.25 * U0)
    assert np.allclose(tr.monitor("max_abs_u_applied"), 0.25 * U0)


def test_rate_limit_bounds_the_applied_rate():
    rate = 5.0  # rad/s; the plain runs' command moves at up to ~90 rad/s at t = 0
    tr = _run(actuator_rate=rate)
    slope = np.abs(np.diff(tr.u_applied, axis=1)).max() / S.DEFAULT_DT
    assert slope <= rate * (1 + 1e-12) and tr.monitor("max_abs_rate").max() <= rate * (1 + 1e-12)


def test_rate_limit_binds_on_the_plain_command():
    assert PLAIN.monitor("max_abs_rate").max() > 5.0


@pytest.mark.parametrize("initial", [None, 0.0])
def test_rate_limited_angle_starts_at_the_chosen_initial_value(initial):
    tr = _run(actuator_rate=5.0, actuator_initial=initial)
    expected = PLAIN.u[:, 0] if initial is None else np.zeros(len(X0))
    assert np.array_equal(tr.u_applied[:, 0], expected)


def test_zero_order_hold_holds_the_command_between_samples():
    tr = _run(sample_period=0.05)  # 5 steps of 0.01 s
    blocks = tr.u[:, :-1].reshape(len(X0), -1, 5)
    assert np.array_equal(blocks, np.repeat(blocks[:, :, :1], 5, axis=2))


def test_zero_order_hold_command_is_the_law_at_the_sample():
    b = S.batch(P, x0=X0, t_final=T, sample_period=0.05)
    tr = S.simulate(b)
    law = S.control_law(b, 1)
    k = np.arange(0, len(tr.times) - 1, 5)
    assert np.allclose([law(tr.times[j], tr.x[1, j]) for j in k], tr.u[1, k], rtol=1e-12)


@pytest.mark.parametrize("period", [0.015, 0.0, -0.01])
def test_sample_period_must_be_a_multiple_of_dt(period):
    with pytest.raises(ParameterError, match="sample_period"):
        S.batch(P, sample_period=period)


BAD_OPTIONS = [  # (id, option)
    ("plant-zero-divisor", dict(plant=[1.54, 0.0, 3.495, -0.1])),
    ("plant-shape", dict(plant=np.zeros((2, 3)))),
    ("limit-negative", dict(actuator_limit=-1.0)),
    ("rate-zero", dict(actuator_rate=0.0)),
    ("initial-nan", dict(actuator_initial=np.nan)),
    ("noise-negative", dict(noise_std=[0.0, -1e-3, 0.0])),
    ("noise-seed-negative", dict(noise_seed=-1)),
]


@pytest.mark.parametrize("option", [o for _, o in BAD_OPTIONS], ids=[i for i, _ in BAD_OPTIONS])
def test_bad_option_is_rejected_naming_it(option):
    with pytest.raises(ParameterError, match=next(iter(option))):
        S.batch(P, **option)


N_NOISE = 20_000


def test_noise_has_the_requested_std():
    # the sample std of N normals has relative standard error 1/sqrt(2N) = 0.5 %: 5 of them
    std = np.array([1e-3, 2e-3, 0.05])
    g = S.measurement_noise(S.batch(P, noise_std=std, noise_seed=7), np.arange(N_NOISE))[0]
    assert np.all(np.abs(g.std(axis=0) / std - 1) <= 5 / np.sqrt(2 * N_NOISE))


def test_noise_is_centred_and_uncorrelated():
    # mean and correlation of N standard normals have standard error 1/sqrt(N): 5 of them
    g = S.measurement_noise(S.batch(P, noise_std=np.ones(3), noise_seed=7), np.arange(N_NOISE))[0]
    corr = np.corrcoef(g.T)[np.triu_indices(3, 1)]
    assert np.abs(g.mean(axis=0)).max() <= 5 / np.sqrt(N_NOISE) and \
        np.abs(corr).max() <= 5 / np.sqrt(N_NOISE)


def test_noisy_run_is_reproducible():
    a = _run(noise_std=[1e-3, 1e-3, 1e-2], noise_seed=3)
    b = _run(noise_std=[1e-3, 1e-3, 1e-2], noise_seed=3)
    assert np.array_equal(a.x, b.x) and np.abs(a.x - PLAIN.x).max() > 1e-6


def test_noise_seed_changes_the_run():
    a = _run(noise_std=[1e-3, 1e-3, 1e-2], noise_seed=3)
    b = _run(noise_std=[1e-3, 1e-3, 1e-2], noise_seed=4)
    assert np.abs(a.x - b.x).max() > 1e-6


NOISY = dict(noise_std=[1e-3, 1e-3, 1e-2], noise_seed=3, sample_period=0.05)


@pytest.mark.parametrize("layout", ["reversed", "other-rows", "alone", "second-chunk"])
def test_a_start_draws_the_same_noise_in_any_batch_layout(layout):
    # the noise is keyed by the start, not by its row: the third start (in row 2 of X0)
    # has the same trajectory reversed, beside other starts, alone, and in the kernel's
    # second chunk of lanes (row 66)
    other = np.column_stack([np.linspace(-0.3, 0.3, 70), np.zeros(70), np.zeros(70)])
    x0 = {"reversed": X0[::-1], "other-rows": np.vstack([other[:2], X0[2:], other[2:4]]),
          "alone": X0[2:], "second-chunk": np.vstack([other[:66], X0[2:], other[66:]])}[layout]
    row = {"reversed": 0, "other-rows": 2, "alone": 0, "second-chunk": 66}[layout]
    first = S.simulate(S.batch(P, x0=X0, t_final=T, **NOISY))
    again = S.simulate(S.batch(P, x0=x0, t_final=T, **NOISY))
    assert np.array_equal(again.x[row], first.x[2]) and np.array_equal(again.u[row], first.u[2])


def test_the_noise_differs_between_starts():
    g = S.measurement_noise(S.batch(P, x0=X0, t_final=T, **NOISY), np.arange(10))
    assert np.abs(g[0] - g[1]).min() > 0 and np.abs(g[1] - g[2]).min() > 0


def test_sampled_command_sees_the_measured_state():
    b = S.batch(P, x0=X0, t_final=1.0, sample_period=0.05, noise_std=[1e-3, 1e-3, 1e-2],
                noise_seed=11)
    tr = S.simulate(b)
    law, k = S.control_law(b, 0), np.arange(0, 100, 5)
    noise = S.measurement_noise(b, k // 5)[0]
    assert np.allclose([law(tr.times[j], tr.x[0, j] + n) for j, n in zip(k, noise)], tr.u[0, k],
                       rtol=1e-12)


def test_wrong_plant_input_gain_changes_the_trajectory():
    tr = _run(plant=MODEL * [1, 1, 1, 0.5])
    assert np.abs(tr.x - PLAIN.x).max() > 1e-3


def test_mismatched_plant_matches_dop853():
    # the mismatched loop is faster than the designed one: at dt = 0.01 s the RK4 error is
    # 7e-5, falling 16x per halving (order 4); dt = 0.0025 s gives ~3e-7
    b = S.batch(P, x0=X0[:1], t_final=T, dt=0.0025, save_every=40,
                plant=MODEL * [1.1, 0.9, 1.2, 0.8])
    assert np.abs(S.simulate(b).x[0] - S.reference_solution(b, 0)).max() <= 1e-6


def test_saturated_loop_matches_dop853_at_matched_accuracy():
    # the clip puts kinks into u(t) and RK4 loses its order across them: at half the
    # largest command the error against solve_ivp (rtol = atol = 1e-12) is 2.4e-4, 1.1e-4,
    # 4.3e-5, 4.5e-6 at dt = 0.01, 0.005, 0.0025, 0.001 s (about first order); 1e-5 at
    # 0.001 s is the accuracy matched here (a quarter of it drives the loop out of the domain)
    b = S.batch(P, x0=X0[:1], t_final=T, dt=0.001, save_every=100, actuator_limit=0.5 * U0)
    tr = S.simulate(b)
    assert tr.completed[0] and np.abs(tr.x[0] - S.reference_solution(b, 0)).max() <= 1e-5
