"""The sweep on a 2-worker LocalCluster: every point exactly once in the table (also
when a worker dies mid-sweep), errors as rows, reruns recompute only what is missing."""
import os
import signal
import uuid

import pytest

from reproduce.cli import main
from reproduce.sweep import load_spec, run_sweep
from reproduce.sweep.point import evaluate_point
from reproduce.sweep.tables import read_parquet

CHEAP = """
claims = ["hurwitz-62", "lambda-16"]
[vary.controller]
sigma = [0.1, 0.2]
gains = {scale = [0.5, 1.0, 2.0]}
"""


@pytest.fixture
def scheduler(dask_scheduler):
    return dask_scheduler   # the session's cluster (tests/conftest.py)


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "cheap.toml"
    path.write_text(CHEAP)
    return load_spec(path)


def counting(calls):
    """A measure that leaves one file per call (calls happen in the worker processes)."""
    def measure(params, claim_ids):
        (calls / uuid.uuid4().hex).touch()
        return evaluate_point(params, claim_ids)
    return measure


def _points(result):
    return sorted(r["point"] for r in result.rows)


def test_a_small_sweep_writes_one_row_per_point_in_parquet_and_csv(tmp_path, spec, scheduler):
    result = run_sweep(spec, tmp_path / "out", scheduler=scheduler)
    table = read_parquet(result.layout.parquet)
    csv_lines = result.layout.csv.read_text().splitlines()
    assert (sorted(r["point"] for r in table), len(csv_lines), result.errors,
            [r["hurwitz-62.status"] for r in table][:3]) == (
        list(range(6)), 7, 0, ["refuted", "holds", "holds"])   # scales 0.5 (n2 n3 < n1), 1, 2


def test_a_rerun_recomputes_only_missing_points(tmp_path, spec, scheduler):
    calls = tmp_path / "calls"
    calls.mkdir()
    first = run_sweep(spec, tmp_path / "out", scheduler=scheduler, measure=counting(calls))
    again = run_sweep(spec, tmp_path / "out", scheduler=scheduler, measure=counting(calls))
    next(first.layout.cache.rglob("*.json")).unlink()
    third = run_sweep(spec, tmp_path / "out", scheduler=scheduler, measure=counting(calls))
    untimed = [[{k: v for k, v in r.items() if k != "seconds"} for r in res.rows]
               for res in (first, third)]
    assert ((first.computed, again.computed, third.computed), len(list(calls.iterdir())),
            untimed[0] == untimed[1]) == ((6, 0, 1), 7, True)


def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path, spec, scheduler):
    def stop_after_two(items, label, total=None):
        for k, item in enumerate(items):
            if k == 2:
                raise KeyboardInterrupt
            yield item
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, tmp_path / "out", scheduler=scheduler, progress=stop_after_two)
    resumed = run_sweep(spec, tmp_path / "out", scheduler=scheduler)
    assert (resumed.computed, resumed.cached, _points(resumed)) == (4, 2, list(range(6)))


def killing_once(marker):
    """A measure that kills its own worker process the first time it runs (marker file)."""
    def measure(params, claim_ids):
        if not marker.exists():
            marker.touch()
            os.kill(os.getpid(), signal.SIGKILL)
        return evaluate_point(params, claim_ids)
    return measure


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_point(tmp_path, spec, scheduler):
    marker = tmp_path / "killed"
    result = run_sweep(spec, tmp_path / "out", scheduler=scheduler, measure=killing_once(marker))
    table = read_parquet(result.layout.parquet)
    assert (marker.exists(), sorted(r["point"] for r in table), len({r["key"] for r in table}),
            [r["error"] for r in table]) == (True, list(range(6)), 6, [None] * 6)


def raising_at(sigma):
    def measure(params, claim_ids):
        if params.controller.sigma == sigma:
            raise RuntimeError("no audit here")
        return evaluate_point(params, claim_ids)
    return measure


def test_a_point_that_raises_is_a_row_with_its_error_and_is_retried_next_time(tmp_path, spec,
                                                                              scheduler):
    result = run_sweep(spec, tmp_path / "out", scheduler=scheduler, measure=raising_at(0.2))
    errors = {r["point"]: r["error"] for r in result.rows if r["error"]}
    again = run_sweep(spec, tmp_path / "out", scheduler=scheduler, measure=raising_at(0.2))
    assert (errors, result.errors, again.computed) == (
        {3: "RuntimeError: no audit here", 4: "RuntimeError: no audit here",
         5: "RuntimeError: no audit here"}, 3, 3)


def test_the_command_line_runs_a_sweep_on_its_own_local_cluster(tmp_path, capsys):
    path = tmp_path / "one.toml"
    path.write_text('claims = ["lambda-16"]\n[vary.controller]\nsigma = [0.1, 0.2]\n')
    code = main(["sweep", str(path), "--out", str(tmp_path / "out"), "--workers", "1"])
    assert (code, capsys.readouterr().out.split(":")[1].strip()) == (
        0, "2 points (2 computed, 0 cached, 0 with errors), 1 figure")
