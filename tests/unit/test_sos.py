"""analysis.systems.sos and analysis.systems.constants: Gram programs, exact re-verification, and the
certified constants of the textbook system against its closed form (TOML header):
V0 = eta^2 (P0 <= 1), m1 = m2 = 1, m3 = 2a, m4 = 2, L_k = |k1|, ||Phi_eta|| = 1,
||Phi_xi|| = sigma^2."""
from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp

from analysis.systems.sos import coefficients, gram_structure, ldl_psd, project_exact, recheck
from analysis.systems.files import shipped_system
from analysis.systems.constants import BACKOFFS, general_constants, v0_certificate
from analysis.systems.zero_dynamics import normal_form

TEXTBOOK = shipped_system("textbook")
NF = normal_form(TEXTBOOK)
GC = general_constants(NF)
A, K1, SIGMA = TEXTBOOK.constant("a"), TEXTBOOK.constant("k1"), TEXTBOOK.sigma
# The certificate backs m3 off by at most the largest back-off and rounds P to 1e-9.
REL = max(BACKOFFS) + 1e-8

PSD_CASES = [
    ("identity", [[1, 0], [0, 1]], True),
    ("singular psd", [[1, 1], [1, 1]], True),
    ("zero", [[0, 0], [0, 0]], True),
    ("indefinite", [[1, 2], [2, 1]], False),
    ("negative diagonal", [[-1, 0], [0, 1]], False),
    ("zero pivot, nonzero row", [[0, 1], [1, 1]], False),
    ("asymmetric", [[1, 1], [0, 1]], False),
    ("3x3 pd", [[2, -1, 0], [-1, 2, -1], [0, -1, 2]], True),
]


@pytest.mark.parametrize("label, m, psd", PSD_CASES, ids=[c[0] for c in PSD_CASES])
def test_exact_ldl_decides_psd(label, m, psd):
    assert ldl_psd([[F(x) for x in row] for row in m])[0] is psd


def test_exact_projection_satisfies_the_polynomial_identity():
    x = sp.Symbol("x")
    target = 3 * x**2 - 2 * x**3 + 5 * x**4
    gs = gram_structure(set(coefficients(target, (x,))), 1)
    q = project_exact([[F(1, 3), F(7, 5)], [F(2, 9), F(1)]], {m: F(int(c)) for m, c in
                                                              coefficients(target, (x,)).items()}, gs)
    z = sp.Matrix([x ** sum(e) for e in gs.basis])
    assert sp.expand((z.T * sp.Matrix(q) * z)[0] - target) == 0


def test_recheck_rejects_a_gram_matrix_that_is_not_psd():
    x = sp.Symbol("x")
    target = x**2 - 3 * x**3 + x**4                # not nonnegative: negative near x = 1.5
    gs = gram_structure(set(coefficients(target, (x,))), 1)
    assert not recheck(np.array([[1.0, -1.5], [-1.5, 1.0]]), target, (x,), gs).exact_psd


def test_textbook_m3_matches_the_closed_form():
    assert abs(GC.certificate.m3 - 2 * A) <= REL * 2 * A


@pytest.mark.parametrize("name", ["m1", "m2"])
def test_textbook_m1_m2_match_the_closed_form(name):
    assert abs(getattr(GC.certificate, name) - 1) <= 1e-8


def test_textbook_m4_is_twice_m2():
    assert GC.certificate.m4 == 2 * GC.certificate.m2


def test_textbook_certificate_is_exactly_verified():
    assert GC.certificate.verified and GC.certificate.status == "optimal"


@pytest.mark.parametrize("name, closed", [("lk", abs(K1)), ("phi_eta_sup", 1), ("phi_xi_sup", SIGMA**2)])
def test_textbook_suprema_match_the_closed_form(name, closed):
    # interval square roots are rounded up by at most a relative 1e-12
    assert 0 <= float(getattr(GC, name)) - float(closed) <= 1e-11 * max(1, float(closed))


def test_textbook_n2_is_min_of_m11_and_m22_and_positive():
    assert GC.n2 == min(GC.m11, GC.m22) > 0


def test_textbook_alpha_star_is_identically_zero():
    assert GC.alpha_star == 0


def test_textbook_mu_maximises_m22():
    m3, m4, lk, pe = GC.certificate.m3, GC.certificate.m4, GC.lk, GC.phi_eta_sup

    def m22(mu):
        return mu * m3 - (mu * m4 * lk) ** 2 - (mu * m4 * pe) ** 2
    assert all(m22(GC.mu) >= m22(GC.mu * F(s)) for s in (F(9, 10), F(11, 10)))


@pytest.mark.parametrize("solver", ["CLARABEL", "SCS"])
def test_both_solvers_give_a_verified_certificate(solver):
    assert v0_certificate(NF, solver).verified
