"""Hypothesis profiles: 'ci' is derandomized (fixed seed) and is the default
under CI; 'dev' explores more. Select with HYPOTHESIS_PROFILE."""
import os
import pickle
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, max_examples=30,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=200,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


import pytest  # noqa: E402


# The session's report is built once, in a process of its own, while the tests that do not
# read it run (pytest_collection_modifyitems puts the readers last). Under pytest-xdist
# (the default: `-n auto` in pyproject.toml) the first worker to start a test starts it and
# every worker reads the same build, through a folder the controller creates for the
# session (SESSION_DIR, inherited by the workers).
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
SESSION_DIR = "UUV_TEST_SESSION_DIR"
REPORT_WAIT = 1800.0   # seconds a reader waits for the build before it fails
# The last third of the tests wait for the report, so its build goes first: the processes
# running tests lower their own priority by this much once it has started (the build keeps
# the default), and the build gets a core of its own while the others run.
TEST_NICENESS = 5     # the build is one process: weight 1024 against 335 per worker gives it a
                      # core, and other users' work (nice 0) still leaves the tests a third


class SessionReport:
    """`reproduce all --fresh` on the paper's defaults (the in-process build_all, one
    process, no result cache), once for every process of the session. Registered as the
    plugin "uuv_session_report", so claims/conftest.py's items reuse its records too.

    - `needed`: whether some collected test reads it (set at collection; never under
      --params, whose records are the user's).
    - `start()`: at a process's first test; the first process of the session to call it
      (an O_EXCL marker file) starts the build, and a thread records its exit code.
    - `load()`: wait for the exit code; the Build, its records put into
      claims.shared_context(None) (once per process); pytest.fail with the log's tail
      when the build failed.
    """

    def __init__(self, folder: Path):
        self.folder, self.needed, self.proc, self._thread, self._build = folder, False, None, None, None

    def start(self) -> None:
        try:
            os.close(os.open(self.folder / "started", os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            return
        log = (self.folder / "build.log").open("w")
        self.proc = subprocess.Popen(
            [sys.executable, "-c", REPORT_PROCESS, str(self.folder / "report"),
             str(self.folder / "records.pickle")], cwd=ROOT, stdin=subprocess.DEVNULL,
            stdout=log, stderr=subprocess.STDOUT)
        log.close()
        self._thread = threading.Thread(target=self._record_exit, daemon=True)
        self._thread.start()

    def _record_exit(self) -> None:
        code = self.proc.wait()
        part = self.folder / "exit.part"
        part.write_text(str(code))
        part.replace(self.folder / "exit")

    def stop(self, abandon: bool) -> None:
        """At this process's end: the build it started is waited for (another process may
        still read it), or terminated when the session is abandoned (-x, Ctrl-C)."""
        if self.proc is None:
            return
        if abandon and self.proc.poll() is None:
            self.proc.terminate()
        self.proc.wait()
        self._thread.join()

    def load(self):
        if self._build is None:
            self._build = self._read()
        return self._build

    def _read(self):
        from claims import shared_context
        from reproduce.build import Build
        from reproduce.figures import all_figures, remember
        from reproduce.paths import Layout, narrow_name
        done, deadline = self.folder / "exit", time.monotonic() + REPORT_WAIT
        while not done.is_file():
            if time.monotonic() > deadline:
                pytest.fail(f"the session's report build did not finish in {REPORT_WAIT:.0f} s",
                            pytrace=False)
            time.sleep(0.2)
        if done.read_text() != "0":
            pytest.fail(f"the session's report build failed (exit {done.read_text()}):\n"
                        + (self.folder / "build.log").read_text()[-4000:], pytrace=False)
        out, records, cached, invalid = pickle.loads((self.folder / "records.pickle").read_bytes())
        ctx = shared_context(None)
        for record in records:
            ctx._memo.setdefault(f"record:{record.id}", record)
        layout, figures = Layout(Path(out)), tuple(all_figures())
        for f in figures:   # as reproduce.evaluate does for images drawn in another process
            narrow = layout.figure(narrow_name(f.name))
            remember(f.name, layout.figure(f.name).read_bytes(),
                     narrow.read_bytes() if narrow.is_file() else None)
        return Build(layout, records, figures, cached, invalid)


def _report(config) -> SessionReport:
    return config.pluginmanager.get_plugin("uuv_session_report")


@pytest.fixture(scope="session", autouse=True)
def _report_process(request):
    """Start the session's report at this process's first test, when some test reads it;
    then this process yields the cores to the build (TEST_NICENESS)."""
    report = _report(request.config)
    if report.needed:
        report.start()
        os.nice(TEST_NICENESS)
    yield report
    session = request.session
    report.stop(abandon=bool(session.shouldstop or session.shouldfail))


@pytest.fixture(autouse=True)
def _report_records(request, _report_process):
    """The tests that read the paper's records through claims.shared_context(None) (rank 2
    in pytest_collection_modifyitems) find the session report's records there."""
    if _report_process.needed and _rank(request.node) == 2:
        _report_process.load()


@pytest.fixture(scope="session")
def fresh_report(request, _report_process):
    """The session's report (SessionReport): its Build; its records land in
    claims.shared_context(None), so the claim items collected from claims/ reuse them
    instead of computing them again."""
    if request.config.getoption("--params"):
        pytest.skip("the committed report is for the paper's defaults")
    return _report_process.load()


TESTS = Path(__file__).parent
_RANKS: dict[Path, int] = {}


def _rank(item) -> int:
    """0 a test module that does not read the session's report, 1 one with a test taking
    fresh_report, 2 one reading the paper's records through the shared context, 3 a claim
    item of claims/."""
    path = Path(str(item.path))
    return _RANKS.get(path, 0)


def _group(item, path: Path) -> str:
    """The pytest-xdist group of a test: its module, so that a module's fixtures (a built
    wheel, a design search, rendered records) are computed once, not once per worker;
    the tests of the session's Dask cluster share one group, as do the browser's (one
    cluster, one Chromium)."""
    if "dask_scheduler" in getattr(item, "fixturenames", ()):
        return "dask"
    if TESTS / "browser" in path.parents:
        return "browser"
    return str(path.relative_to(ROOT)) if ROOT in path.parents else str(path)


@pytest.hookimpl(tryfirst=True)   # before pytest-xdist reads the groups
def pytest_collection_modifyitems(session, config, items):
    """Whole test modules that read the session's report run after the other tests, and
    before the claim items of claims/ (which reuse its records), so the report builds while
    the others run: first the modules with the fresh_report fixture, then those reading its
    records through the shared context (claims.shared_context), so they find them. Under
    pytest-xdist each module's tests go to one worker (`_group`)."""
    for it in items:
        path = Path(str(it.path))
        if TESTS not in path.parents:
            _RANKS[path] = 3
        elif "fresh_report" in getattr(it, "fixturenames", ()):
            _RANKS[path] = 1
        elif path not in _RANKS:
            _RANKS[path] = 2 if "shared_context" in path.read_text() else 0
        it.add_marker(pytest.mark.xdist_group(_group(it, path)))
    items[:] = sorted(items, key=_rank)
    _report(config).needed = (not config.getoption("--params")
                              and any(_rank(it) in (1, 2) for it in items))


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
    of this session, so tests never read a user's cached results nor write beside them;
    the session's report to another. The controller (or the only process) creates both;
    pytest-xdist's workers inherit them."""
    if not hasattr(config, "workerinput"):
        os.environ["REPRODUCE_CACHE_DIR"] = tempfile.mkdtemp(prefix="uuv-test-cache-")
        os.environ[SESSION_DIR] = tempfile.mkdtemp(prefix="uuv-test-session-")
    config.pluginmanager.register(SessionReport(Path(os.environ[SESSION_DIR])),
                                  "uuv_session_report")


def pytest_xdist_auto_num_workers(config):
    """`-n auto` (pyproject.toml): one worker per core this process may use, at most 4 (the
    session's report build, about two minutes on one core, bounds the wall time beyond
    that); none when only files are named (`pytest tests/unit/test_x.py`), whose tests take
    less than the workers' start-up. `-n 2` asks for workers anyway, `-n 0` for none."""
    if all(Path(arg.split("::")[0]).is_file() for arg in config.args):
        return 0
    from reproduce.compile import usable_cores
    return max(1, min(usable_cores(), 4))


def pytest_sessionstart(session):
    """Compile the simulation kernel before the first test, saying so when it is due,
    so no test's time hides a one-off numba compilation (under pytest-xdist the
    controller compiles before it starts the workers, which then load it)."""
    from analysis.practice.baseline_sim import warmup as warm_baselines
    from reproduce.compile import warmup   # the specialisations side by side when due
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    warmup(notify=(lambda m: reporter.write_line(m)) if reporter else None)
    warm_baselines()   # the linear baselines' loop too (a few seconds when due)
