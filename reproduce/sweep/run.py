"""Run a sweep on dask.distributed: each point not in the cache is one task; rows come
back to this process, which caches them as they arrive and writes the table at the end.

Exactly once: the table is assembled from the spec's list of points, one row each, so
a task retried after its worker died (dask reschedules it on another worker) cannot add
a row, and a point whose task failed for good becomes a row with the error.
"""
from __future__ import annotations

import asyncio
import json
import os
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from distributed.diagnostics.plugin import WorkerPlugin

from reproduce._progress import progress as terminal_progress
from reproduce.paths import SweepLayout
from reproduce.sweep import tables
from reproduce.sweep.cache import Cache, point_key, source_hash
from reproduce.sweep.point import evaluate_point, parameter_columns
from reproduce.sweep.spec import Spec


# what a sweep rewrites in place under --out (and the temporary files of tables.write_bytes)
WRITTEN = ("sweep.parquet", "sweep.csv", "sweep.json", "figures/*.png", ".sweep.*-*",
           "figures/.*.png-*")
WAIT_FOR_WORKERS = 60.0   # seconds for --workers N to join an existing scheduler
CLOSE_SECONDS = 10        # seconds to close the client and a local cluster, also after Ctrl-C


def warm_up() -> None:
    """Import the registry and run the compiled kernel once: numba compiles it (or loads
    it from its on-disk cache, `cache=True`) once per worker process, not once per point."""
    from analysis.params import paper
    from analysis.simulation import core as S
    from claims import all_claims
    all_claims()
    S.simulate(S.batch(paper(), x0=[0.1, 0.0, 0.0], t_final=0.1))


class WarmUp(WorkerPlugin):
    """Runs `warm_up` when a worker starts (also on workers that join or restart later)."""
    name = "uuv-sweep-warm-up"

    async def setup(self, worker):
        await asyncio.to_thread(warm_up)


def _why(exc: BaseException) -> str:
    """`Type: first line of the message`, for the row's error column."""
    first = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {first}"


def run_point(measure: Callable, params, claim_ids) -> dict[str, Any]:
    """The task of one point: `measure(params, claim_ids)`; an exception becomes the row's
    `error` instead of failing the task. One numba thread per task: the cluster runs one
    task per core."""
    import numba
    numba.set_num_threads(1)
    start = time.perf_counter()
    try:
        row = measure(params, claim_ids)
    except Exception as exc:
        row = {**parameter_columns(params), "error": _why(exc)}
    row["seconds"] = time.perf_counter() - start
    return row


@contextmanager
def client_for(scheduler: str | None, workers: int | None):
    """A dask Client: of the cluster at `scheduler` (waiting for `workers` to join, if
    given), else of a LocalCluster on this machine, one single-threaded worker process
    per core (or `workers`)."""
    import logging

    from distributed import Client, LocalCluster

    from reproduce.sweep.scheduler import CONNECT_SECONDS, probe
    if scheduler:
        client, cluster = Client(probe(scheduler), timeout=f"{2 * CONNECT_SECONDS}s"), None
        if workers:
            client.wait_for_workers(workers, timeout=WAIT_FOR_WORKERS)
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=True, dashboard_address=":0",
                               silence_logs=logging.ERROR)
        client = Client(cluster)
    try:
        client.register_plugin(WarmUp())
        yield client
    except BaseException:
        _quiet()   # interrupted: cancel and close without a screen of scheduler errors
        raise
    finally:
        client.close(timeout=CLOSE_SECONDS)
        if cluster is not None:
            cluster.close(timeout=CLOSE_SECONDS)


def _quiet() -> None:
    """Silence distributed's loggers: after an interrupt, the closing cluster's complaints
    (cancelled tasks, lost workers) are consequences, not news."""
    import logging
    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)


@dataclass(frozen=True)
class SweepResult:
    layout: SweepLayout
    rows: tuple[dict[str, Any], ...]
    computed: int
    cached: int
    errors: int
    figures: tuple[str, ...]


def _failed(params, exc: BaseException) -> dict[str, Any]:
    return {**parameter_columns(params), "error": f"task failed: {_why(exc)}", "seconds": None}


def compute(spec: Spec, cache: Cache, *, scheduler=None, workers=None, measure=evaluate_point,
            progress=terminal_progress) -> tuple[list[dict], int]:
    """Every point's row (cached rows read, missing ones computed and cached); and how
    many were computed. Rows with an error are not cached: the next run retries them."""
    source = source_hash()
    keys = [point_key(p, spec.claims, measure, source) for p in spec.params]
    rows: list[dict | None] = [cache.get(k) for k in keys]
    todo: dict[str, list[int]] = {}
    for i, row in enumerate(rows):
        if row is None:
            todo.setdefault(keys[i], []).append(i)
    if todo:
        from distributed import as_completed
        with client_for(scheduler, workers) as client:
            futures: dict = {}
            try:
                for key, idx in todo.items():
                    futures[client.submit(run_point, measure, spec.params[idx[0]], spec.claims,
                                          key=f"uuv-sweep-{key}")] = key
                label = f"sweep ({len(rows) - sum(map(len, todo.values()))} cached)"
                for fut in progress(as_completed(futures), label, total=len(futures)):
                    key = futures[fut]
                    try:
                        row = fut.result()
                    except Exception as exc:
                        row = _failed(spec.params[todo[key][0]], exc)
                    if row.get("error") is None:
                        cache.put(key, row)
                    for i in todo[key]:
                        rows[i] = row
            except BaseException:
                _quiet()
                try:
                    client.cancel(list(futures), force=True)
                except Exception:   # the cluster is going away anyway
                    pass
                raise
    table = [{"point": i, **spec.points[i].coords, **row, "key": keys[i]}
             for i, row in enumerate(rows)]
    return table, sum(map(len, todo.values()))


def run_sweep(spec: Spec, out: Path | None = None, *, scheduler: str | None = None,
              workers: int | None = None, measure=evaluate_point,
              progress=terminal_progress) -> SweepResult:
    """Compute the sweep and write, under `out` only (default sweep-out/<spec stem>-<path
    hash>/): sweep.parquet, sweep.csv, sweep.json (the spec and counts), figures/*.png, the
    point cache .sweep-cache/ and the manifest (reproduce.outdir.SWEEP). `out` is checked
    like a report folder (OutDirError) before anything is computed and again before the
    tables are written: a folder holding anything the manifest does not list is refused.
    Nothing outside `out` is written or deleted."""
    from reproduce import outdir
    from reproduce.paths import ROOT
    from reproduce.sweep import charts
    shown = out if out is not None else SweepLayout.default(spec.path).out
    layout = SweepLayout(outdir.check(shown, ROOT, outdir.SWEEP))
    rows, computed = compute(spec, Cache(layout.cache), scheduler=scheduler, workers=workers,
                             measure=measure, progress=progress)
    errors = sum(r.get("error") is not None for r in rows)
    layout.out.mkdir(parents=True, exist_ok=True)
    outdir.guard(layout.out, outdir.SWEEP, shown)   # again: a file added during the run stays
    outdir.write_manifest(layout.out, outdir.SWEEP, pending=WRITTEN)
    tables.write_parquet(rows, layout.parquet)
    tables.write_csv(rows, layout.csv)
    figures = charts.write_all(rows, spec, layout)
    manifest = {**spec.to_json(), "source_sha256": source_hash(), "computed": computed,
                "cached": len(rows) - computed, "errors": errors, "figures": list(figures),
                "packages": tables.versions()}
    tables.write_text(layout.manifest, json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    outdir.write_manifest(layout.out, outdir.SWEEP)
    return SweepResult(layout, tuple(rows), computed, len(rows) - computed, errors, tuple(figures))
