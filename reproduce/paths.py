"""Every output path of `reproduce`, in one place."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUT = ROOT / "report"
README = ROOT / "README.md"
FIGURE_SUFFIX = ".svg"


def figure_href(name: str) -> str:
    """A figure's address relative to the report's pages."""
    return f"figures/{name}{FIGURE_SUFFIX}"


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
