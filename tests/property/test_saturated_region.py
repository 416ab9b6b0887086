"""Starts inside the saturated-region certificate stay inside it: random starts in the set,
random admissible disturbances (|theta| <= the bound), random true input-gain ratios in the
certified range, the stern-plane limit binding; V = e_bar' P e_bar <= 1 at every step."""
import math

import numpy as np
import pytest
from hypothesis import given, settings

from analysis.certify import start_state
from analysis.certify.saturated import saturated_region
from analysis.params import paper
from analysis.simulation import core as S
from analysis.simulation import disturbances as D
from tests.property.strategies import saturated_seeds

DESIGN = {"controller": {"gains": [1.0, 3.0, 3.0], "sigma": 0.1}}
RATIO = (0.8, 1.0)
LIMIT_DEG = 20.0
SIZE = 24
T_FINAL = 10.0   # [s] the slowest error mode (triple pole at -1/sigma = -10 1/s) decays e^-100
# V is read off the kernel's states: RK4 at dt = 0.01 s keeps e_bar within ~1e-6 (core.STATE_TOL);
# V ~ |P| |e_bar| ~ 1e3 x 1e-6
V_TOL = 2e-3


@pytest.fixture(scope="module")
def region():
    r = saturated_region(paper().replace(DESIGN), LIMIT_DEG, RATIO)
    assert r.verified, r.reason
    return r


def _run(region, seed, scale=1.0, limit_deg=LIMIT_DEG):
    rng = np.random.default_rng(seed)
    P = np.array([[float(v) for v in r] for r in region.P])
    L = np.linalg.cholesky(P)
    params = paper().replace(DESIGN)
    x0, eb = [], []
    while len(x0) < SIZE:
        z = rng.normal(size=3)
        e = np.linalg.solve(L.T, z / np.linalg.norm(z)) * rng.uniform(0.5, 1.0) ** (1 / 3) * scale
        x = start_state(e, region.problem.base)
        if x is not None:
            x0.append(x)
            eb.append(e)
    bound = params.disturbance.bound
    split = rng.uniform(0, 1, SIZE)
    sin = D.sinusoids((split * bound * rng.choice([-1, 1], SIZE))[:, None],
                      rng.uniform(0.1, 5.0, (SIZE, 1)), rng.uniform(0, 2 * np.pi, (SIZE, 1)))
    pcv = rng.uniform(-1, 1, (SIZE, 20)) * ((1 - split) * bound)[:, None]
    pc = D.piecewise_constant(pcv, np.full(SIZE, 0.5))
    dist = _sum(sin, pc)
    m = params.model
    kappa = rng.uniform(*RATIO, SIZE)
    plant = np.column_stack([np.full(SIZE, m.depth_coef), np.full(SIZE, m.x3_divisor),
                             np.full(SIZE, m.sin_divisor), m.input_gain * kappa])
    b = S.batch(params, x0=np.array(x0), disturbance=dist, plant=plant, t_final=T_FINAL,
                actuator_limit=math.radians(limit_deg))
    tr = S.simulate(b)
    e = tr.ebar()
    V = np.einsum("bsi,ij,bsj->bs", e, P, e)
    return tr, np.where(tr.valid, V, 0.0)


def _sum(sin, pc):
    return D.Disturbances(sin.sin_amp, sin.sin_freq, sin.sin_phase, pc.pc_values, pc.pc_width)


@settings(max_examples=4, deadline=None)
@given(seed=saturated_seeds)
def test_starts_inside_the_certified_set_never_leave_it(region, seed):
    tr, V = _run(region, seed)
    assert tr.completed.all()
    assert V.max() <= 1.0 + V_TOL


def test_the_limit_binds_on_these_runs(region):
    tr, _ = _run(region, 1)
    assert tr.monitor("max_abs_u").max() > math.radians(LIMIT_DEG)


def test_the_check_can_fail_starts_three_times_wider_leave_the_set(region):
    """Starts from a set 3x as wide under a 5 deg limit: the same measure sees V pass 1."""
    _, V = _run(region, 2, scale=3.0, limit_deg=5.0)
    assert V.max() > 1.0 + V_TOL
