"""Design-search throughput: designs evaluated per second on 1 and 2 Dask workers.

One run: a small spec (both controllers, every judgement but the saturated certificate, so a
design costs about a second), cold cache, through `reproduce.design.run` on a 1-worker then a
2-worker LocalCluster (one single-threaded process per worker; each cluster first evaluates a
warm-up spec so its workers have imported the suite and loaded the compiled kernel). Prints
designs per second for each, the ratio 2 workers / 1 worker (2 cores: at most 2), then the
same spec with the certificate on, 2 workers.
Run: python benchmarks/bench_design.py [samples]
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from analysis.design import from_mapping
from reproduce.design.run import run

SAMPLES = int(sys.argv[1]) if len(sys.argv) > 1 else 6


def _spec(samples: int, seed: int, certificate: bool):
    return from_mapping({"vehicle": {"gain_ratio": [0.5, 1.0]},
                         "starts": {"depth_errors": [-0.05, 0.05], "count": 2, "t_final": 20},
                         "search": {"samples": samples, "refine": 0, "seed": seed},
                         "checks": {"certificate": certificate}})


def _rate(workers: int, certificate: bool, seed: int) -> float:
    quiet = lambda items, label, total=None: items  # noqa: E731
    with tempfile.TemporaryDirectory() as tmp:
        run(_spec(1, 999, False), Path(tmp) / "warm", workers=workers, progress=quiet)
        spec = _spec(SAMPLES, seed, certificate)
        t0 = time.perf_counter()
        res = run(spec, Path(tmp) / "cache", workers=workers, progress=quiet)
        return len(res.rows) / (time.perf_counter() - t0)


def main() -> None:
    one = _rate(1, False, 1)
    two = _rate(2, False, 2)
    print(f"designs per second, no certificate: 1 worker {one:.3f}, 2 workers {two:.3f}, "
          f"ratio {two / one:.2f}")
    cert = _rate(2, True, 3)
    print(f"designs per second with the saturated certificate, 2 workers: {cert:.3f}")


if __name__ == "__main__":
    main()
