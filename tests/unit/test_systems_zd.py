"""analysis.systems.zero_dynamics and analysis.symbolic.interval on the shipped and on broken systems.

Closed forms of the textbook system (its TOML header): eta = x3,
q22(eta, 0) = -a eta - eta^3, d q22/d e_bar = (k1, 0), Phi_eta = 1, Phi_xi = (0, sigma^2).
"""
from dataclasses import replace
from fractions import Fraction
from importlib import resources

import numpy as np
import pytest
import sympy as sp

from analysis.symbolic.interval import DomainError, enclose, sup_abs
from analysis.systems.files import shipped_system
from analysis.systems.zero_dynamics import ZeroDynamicsError, normal_form, rational_parts

TEXTBOOK = shipped_system("textbook")
NF = normal_form(TEXTBOOK)
A, K1, SIGMA = TEXTBOOK.constant("a"), TEXTBOOK.constant("k1"), TEXTBOOK.sigma
ETA = NF.eta_symbols[0]
TEXT = resources.files("analysis.systems").joinpath("textbook.toml").read_text()


def test_textbook_relative_degree_is_two():
    assert NF.r == 2


def test_textbook_q22_at_zero_is_the_closed_form():
    assert sp.expand(NF.q22_zero[0] - (-A * ETA - ETA**3)) == 0


def test_textbook_dq_debar_is_the_closed_form():
    assert NF.dq_debar == sp.ImmutableMatrix([[K1, 0]])


def test_textbook_phi_eta_and_phi_xi_are_the_closed_form():
    assert (NF.phi_eta, NF.phi_xi) == (sp.ImmutableMatrix([[1]]), sp.ImmutableMatrix([[0], [SIGMA**2]]))


def test_eta_is_found_automatically_for_constant_g():
    assert normal_form(replace(TEXTBOOK, eta=None)).eta == NF.eta


def test_heave_pitch_has_one_zero_dynamics_state_and_relative_degree_three():
    nf = normal_form(shipped_system("heave_pitch"))
    assert (nf.r, nf.n_eta) == (3, 1)


def _broken(old, new):
    from analysis.systems.files import from_toml
    assert old in TEXT
    return from_toml(TEXT.replace(old, new))


BROKEN = [  # (label, (old, new) text edit, drop the file's eta?, error must mention)
    ("eta with L_g eta != 0", ('eta = ["x3"]', 'eta = ["x2"]'), False, "L_g eta"),
    ("state-dependent g without eta", ('g = ["0", "1", "0"]', 'g = ["0", "1 + x1**2", "0"]'), True,
     "g depends on the state"),
    ("wrong number of gains", ("gains = [1.0, 2.0]", "gains = [1.0]"), False, "gains"),
    ("wrong manifold", ('eta = ["x3"]', 'eta = ["x3"]\nmanifold = {x1 = "0", x2 = "1", x3 = "eta1"}'),
     False, "xi_2"),
    ("no relative degree", ('g = ["0", "1", "0"]', 'g = ["0", "0", "1"]'), False, "relative degree"),
]


@pytest.mark.parametrize("label, edit, drop_eta, match", BROKEN, ids=[b[0] for b in BROKEN])
def test_unsupported_normal_forms_raise_a_clear_error(label, edit, drop_eta, match):
    spec = _broken(*edit)
    spec = replace(spec, eta=None) if drop_eta else spec
    with pytest.raises(ZeroDynamicsError, match=match):
        normal_form(spec)


def test_trigonometric_zero_dynamics_are_refused_by_the_sos_programs():
    with pytest.raises(ZeroDynamicsError, match="not rational"):
        rational_parts(sp.Matrix([sp.sin(ETA)]), (ETA,))


X = sp.Symbol("x", real=True)
ENCLOSED = [sp.sin(X), sp.cos(X) * X**2, X**3 - X, 1 / (2 + sp.cos(X)), sp.Abs(X - sp.Rational(1, 3))]


@pytest.mark.parametrize("expr", ENCLOSED, ids=str)
def test_interval_enclosure_contains_every_sampled_value(expr):
    lo, hi = enclose(expr, {X: (sp.Rational(-1), sp.Rational(2))})
    values = sp.lambdify(X, expr, "numpy")(np.linspace(-1, 2, 2001))
    assert float(lo) <= values.min() and values.max() <= float(hi)


def test_interval_sup_is_tight_to_the_cell_width():
    # |sin| on [-1/2, 1/2]: 6 cells of width 1/6, slope <= 1, so the excess is <= 1/6
    bound = sup_abs(sp.sin(X), {X: (sp.Rational(-1, 2), sp.Rational(1, 2))})
    assert np.sin(0.5) <= float(bound) <= np.sin(0.5) + 1 / 6


def test_interval_refuses_an_unbounded_variable():
    with pytest.raises(DomainError, match="x"):
        enclose(sp.sin(X), {})


def test_interval_of_a_constant_is_exact():
    assert enclose(sp.Rational(1, 2), {}) == (Fraction(1, 2), Fraction(1, 2))


def test_interval_encloses_irrational_constants():
    lo, hi = enclose(sp.sqrt(2) * X + sp.pi, {X: (sp.Integer(0), sp.Integer(1))})
    assert float(lo) <= np.pi and np.sqrt(2) + np.pi <= float(hi)
