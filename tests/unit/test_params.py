"""Parameter validation: every bad input names its key; good files override a subset."""
import math

import pytest

from analysis.params import ParameterError, load, paper


def _write(tmp_path, text):
    path = tmp_path / "p.toml"
    path.write_text(text)
    return path


BAD = [
    ("[controller]\nsigma = -0.1", "controller.sigma must be > 0, got -0.1"),
    ("[controller]\nsigma = 0.0", "controller.sigma must be > 0"),
    ("[controller]\nsigma = nan", "controller.sigma must be finite"),
    ("[controller]\nsigma = inf", "controller.sigma must be finite"),
    ("[controller]\nsigma = 'big'", "controller.sigma must be a number, got 'big'"),
    ("[controller]\nsigma = true", "controller.sigma must be a number"),
    ("[controller]\ngains = [1.5, 1.5]", "controller.gains must have 3 entries, got 2"),
    ("[controller]\ngains = 1.5", "controller.gains must be a list of 3 numbers"),
    ("[controller]\ngains = [1.5, 'a', 1.5]", "controller.gains[1] must be a number"),
    ("[controller]\nsgima = 0.1", "unknown key controller.sgima"),
    ("[contrller]\nsigma = 0.1", "unknown section [contrller]"),
    ("controller = 3", "[controller] must be a table"),
    ("[disturbance]\namplitude = -0.5", "disturbance.amplitude must be >= 0, got -0.5"),
    ("[disturbance]\nuncertainty_bound = -1", "disturbance.uncertainty_bound must be >= 0"),
    ("[proof]\ndelta = 'largest'", "proof.delta must be > 0 or one of"),
    ("[domain]\npitch_max = 1.6", "domain.pitch_max must be < pi/2"),
    ("[simulation]\ninitial_state = [0.1, 0.0]", "simulation.initial_state must have 3 entries"),
    ("[controller\nsigma = 0.1", "is not valid TOML"),
    ("[fuzzy]\nsign = 0", "fuzzy.sign must be 1 or -1, got 0"),
    ("[simulation]\nmc_size = 0", "simulation.mc_size must be a whole number in [100, 1000000]"),
    ("[simulation]\nmc_size = 1e4", "simulation.mc_size must be a whole number"),
    ("[simulation]\nmc_seed = -1", "simulation.mc_seed must be a whole number in"),
    ("[fuzzy]\nu_range = -1.0", "fuzzy.u_range must be > 0"),
]


@pytest.mark.parametrize("text, message", BAD, ids=[m.split()[0] for _, m in BAD])
def test_bad_file_names_the_key(tmp_path, text, message):
    with pytest.raises(ParameterError, match=message.replace("[", r"\[").replace("(", r"\(")):
        load(_write(tmp_path, text))


def test_missing_file_is_a_parameter_error(tmp_path):
    with pytest.raises(ParameterError, match="cannot read parameter file"):
        load(tmp_path / "absent.toml")


def test_parameter_error_is_a_value_error():
    assert issubclass(ParameterError, ValueError)


def test_override_changes_only_the_given_key(tmp_path):
    params = load(_write(tmp_path, "[controller]\nsigma = 0.2"))
    assert (params.controller.sigma, params.controller.gains) == (0.2, paper().controller.gains)


def test_digest_depends_on_values():
    assert paper().digest() != paper().replace({"controller": {"sigma": 0.2}}).digest()


def test_paper_defaults_are_the_printed_scenario():
    p = paper()
    assert (p.controller.gains, p.controller.sigma, p.disturbance.amplitude) == ((1.5, 1.5, 1.5), 0.1, 0.5)


def test_pitch_default_is_inside_the_singular_set():
    assert paper().domain.pitch_max < math.pi / 2
