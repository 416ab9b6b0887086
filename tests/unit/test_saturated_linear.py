"""The linear law's saturated-region certificate (analysis.certify.saturated_linear): its error
dynamics against the plant as baseline_sim integrates it, exact re-verification, fixtures
where it must be empty, and the design judge's verdict following the design."""
import math
from fractions import Fraction

import numpy as np
import pytest

from analysis.certify.saturated_linear import (linear_saturated_region, reverify_linear,
                                               verify_linear)
from analysis.certify.saturated_linear_verify import linear_problem
from analysis.design import default_spec, judge, linear_gain
from analysis.params import paper
from analysis.practice import baseline_sim as BS

RATIO = (0.5, 1.0)


@pytest.fixture(scope="module")
def gain():
    return [float(v) for v in linear_gain(paper(), "lqr")[0]]


@pytest.fixture(scope="module")
def region(gain):
    # one pitch budget (the one the full search picks here) keeps the fixture to 7 solves
    return linear_saturated_region(paper(), gain, 20.0, RATIO, pitch_budgets=(30.0,))


def test_the_lqr_is_certified_with_the_limit_binding(region):
    assert region.verified, region.reason
    assert region.limit_binds and region.width > 0


def test_the_certificate_survives_exact_reverification(region):
    check = verify_linear(region.P, region.G, region.T, region.multiplier, *region.mu, region.problem)
    assert check.ok and not check.failures()
    assert check.ultimate <= 1


@pytest.mark.parametrize("change", ["G", "T", "lam", "mu_b", "mu_n", "P"])
def test_a_perturbed_certificate_fails_exact_reverification(region, change):
    P, G, T, lam, (mu_b, mu_n) = region.P, region.G, region.T, region.multiplier, region.mu
    if change == "G":
        G = tuple(g * 50 for g in G)                   # breaks the sector condition
    elif change == "T":
        T = -T
    elif change == "lam":
        lam = lam * 10**6                               # no decay that fast exists
    elif change == "mu_b":
        mu_b = mu_b / 10**6                             # the disturbance channel uncovered
    elif change == "mu_n":
        mu_n = mu_n * 10**6                             # over the channel budget
    else:
        P = tuple(tuple(v / 1000 for v in r) for r in P)   # a set 30x wider
    assert not verify_linear(P, G, T, lam, mu_b, mu_n, region.problem).ok


def test_a_stored_certificate_is_reverified_not_trusted(region, gain):
    stored = region.to_json()
    assert reverify_linear(stored, paper(), gain, 20.0, RATIO).verified
    assert not reverify_linear(stored, paper(), gain, 5.0, RATIO).verified          # smaller limit
    assert not reverify_linear(stored, paper(), gain, 20.0, (0.2, 1.0)).verified    # wider range
    assert not reverify_linear(stored, paper(), [g * 0.5 for g in gain], 20.0, RATIO).verified


def test_the_error_dynamics_are_the_plant_minus_the_reference(gain):
    """x~' = (A - kappa k B K) x~ - kappa k B psi(u) + B((kappa - 1) k u_ref + d) + N, the
    derivation the certificate rests on, against (61) and linear_law at random points."""
    rng = np.random.default_rng(3)
    lp = linear_problem(paper(), gain, 20.0, RATIO)
    c, a, b, k = (float(v) for v in lp.model)
    lim = float(lp.limit)
    law = BS.linear_law(gain, np.array([[c, a, b, k]]))
    ref = np.array([[paper().reference.amplitude, paper().reference.frequency]])
    amp, w = ref[0]
    for _ in range(20):
        t, kappa, d = rng.uniform(0, 60), rng.uniform(*RATIO), rng.uniform(-0.5, 0.5)
        y = amp * np.array([math.sin(w * t), w * math.cos(w * t), -w**2 * math.sin(w * t),
                            -w**3 * math.cos(w * t)])
        xr, xr_dot = np.array([y[0], -y[1] / c, -y[2] / c]), np.array([y[1], -y[2] / c, -y[3] / c])
        xt = rng.normal(scale=[0.5, 0.3, 0.3])
        x = xr + xt
        u = float(law(t, x[None, :], ref)[0])
        ua = min(max(u, -lim), lim)
        plant = np.array([-c * math.sin(x[1]), x[2], x[2] / a + math.sin(x[1]) / b + kappa * k * ua + d])
        uref = u + float(np.dot(gain, xt))
        A = np.array([[float(v) for v in r] for r in lp.A(Fraction(kappa))])
        formula = (A @ xt + np.array([0, 0, -kappa * k * (u - ua) + (kappa - 1) * k * uref + d])
                   + (math.sin(x[1]) - x[1]) * np.array([float(v) for v in lp.N]))
        assert np.allclose(plant - xr_dot, formula, atol=1e-9)


def test_the_feedforward_bound_covers_linear_laws_u_ref(gain):
    lp = linear_problem(paper(), gain, 20.0, RATIO)
    p = paper()
    c, a, b, k = (float(v) for v in lp.model)
    ts = np.linspace(0, 2 * math.pi / p.reference.frequency, 4001)
    ref = np.array([[p.reference.amplitude, p.reference.frequency]])
    law = BS.linear_law(np.zeros(3), np.array([[c, a, b, k]]))   # K = 0: u = u_ref
    u = np.array([law(t, np.zeros((1, 3)), ref)[0] for t in ts])
    assert float(lp.uref_lo) - 1e-9 <= np.abs(u).max() <= float(lp.uref_hi)
    assert np.abs(u).max() > 0.999 * float(lp.uref_lo)


def test_a_limit_below_the_feedforward_is_empty(gain):
    lp = linear_problem(paper(), gain, 20.0, RATIO)
    below = 0.5 * math.degrees(float(lp.uref_lo))      # about 0.036 deg
    r = linear_saturated_region(paper(), gain, below, RATIO)
    assert r.status == "empty" and "feedforward u_ref needs" in r.reason


def test_a_law_unstable_at_the_low_gain_end_is_empty():
    # u = -K x with a depth gain of the wrong sign: not Hurwitz at any ratio
    r = linear_saturated_region(paper(), [3.0, 3.4, 1.0], 20.0, RATIO)
    assert r.status == "empty" and "not Hurwitz at gain ratio" in r.reason


def _settings(ratio):
    s = default_spec().settings()
    return {**s, "gain_ratio": list(ratio),
            "checks": {"certificate": True, "monte_carlo": False, "theorem4": False, "sampled": False}}


@pytest.mark.parametrize("design, limit, status", [
    ({}, 20.0, "verified"),
    ({}, 0.03, "empty"),                                                     # limit below u_ref
    ({"practice": {"lqr_q": [100.0, 8.0, 4.0], "lqr_r": 1000.0}}, 20.0, "inconclusive"),
])
def test_the_judge_gives_lqr_rows_the_certificate_of_their_design(design, limit, status):
    params = paper().replace({**design, "simulation": {"actuator_limit_deg": limit}})
    row = judge(params, "lqr", _settings(RATIO))
    assert row["cert_status"] == status, row["cert_reason"]
    assert (row["cert_width_m"] > 0) == (status == "verified")
    assert (row["certificate"] is not None) == (status == "verified")


def test_the_certificate_does_not_cover_the_rate_limit():
    """docs/design.md's account of the default spec: the widest-certified LQR of the stored
    search, from a level start inside its certified set at the model's gain, tracks with the
    limit, ZOH and noise, and stops tracking when the 40 deg/s rate limit is added."""
    import dataclasses
    import json
    from pathlib import Path

    from analysis.design import load_spec, mc_batch
    root = Path(__file__).resolve().parents[2]
    rows = json.loads((root / "claims" / "design" / "default_search.json").read_text())["rows"]
    row = max((r for r in rows if r["controller"] == "LQR"), key=lambda r: r["cert_width_m"])
    assert row["cert_interval"][0] < 0 < row["cert_interval"][1]
    spec = load_spec(root / "examples" / "design.toml")
    p = spec.base.replace({"practice": {"lqr_q": [row[f"q[{i}]"] for i in range(3)], "lqr_r": row["r"]}})
    settings = {**spec.settings(), "depth_errors": [0.0, 0.0], "count": 1, "gain_ratio": [1.0, 1.0]}
    b, _ = mc_batch(p, settings)
    law = BS.linear_law(np.array(linear_gain(p, "lqr")[0].evalf(), float), b.model)
    free = BS.simulate(dataclasses.replace(b, actuator_rate=np.full(b.size, 100.0)), law)
    limited = BS.simulate(b, law)
    assert free.tracks(settings["track_tol"]).all()
    assert not limited.tracks(settings["track_tol"]).all()
