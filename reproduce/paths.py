"""Every output path of `reproduce`, in one place."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUT = ROOT / "report"
README = ROOT / "README.md"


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
        return self.figures / f"{name}.png"


SWEEP_OUT = Path("sweep-out")   # default parent of a sweep's output, relative to the working dir


@dataclass(frozen=True)
class SweepLayout:
    """What `reproduce sweep` writes under its --out (default sweep-out/<spec stem>/)."""
    out: Path

    @classmethod
    def default(cls, spec: Path) -> "SweepLayout":
        return cls(SWEEP_OUT / Path(spec).stem)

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
