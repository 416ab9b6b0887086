"""Every output path of `reproduce`, in one place."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# Run from a source checkout (pyproject.toml beside the packages) the outputs live in the
# checkout; installed (ROOT is site-packages) they go under the current directory instead.
SOURCE_TREE = (ROOT / "pyproject.toml").is_file()
README = ROOT / "README.md"
FIGURE_SUFFIX = ".svg"
NARROW = ".narrow"   # <name>.narrow.svg: a figure's panels stacked for phone width


def narrow_name(name: str) -> str:
    """The file stem of a figure's narrow rendering."""
    return f"{name}{NARROW}"


def figure_href(name: str) -> str:
    """A figure's address relative to the report's pages (narrow_name(name) for its
    narrow rendering)."""
    return f"figures/{name}{FIGURE_SUFFIX}"


def base() -> Path:
    """Where default outputs go: the checkout, or the current directory when installed."""
    return ROOT if SOURCE_TREE else Path.cwd()


def default_out(params_path: str | None) -> Path:
    """`report/` for the paper's defaults; an audit goes to `audit/<params-stem>/` beside
    it, never over the committed report."""
    if params_path is None:
        return base() / "report"
    return base() / "audit" / Path(params_path).stem


DEFAULT_OUT = ROOT / "report"   # the committed report (source tree)


@dataclass(frozen=True)
class Layout:
    out: Path

    @property
    def claims_json(self) -> Path:
        return self.out / "claims.json"

    @property
    def report_md(self) -> Path:
        return self.out / "report.md"

    @property
    def index_html(self) -> Path:
        return self.out / "index.html"

    @property
    def figures(self) -> Path:
        return self.out / "figures"

    def figure(self, name: str) -> Path:
        return self.figures / f"{name}{FIGURE_SUFFIX}"


SWEEP_OUT = Path("sweep-out")   # default parent of a sweep's output, relative to the working dir


@dataclass(frozen=True)
class SweepLayout:
    """What `reproduce sweep` writes under its --out (default sweep-out/<spec stem>-<path hash>/)."""
    out: Path

    @classmethod
    def default(cls, spec: Path) -> "SweepLayout":
        """sweep-out/<spec stem>-<8 hex digits of the spec's absolute path>/: two specs of
        the same name in different folders never share (and replace) one output."""
        import hashlib
        import os
        where = hashlib.sha256(os.fsencode(os.path.abspath(spec))).hexdigest()[:8]
        return cls(SWEEP_OUT / f"{Path(spec).stem}-{where}")

    @property
    def parquet(self) -> Path:
        return self.out / "sweep.parquet"

    @property
    def csv(self) -> Path:
        return self.out / "sweep.csv"

    @property
    def manifest(self) -> Path:
        return self.out / "sweep.json"

    @property
    def cache(self) -> Path:
        return self.out / ".sweep-cache"

    @property
    def figures(self) -> Path:
        return self.out / "figures"

    def figure(self, name: str) -> Path:
        return self.figures / f"{name}.png"
