"""Random parameter files: a verdict or one line of error, never a traceback, in time."""
import time

from hypothesis import HealthCheck, example, given, settings

from analysis.params import ParameterError, Params, load
from reproduce.cli import main

from tests.property.strategies import parameter_files

CHEAP_CLAIMS = ("hurwitz-62", "lyapunov-63", "n2-22a")
SECONDS = 60    # a cheap claim takes ~1 s; this is a hang, not a slow machine


def _write(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("params") / "p.toml"
    path.write_text(text)
    return path


@settings(max_examples=300, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=parameter_files())
@example(text="[reference]\nfrequency = 1e-308\n")
@example(text="[physical]\nF_q = " + "9" * 400 + "\n")
def test_load_gives_params_or_a_parameter_error(tmp_path_factory, text):
    try:
        result = load(_write(tmp_path_factory, text))
    except ParameterError as exc:
        result = exc
    assert isinstance(result, (Params, ParameterError)) and "\n" not in str(result)


@settings(max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=parameter_files(max_keys=2))
@example(text="[controller]\ngains = [0.001, 0.001, 1000.0]\n")
@example(text="[proof]\ndelta = 1000.0\n[controller]\nsigma = 10.0\n")
def test_cheap_claims_give_a_verdict_or_one_line_in_time(tmp_path_factory, capsys, text):
    path = _write(tmp_path_factory, text)
    outcomes = []
    for claim_id in CHEAP_CLAIMS:
        start = time.monotonic()
        code = main(["claim", claim_id, "--params", str(path)])
        captured = capsys.readouterr()
        outcomes.append((code, len(captured.err.strip().splitlines()) if code else 0,
                         time.monotonic() - start < SECONDS))
    assert all(o in ((0, 0, True), (2, 1, True)) for o in outcomes), (text, outcomes)
