"""Hypothesis profiles: 'ci' is derandomized (fixed seed) and is the default
under CI; 'dev' explores more. Select with HYPOTHESIS_PROFILE."""
import os
import pickle
import subprocess
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, max_examples=30,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=200,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


import pytest  # noqa: E402


# The session's report is built in a process of its own while the tests that do not read it
# run here (pytest_collection_modifyitems puts the readers last): the two use both cores.
REPORT_PROCESS = """
import pickle, sys
from pathlib import Path
from analysis.params import load
from claims import Context
from reproduce.build import build_all
built = build_all(None, Path(sys.argv[1]), ctx=Context(load(None)), jobs=1)
Path(sys.argv[2]).write_bytes(pickle.dumps((str(built.layout.out), built.records, built.cached,
                                            built.invalid)))
"""
ROOT = Path(__file__).parents[1]


def _needs_report(session) -> bool:
    return (not session.config.getoption("--params")
            and any("fresh_report" in getattr(it, "fixturenames", ()) for it in session.items))


@pytest.fixture(scope="session", autouse=True)
def _report_process(request, tmp_path_factory):
    """Start `reproduce all --fresh` on the paper's defaults (the in-process build_all, one
    process, no result cache) at the session's first test, when some test reads it."""
    if not _needs_report(request.session):
        yield None
        return
    work = tmp_path_factory.mktemp("report")
    log = (work / "build.log").open("w")
    proc = subprocess.Popen([sys.executable, "-c", REPORT_PROCESS, str(work / "report"),
                             str(work / "records.pickle")], cwd=ROOT, stdin=subprocess.DEVNULL,
                            stdout=log, stderr=subprocess.STDOUT)
    yield proc, work
    if proc.poll() is None:   # the session ended (or was interrupted) before a reader waited
        proc.terminate()
        proc.wait(timeout=60)
    log.close()


@pytest.fixture(scope="session")
def fresh_report(request, _report_process):
    """`reproduce all --fresh` on the paper's defaults into a temporary folder, once per
    session (started by _report_process); its records land in claims.shared_context(None),
    so the claim items collected from claims/ reuse them instead of computing them again."""
    if request.config.getoption("--params"):
        pytest.skip("the committed report is for the paper's defaults")
    from claims import shared_context
    from reproduce.build import Build
    from reproduce.figures import all_figures, remember
    from reproduce.paths import Layout, narrow_name
    proc, work = _report_process
    if proc.wait() != 0:
        pytest.fail(f"the session's report build failed (exit {proc.returncode}):\n"
                    + (work / "build.log").read_text()[-4000:], pytrace=False)
    out, records, cached, invalid = pickle.loads((work / "records.pickle").read_bytes())
    ctx = shared_context(None)
    for record in records:
        ctx._memo.setdefault(f"record:{record.id}", record)
    layout, figures = Layout(Path(out)), tuple(all_figures())
    for f in figures:   # as reproduce.evaluate does for images drawn in another process
        narrow = layout.figure(narrow_name(f.name))
        remember(f.name, layout.figure(f.name).read_bytes(),
                 narrow.read_bytes() if narrow.is_file() else None)
    return Build(layout, records, figures, cached, invalid)


def pytest_collection_modifyitems(session, config, items):
    """Whole test modules that read the session's report run after the other tests, and
    before the claim items of claims/ (which reuse its records), so the report builds while
    the others run: first the modules with the fresh_report fixture, then those reading its
    records through the shared context (claims.shared_context), so they find them."""
    tests = Path(__file__).parent
    rank: dict[Path, int] = {}
    for it in items:
        path = Path(str(it.path))
        if tests not in path.parents:
            rank[path] = 3
        elif "fresh_report" in getattr(it, "fixturenames", ()):
            rank[path] = 1
        elif path not in rank:
            rank[path] = 2 if "shared_context" in path.read_text() else 0
    items[:] = sorted(items, key=lambda it: rank[Path(str(it.path))])


@pytest.fixture(scope="session")
def dask_scheduler():
    """One 2-worker LocalCluster (single-threaded worker processes, as `reproduce sweep`
    starts them) for the session's sweep and design tests: its workers import the suite
    and load the kernel once, not once per test module."""
    from distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster:
        yield cluster.scheduler_address


def pytest_configure(config):
    """The result cache of every command the tests run (reproduce.cache) goes to a folder
    of this session, so tests never read a user's cached results nor write beside them."""
    import tempfile
    os.environ["REPRODUCE_CACHE_DIR"] = tempfile.mkdtemp(prefix="uuv-test-cache-")


def pytest_sessionstart(session):
    """Compile the simulation kernel before the first test, saying so when it is due,
    so no test's time hides a one-off numba compilation."""
    from analysis.simulation.core import warmup
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    warmup(notify=(lambda m: reporter.write_line(m)) if reporter else None)
