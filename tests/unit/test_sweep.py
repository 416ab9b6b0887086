"""The sweep without a cluster: axes, spec validation, one point's row, the cache, the
tables and the charts."""
import json
import threading

import numpy as np
import pytest

from analysis import grid
from analysis.params import paper
from reproduce.cli import main
from reproduce.sweep import load_spec
from reproduce.sweep.cache import Cache, point_key, source_hash
from reproduce.sweep.charts import draw_all
from reproduce.sweep.point import evaluate_point, headline
from reproduce.sweep.tables import read_parquet, write_csv, write_parquet

SMALL = """
claims = ["hurwitz-62", "lambda-16"]
[vary.controller]
sigma = [0.1, 0.2]
gains = {scale = [0.5, 1.0, 2.0]}
"""


def _spec(tmp_path, text=SMALL, name="s.toml"):
    path = tmp_path / name
    path.write_text(text)
    return load_spec(path)


def test_ranges_include_both_ends_and_log_spaces_geometrically():
    assert (grid.coordinates("f", {"start": 0.0, "stop": 1.0, "num": 3}),
            grid.coordinates("f", {"start": 0.01, "stop": 1.0, "num": 3, "log": True})) == (
        (0.0, 0.5, 1.0), pytest.approx((0.01, 0.1, 1.0)))


def test_samples_are_seeded_sorted_and_inside_the_bounds():
    a = grid.coordinates("f", {"low": 0.1, "high": 0.3, "count": 5, "seed": 7})
    assert (a == grid.coordinates("f", {"low": 0.1, "high": 0.3, "count": 5, "seed": 7}),
            list(a) == sorted(a), all(0.1 <= v < 0.3 for v in a),
            a != grid.coordinates("f", {"low": 0.1, "high": 0.3, "count": 5, "seed": 8})) == (
        True, True, True, True)


def test_a_vector_axis_scales_its_direction_and_finds_the_papers_point():
    ax = grid.axis("controller", "gains", {"scale": [0.5, 2.0]}, (1.5, 1.5, 1.5))
    assert (ax.values, ax.name, ax.coordinate_of((1.5, 1.5, 1.5)), ax.coordinate_of((1, 2, 3))) == (
        ((0.75, 0.75, 0.75), (3.0, 3.0, 3.0)), "controller.gains.scale", 1.0, None)


def test_points_are_the_product_last_axis_fastest(tmp_path):
    spec = _spec(tmp_path)
    assert [tuple(p.coords.values()) for p in spec.points] == [
        (0.1, 0.5), (0.1, 1.0), (0.1, 2.0), (0.2, 0.5), (0.2, 1.0), (0.2, 2.0)]


BAD_SPECS = [
    ("[vary.controller]\nsigma = []\n", "vary.controller.sigma"),
    ("[vary.controller]\nsigma = {start = 0.1, stop = 0.2, num = 0}\n", "vary.controller.sigma.num"),
    ("[vary.controller]\nsigma = {start = 0.1, stop = 0.2}\n", "vary.controller.sigma.num"),
    ("[vary.controller]\nsigma = {low = 0.1, high = 0.2, count = 3}\n", "vary.controller.sigma.seed"),
    ("[vary.controller]\nsigma = {low = 0.3, high = 0.2, count = 3, seed = 1}\n", "vary.controller.sigma.high"),
    ("[vary.controller]\nsigma = [0.1, 0.1]\n", "vary.controller.sigma repeats"),
    ("[vary.controller]\nsigma = [-0.1, 0.1]\n", "controller.sigma must be > 0"),
    ("[vary.controller]\nsigmas = [0.1]\n", "vary.controller.sigmas"),
    ("[vary.nope]\nx = [1]\n", "vary.nope"),
    ("[vary.controller]\ngains = [0.5, 1.0]\n", "vary.controller.gains is a vector"),
    ("[vary.controller]\ngains = {scale = [1.0], direction = [1, 2]}\n", "vary.controller.gains.direction"),
    ("[vary.proof]\nmu = ['a']\n", "vary.proof.mu[0]"),
    ("claims = ['no-such-claim']\n[vary.controller]\nsigma = [0.1]\n", "claims[0]"),
    ("claims = 'hurwitz-62'\n[vary.controller]\nsigma = [0.1]\n", "claims must be"),
    ("chart = ['controller.mu']\n[vary.controller]\nsigma = [0.1]\n", "chart[0]"),
    ("params = 'missing.toml'\n[vary.controller]\nsigma = [0.1]\n", "params: cannot read"),
    ("[base.controller]\nsigma = 0\n[vary.proof]\nmu = [1.0]\n", "base: controller.sigma"),
    ("colour = 1\n[vary.controller]\nsigma = [0.1]\n", "unknown key colour"),
    ("claims = ['hurwitz-62']\n", "vary must"),
    ("[vary.controller\n", "not valid TOML"),
]


@pytest.mark.parametrize("text, field", BAD_SPECS, ids=[f for _, f in BAD_SPECS])
def test_bad_spec_one_line_naming_the_field_exit_2_nothing_written(tmp_path, capsys, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    code = main(["sweep", str(path), "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert (code, len(err), field in err[0], out.exists()) == (2, 1, True, False), err


def test_the_shipped_examples_are_valid_specs():
    from reproduce.paths import ROOT
    sizes = {p.name: len(load_spec(p).points) for p in sorted((ROOT / "examples").glob("*.toml"))
             if p.name != "design.toml"}   # a design spec (reproduce design), not a sweep
    assert sizes == {"sigma_gain_full.toml": 400, "sigma_gain_small.toml": 30}


def test_headline_keeps_scalars_and_short_lists_only():
    rec = {"a": 1.0, "b": {"c": "x", "d": [1, 2]}, "m": [[1, 2], [3, 4]], "long": list(range(9))}
    assert dict(headline(rec, "id")) == {"id.a": 1.0, "id.b.c": "x", "id.b.d[0]": 1, "id.b.d[1]": 2}


def test_a_point_row_answers_for_its_own_parameters():
    stable = evaluate_point(paper(), ["hurwitz-62", "lambda-16"])
    unstable = evaluate_point(paper().replace({"controller": {"gains": [0.75, 0.75, 0.75]}}),
                              ["lambda-16"])
    assert (stable["controller.sigma"], stable["hurwitz-62.status"], stable["lambda-16.lambda_min"] > 0,
            unstable["lambda-16.lambda_min"] < 0, stable["error"]) == (0.1, "holds", True, True, None)


def test_the_cache_key_changes_with_parameters_claims_measure_and_source():
    p, q = paper(), paper().replace({"controller": {"sigma": 0.2}})
    key = point_key(p, ["a"], evaluate_point, "s")
    others = {point_key(q, ["a"], evaluate_point, "s"), point_key(p, ["b"], evaluate_point, "s"),
              point_key(p, ["a"], test_headline_keeps_scalars_and_short_lists_only, "s"),
              point_key(p, ["a"], evaluate_point, "t")}
    assert (key == point_key(p, ["a"], evaluate_point, "s"), key in others, len(others),
            len(source_hash())) == (True, False, 4, 64)


def test_concurrent_writers_never_show_a_reader_half_an_entry(tmp_path):
    cache, key = Cache(tmp_path), "ab" * 32
    big = {f"c{i}": float(i) for i in range(2000)}
    seen, stop = [], threading.Event()

    def write(tag):
        while not stop.is_set():
            cache.put(key, {**big, "tag": tag})

    def read():
        for _ in range(80):
            row = cache.get(key)
            seen.append(None if row is None else len(row))

    cache.put(key, {**big, "tag": "first"})
    writers = [threading.Thread(target=write, args=(t,)) for t in "xy"]
    for w in writers:
        w.start()
    read()
    stop.set()
    for w in writers:
        w.join()
    assert set(seen) == {len(big) + 1}
    assert [p.name for p in tmp_path.rglob("*.tmp")] == []


def test_parquet_and_csv_hold_the_same_rows_with_one_type_per_column(tmp_path):
    rows = [{"point": 0, "x": 0.5, "s": "holds", "m": 1.0, "error": None},
            {"point": 1, "x": 1.5, "s": "refuted", "m": "n/a", "error": "boom"}]
    write_parquet(rows, tmp_path / "t.parquet")
    write_csv(rows, tmp_path / "t.csv")
    back = read_parquet(tmp_path / "t.parquet")
    assert (back[1], (tmp_path / "t.csv").read_text().splitlines()) == (
        {"point": 1, "x": 1.5, "s": "refuted", "m": "n/a", "error": "boom"},
        ["point,x,s,m,error", "0,0.5,holds,1.0,", "1,1.5,refuted,n/a,boom"])


def test_charts_draw_from_rows_and_leave_out_what_was_not_computed(tmp_path):
    spec = _spec(tmp_path)
    rows = [{**p.coords, "hurwitz-62.status": "holds", "lambda-16.status": "refuted",
             "lambda-16.lambda_min": 1.0, "error": None} for p in spec.points]
    assert sorted(draw_all(rows, spec)) == ["verdicts"]


def test_further_swept_axes_give_one_set_of_charts_per_slice(tmp_path):
    spec = _spec(tmp_path, SMALL + "[vary.proof]\nmu = [1.0, 2.0]\n")
    rows = [{**p.coords, "hurwitz-62.status": "holds", "lambda-16.status": "holds", "error": None}
            for p in spec.points]
    assert sorted(draw_all(rows, spec)) == ["verdicts_proof.mu=1", "verdicts_proof.mu=2"]


def test_the_progress_bar_counts_points_and_estimates_the_time_left():
    import io

    from reproduce._progress import progress
    stream = io.StringIO()
    list(progress(range(4), "sweep", stream=stream, force=True))
    frames = stream.getvalue().split("\r")[1:]
    assert (["eta" in f for f in frames], frames[-1].split("]")[1].split()[0]) == (
        [True, True, True, False], "4/4")


def test_the_region_chart_shows_only_the_region_sizes_the_sweep_computed(tmp_path):
    spec = _spec(tmp_path)
    rows = [{**p.coords, "sim-global-solvable.depth_error_limits_m[0]": -0.2,
             "sim-global-solvable.depth_error_limits_m[1]": p.coords["controller.sigma"],
             "error": None} for p in spec.points]
    fig = draw_all(rows, spec)["region"]
    assert [ax.get_title() for ax in fig.axes if ax.get_title()] == [
        "simulated: width of the tracked depth-error interval [m]",
        "simulated: largest tracked depth error [m]"]


def test_a_point_row_carries_the_design_summary_and_its_verdict_follows_the_parameters():
    good = evaluate_point(paper(), ["hurwitz-62"])
    bad = evaluate_point(paper().replace({"controller": {"gains": [2.0, 0.5, 1.0]}}), ["hurwitz-62"])
    assert (good["summary.applies"], bad["summary.applies"], good["summary.constants.N2"] > 0) == \
        (True, False, True)
