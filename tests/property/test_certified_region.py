"""The certified region (analysis.certify) against simulation, by hypothesis.

Starts sampled in {e_bar' P e_bar <= c} (the certificate of the paper's parameters) are
simulated under the dynamic claims' disturbances (random_mix: sinusoids, steps,
piecewise-constant signals, sup |theta| <= the bound): none may leave the domain
|x2| <= pitch_max, and V = e_bar' P e_bar may not rise above c. The same check fed a
4x larger level, or the level of the simulated counterexample start, must find exits:
otherwise it could not fail.

Horizon 25 s: the slowest closed-loop mode of (34b) decays as exp(-1.22 t) (eigenvalue
-0.122/sigma), so 25 s leave e^-30 of the transient; exits happen within the first
second. Step 1 ms and u_max 1e12: starts near |x2| = 89 deg carry pitch rates of ~100
rad/s (e_bar3 / (sigma^2 c cos x2)) and command |u| ~ 1e4 rad, which the default 10 ms
step and the simulator's u_max stop at 1e6 (a simulator guard, not the domain) cannot
follow; the certificate bounds the pitch, not u.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from hypothesis import given, settings

from analysis.certify import start_state
from analysis.params import paper
from analysis.simulation import core as S
from analysis.simulation.disturbances import random_mix
from claims import shared_context
from claims.dynamic.region_certified import region
from tests.property.strategies import region_seeds, unit_ball_points

REGION = region(shared_context(None))            # the paper's certificate (memoised per run)
P = paper().replace({"simulation": {"u_max": 1e12}})
PM = np.array([[float(v) for v in row] for row in REGION.P])
R = np.linalg.cholesky(PM).T            # P = R' R
T_FINAL, DT = 25.0, 0.001
# V along a run is compared with the level up to the integrator's error: on 64 boundary
# starts RK4 at 1 ms and at 0.5 ms differ by 2.1e-6 in e_bar (Richardson: error ~2.2e-6),
# so V is off by at most 2 ||P e_bar|| 2.2e-6 <= 2 sqrt(lambda_max(P) c) 2.2e-6 ~ 4e-5.
V_TOL = 1e-4
FIXTURE = json.loads((Path(__file__).parents[1] / "fixtures" / "sim_global_counterexamples.json")
                     .read_text())


def _run(ebar: np.ndarray, seed: int):
    """Simulate the starts whose e_bar(0) are the rows of `ebar` (those that map to a state
    inside the domain); returns (trajectories, V along them with invalid samples at 0)."""
    x0 = [start_state(e, REGION.problem) for e in ebar]
    x0 = np.array([x for x in x0 if x is not None and abs(x[1]) <= P.domain.pitch_max])
    dist = random_mix(np.random.default_rng(seed), len(x0), P.disturbance.bound, T_FINAL, DT)
    tr = S.simulate(S.batch(P, x0=x0, disturbance=dist, t_final=T_FINAL, dt=DT,
                            save_every=int(round(0.05 / DT))))
    eb = tr.ebar()
    v = np.where(tr.valid, np.einsum("bsi,ij,bsj->bs", eb, PM, eb), 0.0)
    return tr, v


def leaves_domain(ebar: np.ndarray, seed: int) -> np.ndarray:
    """Per start: did it stop early or pass |x2| = pitch_max? The check both tests use."""
    tr, _ = _run(ebar, seed)
    return ~tr.completed | (tr.monitor("max_abs_x2") > P.domain.pitch_max)


def inside(z: np.ndarray, level: float) -> np.ndarray:
    """Unit-ball points z mapped into {e' P e <= level}."""
    return np.sqrt(level) * np.linalg.solve(R, z.T).T


def test_the_certificate_is_verified():
    assert REGION.verified, REGION.reason


@settings(max_examples=15)
@given(unit_ball_points(8), region_seeds)
def test_starts_in_the_certified_set_never_leave_the_domain(z, seed):
    assert not leaves_domain(inside(z, float(REGION.level)), seed).any()


@settings(max_examples=15)
@given(unit_ball_points(8), region_seeds)
def test_the_certified_set_is_invariant_along_simulated_runs(z, seed):
    _, v = _run(inside(z, float(REGION.level)), seed)
    assert v.max() <= float(REGION.level) + V_TOL


def test_the_check_finds_exits_from_a_four_times_larger_level():
    z = np.random.default_rng(7).normal(size=(64, 3))
    z /= np.linalg.norm(z, axis=1)[:, None]
    assert leaves_domain(inside(z, 4 * float(REGION.level)), seed=7).any()


def test_the_check_finds_the_exit_at_the_level_of_the_simulated_counterexample():
    e1 = FIXTURE["cases"][0]["e1"]
    d2, d3 = (float(v) for v in REGION.problem.start_offset)
    ebar = np.array([[e1, d2, d3]])
    level = float(ebar[0] @ PM @ ebar[0])
    assert level > float(REGION.level) and leaves_domain(ebar, seed=0).all()


def _actuator_region():
    return region(shared_context(None), actuator_limit=P.simulation.actuator_limit_deg)


@settings(max_examples=10)
@given(unit_ball_points(8), region_seeds)
def test_the_actuator_bound_holds_along_runs_from_the_actuator_limited_set(z, seed):
    act = _actuator_region()
    pm = np.array([[float(v) for v in row] for row in act.P])
    ebar = np.linalg.solve(np.linalg.cholesky(pm).T, z.T).T * np.sqrt(float(act.level))
    x0 = np.array([start_state(e, act.problem) for e in ebar])
    dist = random_mix(np.random.default_rng(seed), len(x0), P.disturbance.bound, T_FINAL, DT)
    tr = S.simulate(S.batch(P, x0=x0, disturbance=dist, t_final=T_FINAL, dt=DT,
                            save_every=int(round(T_FINAL / DT))))
    # the bound is a sum of term-wise maxima, exact; |u| is a float evaluation (rel. 1e-12)
    assert tr.monitor("max_abs_u").max() <= float(act.verification.actuator_bound) * (1 + 1e-9)
