"""The symbolic machinery on systems whose answers are known."""
import pytest
import sympy as sp

from analysis.symbolic.diffeo import analyse
from analysis.symbolic.lie import error_dynamics_residual, relative_degree, tower, xi_map
from analysis.symbolic.lyapunov import companion, eigen_bounds, hurwitz_minors, is_positive_definite, lyapunov_exact
from analysis.symbolic.model import System, exact

x, y, z = sp.symbols("x y z", real=True)
CHAIN = System("triple integrator", (x, y, z), sp.ImmutableMatrix([y, z, 0]),
               sp.ImmutableMatrix([0, 0, 1]), x, sp.ImmutableMatrix([0, 0, 1]))


def test_exact_reads_the_printed_decimal():
    assert exact(3.495) == sp.Rational(699, 200)


def test_chain_has_relative_degree_three_everywhere():
    rd = relative_degree(CHAIN)
    assert (rd.r, rd.decoupling) == (3, 1)


def test_relative_degree_two_when_input_enters_earlier():
    s = System("double", (x, y, z), sp.ImmutableMatrix([y, 0, -z]), sp.ImmutableMatrix([0, 1, 0]),
               x, sp.ImmutableMatrix([0, 0, 1]))
    assert relative_degree(s).r == 2


def test_tower_of_the_chain():
    assert tower(CHAIN, 2) == [x, y, z]


def test_linear_normal_form_is_global():
    assert analyse(xi_map(CHAIN, 3), CHAIN.states).is_global


def test_error_dynamics_identity_on_the_chain():
    residual, _ = error_dynamics_residual(CHAIN, [1, 2, 3], sp.Rational(1, 2))
    assert residual == sp.zeros(3, 1)


def test_lyapunov_solution_has_zero_residual():
    a = companion([2, 3, 4])
    p = lyapunov_exact(a)
    assert a.T * p + p * a + sp.eye(3) == sp.zeros(3, 3)


def test_hurwitz_minors_detect_instability():
    # s^3 + s^2 + s + 3: a1 a2 = 1 < 3 = a3
    assert min(hurwitz_minors([3, 1, 1])) < 0


def test_hurwitz_minors_accept_a_stable_polynomial():
    assert min(hurwitz_minors([1, 3, 3])) > 0  # (s + 1)^3


def test_eigen_bounds_enclose_known_eigenvalues():
    bounds = eigen_bounds(sp.Matrix([[2, 1], [1, 2]]))
    assert [lo <= v <= hi for (lo, hi), v in zip(bounds.intervals, (1, 3))] == [True, True]


def test_positive_definiteness_is_exact():
    assert not is_positive_definite(sp.Matrix([[1, 2], [2, 1]]))


@pytest.mark.parametrize("gains, expected", [
    ([1, 3, 3], [-1, -1, -1]),                 # (s + 1)^3: a triple root, where nroots fails
    ([8, 12, 6], [-2, -2, -2]),                # (s + 2)^3
    ([3, 3, 1], [-1, -1.7320508075688772j, 1.7320508075688772j]),   # (s + 1)(s^2 + 3)
])
def test_companion_eigenvalues_cannot_fail_on_repeated_or_imaginary_roots(gains, expected):
    from analysis.symbolic.lyapunov import companion_eigenvalues
    got = companion_eigenvalues(gains)
    assert max(abs(a - b) for a, b in zip(got, sorted(expected, key=lambda z: (complex(z).real, complex(z).imag)))) < 1e-12


def test_a_real_part_below_the_numeric_precision_keeps_its_exact_sign():
    """(s + 1)(s^2 + 2e-32 s + 1): the numeric roots put the pair on the imaginary axis,
    the exact count says no root is there, so the exact roots decide: Re = -1e-32 < 0."""
    from analysis.symbolic.lyapunov import spectral_abscissa
    e = sp.Rational(1, 10**32)
    c = sp.Poly(sp.expand((sp.Symbol("s") ** 2 + 2 * e * sp.Symbol("s") + 1) * (sp.Symbol("s") + 1))).all_coeffs()
    assert spectral_abscissa([c[3], c[2], c[1]]) == pytest.approx(-1e-32, rel=1e-9)


def test_the_spectral_abscissa_of_an_imaginary_axis_pair_is_exactly_zero():
    from analysis.symbolic.lyapunov import spectral_abscissa
    assert spectral_abscissa([3, 3, 1]) == 0.0


def test_the_statement_follows_the_design_in_force():
    from analysis.params import paper
    from claims import Context, get, run
    ctx = Context(paper().replace({"controller": {"gains": [1.0, 3.0, 3.0]}}))
    design, printed = run(get("hurwitz-62"), ctx), run(get("hurwitz-62"), Context(paper()))
    assert ("n = (1, 3, 3)" in design.statement, printed.statement) == (True, get("hurwitz-62").statement)
