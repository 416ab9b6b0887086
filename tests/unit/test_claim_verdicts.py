"""For every kind of spine claim: a wrong printed value or wrong parameters changes the verdict.

Each row: claim id, how to perturb (printed value or parameter override), the status
on the paper's input and the status after the perturbation.
"""
import pytest

from analysis.params import paper
from claims import Context, Status, get, run, shared_context
from claims.proof import eq22_constants as k
from claims.model import eq60_coefficients as coef
from claims.model import eq62_lyapunov as lyap
from claims.model import eq64_lie_derivatives as lie

CTX = shared_context(None)   # the paper's records, computed once per session (claims items, report)


def _with(overrides):
    return Context(paper().replace(overrides))


PRINTED = [  # (check, wrong printed value, status with the wrong value)
    (lyap.lyapunov, [["5", "4", "1/3"], ["4", "23/3", "3"], ["1/3", "3", "7/3"]], Status.HOLDS),
    (lyap.hurwitz, [[0, 1, 0], [0, 0, 1], [-1.5, -1.5, -2.5]], Status.REFUTED),
    (lie.lie_64b, "-23.9*cos(x2)", Status.REFUTED),
    (lie.lie_64e, "-1.54*cos(x2)", Status.REFUTED),
    (lie.lie_64f, "-1.54*x3*sin(x2)", Status.REFUTED),
    (lie.lie_64c, "1.54*x3**2*sin(x2) - 1.54*cos(x2)*(k1/3.495*x3 - k7/3.495*sin(x2))", Status.REFUTED),
    (lie.reference, {"1": "0.1*cos(0.1*t)", "2": "0.01*sin(0.1*t)", "3": "-0.001*cos(0.1*t)"}, Status.REFUTED),
    (k.m11, 1.85, Status.REFUTED),
    (k.n2, 1.65, Status.REFUTED),
    (k.n1, 0.25, Status.REFUTED),
    (coef.input_gain, 4.41749, Status.HOLDS),   # the value (60)'s physics gives, had it been printed
]


@pytest.mark.parametrize("check, wrong, status", PRINTED, ids=lambda v: getattr(v, "__name__", None))
def test_wrong_printed_value_changes_the_verdict(check, wrong, status):
    assert (check(CTX).status != status, check(CTX, printed=wrong).status) == (True, status)


PARAMS = [  # (claim id, override, status after)
    # the design's own input gain is not the printed one: not comparable, never "the printed"
    ("coef-61c-input-gain", {"model": {"input_gain": 4.41749}}, Status.INCONCLUSIVE),
    ("coef-61c-disturbance", {"physical": {"m_q": 1.0}}, Status.HOLDS),
    ("coef-61c-x3", {"physical": {"theta1": 2.0}}, Status.REFUTED),
    ("hurwitz-62", {"controller": {"gains": [3.0, 1.0, 1.0]}}, Status.REFUTED),
    ("m11-22b", {"proof": {"delta": 3.0}}, Status.INCONCLUSIVE),   # printed 1.75 not comparable
    ("n2-22a", {"controller": {"sigma": 1.0}}, Status.REFUTED),
    ("n1-23e", {"disturbance": {"amplitude": 1.0}}, Status.INCONCLUSIVE),  # not comparable
    ("lie-64b", {"model": {"input_gain": 4.41749}}, Status.INCONCLUSIVE),  # not comparable
    ("sigma-example", {"controller": {"sigma": 0.5}}, Status.REFUTED),
    ("iss-41", {"controller": {"sigma": 0.5}}, Status.INCONCLUSIVE),   # N2 <= 0: not applicable
]


@pytest.mark.parametrize("claim_id, override, status", PARAMS, ids=[p[0] for p in PARAMS])
def test_wrong_parameters_change_the_verdict(claim_id, override, status):
    before = run(get(claim_id), CTX).status
    after = run(get(claim_id), _with(override)).status
    assert (before != status, after) == (True, status)


def test_reproduce_m11_rule_reproduces_the_print():
    assert k.m11(_with({"proof": {"delta": "reproduce_m11"}})).status is Status.CONDITIONAL


def test_inapplicable_theorem_is_a_verdict_not_an_error():
    ctx = _with({"controller": {"gains": [3.0, 1.0, 1.0]}})
    statuses = {c: run(get(c), ctx).status for c in ("hurwitz-62", "lambda-16", "n2-22a")}
    assert statuses["hurwitz-62"] is Status.REFUTED and statuses["lambda-16"] is Status.REFUTED


@pytest.mark.parametrize("claim_id", ["sim-47-pointwise", "sim-attenuation-N2", "iss-41"])
def test_bounds_of_an_inapplicable_theorem_are_not_applicable(claim_id):
    record = run(get(claim_id), _with({"controller": {"gains": [3.0, 1.0, 1.0]}}))
    failing = [h["name"] for h in record.evidence["not_applicable"]["failing_hypotheses"]]
    assert (record.status, record.finding.startswith("not applicable"), failing) == \
        (Status.INCONCLUSIVE, True, ["hurwitz", "lyapunov_pd"])


def test_a_simulation_reports_what_it_shows_where_the_theorem_does_not_apply():
    record = run(get("sim-fig5-tracking"), _with({"controller": {"gains": [3.0, 1.0, 1.0]}}))
    assert (record.status, record.finding.startswith("Theorem 4 does not apply"),
            "does not track" in record.finding) == (Status.REFUTED, True, True)
