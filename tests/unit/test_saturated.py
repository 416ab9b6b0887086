"""The saturated-region certificate (analysis.certify.saturated): exact re-verification,
verdicts that follow the parameters, and fixtures where the certificate must be empty."""
import math

import numpy as np
import pytest

from analysis.certify import start_state
from analysis.certify.saturated import reverify, saturated_region, verify_saturated
from analysis.params import paper
from analysis.simulation import core as S
from analysis.simulation.disturbances import sinusoids

# a design the search finds certifiable with the limit binding (gains with kappa n2 n3 > n1)
DESIGN = {"controller": {"gains": [1.0, 3.0, 3.0], "sigma": 0.1}}
RATIO = (0.8, 1.0)


@pytest.fixture(scope="module")
def region():
    return saturated_region(paper().replace(DESIGN), 20.0, RATIO)


def test_the_design_is_certified_with_the_limit_binding(region):
    assert region.verified, region.reason
    assert region.limit_binds


def test_the_certificate_survives_exact_reverification(region):
    check = verify_saturated(region.P, region.G, region.T, region.multiplier, region.problem)
    assert check.ok and not check.failures()


@pytest.mark.parametrize("change", ["G", "T", "lam", "P"])
def test_a_tampered_certificate_fails_exact_reverification(region, change):
    P, G, T, lam = region.P, region.G, region.T, region.multiplier
    if change == "G":
        G = tuple(g * 50 for g in G)        # breaks the sector condition
    elif change == "T":
        T = -T
    elif change == "lam":
        lam = lam * 10**6                    # no decay that fast exists
    else:
        P = tuple(tuple(v / 1000 for v in r) for r in P)   # a set 30x wider
    assert not verify_saturated(P, G, T, lam, region.problem).ok


def test_a_stored_certificate_is_reverified_not_trusted(region):
    stored = region.to_json()
    assert reverify(stored, paper().replace(DESIGN), 20.0, RATIO).verified
    # the same rationals do not certify a smaller limit
    assert not reverify(stored, paper().replace(DESIGN), 2.0, RATIO).verified


def test_the_verdict_follows_the_gain_range():
    # the paper's gains are not Hurwitz at the ratio (60) implies: no ellipsoid exists
    r = saturated_region(paper(), 20.0, (0.285, 1.0))
    assert r.status == "empty" and "not Hurwitz at gain ratio 0.285" in r.reason


def test_unstable_linearisation_is_empty():
    r = saturated_region(paper().replace({"controller": {"gains": [1.5, -1.5, 1.5]}}), 20.0)
    assert r.status == "empty" and "not Hurwitz" in r.reason


TINY_LIMIT_DEG = 0.05


def test_a_limit_below_the_references_own_demand_is_empty():
    r = saturated_region(paper().replace(DESIGN), TINY_LIMIT_DEG)
    assert r.status == "empty" and "the reference itself needs" in r.reason


def test_under_that_limit_the_loop_indeed_cannot_stay_on_the_reference():
    """The emptiness is a fact of the loop, not of the method: started exactly on the
    reference (e_bar = 0) without disturbance, the limited loop leaves it."""
    p = paper().replace({**DESIGN, "disturbance": {"amplitude": 0.0}})
    x0 = start_state(np.zeros(3), saturated_region(p, 20.0).problem.base)
    b = S.batch(p, x0=x0, t_final=100.0, save_every=100, actuator_limit=math.radians(TINY_LIMIT_DEG),
                disturbance=sinusoids(np.zeros((1, 1)), np.ones((1, 1))))
    tr = S.simulate(b)
    assert np.max(np.abs(tr.errors()[0, :, 0])) > 1e-3


def test_the_level_start_interval_is_exact_from_P(region):
    lo, hi = region.depth_interval
    P = np.array([[float(v) for v in r] for r in region.P])
    d = [float(v) for v in region.problem.base.start_offset]
    for e1, inside in ((lo, True), (hi, True), (lo - 1e-4, False), (hi + 1e-4, False)):
        e = np.array([e1, *d])
        assert (e @ P @ e <= 1.0 + 1e-12) == inside
