"""The certified region (analysis.certify): the exact re-verification rejects what it
must, the level-start interval is what the matrix says, and the claim region-certified
changes its verdict with the parameters."""
from __future__ import annotations

import math
from dataclasses import replace
from fractions import Fraction

import numpy as np

import pytest
from scipy.optimize import brentq

from analysis.certify import (certified_region, level_start_interval, region_problem,
                              sin_lower, sqrt_lower, sqrt_upper, verify)
from analysis.params import paper
from claims import Context, Status, get, run, shared_context
from claims.dynamic.region_certified import region as memoised

PAPER = paper()


@pytest.fixture(scope="module")
def region():
    return memoised(shared_context(None))     # the claim's own run shares it


def test_the_paper_certificate_survives_exact_reverification(region):
    assert region.verified and region.verification.ok


def _scaled(P, i, j, factor):
    rows = [list(r) for r in P]
    rows[i][j] *= factor
    if i != j:
        rows[j][i] *= factor
    return tuple(tuple(r) for r in rows)


PERTURBED = [  # (id, perturbation of P, the check that must catch it)
    ("negated", lambda P: tuple(tuple(-v for v in r) for r in P), "p_positive_definite"),
    ("P33-halved", lambda P: _scaled(P, 2, 2, Fraction(1, 2)), "invariance"),
    ("P12-doubled", lambda P: _scaled(P, 0, 1, Fraction(2)), "invariance"),
    ("shrunk-1e-3", lambda P: tuple(tuple(v * Fraction(999, 1000) for v in r) for r in P),
     "pitch_contained"),
]


@pytest.mark.parametrize("perturb,check", [p[1:] for p in PERTURBED], ids=[p[0] for p in PERTURBED])
def test_exact_reverification_rejects_a_perturbed_P(region, perturb, check):
    out = verify(perturb(region.P), region.level, region.multiplier, region.problem)
    assert not getattr(out, check) and not out.ok


def test_a_four_times_larger_level_fails_the_containment_check(region):
    out = verify(region.P, 4 * region.level, region.multiplier, region.problem)
    assert not out.pitch_contained


def test_a_level_below_the_s_procedure_level_is_not_invariant(region):
    out = verify(region.P, region.level / 2, region.multiplier, region.problem)
    assert not out.level_invariant


def test_a_zero_multiplier_with_a_disturbance_is_rejected(region):
    assert not verify(region.P, region.level, Fraction(0), region.problem).invariance


def test_the_level_start_interval_matches_a_direct_root_search(region):
    P = np.array([[float(v) for v in r] for r in region.P])
    d = [float(v) for v in region.problem.start_offset]

    def excess(e1):
        e = np.array([e1, *d])
        return e @ P @ e - float(region.level)
    direct = (brentq(excess, -1.0, 0.0, xtol=1e-14), brentq(excess, 0.0, 1.0, xtol=1e-14))
    # the exact endpoints are rounded inward by one ulp; brentq stops within 1e-14
    assert region.depth_interval == pytest.approx(direct, abs=1e-12)


def test_the_level_start_interval_is_empty_when_the_line_misses_the_set(region):
    assert level_start_interval(region.P, region.level, region.problem, offset=(1, 0)) is None


@pytest.mark.parametrize("x", [Fraction(0), Fraction(1, 3), Fraction(3, 2), Fraction(2)])
def test_sin_lower_is_below_sin_by_a_hair(x):
    assert float(sin_lower(x)) <= math.sin(float(x)) + 1e-16
    assert math.sin(float(x)) - float(sin_lower(x)) < 1e-15


@pytest.mark.parametrize("q", [Fraction(0), Fraction(2), Fraction(1, 7), Fraction(10**12 + 1, 3)])
def test_sqrt_bounds_bracket_the_root(q):
    lo, hi = sqrt_lower(q), sqrt_upper(q)
    assert lo * lo <= q <= hi * hi and hi - lo <= Fraction(2, 2**64) * max(1, q.denominator)


def test_zero_disturbance_certifies_a_wider_set(region):
    calm = certified_region(PAPER.replace({"disturbance": {"amplitude": 0.0}}))
    assert calm.verified and calm.depth_interval[1] - calm.depth_interval[0] > \
        region.depth_interval[1] - region.depth_interval[0]


def test_a_reference_faster_than_the_vehicle_dives_has_no_region():
    # validation refuses A w >= |c| (no faster reference can be tracked); the certificate's
    # own answer to it is checked on a set built past the validation
    fast = certified_region(replace(PAPER, reference=replace(PAPER.reference, amplitude=20.0)))
    assert not fast.verified and "pitch margin" in fast.reason


def test_a_huge_disturbance_has_no_region():
    storm = certified_region(PAPER.replace({"disturbance": {"amplitude": 1e3}}))
    assert not storm.verified and "no feasible" in storm.reason


def test_non_hurwitz_gains_have_no_region():
    bad = certified_region(PAPER.replace({"controller": {"gains": [2.0, 0.5, 1.0]}}))
    assert not bad.verified and "not Hurwitz" in bad.reason


@pytest.fixture(scope="module")
def act():
    return memoised(shared_context(None), actuator_limit=PAPER.simulation.actuator_limit_deg)


def test_the_actuator_limit_shrinks_the_set_and_is_bounded_exactly(region, act):
    assert act.verified and act.verification.actuator_bound <= act.problem.actuator_limit
    assert act.depth_extent < region.depth_extent


def test_a_tighter_actuator_limit_than_the_bound_is_rejected(act):
    tight = replace(act.problem, actuator_limit=act.verification.actuator_bound / 2)
    assert verify(act.P, act.level, act.multiplier, tight).actuator_within is False


def test_the_problem_keeps_the_level_start_offset_of_the_reference():
    pr = region_problem(PAPER)
    amp, w = PAPER.reference.amplitude, PAPER.reference.frequency
    assert float(pr.start_offset[0]) == pytest.approx(-PAPER.controller.sigma * amp * w, rel=1e-15)


VERDICTS = [  # (id, parameter overrides, expected status, a word of the finding)
    ("paper", {}, Status.CONDITIONAL, "certifies"),
    ("no-disturbance", {"disturbance": {"amplitude": 0.0}}, Status.CONDITIONAL, "certifies"),
    ("gains-6-11-6", {"controller": {"gains": [6.0, 11.0, 6.0]}}, Status.CONDITIONAL, "certifies"),
    ("not-hurwitz", {"controller": {"gains": [2.0, 0.5, 1.0]}}, Status.INCONCLUSIVE, "not Hurwitz"),
    ("storm", {"disturbance": {"amplitude": 1e3}}, Status.INCONCLUSIVE, "no certified region"),
]


@pytest.mark.parametrize("overrides,status,word", [v[1:] for v in VERDICTS], ids=[v[0] for v in VERDICTS])
def test_the_claim_verdict_follows_the_parameters(overrides, status, word):
    ctx = shared_context(None) if not overrides else Context(PAPER.replace(overrides))
    rec = run(get("region-certified"), ctx)
    assert rec.status is status and word in rec.finding


def test_the_comparison_with_simulation_holds_on_the_paper_and_fails_on_a_wrong_simulation(monkeypatch):
    """region-certified-vs-simulated: on the paper every certified interval lies inside the
    simulated level starts; fed a simulated set that misses it, the verdict turns."""
    from analysis.startset import start_set
    from claims.dynamic import region_certified as RC
    rec = run(get("region-certified-vs-simulated"), shared_context(None))
    assert (rec.status, "lie inside" in rec.finding, rec.recomputed["inside_at_every_sigma"]) == (
        Status.CONDITIONAL, True, True)
    narrow = start_set(lambda x: abs(x) < 0.01, -0.5, 0.5, n=21, tol=1e-4)
    monkeypatch.setattr(RC, "simulated", lambda ctx, sigma: narrow)
    bad = run(get("region-certified-vs-simulated"), Context(PAPER))
    assert (bad.status, "disagree" in bad.finding) == (Status.INCONCLUSIVE, True)
