"""analysis.fuzzy.inference: parameters, memberships, the exact centroid, the Mamdani map."""
import json
from pathlib import Path

import numpy as np
import pytest

from analysis.fuzzy import inference as F
from analysis.fuzzy import rules as R
from analysis.params import ParameterError

BAD_PARAMS = [  # (field, value, fragment of the message)
    ("e_range", 0.0, "fuzzy.e_range must be a finite number > 0"),
    ("e_range", -1.0, "fuzzy.e_range"),
    ("edot_range", float("nan"), "fuzzy.edot_range"),
    ("u_range", float("inf"), "fuzzy.u_range"),
    ("u_range", "1", "fuzzy.u_range"),
    ("u_range", True, "fuzzy.u_range"),
    ("sign", 0, "fuzzy.sign must be +1 or -1"),
    ("sign", 2, "fuzzy.sign"),
    ("sign", True, "fuzzy.sign"),
]


@pytest.mark.parametrize("name, value, message", BAD_PARAMS)
def test_bad_fuzzy_params_name_the_field(name, value, message):
    with pytest.raises(ParameterError, match=message.replace("+", r"\+")):
        F.FuzzyParams(**{name: value})


def test_from_mapping_rejects_an_unknown_key():
    with pytest.raises(ParameterError, match="unknown key fuzzy.gain"):
        F.FuzzyParams.from_mapping({"gain": 1.0})


def test_fuzzy_params_without_a_section_are_the_defaults():
    class NoFuzzy:  # a Params without a [fuzzy] section
        pass
    assert F.fuzzy_params(NoFuzzy()) == F.FuzzyParams()


@pytest.mark.parametrize("x", [-1.3, -1.0, -0.9, -2 / 3, -0.1, 0.0, 1 / 6, 0.5, 1.0, 7.0])
def test_memberships_are_a_partition_of_unity(x):
    # neighbouring triangles cross at 1/2; saturation keeps points outside [-1, 1] covered
    assert F.memberships(np.array([x])).sum() == pytest.approx(1.0, abs=1e-15)


def _levels(**terms):
    levels = np.zeros((1, F.N_TERMS))
    for name, a in terms.items():
        levels[0, R.code(name) + R.HALF] = a
    return levels


# centroids of single clipped terms, from plane geometry (independent of the code path):
# a symmetric trapezoid's centroid is its axis; the end term PB is the left half of a
# triangle on [2/3, 1] (vertical side at 1), centroid 1 - (1/3)/3 = 8/9.
CENTROIDS = [
    ({"ZE": 1.0}, 0.0),
    ({"ZE": 0.3}, 0.0),
    ({"PS": 1.0}, 1 / 3),
    ({"NM": 0.6}, -2 / 3),
    ({"PB": 1.0}, 8 / 9),
    ({"NB": 1.0}, -8 / 9),
    ({"NS": 0.5, "PS": 0.5}, 0.0),
]


@pytest.mark.parametrize("terms, expected", CENTROIDS, ids=str)
def test_centroid_of_simple_sets_matches_geometry(terms, expected):
    assert F.centroid(_levels(**terms))[0] == pytest.approx(expected, abs=1e-14)


@pytest.mark.parametrize("a", [0.1, 0.5, 0.77, 1.0])
def test_area_of_a_clipped_triangle_is_a_times_2_minus_a_over_3(a):
    # trapezoid of height a under a triangle of base 2/3, height 1
    area, _ = F.area_and_moment(_levels(PS=a))
    assert area[0] == pytest.approx(a * (2 - a) / 3, abs=1e-14)


def test_centroid_matches_fine_quadrature_on_random_levels():
    # 2e5-point trapezoid quadrature of the aggregated set; its error is O(h^2) ~ 1e-9
    rng = np.random.default_rng(7)
    levels = rng.uniform(0, 1, (20, F.N_TERMS)) * (rng.uniform(size=(20, F.N_TERMS)) < 0.6)
    levels[:, 3] = np.maximum(levels[:, 3], 0.1)  # some area everywhere
    y = np.linspace(-1, 1, 200001)
    grades = F.memberships(y)                                    # (Y, 7)
    agg = np.max(np.minimum(grades[None], levels[:, None, :]), axis=-1)
    numeric = np.trapezoid(agg * y, y, axis=1) / np.trapezoid(agg, y, axis=1)
    assert np.max(np.abs(F.centroid(levels) - numeric)) < 1e-8


def test_no_rule_firing_gives_the_universe_midpoint():
    assert F.centroid(np.zeros((1, F.N_TERMS)))[0] == 0.0


def test_reading_without_the_lost_rule_gives_zero_where_only_it_would_fire():
    table = R.complete(R.Reading(gap=6, fill=None))
    y = F.infer_normalised(1.0, 0.0, F.RuleBase.from_table(table))
    assert float(y) == 0.0


def test_default_rules_are_the_macvicar_whelan_table():
    assert F.default_rules().table == R.macvicar_whelan()


@pytest.mark.parametrize("e, edot", [(0.3, -0.2), (0.9, 0.95), (-1.0, 0.4), (0.0, 0.0)])
def test_map_is_antisymmetric(e, edot):
    # Table 1 repaired is antisymmetric and the terms are symmetric about 0
    y = F.infer_normalised(np.array([e, -e]), np.array([edot, -edot]))
    assert y[0] == pytest.approx(-y[1], abs=1e-15)


def test_inputs_saturate_at_the_universe_edges():
    assert F.infer_normalised(5.0, -3.0) == F.infer_normalised(1.0, -1.0)


def test_u_fuzzy_scales_inputs_and_output():
    fp = F.FuzzyParams(e_range=0.5, edot_range=2.0, u_range=3.0)
    assert F.u_fuzzy(0.25, -1.0, fp) == pytest.approx(3.0 * F.infer_normalised(0.5, -0.5))


def test_slopes_at_origin_are_equal_for_a_symmetric_table():
    # Table 1 is symmetric in (e, de/dt), so the two partial slopes coincide
    s_e, s_d = F.slope_at_origin()
    assert s_e == pytest.approx(s_d, rel=1e-9)


def test_the_map_is_not_monotone_although_the_table_is():
    along_e, _ = F.largest_rise()
    assert along_e.amount > 1e-3


@pytest.mark.parametrize("dx", [1e-2, 1 / 300, 1e-3])
def test_sampled_centroid_bound_is_second_order(dx):
    assert F.sampled_centroid_bound(dx) == pytest.approx(144 * dx**2, rel=0.1)


def _levels_from_all_49_rules(e_n, edot_n, table):
    """Every rule's strength min(grade_de, grade_e), max per output term (no shortcut)."""
    strength = np.minimum(F.memberships(edot_n)[:, :, None], F.memberships(e_n)[:, None, :])
    levels = np.zeros((len(e_n), F.N_TERMS))
    for i, row in enumerate(table):
        for j, k in enumerate(row):
            if k is not None:
                levels[:, k + R.HALF] = np.maximum(levels[:, k + R.HALF], strength[:, i, j])
    return levels


@pytest.mark.parametrize("reading", [R.pattern_reading(), R.Reading(6, None), R.Reading(0, 3)],
                         ids=lambda r: r.name)
def test_four_rule_shortcut_equals_all_49_rules(reading):
    rng = np.random.default_rng(5)
    pts = np.concatenate([rng.uniform(-1.2, 1.2, (500, 2)),
                          np.array([(a, b) for a in np.arange(-6, 7) / 6 for b in (-1, 0, 0.5, 1)])])
    table = R.complete(reading)
    got = F.clip_levels(pts[:, 0], pts[:, 1], F.RuleBase.from_table(table))
    # the two round the grades differently (z - m against 1 - |3x - k|): a few ulps
    assert np.allclose(got, _levels_from_all_49_rules(pts[:, 0], pts[:, 1], table), rtol=0,
                       atol=1e-15)


_SURFACE = json.loads((Path(__file__).parents[1] / "fixtures" / "fuzzy_counterexamples.json")
                      .read_text())["surface"]["pairs"]


@pytest.mark.parametrize("pair", _SURFACE, ids=[p["along"] for p in _SURFACE])
def test_kept_surface_rise_still_rises(pair):
    (ea, da), (eb, db) = pair["from"], pair["to"]
    assert F.infer_normalised(eb, db) > F.infer_normalised(ea, da)
