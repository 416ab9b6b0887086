"""Run a design search: candidates as Dask tasks through the sweep's own machinery
(reproduce.sweep.run.compute: one task per candidate not in the cache, progress, a task
that fails becomes a row with the error), or in this process (`local=True`)."""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from analysis.design import Candidate, DesignSpec, candidate_params, evaluate_candidate, search
from analysis.design.judge import judge
from analysis.params import ParameterError
from reproduce._progress import progress as terminal_progress
from reproduce.sweep.cache import Cache
from reproduce.sweep.run import compute

DESIGN_OUT = Path("design-out")   # default parent of a search's output, relative to the working dir


def judge_point(params, settings_ids) -> dict[str, Any]:
    """The sweep task's measure: settings_ids = (JSON of {controller, settings},), so the
    cache key (parameters, this tuple, this function, the source hash) covers all a row
    depends on."""
    job = json.loads(settings_ids[0])
    return judge(params, job["controller"], job["settings"])


@dataclass(frozen=True)
class _Point:
    coords: dict


@dataclass(frozen=True)
class _Batch:
    """The duck-typed sweep spec `compute` reads: params, claims, points[i].coords."""
    params: tuple
    claims: tuple
    points: tuple


def dask_evaluator(spec: DesignSpec, cache_dir: Path, *, scheduler=None, workers=None,
                   progress=terminal_progress):
    def evaluate(cands: list[Candidate]) -> list[dict]:
        rows: list[dict | None] = [None] * len(cands)
        groups: dict[str, list[int]] = {}
        built = {}
        for i, c in enumerate(cands):
            values = c.values(spec)
            try:
                built[i] = candidate_params(spec, c.controller, values)
                groups.setdefault(c.controller, []).append(i)
            except ParameterError as exc:
                rows[i] = {"controller": c.controller, **values, "u": list(c.u),
                           "feasible": False, "error": str(exc)}
        for ctrl, idx in groups.items():
            ids = (json.dumps({"controller": ctrl, "settings": spec.settings()}, sort_keys=True),)
            batch = _Batch(tuple(built[i] for i in idx), ids,
                           tuple(_Point({}) for _ in idx))
            table, _ = compute(batch, Cache(cache_dir), scheduler=scheduler, workers=workers,
                               measure=judge_point, progress=progress)
            for i, row in zip(idx, table):
                row = {k: v for k, v in row.items() if k not in ("point", "key")}
                # the sweep's parameter columns name the params' keys; the candidate's own
                # values (axis names) and its unit coordinates come first
                rows[i] = {"controller": cands[i].controller, **cands[i].values(spec),
                           "u": list(cands[i].u), **row,
                           "controller_kind": cands[i].controller}
        return rows
    return evaluate


def local_evaluator(spec: DesignSpec):
    return lambda cands: [evaluate_candidate(spec, c) for c in cands]


def run(spec: DesignSpec, cache_dir: Path, *, local=False, scheduler=None, workers=None,
        progress=terminal_progress):
    evaluate = (local_evaluator(spec) if local else
                dask_evaluator(spec, cache_dir, scheduler=scheduler, workers=workers,
                               progress=progress))
    return search(spec, evaluate)
