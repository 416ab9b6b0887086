"""Hypothesis profiles: 'ci' is derandomized (fixed seed) and is the default
under CI; 'dev' explores more. Select with HYPOTHESIS_PROFILE."""
import os

from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, max_examples=30,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=200,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


import pytest  # noqa: E402


@pytest.fixture(scope="session")
def fresh_report(request, tmp_path_factory):
    """`reproduce all` on the paper's defaults into a temporary folder, once per session
    (the claims are shared with the claim items through claims.shared_context)."""
    if request.config.getoption("--params"):
        pytest.skip("the committed report is for the paper's defaults")
    from claims import shared_context
    from reproduce.build import build_all
    from reproduce.evaluate import default_jobs
    # fresh (no result cache), on every core; the records land in the shared context, so
    # the claim items collected from claims/ reuse them instead of computing them again
    return build_all(None, tmp_path_factory.mktemp("report") / "report", ctx=shared_context(None),
                     jobs=default_jobs())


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
