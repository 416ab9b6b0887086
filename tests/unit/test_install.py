"""A normal (non-editable) install works: build the wheel, install it into a fresh venv
and run `reproduce` from another directory (the dependencies are borrowed from this
environment, so nothing is downloaded but the build backend if pip needs it)."""
import site
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from reproduce.paths import ROOT

pytestmark = pytest.mark.slow   # CI (.ci/run) runs it; `-m "not slow"` leaves it out locally


def _run(*cmd, cwd, timeout=180):
    return subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("install")
    wheel = _run(sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", tmp / "dist", ROOT,
                 cwd=tmp)
    assert wheel.returncode == 0, wheel.stderr
    venv = tmp / "venv"
    assert _run(sys.executable, "-m", "venv", "--without-pip", venv, cwd=tmp).returncode == 0
    python = venv / "bin" / "python"
    purelib = Path(_run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])",
                        cwd=tmp).stdout.strip())
    # this environment's packages after the fresh venv's own (a plain path: its .pth
    # files, among them the editable install of this checkout, are not processed)
    deps = {sysconfig.get_paths()["purelib"], *site.getsitepackages()}
    (purelib / "_deps.pth").write_text("\n".join(sorted(deps)) + "\n")
    whl = next((tmp / "dist").glob("*.whl"))
    done = _run(sys.executable, "-m", "pip", "--python", python, "install", "-q", "--no-deps",
                "--no-index", whl, cwd=tmp)
    assert done.returncode == 0, done.stderr
    elsewhere = tmp / "elsewhere"
    elsewhere.mkdir()
    return venv, elsewhere


def test_the_installed_package_is_the_wheel_not_the_checkout(installed):
    venv, cwd = installed
    where = _run(venv / "bin" / "python", "-c", "import reproduce.figures; print(reproduce.figures.__file__)",
                 cwd=cwd).stdout.strip()
    assert where.startswith(str(venv))


def test_installed_reproduce_list(installed):
    venv, cwd = installed
    run = _run(venv / "bin" / "reproduce", "list", cwd=cwd)
    assert (run.returncode, "hurwitz-62" in run.stdout) == (0, True), run.stderr


def test_installed_reproduce_claim(installed):
    venv, cwd = installed
    run = _run(venv / "bin" / "reproduce", "claim", "hurwitz-62", cwd=cwd)
    assert (run.returncode, run.stdout.startswith("hurwitz-62 (62, 14): holds")) == (0, True), run.stderr


def test_installed_default_out_is_under_the_current_directory(installed):
    venv, cwd = installed
    run = _run(venv / "bin" / "python", "-c",
               "from reproduce.paths import default_out; print(default_out(None), default_out('a/x.toml'))",
               cwd=cwd)
    assert run.stdout.split() == [str(cwd / "report"), str(cwd / "audit" / "x")]
