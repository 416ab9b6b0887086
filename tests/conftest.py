"""Hypothesis profiles: 'ci' is derandomized (fixed seed) and is the default
under CI; 'dev' explores more. Select with HYPOTHESIS_PROFILE."""
import os

from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, deadline=None, max_examples=30,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=200,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_sessionstart(session):
    """Compile the simulation kernel before the first test, saying so when it is due,
    so no test's time hides a one-off numba compilation."""
    from analysis.simulation.core import warmup
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    warmup(notify=(lambda m: reporter.write_line(m)) if reporter else None)
