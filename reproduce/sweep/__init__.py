"""`reproduce sweep`: a grid (or seeded sample) of parameter sets, each evaluated like an
audit, on dask.distributed, cached per point, written as a tidy table and design charts.

spec (read and validate a SPEC.toml) -> point (one point's row) -> cache (rows by key) ->
run (the dask tasks) -> tables, charts (the output under --out).
"""
from reproduce.sweep.point import DEFAULT_CLAIMS, evaluate_point
from reproduce.sweep.run import SweepResult, run_sweep
from reproduce.sweep.spec import Spec, SpecError, load_spec

MAX_WORKERS = 256   # local worker processes; each holds an interpreter and the kernel


def sweep(spec_path, out=None, *, scheduler=None, workers=None, force=False,
          notify=None) -> SweepResult:
    """Validate the spec (SpecError, before anything is written), estimate its time and
    memory (refused beyond reproduce.budget's thresholds unless `force`; `notify(text)`
    hears a long run's estimate), then run it."""
    import os

    from reproduce import budget
    from reproduce.sweep.scheduler import parse
    if workers is not None and not 1 <= workers <= MAX_WORKERS:
        raise SpecError(f"--workers must be in [1, {MAX_WORKERS}], got {workers}")
    if scheduler is not None and ("://" not in scheduler or scheduler.startswith("tcp://")):
        parse(scheduler)   # a malformed address: one line before the spec is even read
    from reproduce import outdir
    from reproduce.paths import ROOT, SweepLayout
    outdir.check(out if out is not None else SweepLayout.default(spec_path).out, ROOT, outdir.SWEEP)
    spec = load_spec(spec_path, force=force)
    if scheduler is None:
        from claims import get
        from claims._format import count
        n = workers or os.cpu_count() or 1
        e = budget.for_sweep(spec.params, [get(c) for c in spec.claims], n)
        why = None if force else budget.refuse(e, f"this sweep of {count(len(spec.params), 'point')} on "
                                               f"{count(n, 'worker')}", "the points or base.simulation.mc_size")
        if why:
            raise SpecError(why)
        if notify is not None and e.seconds > budget.NOTICE_SECONDS:
            notify(f"this sweep will take {e.line()} (estimate)")
    return run_sweep(spec, out, scheduler=scheduler, workers=workers)


__all__ = ["DEFAULT_CLAIMS", "Spec", "SpecError", "SweepResult", "evaluate_point", "load_spec",
           "run_sweep", "sweep"]
