"""Every bad input of the fuzz campaign (issue "nothing lost, nothing hangs") in one table:
`reproduce` answers with one line on stderr and exit 2, before computing anything."""
import os
import subprocess
import sys
import time

import pytest

from reproduce.cli import main
from reproduce.paths import ROOT


def _toml(text):
    def make(tmp):
        (tmp / "p.toml").write_text(text)
        return tmp / "p.toml"
    return make


def _bytes(data):
    def make(tmp):
        (tmp / "p.toml").write_bytes(data)
        return tmp / "p.toml"
    return make


def _fifo(tmp):
    os.mkfifo(tmp / "fifo")
    return tmp / "fifo"


def _system(old, new):
    """The shipped textbook system file with one edit."""
    from importlib import resources
    text = resources.files("analysis.systems").joinpath("textbook.toml").read_text()
    assert old in text
    return _toml(text.replace(old, new))


def _big(tmp):
    (tmp / "p.toml").write_text("# padding\n" * 200_000)
    return tmp / "p.toml"


# (id, makes the --params file, command, fragment of the one-line error); exit 2 for all
ROWS = [
    # 3: values that passed validation, then crashed or hung a claim
    ("input_gain-0", _toml("[model]\ninput_gain = 0"), "claim", "model.input_gain must be nonzero"),
    ("depth_coef-0", _toml("[model]\ndepth_coef = 0"), "claim", "model.depth_coef must be nonzero"),
    ("x3_divisor-0", _toml("[model]\nx3_divisor = 0.0"), "claim", "model.x3_divisor must be nonzero"),
    ("sin_divisor-0", _toml("[model]\nsin_divisor = 0"), "claim", "model.sin_divisor must be nonzero"),
    ("gains-0", _toml("[controller]\ngains = [0, 0, 0]"), "claim", "controller.gains[0] must be nonzero"),
    ("F_q-1e308", _toml("[physical]\nF_q = 1e308"), "claim", "physical.F_q must satisfy"),
    ("u0-1e308", _toml("[physical]\nu0 = 1e308"), "claim", "physical.u0 must satisfy"),
    ("sigma-1e308", _toml("[controller]\nsigma = 1e308"), "claim", "controller.sigma must satisfy"),
    ("delta-1e308", _toml("[proof]\ndelta = 1e308"), "claim", "proof.delta must satisfy"),
    ("m_q-1e-308", _toml("[physical]\nm_q = 1e-308"), "claim", "physical.m_q must satisfy"),
    ("sigma-1e-308", _toml("[controller]\nsigma = 1e-308"), "claim", "controller.sigma must satisfy"),
    ("pitch_max-1e-308", _toml("[domain]\npitch_max = 1e-308"), "claim", "domain.pitch_max must be >= 0.01"),
    ("delta-8.2e220", _toml("[proof]\ndelta = 8.2e220"), "claim", "proof.delta must satisfy"),
    ("frequency-1e-308", _toml("[reference]\nfrequency = 1e-308"), "claim", "reference.frequency must satisfy"),
    ("t_final-1e7", _toml("[simulation]\nt_final = 1e7"), "claim", "simulation.t_final must be a whole number"),
    ("t_final-1e29", _toml("[simulation]\nt_final = 1e29"), "claim", "simulation.t_final must be a whole number"),
    ("mc_size-1e9", _toml("[simulation]\nmc_size = 1000000000"), "claim", "simulation.mc_size must be"),
    ("over-an-hour", _toml("[simulation]\nmc_size = 1000000\nt_final = 3600"), "all", "--force"),
    # 4: decoding and conversion
    ("binary-file", _bytes(b"\xff\xfe[model]\x00\x81"), "claim", "is not UTF-8 text"),
    ("400-digit-int", _toml("[physical]\nF_q = " + "9" * 400), "claim", "physical.F_q must be a number below 1e308"),
    ("fifo", _fifo, "claim", "is not a regular file"),
    ("dev-zero", lambda tmp: "/dev/zero", "claim", "is not a regular file"),
    ("directory", lambda tmp: tmp, "claim", "is not a regular file"),
    ("over-1-MiB", _big, "claim", "is larger than"),
    ("toml-syntax", _toml("[controller\nsigma = 0.1"), "claim", "is not valid TOML"),
    ("missing-file", lambda tmp: tmp / "absent.toml", "claim", "cannot read parameter file"),
    # 6: late errors
    ("t_final-100.003", _toml("[simulation]\nt_final = 100.003"), "claim", "whole number of seconds"),
    ("t_final-1", _toml("[simulation]\nt_final = 1"), "claim", "whole number of seconds in [20, 3600]"),
    # 7: vacuous acceptance
    ("cos_min-1e308", _toml("[simulation]\ncos_min = 1e308"), "claim", "simulation.cos_min must be in"),
    ("cos_min-past-domain", _toml("[simulation]\ncos_min = 0.5"), "claim", "cos(domain.pitch_max)"),
    ("u_max-1e-308", _toml("[simulation]\nu_max = 1e-308"), "claim", "simulation.u_max must be in"),
    ("pitch-past-pi/2", _toml("[simulation]\ninitial_state = [0.1, 2.0, 0.0]"), "claim",
     "simulation.initial_state[1]"),
    ("reference-too-fast", _toml("[reference]\namplitude = 20.0"), "claim",
     "reference.amplitude * reference.frequency"),
    # the fuzz campaign's special values, on one key each
    ("nan", _toml("[controller]\nsigma = nan"), "claim", "controller.sigma must be finite"),
    ("-inf", _toml("[fuzzy]\nu_range = -inf"), "claim", "fuzzy.u_range must be finite"),
    ("-1", _toml("[simulation]\nu_max = -1"), "claim", "simulation.u_max must be > 0"),
    # 5: system files (`reproduce system FILE`); the reader's own table is tests/unit/test_systems.py
    ("system-misspelt-table", _system("[disturbance]", "[disturbances]"), "system", "did you mean 'disturbance'"),
    ("system-missing-q", _system('q = [["0", "1", "1"]]', ""), "system", "dynamics.q is missing"),
    ("system-1e999999", _system("k1*x1", "1e999999*x1"), "system", "out of range"),
    ("system-tower", _system("x3**3", "x3**9**9**9**9"), "system", "exponent"),
    ("system-sigma-1e308", _system("sigma = 0.3", "sigma = 1e308"), "system", "controller.sigma"),
    ("system-fifo", _fifo, "system", "is not a regular file"),
    ("system-binary", _bytes(b"\xff\xfe[system]\x00"), "system", "is not UTF-8 text"),
]


@pytest.mark.parametrize("make, command, fragment", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS])
def test_bad_input_is_one_line_exit_2_before_computing(tmp_path, capsys, make, command, fragment):
    params = make(tmp_path)
    out = tmp_path / "out"
    argv = {"all": ["all", "--out", str(out), "--params", str(params)],
            "claim": ["claim", "hurwitz-62", "--params", str(params)],
            "system": ["system", str(params)]}[command]
    start = time.monotonic()
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert (code, len(err), fragment in err[0], out.exists(), time.monotonic() - start < 10) == \
        (2, 1, True, False, True), err


def test_pytest_with_bad_params_is_one_usage_error_at_start_up(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[model]\ninput_gain = 0\n")
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          "--params", str(bad), "claims/model/eq62_lyapunov.py"],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    lines = [line for line in (run.stdout + run.stderr).splitlines() if line.strip()]
    assert (run.returncode, lines) == (pytest.ExitCode.USAGE_ERROR,
                                       ["ERROR: --params: model.input_gain must be nonzero "
                                        "(it divides or scales the control), got 0"])
