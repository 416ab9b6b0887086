"""Sweep throughput on a LocalCluster: points per second with 1 and 2 workers, and the
README's example sweep.

One run: a POINTS-point sigma sweep of the default claims (mc_size 100, as in the
examples), cold cache, on a 1-worker then a 2-worker LocalCluster (one single-threaded
process per worker). Each cluster first runs a 2-point sweep so that its workers have
imported the suite and loaded the compiled kernel (the warm-up plugin does this when a
worker starts); the timed sweep is then submitted through a new client. Prints points
per second for each and the ratio 2 workers / 1 worker (2 cores: at most 2). Then
`reproduce sweep examples/sigma_gain_small.toml` into a temporary folder on the default
cluster (cold, then the rerun that reads every point from the cache).
Run: python benchmarks/bench_sweep.py [points]
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

from distributed import LocalCluster

from reproduce.paths import ROOT
from reproduce.sweep import load_spec, run_sweep, sweep

POINTS = int(sys.argv[1]) if len(sys.argv) > 1 else 12
SPEC = """
[base.simulation]
mc_size = 100
[vary.controller]
sigma = {{start = {lo}, stop = {hi}, num = {num}}}
"""


def _spec(folder: Path, name: str, lo: float, hi: float, num: int):
    path = folder / f"{name}.toml"
    path.write_text(SPEC.format(lo=lo, hi=hi, num=num))
    return load_spec(path)


def rate(workers: int, folder: Path) -> tuple[float, float]:
    """(points per second, mean seconds a point's task took on its worker)."""
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster:
        run_sweep(_spec(folder, f"warm{workers}", 0.3, 0.4, 2), folder / f"warm{workers}",
                  scheduler=cluster.scheduler_address)
        spec = _spec(folder, f"timed{workers}", 0.05, 0.25, POINTS)
        start = time.perf_counter()
        result = run_sweep(spec, folder / f"timed{workers}", scheduler=cluster.scheduler_address)
        seconds = time.perf_counter() - start
    assert result.computed == POINTS and result.errors == 0
    return POINTS / seconds, sum(r["seconds"] for r in result.rows) / POINTS


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        load = os.getloadavg()[0]
        (one, t1), (two, t2) = rate(1, folder), rate(2, folder)
        print(f"{POINTS} points, default claims, mc_size 100 (tables and charts included); "
              f"load average at the start {load:.1f} on {os.cpu_count()} cores")
        print(f"1 worker : {one:6.3f} points/s   {t1:5.2f} s per point in its task")
        print(f"2 workers: {two:6.3f} points/s   {t2:5.2f} s per point in its task   "
              f"ratio {two / one:.2f}x")
        print("(per-point task times that differ between the two runs mean other work on the "
              "cores changed between them: the ratio is then not the sweep's)")
        example = ROOT / "examples" / "sigma_gain_small.toml"
        for label in ("cold cache", "rerun (cached)"):
            start = time.perf_counter()
            result = sweep(example, folder / "example")
            print(f"{example.name}: {len(result.rows)} points, {label}: "
                  f"{time.perf_counter() - start:6.1f} s ({result.computed} computed)")


if __name__ == "__main__":
    main()
