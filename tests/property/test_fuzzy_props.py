"""Properties of the Mamdani map and of the composite controller (56), by hypothesis.

Strategies: the "fuzzy" section of tests/property/strategies.py, and its simulation
section's bounded disturbances (the same generator as the simulation issue's tests).
"""
import numpy as np
from hypothesis import given

from analysis.fuzzy import composite as C
from analysis.fuzzy import inference as F
from analysis.symbolic.constants import vehicle_constants
from analysis.fuzzy.inference import FuzzyParams
from analysis.params import paper
from tests.property.strategies import (disturbance_batch, fuzzy_choices, fuzzy_inputs,
                                       fuzzy_levels, fuzzy_near_states, fuzzy_outside_states)

P = paper()
R = vehicle_constants(P).r
TABLE = C.tabulate()


@given(fuzzy_inputs, fuzzy_inputs)
def test_map_is_antisymmetric(e, d):
    y = F.infer_normalised(np.array([e, -e]), np.array([d, -d]))
    assert abs(y[0] + y[1]) <= 1e-15


@given(fuzzy_inputs, fuzzy_inputs)
def test_output_lies_within_the_end_terms_centroids(e, d):
    # the extreme centroid is that of an end term alone at full grade, +-8/9
    assert abs(float(F.infer_normalised(e, d))) <= 8 / 9 + 1e-15


@given(fuzzy_levels)
def test_exact_centroid_matches_quadrature(v):
    # 1e5-point trapezoid quadrature: error O(h^2 * slope jumps / area) < 1e-7 here
    lv = np.array([v])
    y = np.linspace(-1, 1, 100001)
    agg = np.max(np.minimum(F.memberships(y), lv), axis=-1)
    numeric = np.trapezoid(agg * y, y) / np.trapezoid(agg, y)
    assert abs(F.centroid(lv)[0] - numeric) < 1e-7


@given(fuzzy_near_states, disturbance_batch(1, 0.5))
def test_switch_at_zero_exactly_when_starting_in_the_ball(x0, dist):
    tr = C.simulate(P, FuzzyParams(), np.array([x0]), R, table=TABLE, disturbance=dist,
                    t_final=0.05)
    inside = np.linalg.norm(tr.ebar()[0, 0]) <= R
    assert (tr.monitor("switch_time")[0] == 0.0) == inside


@given(fuzzy_outside_states, fuzzy_choices, disturbance_batch(1, 0.5))
def test_composite_equals_feedback_only_before_t1(x0, fp, dist):
    x0 = np.array([x0])
    a = C.simulate(P, None, x0, R, table=TABLE, disturbance=dist, t_final=0.2)
    b = C.simulate(P, fp, x0, R, table=TABLE, disturbance=dist, t_final=0.2)
    t1 = a.monitor("switch_time")[0]
    n = int(round(t1 / 0.005)) if t1 >= 0 else len(a.times) - 1
    assert np.array_equal(a.x[0, : n + 1], b.x[0, : n + 1])
