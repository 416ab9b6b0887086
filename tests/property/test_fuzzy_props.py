"""Properties of the Mamdani map and of the composite controller (56), by hypothesis.

The strategies are local (marked section below): tests/property/strategies.py, the
simulation worker's module, did not exist when these were written; they move
there, as its "fuzzy" section, once it does.
"""
import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from analysis import composite as C
from analysis import fuzzy as F
from analysis.constants import vehicle_constants
from analysis.fuzzy import FuzzyParams
from analysis.params import paper

# --- strategies (fuzzy) -------------------------------------------------------------
inputs = st.floats(-1.5, 1.5, allow_nan=False)              # normalised, past both edges
grades = st.floats(0.0, 1.0, allow_nan=False)
levels = st.lists(grades, min_size=F.N_TERMS, max_size=F.N_TERMS).filter(lambda v: max(v) > 0.05)
# states near the paper's scenario, inside the controller's domain
near_states = st.tuples(st.floats(-0.25, 0.25), st.floats(-0.3, 0.3), st.floats(-25.0, 25.0))
# pitch-rate offsets that start outside B_r and touch it later
outside_states = st.tuples(st.floats(-0.05, 0.05), st.just(0.0),
                           st.one_of(st.floats(18.0, 22.0), st.floats(-22.0, -18.0)))
fuzzy_choices = st.builds(FuzzyParams, e_range=st.sampled_from([0.125, 0.25, 0.5]),
                          edot_range=st.sampled_from([0.625, 2.5, 10.0]),
                          u_range=st.sampled_from([0.3, 1.0, 3.0]), sign=st.sampled_from([1, -1]))
# ------------------------------------------------------------------------------------

P = paper()
R = vehicle_constants(P).r
TABLE = C.tabulate()


@given(inputs, inputs)
def test_map_is_antisymmetric(e, d):
    y = F.infer_normalised(np.array([e, -e]), np.array([d, -d]))
    assert abs(y[0] + y[1]) <= 1e-15


@given(inputs, inputs)
def test_output_lies_within_the_end_terms_centroids(e, d):
    # the extreme centroid is that of an end term alone at full grade, +-8/9
    assert abs(float(F.infer_normalised(e, d))) <= 8 / 9 + 1e-15


@given(levels)
def test_exact_centroid_matches_quadrature(v):
    # 1e5-point trapezoid quadrature: error O(h^2 * slope jumps / area) < 1e-7 here
    lv = np.array([v])
    y = np.linspace(-1, 1, 100001)
    agg = np.max(np.minimum(F.memberships(y), lv), axis=-1)
    numeric = np.trapezoid(agg * y, y) / np.trapezoid(agg, y)
    assert abs(F.centroid(lv)[0] - numeric) < 1e-7


@given(near_states)
def test_switch_at_zero_exactly_when_starting_in_the_ball(x0):
    tr = C.simulate(P, FuzzyParams(), np.array([x0]), R, table=TABLE, t_final=0.05)
    inside = np.linalg.norm(tr.ebar()[0, 0]) <= R
    assert (tr.monitor("switch_time")[0] == 0.0) == inside


@given(outside_states, fuzzy_choices)
def test_composite_equals_feedback_only_before_t1(x0, fp):
    x0 = np.array([x0])
    a = C.simulate(P, None, x0, R, table=TABLE, t_final=0.2)
    b = C.simulate(P, fp, x0, R, table=TABLE, t_final=0.2)
    t1 = a.monitor("switch_time")[0]
    n = int(round(t1 / 0.005)) if t1 >= 0 else len(a.times) - 1
    assert np.array_equal(a.x[0, : n + 1], b.x[0, : n + 1])
