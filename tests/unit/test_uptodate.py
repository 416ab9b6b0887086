"""Answers already on disk (reproduce.uptodate): `reproduce all` on a folder that holds
exactly what its build wrote, and `reproduce audit` of a file audited before, are answered
without computing or importing anything numerical; any change to the sources, the
parameters, the libraries, the commit or the folder's files computes again."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from analysis.params import load, paper
from reproduce import build, cli, outdir, provenance, uptodate
from reproduce import cache as C
from reproduce.build import Build
from reproduce.paths import Layout


def _writer(text):
    def write(folder):
        (folder / "claims.json").write_text(text)
        (folder / "figures").mkdir()
        (folder / "figures" / "a.svg").write_text("<svg/>")
    return write


@pytest.fixture
def fake_build(monkeypatch, tmp_path):
    """reproduce all with its computing replaced by a two-file writer (counting its calls)
    and the result cache in a folder of the test's own."""
    calls = []

    def build_all(params_path, out, cache_dir=None, fresh=False, jobs=1, before_compute=None):
        calls.append(fresh)
        return Build(Layout(outdir.replace(out, _writer(f"build {len(calls)}"))), (), ())

    monkeypatch.setenv("REPRODUCE_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(build, "build_all", build_all)
    monkeypatch.setattr(cli, "_warm", lambda every=False: False)
    return calls


def _all(tmp_path, capsys, *extra):
    assert cli.main(["all", "--out", str(tmp_path / "out"), *extra]) == 0
    return capsys.readouterr().out


def test_a_second_build_of_an_unchanged_folder_is_answered_from_disk(fake_build, tmp_path, capsys):
    first, second = _all(tmp_path, capsys), _all(tmp_path, capsys)
    assert (len(fake_build), first.startswith("wrote"), "is up to date" in second,
            (tmp_path / "out" / "claims.json").read_text()) == (1, True, True, "build 1")


@pytest.mark.parametrize("change", ["removed", "added-by-a-build", "fresh"])
def test_a_changed_folder_or_fresh_builds_again(fake_build, tmp_path, capsys, change):
    _all(tmp_path, capsys)
    out = tmp_path / "out"
    extra = ()
    if change == "removed":
        (out / "figures" / "a.svg").unlink()
        (out / "figures").rmdir()
        outdir.write_manifest(out)   # the folder verifies, but is not what the build wrote
    elif change == "added-by-a-build":
        (out / "extra.txt").write_text("x")
        outdir.write_manifest(out)
    else:
        extra = ("--fresh",)
    assert "wrote" in _all(tmp_path, capsys, *extra) and len(fake_build) == 2


def test_an_edited_file_in_the_folder_is_refused_not_taken_for_up_to_date(fake_build, tmp_path, capsys):
    _all(tmp_path, capsys)
    (tmp_path / "out" / "claims.json").write_text("edited")
    assert cli.main(["all", "--out", str(tmp_path / "out")]) == 2 and len(fake_build) == 1


def test_a_build_with_a_contained_error_is_not_remembered(fake_build, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(Build, "contained", property(lambda self: True))
    _all(tmp_path, capsys)
    _all(tmp_path, capsys)
    assert len(fake_build) == 2


def _keys(monkeypatch):
    params = paper()
    base = uptodate.build_key(params, True)
    changed = {"parameters": uptodate.build_key(params.replace({"controller": {"sigma": 0.2}}), False)}
    monkeypatch.setattr(provenance, "_git", lambda *a: "0" * 40)
    changed["commit"] = uptodate.build_key(params, True)
    monkeypatch.undo()
    installed = C.versions()
    monkeypatch.setattr(uptodate.C, "versions", lambda: {**installed, "numpy": "0.0"})
    changed["library"] = uptodate.build_key(params, True)
    monkeypatch.undo()
    monkeypatch.setattr(uptodate.C, "versions", lambda: {**installed, "cpu": "other"})
    changed["platform"] = uptodate.build_key(params, True)
    monkeypatch.undo()
    monkeypatch.setattr(uptodate, "sources_digest", lambda: "0" * 64)
    changed["source"] = uptodate.build_key(params, True)
    monkeypatch.undo()
    return base, changed, uptodate.build_key(params, True)


def test_the_key_changes_with_sources_parameters_libraries_platform_and_commit(monkeypatch):
    base, changed, again = _keys(monkeypatch)
    assert again == base and all(v != base for v in changed.values()), changed


def test_the_keys_read_the_cpu_and_the_variables_that_steer_its_dispatch(monkeypatch):
    from reproduce.provenance import cpu_identity
    assert C.versions()["cpu"] == cpu_identity()
    base = cpu_identity()
    monkeypatch.setenv("OPENBLAS_CORETYPE", "Prescott")
    assert cpu_identity() != base


def test_the_sources_digest_covers_every_file_of_the_packages(tmp_path, monkeypatch):
    for name in ("analysis/a.py", "claims/b.py", "reproduce/data.toml"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("x = 1\n")
    monkeypatch.setattr(uptodate, "ROOT", tmp_path)
    digests = []
    for edit in (None, "analysis/a.py", "reproduce/data.toml", "claims/new.py"):
        if edit:
            (tmp_path / edit).write_text("x = 2\n")
        uptodate.sources_digest.cache_clear()
        digests.append(uptodate.sources_digest())
    uptodate.sources_digest.cache_clear()
    assert len(set(digests)) == 4


def test_the_readme_table_is_put_back_from_the_entry(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text(f"a\n{uptodate.README_START}\nold\n{uptodate.README_END}\nb\n")
    assert uptodate.put_table("new", readme) and "\nnew\n" in readme.read_text()
    readme.write_text("no markers\n")
    assert not uptodate.put_table("new", readme) and readme.read_text() == "no markers\n"


@pytest.fixture
def fake_audit(monkeypatch, tmp_path):
    calls = []

    def audit(path, simulate=False, as_json=False, progress=None):
        calls.append(path)
        return f"audit {len(calls)}", 1, complete[0]

    complete = [True]
    import reproduce.summary as summary
    monkeypatch.setenv("REPRODUCE_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(summary, "audit", audit)
    return calls, complete


def test_an_audit_again_is_answered_from_disk_with_its_exit_code(fake_audit, tmp_path, capsys):
    calls, _ = fake_audit
    file = tmp_path / "d.toml"
    file.write_text("[controller]\nsigma = 0.2\n")
    codes = [cli.main(["audit", str(file)]) for _ in range(2)]
    outs = capsys.readouterr().out.splitlines()
    file.write_text("[controller]\nsigma = 0.3\n")
    cli.main(["audit", str(file)])
    assert (codes, outs, len(calls)) == ([1, 1], ["audit 1", "audit 1"], 2)


def test_an_audit_with_a_contained_error_is_not_remembered(fake_audit, tmp_path):
    calls, complete = fake_audit
    complete[0] = False
    for _ in range(2):
        cli.main(["audit", "paper"])
    assert len(calls) == 2


SCRIPT = """
import json, sys
from analysis.params import paper
from reproduce import outdir, uptodate
from reproduce.cache import default_dir
from reproduce.cli import main
from reproduce.paths import ROOT
out = sys.argv[1]
outdir.replace(outdir.check(out, ROOT), lambda f: (f / 'claims.json').write_text('{}'))
uptodate.remember_build(outdir.Path(out), uptodate.build_key(paper(), True), default_dir(), 'line', None)
code = main(['all', '--out', out])
heavy = [m for m in ('numpy', 'scipy', 'sympy', 'numba', 'cvxpy', 'matplotlib', 'control') if m in sys.modules]
print(json.dumps([code, heavy]))
"""


def test_the_up_to_date_answer_imports_no_numerical_library(tmp_path):
    env = {"REPRODUCE_CACHE_DIR": str(tmp_path / "cache"), "PATH": "/usr/bin:/bin"}
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "out")], env=env,
                          capture_output=True, text=True, cwd=tmp_path)
    assert json.loads(done.stdout.splitlines()[-1]) == [0, []], done.stderr


def test_the_audit_imports_no_plotting_library():
    """An audit draws no figure: the evaluation and the summary leave matplotlib out."""
    done = subprocess.run([sys.executable, "-c", "import sys, reproduce.summary, reproduce.evaluate; "
                           "print('matplotlib' in sys.modules)"], capture_output=True, text=True)
    assert done.stdout.strip() == "False", done.stderr


def test_reproduce_claim_reads_the_record_reproduce_all_would_cache(tmp_path, capsys, monkeypatch):
    """`reproduce claim ID` keeps its record in the result cache: the second call prints
    the same without running the claim; --fresh runs it again."""
    from reproduce import evaluate as E
    ran = []
    real = E.run
    monkeypatch.setattr(E, "run", lambda c, ctx, contain=False: (ran.append(c.id), real(c, ctx, contain=contain))[1])
    monkeypatch.setenv("REPRODUCE_CACHE_DIR", str(tmp_path))
    outs = []
    for extra in ((), (), ("--fresh",)):
        assert cli.main(["claim", "lyapunov-63", *extra]) == 0
        outs.append(capsys.readouterr().out)
    assert ran == ["lyapunov-63", "lyapunov-63"] and outs[0] == outs[1] == outs[2]
