"""analysis.practice: the linearised loop, sampling, the LQR certificate, plausibility,
structure, the baseline integrator against the kernel, and the [practice] parameters."""
import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from analysis.params import ParameterError, load, paper
from analysis.practice import (CriticalPeriod, LqrDesign, character, charpoly, closed_loop,
                               critical_period, gain_21, gain_margin, gravity_terms, hurwitz,
                               lqr, model_coefficients, noise_gain, of_model, physics_coefficients,
                               remus, strict_feedback)
from analysis.practice import baseline_sim as BS
from analysis.practice.linear import RATIO, X1, X2, X3, positive_set
from analysis.practice.sampled import REL_TOL, spectral_radius, spectral_radius_scipy
from analysis.roots import value
from analysis.simulation import core as S
from analysis.symbolic.model import exact, vehicle

P = paper()
S_ = sp.Symbol("s")
MODEL = model_coefficients(P)
K21 = gain_21(MODEL, P.controller.gains, P.controller.sigma)


def test_gain_21_is_the_closed_form_linearisation():
    c, a, b, k = MODEL.c, MODEL.a, MODEL.b, MODEL.k
    n1, n2, n3 = (exact(g) for g in P.controller.gains)
    s = exact(P.controller.sigma)
    expected = sp.Matrix([[-n1 / (s**3 * c * k), (1 / b + n2 / s**2) / k, (1 / a + n3 / s) / k]])
    assert sp.simplify(K21 - expected) == sp.zeros(1, 3)


def test_closed_loop_polynomial_is_a_pvc_over_sigma():
    assert charpoly(closed_loop(MODEL, K21)) == [1, 15, 150, 1500]


def test_poles_agree_with_numpy_eigenvalues():
    ch = character(MODEL, K21)
    eig = np.sort_complex(np.linalg.eigvals(np.array(closed_loop(MODEL, K21).evalf(), dtype=float)))
    assert np.allclose(np.sort_complex(np.array(ch.poles_float)), eig, rtol=1e-12)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.integers(-4, 4), min_size=1, max_size=3), st.lists(st.integers(1, 3), min_size=1,
       max_size=3), st.fractions(-10, 10, max_denominator=10**6))
def test_a_pole_is_the_exact_root_to_the_last_bit(roots, powers, shift):
    """analysis.roots.value(z, 15) on polynomials with repeated, complex and large-denominator roots
    ((s - r)^p factors and an irreducible cubic shifted by a fraction) against mpmath's
    polyroots at 50 digits on each square-free factor: within an ulp of the true pole."""
    import mpmath
    poly = sp.Poly(sp.prod((S_ - r)**p for r, p in zip(roots, powers))
                   * ((S_ - shift)**3 + 3 * (S_ - shift)**2 + 6 * (S_ - shift) + 12), S_)
    with mpmath.workdps(50):
        truth = [complex(z) for f, m in poly.sqf_list()[1] for z in
                 mpmath.polyroots([mpmath.mpf(c.p) / c.q for c in map(sp.Rational, f.all_coeffs())],
                                  maxsteps=200, extraprec=200) * m]
    order = lambda z: (round(z.real, 9), round(z.imag, 9))  # noqa: E731  (a conjugate pair's
    got = sorted((value(z, 15) for z in poly.all_roots()), key=order)  # real parts may differ by an ulp)
    truth = sorted(truth, key=order)
    assert len(got) == len(truth)
    for g, t in zip(got, truth):
        assert abs(g - t) <= 2.3e-16 * abs(t), (g, t)


def test_bandwidth_is_where_the_gain_falls_by_sqrt2():
    ch = character(MODEL, K21)
    w = ch.bandwidth_float
    t = lambda s: 1500 / (s**3 + 15 * s**2 + 150 * s + 1500)  # noqa: E731
    assert abs(abs(t(1j * w)) - 1 / np.sqrt(2)) < 1e-12


@pytest.mark.parametrize("coeffs, stable", [([1, 15, 150, 1500], True), ([1, 1, 1, 2], False),
                                            ([1, 2, 3, 4, 1], True), ([1, 0, 1], False)])
def test_hurwitz_minors_decide_stability(coeffs, stable):
    assert all(m > 0 for m in hurwitz([sp.Integer(c) for c in coeffs])) is stable


def test_positive_set_of_a_quadratic():
    assert positive_set((RATIO - 1) * (RATIO - 2)) == sp.Union(sp.Interval.open(0, 1), sp.Interval.open(2, sp.oo))


@pytest.mark.parametrize("side, stable", [(1 - 1e-6, False), (1 + 1e-6, True)])
def test_gain_threshold_separates_stable_from_unstable(side, stable):
    g = gain_margin(MODEL, K21)
    ratio = float(g.lower) * side
    acl = np.array(closed_loop(MODEL.scaled(k=sp.Float(ratio, 30)), K21).evalf(), dtype=float)
    assert bool(np.linalg.eigvals(acl).real.max() < 0) is stable


def test_physics_plant_ratio():
    assert physics_coefficients(P).k / MODEL.k == sp.Rational(651, 100) * sp.Rational(154, 100)**2 / (
        sp.Rational(699, 200) * sp.Rational(155126, 10000))


def test_noise_gain_is_n1_over_sigma_cubed_ck():
    assert noise_gain(K21).depth_rad_per_m == sp.Rational(3, 2) * 1000 / (MODEL.c * MODEL.k)


def test_critical_period_of_an_integrator_is_two_over_k():
    # x' = u, u = -k x: the ZOH pole is 1 - k Ts, so the critical period is exactly 2/k
    cp = critical_period(np.zeros((1, 1)), np.ones((1, 1)), np.array([[4.0]]), ts_max=5.0)
    assert cp.verified and abs(cp.ts - 0.5) <= 2 * REL_TOL * 0.5


def test_modal_and_scipy_discretisations_agree():
    a, b = (np.array(m.evalf(), dtype=float) for m in (closed_loop(MODEL, sp.zeros(1, 3)),
                                                      sp.Matrix([0, 0, MODEL.k])))
    k = np.array(K21.evalf(), dtype=float)
    assert abs(spectral_radius(a, b, k, 0.07) - spectral_radius_scipy(a, b, k, 0.07)) < 1e-10


def test_unverified_critical_period_is_not_verified():
    assert not CriticalPeriod(None, None, None, None, ()).verified


def test_lqr_certificate_holds_on_the_defaults():
    d = lqr(MODEL, P.practice.lqr_q, P.practice.lqr_r)
    assert d.certified


def test_lqr_certificate_fails_with_a_large_residual():
    d = lqr(MODEL, P.practice.lqr_q, P.practice.lqr_r)
    broken = LqrDesign(d.k_row, d.k_float, 1.0, d.s_eigs, d.hurwitz_exact)
    assert not broken.certified


def test_remus_pitch_mode_is_stable_and_61c_is_not():
    assert (remus().open_loop_stable, of_model(MODEL).open_loop_stable) == (True, False)


@pytest.mark.parametrize("f3, consistent", [(X3 / 3 + sp.sin(X2) / 3, False), (X3 / 3, True),
                                            (X3 + sp.cos(X2), False)])
def test_gravity_terms(f3, consistent):
    assert gravity_terms(f3, X2).consistent is consistent


def _sin_coordinates(f, g):
    z = sp.symbols("z1:4", real=True)
    return strict_feedback(f, g, (X1, X2, X3), [X1, sp.sin(X2), X3], [z[0], sp.asin(z[1]), z[2]],
                           {X2: sp.Interval.open(-sp.pi / 2, sp.pi / 2)})


def test_vehicle_is_strict_feedback_in_sin_coordinates():
    v = vehicle(P)
    assert _sin_coordinates(list(v.f), list(v.g)).ok


def test_a_non_triangular_system_is_not_strict_feedback():
    v = vehicle(P)
    f = [v.f[0] + X3, v.f[1], v.f[2]]
    assert not _sin_coordinates(f, list(v.g)).ok


OPTIONS = [{}, {"actuator_limit": np.radians(20.0)}, {"sample_period": 0.05},
           {"noise_std": [0.01, 0.002, 0.003], "noise_seed": 3, "sample_period": 0.02}]


@pytest.mark.parametrize("options", OPTIONS, ids=["plain", "saturated", "zoh", "noise"])
def test_baseline_integrator_reproduces_the_kernel_on_21(options):
    # near-reference starts that complete under every option
    b = S.batch(P, x0=[[0.0, 0.0, 0.0], [0.0, -0.03, 0.0]], t_final=10.0, dt=0.005, t_tail=5.0,
                **options)
    tr = S.simulate(b)
    run = BS.simulate(b, BS.law_21(b))
    assert tr.completed.all() and np.allclose(run.tail_max_abs_e1, tr.monitor("tail_max_abs_e1"),
                                              rtol=1e-9, atol=1e-12)


def test_noise_draws_are_the_kernels():
    b = S.batch(P, x0=np.zeros((2, 3)), t_final=1.0, noise_std=[0.01, 0.002, 0.003], noise_seed=7,
                sample_period=0.02)
    draws = BS.noise_draws(b)
    assert np.array_equal(draws, S.measurement_noise(b, np.arange(draws.shape[1])))


def test_linear_law_is_the_small_angle_controller():
    from analysis.practice.linear import vehicle_like
    from analysis.symbolic.lie import controller
    from analysis.symbolic.model import System
    full = vehicle_like(MODEL)
    small = System("small", full.states, sp.ImmutableMatrix([-MODEL.c * X2, X3, X3 / MODEL.a + X2 / MODEL.b]),
                   full.g, full.h, full.q)
    y = sp.symbols("y0:4", real=True)
    u = controller(small, [exact(g) for g in P.controller.gains], exact(P.controller.sigma), y)
    t, x = 3.7, np.array([[0.05, 0.02, -0.01]])
    w = P.reference.frequency
    ys = [np.sin(w * t), w * np.cos(w * t), -w**2 * np.sin(w * t), -w**3 * np.cos(w * t)]
    expected = float(u.subs({X1: x[0, 0], X2: x[0, 1], X3: x[0, 2], **dict(zip(y, ys))}))
    law = BS.linear_law(np.array(K21.evalf(), dtype=float), np.array([[float(v) for v in
                        (MODEL.c, MODEL.a, MODEL.b, MODEL.k)]]))
    assert abs(law(t, x, np.array([[1.0, w]]))[0] - expected) < 1e-9 * abs(expected)


BAD = [
    ("[practice]\nlqr_q = [1.0, 0.0, 1.0]", "practice.lqr_q[1] must be > 0"),
    ("[practice]\nlqr_r = -1", "practice.lqr_r must be > 0"),
    ("[practice]\nsigma_grid = [0.1]", "practice.sigma_grid must be a list of 2 to 20"),
    ("[practice]\nsigma_grid = [0.1, 50.0]", "practice.sigma_grid[1] must satisfy"),
    ("[practice]\nsample_periods = [0.02, 100.0]", "practice.sample_periods[1] must satisfy"),
    ("[practice]\nmc_plants = 1000000", "practice.mc_plants must be a whole number in [10, 10000]"),
    ("[practice]\nuncertainty = 1.5", "practice.uncertainty must be in [0, 1)"),
    ("[practice]\nmc_plants = 0", "practice.mc_plants must be a whole number in [10, 10000]"),
    ("[practice]\nnoise_std = [0.01, -1, 0]", "practice.noise_std[1] must be >= 0"),
    ("[practice]\nrate_limit_deg_s = 0", "practice.rate_limit_deg_s must be > 0"),
    ("[practice]\nsample_periods = [0.02, 'a']", "practice.sample_periods[1] must be a number"),
    ("[practice]\ntrack_tol = nan", "practice.track_tol must be finite"),
    ("[practice]\nsample_periods = [0.013, 0.02]", "practice.sample_periods[0] must be a whole multiple of 0.005 s"),
    ("[practice]\nsensor_period = 0.025", "practice.sensor_period must be a whole multiple of 0.01 s"),
]


@pytest.mark.parametrize("text, message", BAD, ids=[m.split()[0] for _, m in BAD])
def test_bad_practice_key_names_the_key(tmp_path, text, message):
    path = tmp_path / "p.toml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=re.escape(message)):
        load(path)


def test_noise_transfer_peak_agrees_with_a_dense_frequency_response():
    """The exact peak of |u / n_depth| against numpy's state-space response (independent:
    -K0 + K (j w I - A_cl)^-1 B K0 on a fine grid), 0 at DC, the instantaneous gain at
    high frequency."""
    import numpy as np
    from analysis.practice import gain_21, model_coefficients, noise_transfer, plant
    p = paper()
    co = model_coefficients(p)
    k = gain_21(co, p.controller.gains, p.controller.sigma)
    tf = noise_transfer(co, k)
    a, b = (np.array(m.evalf(), dtype=float) for m in plant(co))
    kf = np.array(k.evalf(), dtype=float)
    acl = a - b @ kf
    w = np.linspace(0.5 * tf.peak_omega, 2 * tf.peak_omega, 20001)
    g = np.abs([-kf[0, 0] + (kf @ np.linalg.solve(1j * x * np.eye(3) - acl, b))[0, 0] * kf[0, 0] for x in w])
    assert (abs(g.max() / tf.peak - 1) < 1e-6, tf.dc, tf.peak > tf.instantaneous, tf.verified) == (
        True, 0.0, True, True)


def test_noise_transfer_refuses_an_unstable_loop():
    from analysis.practice import gain_21, model_coefficients, noise_transfer
    co = model_coefficients(paper())
    with pytest.raises(ValueError, match="not Hurwitz"):
        noise_transfer(co, gain_21(co, [1.5, 1.5, -1.0], 0.1))


def test_remus_heave_pitch_is_unstable_through_the_munk_moment():
    """Exact Routh-Hurwitz of the coupled (w, q, theta) linearisation, the eigenpairs'
    residual, and stability once M_uw = 0."""
    from analysis.practice.plausibility import remus_heave_pitch
    h = remus_heave_pitch()
    assert (h.stable, h.growth_rate > 0, h.residual < 1e-12,
            max(z.real for z in h.without_munk_poles) < 0) == (False, True, True, True)


def test_a_run_that_leaves_the_domain_has_no_steady_rms_not_zero():
    # a fast reference from x0 = 0 leaves the domain within 0.2 s, before the tail starts,
    # where the kernel's monitor reads 0; the sweep and the design search must not report it
    from analysis.design.judge import _monte_carlo  # noqa: PLC0415 - the search's own reading
    from analysis.practice.scenarios import noise_sweep
    fast = P.replace({"reference": {"frequency": 1.0}})
    s = noise_sweep(fast, [0.25, 4.0], [0.01, 0.0017, 0.0035], 0.02, 1, 0.05)
    assert np.isfinite(s.rms[0]) and s.rms[0] > 0 and np.isnan(s.rms[1])
    assert not np.isfinite(s.tail[1])
    settings = {"gain_ratio": [1.0], "depth_errors": [0.0, 0.0], "count": 1, "t_final": 20.0,
                "track_tol": 0.05}
    row = _monte_carlo(fast, "feedback", None, settings)
    assert row["mc_tracked_fraction"] == 0.0 and row["mc_rms_u_deg"] == np.inf
