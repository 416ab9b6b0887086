"""Project-wide pytest options, and the start-up check of --params."""
import pytest


def pytest_addoption(parser):
    parser.addoption("--params", action="store", default=None, metavar="FILE",
                     help="TOML file overriding the paper's parameters (see analysis/paper.toml)")
    parser.addoption("--force", action="store_true", default=False,
                     help="run a --params audit even if its estimate exceeds an hour or the memory")


def pytest_configure(config):
    """A bad --params file is one usage error before collection, not a failure per claim."""
    path = config.getoption("--params")
    if path is None:
        return
    from analysis.params import ParameterError, load
    try:
        params = load(path)
    except ParameterError as exc:
        raise pytest.UsageError(f"--params: {exc}") from None
    # after the file is read: the estimate imports the simulation (~3 s), a bad file needs none
    from reproduce.budget import refusal
    why = None if config.getoption("--force") else refusal(params)
    if why:
        raise pytest.UsageError(f"--params: {why}")
