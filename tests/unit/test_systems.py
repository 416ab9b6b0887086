"""analysis.systems.files: reading system files safely, and the shipped systems."""
from importlib import resources

import pytest
import sympy as sp

from analysis.symbolic.model import vehicle
from analysis.params import paper
from analysis.systems.files import SystemFileError, from_toml, parse, shipped, shipped_system

TEXTBOOK = shipped_system("textbook")
TEXTBOOK_TEXT = resources.files("analysis.systems").joinpath("textbook.toml").read_text()

GOOD = """
[system]
name = "t"
states = ["x1", "x2"]
output = "x1"
[constants]
c = 0.5
[dynamics]
f = ["x2", "-c*x1"]
g = ["0", "1"]
q = [["0", "1"]]
[controller]
gains = [1.0, 2.0]
sigma = 0.5
"""


def _edit(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new)


@pytest.mark.parametrize("name", shipped())
def test_shipped_systems_load(name):
    spec = shipped_system(name)
    assert spec.system.n == len(spec.system.f) and spec.source


def test_decimals_become_exact_rationals():
    assert parse("3.495*x", "k", {"x": sp.Symbol("x")}) == sp.Rational(699, 200) * sp.Symbol("x")


def test_vehicle_written_as_a_file_is_the_model_vehicle():
    m = paper().model
    text = GOOD.replace('states = ["x1", "x2"]', 'states = ["x1", "x2", "x3"]').replace(
        'f = ["x2", "-c*x1"]', f'f = ["-{m.depth_coef!r}*sin(x2)", "x3", '
        f'"x3/{m.x3_divisor!r} + sin(x2)/{m.sin_divisor!r}"]').replace(
        'g = ["0", "1"]', f'g = ["0", "0", "{m.input_gain!r}"]').replace(
        'q = [["0", "1"]]', 'q = [["0", "0", "1"]]').replace("gains = [1.0, 2.0]", "gains = [1.5, 1.5, 1.5]")
    spec, ref = from_toml(text).system, vehicle(paper())
    same = [sp.simplify(a - b) == 0 for a, b in zip(list(spec.f) + list(spec.g) + list(spec.q) + [spec.h],
                                                    list(ref.f) + list(ref.g) + list(ref.q) + [ref.h])]
    assert all(same)


BAD = [
    ("__import__", _edit('"-c*x1"', '"__import__(1)"'), "dynamics.f[1]"),
    ("attribute", _edit('"-c*x1"', '"x1.real"'), "dynamics.f[1]"),
    ("unknown function", _edit('"-c*x1"', '"eval(x1)"'), "dynamics.f[1]"),
    ("keyword", _edit('"-c*x1"', '"lambda: 1"'), "dynamics.f[1]"),
    ("string literal", _edit('"-c*x1"', "\"'a'\""), "dynamics.f[1]"),
    ("indexing", _edit('"-c*x1"', '"x1[0]"'), "dynamics.f[1]"),
    ("not a string", _edit('"-c*x1"', "3"), "dynamics.f[1]"),
    ("wrong length", _edit('f = ["x2", "-c*x1"]', 'f = ["x2"]'), "dynamics.f"),
    ("q wrong length", _edit('q = [["0", "1"]]', 'q = [["0"]]'), "dynamics.q[0]"),
    ("missing controller", _edit("[controller]\ngains = [1.0, 2.0]\nsigma = 0.5\n", ""), "[controller]"),
    ("misspelt table", _edit("[controller]", "[controllers]"), "did you mean 'controller'"),
    ("misspelt key", _edit("sigma = 0.5", "sigm = 0.5"), "did you mean 'sigma'"),
    ("unknown key", _edit('output = "x1"', 'output = "x1"\nouput = "x2"'), "system.ouput"),
    ("missing q", _edit('q = [["0", "1"]]', ""), "dynamics.q is missing"),
    ("empty q", _edit('q = [["0", "1"]]', "q = []"), "dynamics.q must list"),
    ("overflowing number", _edit('"-c*x1"', '"1e999999*x1"'), "out of range"),
    ("exponent tower", _edit('"-c*x1"', '"9**9**9**9"'), "exponent"),
    ("huge exponent", _edit('"-c*x1"', '"x1**1000"'), "exponent beyond"),
    ("symbolic exponent", _edit('"-c*x1"', '"x1**x2"'), "exponent must be a constant"),
    ("too long", _edit('"-c*x1"', '"' + "+".join(["x1"] * 1000) + '"'), "longer than"),
    ("sigma too large", _edit("sigma = 0.5", "sigma = 1e308"), "controller.sigma must be in"),
    ("integer too large", _edit("c = 0.5", "c = " + "9" * 400), "constants.c"),
    ("sigma <= 0", _edit("sigma = 0.5", "sigma = -0.5"), "controller.sigma"),
    ("domain lo >= hi", GOOD + "[domain]\nx1 = [1.0, 0.0]\n", "domain.x1"),
    ("domain not a state", GOOD + "[domain]\ny = [0.0, 1.0]\n", "domain.y"),
    ("constant clash", _edit("c = 0.5", "x1 = 0.5"), "constants.x1"),
    ("bad toml", GOOD + "[[[", "not valid TOML"),
    ("repeated state", _edit('states = ["x1", "x2"]', 'states = ["x1", "x1"]'), "system.states"),
    ("manifold without eta", GOOD + '[zero_dynamics]\nmanifold = {x1 = "0", x2 = "0"}\n',
     "zero_dynamics.manifold"),
]


@pytest.mark.parametrize("label, text, key", BAD, ids=[b[0] for b in BAD])
def test_bad_system_files_name_the_key(label, text, key):
    with pytest.raises(SystemFileError, match=key.replace("[", r"\[").replace("]", r"\]")):
        from_toml(text)


def test_unknown_shipped_system_lists_the_known_ones():
    with pytest.raises(SystemFileError, match="textbook"):
        shipped_system("nope")


def test_disturbance_bound_is_euclidean_over_directions():
    spec = shipped_system("heave_pitch")
    assert spec.disturbance_bound == sp.sqrt(sum(b**2 for b in spec.theta_bound))


def test_errors_quote_at_most_a_short_excerpt_of_the_input():
    text = _edit('"-c*x1"', '"' + "y" * 5000 + '"')
    with pytest.raises(SystemFileError) as err:
        from_toml(text)
    assert len(str(err.value)) < 300


def test_a_check_that_breaks_on_a_users_system_is_inconclusive_not_a_traceback():
    from analysis.params import paper
    from claims.systems.zd_systems import system_verdicts
    text = TEXTBOOK_TEXT.replace('"-a*x3 - x3**3 + k1*x1"', '"-a*x3 - x3**3 + k1/x1"')
    verdicts = [v for *_, v in system_verdicts(from_toml(text), paper().reference)]
    assert all(v.finding and "\n" not in v.finding for v in verdicts)
    assert any("could not be evaluated" in v.finding for v in verdicts)
