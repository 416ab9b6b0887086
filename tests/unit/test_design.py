"""reproduce design: the spec's validation (one table of bad inputs), the search on a family
whose optimum is known in closed form, and the command line (Dask, audit files)."""

import pytest
from scipy.optimize import brentq

from analysis.design import DesignSpecError, from_mapping, local_evaluator, search
from analysis.design.spec import default_spec, load_spec
from reproduce.cli import main

BAD = [
    ({"vehicel": {}}, "unknown key vehicel (did you mean 'vehicle'?)"),
    ({"vehicle": {"actuator_limt_deg": 20}}, "unknown key vehicle.actuator_limt_deg (did you mean 'actuator_limit_deg'?)"),
    ({"vehicle": {"actuator_limit_deg": 0}}, "vehicle.actuator_limit_deg must be > 0"),
    ({"vehicle": {"actuator_limit_deg": 120}}, "vehicle.actuator_limit_deg must be in (0, 90]"),
    ({"vehicle": {"sample_period": 0.013}}, "vehicle.sample_period must be a whole multiple"),
    ({"vehicle": {"gain_ratio": [1.0, 0.5]}}, "vehicle.gain_ratio must be [lo, hi]"),
    ({"vehicle": {"gain_ratio": [0.01, 1.0]}}, "vehicle.gain_ratio must be [lo, hi] with 0.05"),
    ({"vehicle": {"noise_std": [0.01, 0.0]}}, "vehicle.noise_std must have 3 entries"),
    ({"disturbance": {"amplitude": -1}}, "disturbance.amplitude must be >= 0"),
    ({"reference": {"amplitude": 20.0}}, "reference.amplitude * reference.frequency must be below"),
    ({"starts": {"count": 1}}, "starts.count must be a whole number in [2, 50]"),
    ({"search": {"controllers": ["lqg"]}}, "search.controllers: unknown 'lqg' (did you mean 'lqr'?)"),
    ({"search": {"objectives": ["trackin"]}}, "search.objectives: unknown 'trackin' (did you mean 'tracking'?)"),
    ({"search": {"samples": 0}}, "search.samples must be a whole number in [1, 256]"),
    ({"free": {"feedback": {"sigmaa": [0.1, 0.2]}}}, "unknown key free.feedback.sigmaa (did you mean 'sigma'?)"),
    ({"free": {"feedback": {"sigma": [0.001, 0.2]}}}, "free.feedback.sigma must be [lo, hi] with 0.01"),
    ({"free": {"feedback": {"gains": [[1, 2], [1, 2]]}}}, "free.feedback.gains must be 3 ranges"),
    ({"free": {"lqr": {"r": [5.0, 1.0]}}}, "free.lqr.r must be [lo, hi]"),
    ({"checks": {"monte_carlo": False}}, "requirements.track needs checks.monte_carlo = true"),
    ({"checks": {"certificate": "yes"}}, "checks.certificate must be true or false"),
]


@pytest.mark.parametrize("data, message", BAD, ids=[m[:40] for _, m in BAD])
def test_bad_specs_name_the_field(data, message):
    with pytest.raises(DesignSpecError) as err:
        from_mapping(data)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("text, message", [
    ("x = " + "[" * 3000 + "]" * 3000 + "\n", "nests arrays or tables more than"),
    ("x = = 1\n", "is not valid TOML"),
], ids=["nested 3000 deep", "not TOML"])
def test_a_bad_spec_file_is_one_line_before_any_recursion(tmp_path, text, message):
    path = tmp_path / "spec.toml"
    path.write_text(text)
    with pytest.raises(DesignSpecError) as err:
        load_spec(path)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_the_default_gain_range_covers_the_ratio_60_implies():
    lo, hi = default_spec().gain_ratio
    assert hi == 1.0 and lo == pytest.approx(6.51 * 1.54**2 / 3.495 / 15.5126, rel=1e-12)


# --- a spec whose optimum is known in closed form --------------------------------------
# gains (1, 3, 3), sigma free: the quietest design (least noise-to-command gain) among those
# whose linearised loop is Hurwitz for every true input gain down to KAPPA x the model's. With
# p(s) = s^3 + p2 s^2 + p1 s + p0, p2 = k (1/a + n3/s) - 1/a, p1 = k (1/b + n2/s^2) - 1/b,
# p0 = k n1/s^3 (the loop (61) + (21) linearised, k the ratio), Routh-Hurwitz decides: the
# noise gain falls with sigma, so the optimum is the largest sigma with p2 p1 > p0 at k = KAPPA.
KAPPA, N, A = 0.2, (1.0, 3.0, 3.0), 3.495
FAMILY = {"vehicle": {"gain_ratio": [KAPPA, 1.0]},
          "search": {"controllers": ["feedback"], "samples": 4, "refine": 5, "objectives": ["noise"]},
          "checks": {"certificate": False, "monte_carlo": False, "theorem4": False, "sampled": False},
          "requirements": {"track": False, "sampled": False},
          "free": {"feedback": {"sigma": [0.1, 2.0], "gains": [[1, 1], [3, 3], [3, 3]]}}}


def _routh_edge() -> float:
    def margin(s):
        k, (n1, n2, n3) = KAPPA, N
        p2 = k * (1 / A + n3 / s) - 1 / A
        p1 = k * (1 / A + n2 / s**2) - 1 / A
        return min(p2, p1, p2 * p1 - k * n1 / s**3)
    return brentq(margin, 0.3, 1.5, xtol=1e-12)


@pytest.fixture(scope="module")
def family():
    spec = from_mapping(FAMILY)
    return spec, search(spec, local_evaluator(spec))


def test_the_search_finds_the_closed_form_optimum(family):
    spec, res = family
    edge = _routh_edge()
    best = res.rows[res.front[0]]["sigma"]
    step = (2.0 - 0.1) * 0.25 / 2**(spec.refine - 1)
    assert len(res.front) == 1
    assert edge - step <= best <= edge


def test_no_design_past_the_routh_edge_is_called_feasible(family):
    _, res = family
    edge = _routh_edge()
    for row in res.rows:
        assert row["feasible"] == (row["sigma"] < edge), row["sigma"]


def test_wrong_parameters_move_the_optimum():
    """A narrower gain range (down to 0.3 only) admits slower designs: the verdict follows."""
    spec = from_mapping({**FAMILY, "vehicle": {"gain_ratio": [0.3, 1.0]},
                         "search": {**FAMILY["search"], "samples": 3, "refine": 1}})
    res = search(spec, local_evaluator(spec))
    assert res.rows[res.front[0]]["sigma"] > _routh_edge()


# --- the command line ------------------------------------------------------------------
SMALL = """
[vehicle]
gain_ratio = [0.8, 1.0]
[starts]
depth_errors = [-0.02, 0.02]
count = 2
t_final = 20
[search]
samples = 1
refine = 0
[checks]                 # the cheap judgements only: this tests the Dask path and the files
certificate = false
monte_carlo = false
theorem4 = false
sampled = false
[requirements]
track = false
sampled = false
[free.feedback]
sigma = [0.1, 0.3]
gains = [[1, 1], [3, 3], [3, 3]]
[free.lqr]
q = [[100, 100], [8, 8], [1, 10]]
r = [8, 8]
"""


@pytest.fixture(scope="module")
def designed(tmp_path_factory, dask_scheduler):
    """The command line on a small spec, its candidates as tasks on the session's Dask
    cluster (the path `reproduce design` takes with its own LocalCluster)."""
    root = tmp_path_factory.mktemp("design")
    (root / "small.toml").write_text(SMALL)
    out = root / "out"
    code = main(["design", str(root / "small.toml"), "--out", str(out),
                 "--scheduler", dask_scheduler])
    return code, out


def test_design_writes_the_table_chart_and_files(designed):
    code, out = designed
    assert code == 0
    for name in ("design.parquet", "design.csv", "design.json", "pareto.svg"):
        assert (out / name).is_file()
    assert list((out / "designs").glob("*.toml"))


def test_the_returned_designs_pass_reproduce_audit(designed):
    _, out = designed
    files = sorted((out / "designs").glob("*.toml"))
    assert files
    for f in files:
        assert main(["audit", str(f)]) == 0, f


def test_a_bad_spec_exits_2_with_one_line(tmp_path, capsys):
    (tmp_path / "bad.toml").write_text("[vehicle]\nactuator_limit_deg = -1\n")
    code = main(["design", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip().count("\n") == 0 and "vehicle.actuator_limit_deg" in err
    assert not (tmp_path / "o").exists()
