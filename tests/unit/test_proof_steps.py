"""The proof-step checkers: each must reject a wrong inequality."""
import numpy as np
import pytest
import sympy as sp

from analysis.symbolic import proof
from analysis.symbolic.linear_response import depth_threshold, first_exit
from analysis.symbolic.lyapunov import companion, lyapunov_exact

a_, b_ = sp.symbols("a b", nonnegative=True)
A = np.array([[0, 1, 0], [0, 0, 1], [-1.5, -1.5, -1.5]])


def test_young_with_the_right_constant_is_psd():
    assert proof.psd_form(a_**2 + b_**2 / 4 - a_ * b_, [a_, b_])[0]


def test_young_with_too_small_a_constant_is_not_psd():
    assert not proof.psd_form(a_**2 + b_**2 / 8 - a_ * b_, [a_, b_])[0]


def test_sampling_finds_a_counterexample_to_a_false_step():
    assert proof.sampled(a_ * b_ + 1, a_**2 / 2 + 1) is not None


def test_sampling_accepts_a_true_step():
    assert proof.sampled(2 * a_ * b_, a_**2 + b_**2) is None


def test_v1_identity_vanishes_for_the_lyapunov_solution():
    a = companion([sp.Rational(3, 2)] * 3)
    assert proof.v1_identity(a, lyapunov_exact(a), sp.Rational(1, 10)) == 0


def test_v1_identity_fails_for_a_wrong_p():
    a = companion([sp.Rational(3, 2)] * 3)
    assert proof.v1_identity(a, sp.eye(3), sp.Rational(1, 10)) != 0


def test_a_ball_is_invariant_for_a_negative_definite_system():
    found = proof.attractor_51(-sp.eye(3), sp.Rational(1, 10), 1, 1, 1)
    assert not found["leaves_B_r"]


def test_alpha_star_is_zero_at_the_paper_radius():
    steps = {s.label: s for s in proof.rate_52(*sp.symbols("N1 N2 w", positive=True))}
    assert not steps["23d-alpha-zero"].holds


def test_small_depth_offset_stays_inside_the_image():
    assert first_exit(A, 0.1, np.array([0.1, -0.1, 0.0]), 1.0, 0.1, 1.54).time is None


def test_large_depth_offset_demands_an_impossible_depth_rate():
    assert first_exit(A, 0.1, np.array([1.0, -0.1, 0.0]), 1.0, 0.1, 1.54).time is not None


def test_threshold_separates_the_two():
    z = depth_threshold(A, 0.1, 1.0, 0.1, 1.54)
    exits = [first_exit(A, 0.1, np.array([f * z, -0.1, 0.0]), 1.0, 0.1, 1.54).time is not None
             for f in (0.99, 1.01)]
    assert exits == [False, True]


def test_slower_design_tolerates_larger_offsets():
    assert depth_threshold(A, 0.5, 1.0, 0.1, 1.54) > depth_threshold(A, 0.1, 1.0, 0.1, 1.54)


def _exact_path(a, x0, h, ks):
    """expm(a k h) x0 at 40 digits for each k of ks (a, h exact as printed decimals)."""
    import mpmath as mp
    with mp.workdps(40):
        am = mp.matrix([[mp.mpf(repr(float(v))) for v in row] for row in a])
        return [mp.expm(am * mp.mpf(k) * mp.mpf(repr(h))) * mp.matrix(list(x0)) for k in ks]


@pytest.mark.parametrize("gains, sigma", [((1.5, 1.5, 1.5), 0.1), ((0.3, 1.0, 1.0), 0.05),
                                          ((1.0, 3.0, 3.0), 0.137), ((1.0, -0.5, 1.0), 0.1)],
                         ids=["paper", "slow", "fast-ratio", "not-hurwitz"])
def test_the_blocked_propagation_is_as_accurate_as_one_product_per_step(gains, sigma):
    """linear_response._propagate (blocks of step powers) against the step-by-step product,
    both measured against mpmath's exact solution on the 30 s grid of the linear claims."""
    import mpmath as mp
    from scipy.linalg import expm
    from analysis.symbolic.linear_response import _propagate
    a = np.array(companion(list(gains)).evalf(), dtype=float)
    step, x0, n, ks = expm(a * 1e-3 / sigma), np.array([0.3, -0.01, 0.002]), 30001, (1, 63, 64, 5000, 30000)
    loop = np.empty((n, 3))
    loop[0] = x0
    for k in range(1, n):
        loop[k] = step @ loop[k - 1]
    exact = _exact_path(a, x0, 1e-3 / sigma, ks)
    blocked = _propagate(step, x0, n)

    def error(path):
        return max(float(mp.norm(mp.matrix(list(path[k])) - e) / mp.norm(e)) for k, e in zip(ks, exact))
    assert error(blocked) <= 2 * error(loop) + 1e-15


@pytest.mark.parametrize("amplitude, noted", [(0.0, True), (0.5, False)])
def test_the_rate_steps_say_so_when_the_design_has_no_disturbance(amplitude, noted):
    """proof-52-55 checks the step symbolically for N1 > 0; a design without disturbance
    (N1 = 0, r = 0) is told that (52) is 0/0 there and where its rate is decided."""
    from analysis.params import paper
    from claims import Context, get, run
    r = run(get("proof-52-55"), Context(paper().replace({"disturbance": {"amplitude": amplitude}})))
    assert ("with these parameters N1 = 0: r = 0" in r.finding, r.status.value) == (noted, "corrected")
