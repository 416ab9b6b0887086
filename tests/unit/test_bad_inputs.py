"""Every bad input of the fuzz campaign (issue "nothing lost, nothing hangs") in one table:
`reproduce` answers with one line on stderr and exit 2, before computing anything."""
import os
import subprocess
import sys
from pathlib import Path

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


def _utf16(text):
    def make(tmp):
        (tmp / "p.toml").write_text(text, encoding="utf-16")
        return tmp / "p.toml"
    return make


def _deep(kind, depth=3000):
    """A 10 KB file nesting arrays (or inline tables) `depth` levels deep."""
    value = {"array": "[" * depth + "]" * depth,
             "table": "{a = " * depth + "1" + "}" * depth}[kind]
    return _toml(f"[controller]\nsigma = {value}\n")


def _spec(text):
    """A sweep spec (the parameter-file column holds the spec for the sweep commands)."""
    def make(tmp):
        (tmp / "s.toml").write_text(text)
        return tmp / "s.toml"
    return make


SMALL_SPEC = "[vary.controller]\nsigma = [0.1, 0.2]\n"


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
    # issue 18 (second pass): readers
    ("deep-arrays", _deep("array"), "claim", "nests arrays or tables more than 16 levels"),
    ("deep-inline-tables", _deep("table"), "claim", "nests arrays or tables more than 16 levels"),
    ("deep-arrays-audit", _deep("array"), "audit", "nests arrays or tables"),
    ("deep-arrays-all", _deep("array"), "all", "nests arrays or tables"),
    ("deep-arrays-compare", _deep("array"), "compare", "nests arrays or tables"),
    ("deep-system", _system('q = [["0", "1", "1"]]', "q = " + "[" * 3000 + "]" * 3000), "system",
     "nests arrays or tables"),
    ("utf-16", _utf16("[controller]\nsigma = 0.2\n"), "claim", "is UTF-16 text, not UTF-8"),
    ("dev-urandom", lambda tmp: "/dev/urandom", "claim", "is not a regular file"),
    ("400k-list", _toml("[controller]\nsigma = [" + ",".join(["1"] * 400_000) + "]"), "claim",
     "controller.sigma must be a number, got [1, 1"),
    ("long-string", _toml(f"[proof]\ndelta = '{'x' * 100_000}'"), "claim", "chars)"),
    ("pitch_max-just-below-pi/2", _toml("[domain]\npitch_max = 1.5707963267948963"), "claim",
     "domain.pitch_max must be < acos(simulation.cos_min)"),
    ("pitch_max-below-the-start", _toml("[domain]\npitch_max = 0.05\n[simulation]\n"
                                        "initial_state = [0.1, 0.06, 0.0]"), "claim",
     "simulation.initial_state[1]"),
    ("compare-claims-json", _bytes(b'{"claims": [], "parameters": {}}'), "compare",
     "is a claims.json report (what `reproduce all` writes); expected a parameter file"),
    ("compare-fifo", _fifo, "compare", "is not a regular file"),
    # resource estimates: every simulating command refuses a many-hour run without --force
    ("claim-over-an-hour", _toml("[simulation]\nmc_size = 1000000\nt_final = 3600"), "claim-mc",
     "--force runs it anyway"),
    ("audit-simulate-over-an-hour", _toml("[simulation]\nmc_size = 1000000\nt_final = 3600"),
     "audit-simulate", "--force runs it anyway"),
    ("compare-full-over-an-hour", _toml("[simulation]\nmc_size = 1000000\nt_final = 3600"),
     "compare-full", "--force runs it anyway"),
    # sweep specs and their options
    ("sweep-fifo", _fifo, "sweep", "is not a regular file"),
    ("sweep-dev-zero", lambda tmp: "/dev/zero", "sweep", "is not a regular file"),
    ("sweep-utf-16", _utf16(SMALL_SPEC), "sweep", "is UTF-16 text"),
    ("sweep-deep", _spec("[vary.controller]\nsigma = " + "[" * 3000 + "]" * 3000), "sweep",
     "nests arrays or tables"),
    ("sweep-num-1e11-float", _spec("[vary.controller]\nsigma = {start = 0.05, stop = 0.2, num = 1e11}"),
     "sweep", "num must be a whole number"),
    ("sweep-num-1e11", _spec("[vary.controller]\nsigma = {start = 0.05, stop = 0.2, num = 100000000000}"),
     "sweep", "num must be at most 1000000"),
    ("sweep-too-many-points", _spec("[vary.controller]\nsigma = {start = 0.05, stop = 0.2, num = 200}\n"
                                    "gains = {scale = {start = 0.5, stop = 2.0, num = 200}}"),
     "sweep", "more than 10000 (each point is an audit); --force"),
    ("sweep-scheduler-malformed", _spec(SMALL_SPEC), "sweep-scheduler", "expected tcp://HOST:PORT"),
    ("sweep-out-a-file", _spec(SMALL_SPEC), "sweep-out-file", "is a file, not a folder"),
    ("sweep-out-foreign", _spec(SMALL_SPEC), "sweep-out-foreign", "sweep.csv, which reproduce did not write"),
    ("sweep-out-home", _spec(SMALL_SPEC), "sweep-out-home", "a home directory"),
]


def _foreign_sweep_out(tmp):
    (tmp / "mine").mkdir()
    (tmp / "mine" / "sweep.csv").write_text("my own table")
    return tmp / "mine"


def _a_file(tmp):
    (tmp / "f").write_text("keep")
    return tmp / "f"


ARGV = {
    "all": lambda p, tmp: ["all", "--out", str(tmp / "out"), "--params", str(p)],
    "claim": lambda p, tmp: ["claim", "hurwitz-62", "--params", str(p)],
    "claim-mc": lambda p, tmp: ["claim", "sim-global-solvable", "--params", str(p)],
    "system": lambda p, tmp: ["system", str(p)],
    "audit": lambda p, tmp: ["audit", str(p)],
    "audit-simulate": lambda p, tmp: ["audit", "--simulate", str(p)],
    "compare": lambda p, tmp: ["compare", str(p), "paper"],
    "compare-full": lambda p, tmp: ["compare", "--full", str(p), "paper"],
    "sweep": lambda p, tmp: ["sweep", str(p), "--out", str(tmp / "out")],
    "sweep-scheduler": lambda p, tmp: ["sweep", str(p), "--out", str(tmp / "out"),
                                       "--scheduler", "tcp://no host:x"],
    "sweep-out-file": lambda p, tmp: ["sweep", str(p), "--out", str(_a_file(tmp))],
    "sweep-out-foreign": lambda p, tmp: ["sweep", str(p), "--out", str(_foreign_sweep_out(tmp))],
    "sweep-out-home": lambda p, tmp: ["sweep", str(p), "--out", str(Path.home())],
}


@pytest.mark.parametrize("make, command, fragment", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS])
def test_bad_input_is_one_line_exit_2_before_computing(tmp_path, capsys, make, command, fragment):
    params = make(tmp_path)
    out = tmp_path / "out"
    argv = ARGV[command](params, tmp_path)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    start = cpu_seconds()
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert (code, len(err), fragment in err[0], len(err[0]) <= 400, out.exists(),
            sorted(p.name for p in tmp_path.rglob("*")) == before,
            cpu_seconds() - start < 20) == (2, 1, True, True, False, True, True), err


def cpu_seconds() -> float:
    """CPU seconds of this process and its finished children: refusing before computing
    is a matter of work done, which other load on the cores does not change (wall time
    does: the test workers yield the cores to the session's report build)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


PYTEST_BAD = [
    ("input_gain-0", "[model]\ninput_gain = 0\n",
     "ERROR: --params: model.input_gain must be nonzero (it divides or scales the control), got 0"),
    ("deep-arrays", "[controller]\nsigma = " + "[" * 3000 + "]" * 3000 + "\n",
     "ERROR: --params: {path} nests arrays or tables more than 16 levels deep"),
]


@pytest.mark.parametrize("text, line", [r[1:] for r in PYTEST_BAD], ids=[r[0] for r in PYTEST_BAD])
def test_pytest_with_bad_params_is_one_usage_error_at_start_up(tmp_path, text, line):
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-n", "0",
                          "--params", str(bad), "claims/model/eq62_lyapunov.py"],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    lines = [line for line in (run.stdout + run.stderr).splitlines() if line.strip()]
    assert (run.returncode, lines) == (pytest.ExitCode.USAGE_ERROR, [line.format(path=bad)])
