"""`reproduce design SPEC.toml`: search (21)'s parameters and the LQR baseline's weights
under the vehicle's limits, each candidate judged by the suite's machinery
(analysis.design), and write the Pareto set.

spec (analysis.design.load_spec) -> run (Dask tasks through reproduce.sweep's compute, or
in process) -> the outputs under --out (default design-out/<spec stem>/): design.parquet
and design.csv (every candidate, `pareto` marks the set), design.json (the spec, the
counts, the Pareto designs), pareto.svg (the chart), designs/NN-<controller>.toml (a
parameter file per Pareto design, for `reproduce audit`).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from analysis.design import DesignSpec, candidate_params, load_spec
from reproduce.design.chart import pareto_figure, svg_bytes
from reproduce.design.files import parameter_file


@dataclass(frozen=True)
class DesignResult:
    out: Path
    rows: tuple[dict, ...]
    front: tuple[int, ...]
    files: tuple[Path, ...]


def _header(spec: DesignSpec, row: dict) -> str:
    return (f"A Pareto design of `reproduce design {spec.path}` ({row['controller']}).\n"
            f"feasible: {row.get('feasible')}; tail |e1| {row.get('mc_tail_error_m')} m, "
            f"certified level-start width {row.get('cert_width_m')} m, RMS stern plane "
            f"{row.get('mc_rms_u_deg')} deg, robustness margin {row.get('robust_margin')}")


def write(spec: DesignSpec, out: Path, rows, front) -> tuple[Path, ...]:
    from reproduce.sweep import tables
    out.mkdir(parents=True, exist_ok=True)
    (out / "designs").mkdir(exist_ok=True)
    flat = [{**{k: (json.dumps(v) if isinstance(v, (dict, list)) else v) for k, v in r.items()},
             "pareto": i in set(front)} for i, r in enumerate(rows)]
    tables.write_parquet(flat, out / "design.parquet")
    tables.write_csv(flat, out / "design.csv")
    files = []
    for rank, i in enumerate(front):
        r = rows[i]
        kind = r.get("controller_kind", "feedback")
        values = {a.name: r[a.name] for a in spec.free[kind] if a.name in r}
        params = candidate_params(spec, kind, values)
        path = out / "designs" / f"{rank:02d}-{kind}.toml"
        tables.write_text(path, parameter_file(params, _header(spec, r)))
        files.append(path)
    tables.write_bytes(out / "pareto.svg", svg_bytes(pareto_figure(list(rows), list(front))))
    manifest = {"spec": None if spec.path is None else str(spec.path), "settings": spec.settings(),
                "objectives": list(spec.objectives), "candidates": len(rows),
                "feasible": sum(bool(r.get("feasible")) for r in rows),
                "errors": sum(r.get("error") is not None for r in rows),
                "pareto": [{k: v for k, v in rows[i].items() if k != "certificate"} for i in front],
                "files": [str(p.relative_to(out)) for p in files]}
    tables.write_text(out / "design.json",
                      json.dumps(manifest, indent=2, sort_keys=True, default=str) + "\n")
    return tuple(files)


def design(spec_path, out=None, *, scheduler=None, workers=None, local=False) -> DesignResult:
    """Validate the spec (DesignSpecError before anything is written), search, write."""
    from analysis.design import DesignSpecError
    if workers is not None and workers < 1:
        raise DesignSpecError(f"--workers must be >= 1, got {workers}")
    spec = load_spec(spec_path)
    # Dask only when a search runs: the chart module of this package is also a figure of
    # the report, which needs none of it
    from reproduce.design.run import DESIGN_OUT, run
    out = Path(out) if out is not None else DESIGN_OUT / Path(spec_path).stem
    result = run(spec, out / ".design-cache", local=local, scheduler=scheduler, workers=workers)
    files = write(spec, out, result.rows, result.front)
    return DesignResult(out, result.rows, result.front, files)


__all__ = ["DesignResult", "design", "write"]
