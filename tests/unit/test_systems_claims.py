"""The zero-dynamics claims change their verdict when fed wrong systems or constants."""
from dataclasses import replace
from importlib import resources

import pytest

from analysis.params import paper
from analysis.systems.files import from_toml
from claims import Context, Status, get, run, shared_context
from claims.systems.zd_systems import (analysed, lk_verdict, m22_verdict, n2_verdict, normal_form_verdict,
                               tracking_verdict,
                               trajectories_verdict, v0_verdict)
from claims.systems.zd_vehicle import vacuity_verdict

TEXT = resources.files("analysis.systems").joinpath("textbook.toml").read_text()
F3 = '"-a*x3 - x3**3 + k1*x1"'


def textbook(old=None, new=None):
    if old is not None:
        assert old in TEXT
    return from_toml(TEXT if old is None else TEXT.replace(old, new))


def test_vehicle_zero_dynamics_are_vacuous_on_the_defaults():
    assert run(get("zd-vehicle-vacuous"), shared_context(None)).status == Status.HOLDS


def test_vehicle_without_depth_kinematics_has_no_normal_form():
    # depth_coef = 0 is refused by parameter validation (other claims divide by it), so
    # the claim's own answer to it is checked on a set built past the validation
    p = paper()
    ctx = Context(replace(p, model=replace(p.model, depth_coef=0.0)))
    assert run(get("zd-vehicle-vacuous"), ctx).status == Status.REFUTED


def test_a_system_with_zero_dynamics_is_not_vacuous():
    spec = textbook()
    assert vacuity_verdict(spec.system, spec.gains, spec.sigma).status == Status.REFUTED


CHANGED = [  # (label, text edit, verdict function, status on the edited system)
    ("unstable zero dynamics refute (23b)", ("a = 1.0", "a = -1.0"), v0_verdict, Status.REFUTED),
    ("marginal zero dynamics: no m3 > 0", ("a = 1.0", "a = 0.0"), v0_verdict, Status.INCONCLUSIVE),
    ("D(eta) changes sign: D > 0 not certified", (F3, '"-x3/(1 - x3**2) + k1*x1"'), v0_verdict,
     Status.INCONCLUSIVE),
    ("k1 > 1: (22c) as printed is the smaller m22", ("k1 = 0.5", "k1 = 2.0"), m22_verdict, Status.HOLDS),
    ("sigma too large: m11 < 0, N2 < 0", ("sigma = 0.3", "sigma = 3.0"), n2_verdict, Status.REFUTED),
    ("defaults: (22c) as printed fails near 0", (None, None), m22_verdict, Status.CORRECTED),
    ("defaults: normal form holds globally", (None, None), normal_form_verdict, Status.HOLDS),
    ("defaults: L_k holds globally", (None, None), lk_verdict, Status.HOLDS),
]


@pytest.mark.parametrize("label, edit, verdict, status", CHANGED, ids=[c[0] for c in CHANGED])
def test_verdicts_follow_the_system(label, edit, verdict, status):
    assert verdict(textbook(*edit)).status == status


def test_inconclusive_verdicts_give_the_reason():
    assert "D(eta) > 0 not certified" in v0_verdict(textbook(F3, '"-x3/(1 - x3**2) + k1*x1"')).finding


def test_trajectory_bounds_refuted_when_N2_is_overstated():
    spec = textbook()
    nf, gc = analysed(spec)
    inflated = replace(gc, n2=gc.n2 * 10**4)
    assert trajectories_verdict(spec, (nf, inflated), n_runs=1, t_final=5.0).status == Status.REFUTED


def test_a_domain_too_small_for_the_system_is_inconclusive_with_the_reason():
    # dq22/de_bar depends on x3 here, and the textbook file bounds no state
    spec = textbook(F3, '"-a*x3 - x3**3 + k1*x1*x3**2"')
    verdict = lk_verdict(spec)
    assert (verdict.status, "unbounded" in verdict.finding) == (Status.INCONCLUSIVE, True)


@pytest.mark.parametrize("old, new, status", [
    (None, None, Status.REFUTED),                                   # k1 y_t forces eta at e_bar = 0
    ("k1 = 0.5", "k1 = 0.0", Status.HOLDS),                         # no coupling: autonomous again
], ids=["coupled", "uncoupled"])
def test_23b_under_the_papers_reference_follows_the_coupling(old, new, status):
    assert tracking_verdict(textbook(old, new), None, 1.0, 0.1).status == status


def test_23b_under_regulation_holds_for_the_coupled_system():
    assert tracking_verdict(textbook(), None, 0.0, 0.1).status == Status.HOLDS
