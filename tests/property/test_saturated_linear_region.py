"""Starts inside the LQR's saturated-region certificate stay inside it: random starts near the
set's boundary, random admissible disturbances (|d_q| <= the bound), random true input-gain
ratios in the certified range, the stern-plane limit binding; V = x~' P x~ <= 1 throughout.

The loop is integrated here from (61) and the law's definition alone (RK4, vectorised over the
starts), sharing no code with analysis.certify or analysis.practice.baseline_sim."""
import math

import numpy as np
import pytest
from hypothesis import given, settings

from analysis.certify.saturated_linear import linear_saturated_region
from analysis.design import linear_gain
from analysis.params import paper
from tests.property.strategies import saturated_seeds

RATIO = (0.5, 1.0)
LIMIT_DEG = 20.0
SIZE = 16
T_FINAL, DT = 15.0, 0.01   # the largest V of a run comes within a few seconds (poles ~ -1 to -10 1/s)
# RK4 at dt = 0.01 s on a loop whose fastest pole is ~ -10 1/s: state error ~1e-8, V error
# ~ |P| 1e-8 ~ 1e-6; the clipped command is only Lipschitz, which costs RK4 its order at the
# switching instants (still ~dt^2 ~ 1e-4 locally).
V_TOL = 1e-3


@pytest.fixture(scope="module")
def design():
    K = [float(v) for v in linear_gain(paper(), "lqr")[0]]
    r = linear_saturated_region(paper(), K, LIMIT_DEG, RATIO, pitch_budgets=(30.0,))
    assert r.verified, r.reason
    return np.array(K), np.array([[float(v) for v in row] for row in r.P])


def _run(design, seed, scale=1.0, limit_deg=LIMIT_DEG):
    """max V over each run (SIZE,) and max |u| commanded."""
    K, P = design
    rng = np.random.default_rng(seed)
    p = paper()
    c, a, b, k = (p.model.depth_coef, p.model.x3_divisor, p.model.sin_divisor, p.model.input_gain)
    amp, w = p.reference.amplitude, p.reference.frequency
    bound, lim = p.disturbance.bound, math.radians(limit_deg)
    z = rng.normal(size=(SIZE, 3))
    z *= (rng.uniform(0.9, 1.0, SIZE) * scale / np.linalg.norm(z, axis=1))[:, None]
    xt0 = np.linalg.solve(np.linalg.cholesky(P).T, z.T).T        # x~' P x~ = (scale r)^2
    kappa = rng.uniform(*RATIO, SIZE)
    split = rng.uniform(0, 1, SIZE)
    d_amp, d_const = split * bound, (1 - split) * bound * rng.uniform(-1, 1, SIZE)
    d_freq, d_phase = rng.uniform(0.1, 5.0, SIZE), rng.uniform(0, 2 * np.pi, SIZE)

    def ref(t):
        y = amp * np.array([math.sin(w * t), w * math.cos(w * t), -w**2 * math.sin(w * t),
                            -w**3 * math.cos(w * t)])
        xr = np.array([y[0], -y[1] / c, -y[2] / c])
        return xr, (-y[3] / c - xr[2] / a - xr[1] / b) / k

    def rhs(t, x):
        xr, uref = ref(t)
        u = uref - (x - xr) @ K
        d = d_amp * np.sin(d_freq * t + d_phase) + d_const
        ua = np.clip(u, -lim, lim)
        return np.stack([-c * np.sin(x[:, 1]), x[:, 2],
                         x[:, 2] / a + np.sin(x[:, 1]) / b + kappa * k * ua + d], axis=1), u

    x = ref(0.0)[0] + xt0
    vmax, umax = np.zeros(SIZE), 0.0
    for step in range(int(T_FINAL / DT)):
        t = step * DT
        e = x - ref(t)[0]
        vmax = np.maximum(vmax, np.einsum("bi,ij,bj->b", e, P, e))
        k1, u = rhs(t, x)
        umax = max(umax, float(np.abs(u).max()))
        k2, _ = rhs(t + DT / 2, x + DT / 2 * k1)
        k3, _ = rhs(t + DT / 2, x + DT / 2 * k2)
        k4, _ = rhs(t + DT, x + DT * k3)
        x = x + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return vmax, umax


@settings(max_examples=3, deadline=None)
@given(seed=saturated_seeds)
def test_starts_inside_the_certified_set_never_leave_it(design, seed):
    vmax, _ = _run(design, seed)
    assert vmax.max() <= 1.0 + V_TOL


def test_the_limit_binds_on_these_runs(design):
    _, umax = _run(design, 1)
    assert umax > math.radians(LIMIT_DEG)


def test_the_check_can_fail_starts_three_times_wider_leave_the_set(design):
    """Starts from a set 3x as wide under a 2 deg limit: the same measure sees V pass 1."""
    vmax, _ = _run(design, 2, scale=3.0, limit_deg=2.0)
    assert vmax.max() > 1.0 + V_TOL
