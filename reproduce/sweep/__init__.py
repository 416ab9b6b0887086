"""`reproduce sweep`: a grid (or seeded sample) of parameter sets, each evaluated like an
audit, on dask.distributed, cached per point, written as a tidy table and design charts.

spec (read and validate a SPEC.toml) -> point (one point's row) -> cache (rows by key) ->
run (the dask tasks) -> tables, charts (the output under --out).
"""
from reproduce.sweep.point import DEFAULT_CLAIMS, evaluate_point
from reproduce.sweep.run import SweepResult, run_sweep
from reproduce.sweep.spec import Spec, SpecError, load_spec


def sweep(spec_path, out=None, *, scheduler=None, workers=None) -> SweepResult:
    """Validate the spec (SpecError, before anything is written), then run it."""
    if workers is not None and workers < 1:
        raise SpecError(f"--workers must be >= 1, got {workers}")
    return run_sweep(load_spec(spec_path), out, scheduler=scheduler, workers=workers)


__all__ = ["DEFAULT_CLAIMS", "Spec", "SpecError", "SweepResult", "evaluate_point", "load_spec",
           "run_sweep", "sweep"]
