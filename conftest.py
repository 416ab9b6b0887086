"""Project-wide pytest options."""


def pytest_addoption(parser):
    parser.addoption("--params", action="store", default=None, metavar="FILE",
                     help="TOML file overriding the paper's parameters (see analysis/paper.toml)")
