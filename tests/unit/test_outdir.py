"""--out safety and the atomic report swap (reproduce.outdir): nothing this suite did not
write is ever deleted, and a kill at any point leaves a complete report."""
import json
import os
import signal
import stat
import subprocess
import sys
import sysconfig
import textwrap
import time
from pathlib import Path

import pytest

from reproduce import outdir
from reproduce.cli import main
from reproduce.paths import ROOT

from tests.unit.test_bad_inputs import cpu_seconds
from tests.children import default_sigint


def _file(tmp):
    (tmp / "f").write_text("keep")
    return tmp / "f"


def _under_file(tmp):
    return _file(tmp) / "out"


def _foreign(tmp):
    (tmp / "x").mkdir()
    (tmp / "x" / "keep.txt").write_text("keep")
    return tmp / "x"


def _git_clone(tmp):
    (tmp / "clone" / ".git").mkdir(parents=True)
    return tmp / "clone"


def _link_to(target):
    def make(tmp):
        (tmp / "link").symlink_to(target)
        return tmp / "link"
    return make


# (id, builds the --out argument from tmp_path, fragment of the one-line error)
REFUSED = [
    ("existing-file", _file, "is a file"),
    ("under-a-file", _under_file, "is under the file"),
    ("foreign-non-empty", _foreign, "not a report of this suite"),
    ("git-clone", _git_clone, "not a report of this suite"),
    ("dot", lambda tmp: Path("."), "the current directory"),
    ("repo-root", lambda tmp: ROOT, "the repository root"),
    ("home", lambda tmp: Path.home(), "a home directory"),
    ("filesystem-root", lambda tmp: Path("/"), "an ancestor of"),
    ("symlink-to-home", _link_to(Path.home()), "is a symlink"),
    ("symlink-to-root", _link_to(ROOT), "is a symlink"),
    ("site-packages", lambda tmp: Path(sysconfig.get_paths()["purelib"]) / "report",
     "inside site-packages"),
    ("mount-point", lambda tmp: Path("/proc"), "is a mount point"),
    ("copied-marker", lambda tmp: _with_marker(_foreign(tmp)), "keep.txt, which reproduce did not write"),
    ("copied-old-marker", lambda tmp: _with_marker(_foreign(tmp), outdir.LEGACY_TEXT),
     "keep.txt, which reproduce did not write"),
    ("added-file", lambda tmp: _report_with(tmp, "notes.txt", "mine"), "notes.txt, which reproduce did not write"),
    ("params-beside-report", lambda tmp: _report_with(tmp, "mine.toml", "[controller]"), "mine.toml"),
    ("changed-file", lambda tmp: _report_with(tmp, "claims.json", "edited"), "claims.json, changed since"),
    ("added-link", lambda tmp: _report_with(tmp, "link", None), "link, a symbolic link"),
    ("added-empty-folder", lambda tmp: _report_with(tmp, "drafts", "dir"), "the folder drafts"),
]


def _with_marker(folder, text=json.dumps({"files": {}})):
    """A folder with a report's marker copied in: it does not list the folder's files."""
    (folder / outdir.MARKER).write_text(text)
    return folder


def _report_with(tmp, name, content):
    out = tmp / "rep"
    outdir.replace(out, _writer("ours"))
    if content is None:
        (out / name).symlink_to(out / "claims.json")
    elif content == "dir":
        (out / name).mkdir()
    else:
        (out / name).write_text(content)
    return out


@pytest.mark.parametrize("make, fragment", [r[1:] for r in REFUSED], ids=[r[0] for r in REFUSED])
def test_bad_out_is_refused_before_computing(tmp_path, capsys, monkeypatch, make, fragment):
    monkeypatch.chdir(tmp_path)   # so that "." is not also the repository root
    out = make(tmp_path)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    start = cpu_seconds()   # CPU, not wall time: see test_bad_inputs
    code = main(["all", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert (code, len(err), fragment in err[0], cpu_seconds() - start < 5,
            sorted(p.name for p in tmp_path.rglob("*"))) == (2, 1, True, True, before)


@pytest.mark.parametrize("prepare", ["missing", "empty", "previous-report"])
def test_check_accepts_new_empty_or_previous_report(tmp_path, prepare):
    out = tmp_path / "out"
    if prepare != "missing":
        out.mkdir()
    if prepare == "previous-report":
        (out / "claims.json").write_text("{}")
        outdir.write_manifest(out)
    assert outdir.check(out, ROOT) == out.resolve()


def _writer(text):
    def write(folder):
        (folder / "claims.json").write_text(text)
    return write


def test_replace_swaps_in_the_new_report_and_leaves_no_staging(tmp_path):
    out = tmp_path / "out"
    outdir.replace(out, _writer("old"))
    outdir.replace(out, _writer("new"))
    assert ((out / "claims.json").read_text(), outdir.is_report(out),
            sorted(p.name for p in tmp_path.iterdir())) == ("new", True, ["out"])


def test_a_failing_write_leaves_the_old_report(tmp_path):
    out = tmp_path / "out"
    outdir.replace(out, _writer("old"))

    def boom(folder):
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        outdir.replace(out, boom)
    assert ((out / "claims.json").read_text(), sorted(p.name for p in tmp_path.iterdir())) == \
        ("old", ["out"])


CHILD = textwrap.dedent("""
    import sys
    from pathlib import Path
    from reproduce import outdir
    def write(folder):
        (folder / "claims.json").write_text("new")
    outdir.replace(Path(sys.argv[1]), write)
""")


def _dead_pid():
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def _kill_at(tmp_path, hook, reached):
    """Run a child that replaces tmp/out, SIGKILL it once `reached()` is true (it sleeps
    at `hook`), return out."""
    out = tmp_path / "out"
    outdir.replace(out, _writer("old"))
    env = {**os.environ, hook: "60"}
    if hook == outdir.PAUSE_BETWEEN_RENAMES:
        env[outdir.NO_EXCHANGE] = "1"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(out)], env=env, cwd=ROOT)
    deadline = time.monotonic() + 30
    while not reached(tmp_path) and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.05)
    child.send_signal(signal.SIGKILL)
    child.wait()
    return out, child.pid


def _staged(tmp):
    return any((p / outdir.MARKER).exists() for p in tmp.glob(".out.staging-*"))


def _between_renames(tmp):
    return not (tmp / "out").exists() and any(tmp.glob(".out.old-*"))


def test_kill_before_the_swap_leaves_the_old_report_and_the_next_run_cleans_up(tmp_path):
    out, pid = _kill_at(tmp_path, outdir.PAUSE_BEFORE_SWAP, _staged)
    complete = (out / "claims.json").read_text()
    outdir.recover(out)
    assert (complete, sorted(p.name for p in tmp_path.iterdir())) == ("old", ["out"])


def test_kill_between_the_fallback_renames_is_recovered_by_the_next_run(tmp_path):
    out, pid = _kill_at(tmp_path, outdir.PAUSE_BETWEEN_RENAMES, _between_renames)
    old = tmp_path / f".out.old-{pid}"
    held = (old / "claims.json").read_text(), outdir.is_report(old)
    outdir.recover(out)
    assert (held, (out / "claims.json").read_text(), sorted(p.name for p in tmp_path.iterdir())) \
        == (("old", True), "old", ["out"])


def _staging_of(tmp, pid, marked=True):
    folder = tmp / f".out.staging-{pid}"
    folder.mkdir()
    (folder / "claims.json").write_text("half")
    if marked:
        (folder / outdir.STAGING_MARKER).write_text(f'{{"pid": {pid}, "out": "out"}}\n')
    return folder


def test_recover_keeps_the_folders_of_a_live_run(tmp_path):
    out = tmp_path / "out"
    _staging_of(tmp_path, os.getpid())
    _staging_of(tmp_path, _dead_pid())
    outdir.recover(out)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f".out.staging-{os.getpid()}"]


def test_recover_leaves_a_folder_that_only_has_the_name_of_a_staging_folder(tmp_path):
    folder = _staging_of(tmp_path, _dead_pid(), marked=False)
    outdir.recover(tmp_path / "out")
    assert (folder / "claims.json").read_text() == "half"


SIGNALLED = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    from reproduce import cli, outdir
    def slow(args):
        def write(folder):
            (folder / "claims.json").write_text("new")
            print("writing", flush=True)
            time.sleep(60)
        outdir.replace(Path(sys.argv[1]), write)
    cli.COMMANDS["list"] = slow   # a long build without computing the claims
    sys.exit(cli.main(["list"]))
""")


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["SIGINT", "SIGTERM"])
def test_a_signal_ends_with_one_line_and_leaves_the_old_report(tmp_path, sig, code):
    out = tmp_path / "out"
    outdir.replace(out, _writer("old"))
    child = subprocess.Popen([sys.executable, "-c", SIGNALLED, str(out)], cwd=ROOT,
                             preexec_fn=default_sigint,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "writing"
    child.send_signal(sig)
    _, err = child.communicate(timeout=30)
    assert (child.returncode, err.strip(), (out / "claims.json").read_text(),
            sorted(p.name for p in tmp_path.iterdir())) == (code, "reproduce: interrupted", "old", ["out"])


def test_an_audit_defaults_beside_the_committed_report():
    from reproduce.paths import default_out
    assert (default_out(None), default_out("some/where/mine.toml")) == \
        (ROOT / "report", ROOT / "audit" / "mine")


def test_refusing_the_filesystem_root_suggests_a_real_folder(capsys):
    main(["all", "--out", "/"])
    assert "//report" not in capsys.readouterr().err


def test_a_replaced_folder_keeps_its_mode_and_group(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    os.chmod(out, 0o750)
    gid = os.stat(out).st_gid
    outdir.replace(out, _writer("new"))
    outdir.replace(out, _writer("newer"))
    st = os.stat(out)
    assert (stat.S_IMODE(st.st_mode), st.st_gid, (out / "claims.json").read_text()) == (0o750, gid, "newer")


def test_two_specs_of_one_name_in_two_folders_default_to_two_outputs(tmp_path):
    from reproduce.paths import SweepLayout
    a, b = SweepLayout.default(tmp_path / "a" / "s.toml"), SweepLayout.default(tmp_path / "b" / "s.toml")
    assert a.out != b.out and a.out.name.startswith("s-")


def test_the_sweep_guard_refuses_a_users_table_and_accepts_its_own_output(tmp_path):
    out = tmp_path / "sw"
    (out / ".sweep-cache" / "ab").mkdir(parents=True)
    (out / "sweep.csv").write_text("ours")
    outdir.write_manifest(out, outdir.SWEEP)
    ours = outdir.check(out, ROOT, outdir.SWEEP)
    (out / "sweep.csv").write_text("the user's own table")
    with pytest.raises(outdir.OutDirError, match="sweep.csv, changed since"):
        outdir.check(out, ROOT, outdir.SWEEP)
    assert ours == out.resolve()


WRITE_DURING_RUN = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    from reproduce import cli, outdir
    from reproduce.paths import ROOT
    def slow(args):
        out = outdir.check(Path(sys.argv[1]), ROOT)
        def write(folder):
            (folder / "claims.json").write_text("new")
            print("computing", flush=True)
            sys.stdin.readline()   # the parent writes into --out meanwhile
        outdir.replace(out, write)
    cli.COMMANDS["list"] = slow   # a long build without computing the claims
    sys.exit(cli.main(["list"]))
""")


def test_a_file_written_into_out_during_the_run_survives_and_the_run_refuses(tmp_path):
    out = tmp_path / "out"
    outdir.replace(out, _writer("old"))
    child = subprocess.Popen([sys.executable, "-c", WRITE_DURING_RUN, str(out)], cwd=ROOT,
                             stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    assert child.stdout.readline().strip() == "computing"
    (out / "notes.txt").write_text("written while the run computed")
    _, err = child.communicate("go\n", timeout=60)
    assert (child.returncode, len(err.strip().splitlines()), "notes.txt" in err,
            (out / "notes.txt").read_text(), (out / "claims.json").read_text(),
            sorted(p.name for p in tmp_path.iterdir())) == \
        (2, 1, True, "written while the run computed", "old", ["out"])


def test_a_sweep_killed_while_rewriting_its_tables_can_run_again(tmp_path):
    from reproduce.sweep.run import WRITTEN
    out = tmp_path / "sw"
    out.mkdir()
    outdir.write_manifest(out, outdir.SWEEP, pending=WRITTEN)
    (out / "figures").mkdir()
    (out / "figures" / "a.png").write_bytes(b"half")
    (out / ".sweep.csv-x1y2").write_text("half")   # killed mid-write
    assert outdir.check(out, ROOT, outdir.SWEEP) == out.resolve()
