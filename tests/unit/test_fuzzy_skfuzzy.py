"""The exact Mamdani map against scikit-fuzzy's ControlSystemSimulation (test-only).

scikit-fuzzy samples the universes; with the term peaks on its grid the only
difference is the sampled output set, bounded by `sampled_centroid_bound(dx)`.
"""
import numpy as np
import pytest

pytest.importorskip("skfuzzy.control")

from analysis.fuzzy import inference as F  # noqa: E402
from tests.skfuzzy_oracle import simulation as _build  # noqa: E402

# scikit-fuzzy 0.5 calls np.maximum with three positional arguments (its own deprecation)
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

POINTS = 601  # spacing 1/300: every peak k/3 and half-grade point k/3 + 1/6 is a sample
DX = 2.0 / (POINTS - 1)


@pytest.fixture(scope="module")
def simulation():
    return _build(POINTS)


def _sampled(sim, pts):
    out = []
    for e, d in np.clip(pts, -1, 1):  # scikit-fuzzy does not saturate: compare at the edge
        sim.input["e"], sim.input["edot"] = e, d
        sim.compute()
        out.append(sim.output["u"])
    return np.array(out)


_SIXTHS = np.arange(-6, 7) / 6.0  # peaks and half-grade points (the grades' kinks)
_RNG = np.random.default_rng(11)
POINT_SETS = {
    "random": _RNG.uniform(-1, 1, (25, 2)),
    "kinks_in_e": np.column_stack([_SIXTHS, np.full(13, 0.37)]),
    "kinks_in_both": np.array([(a, b) for a in _SIXTHS[::2] for b in _SIXTHS[1::4]]),
    # diagonals of equal grades, where min() switches rule and the map has kinks
    "diagonals": np.array([(c + t, c2 + t) for c, c2 in ((0, 1 / 3), (-2 / 3, 0), (1 / 3, -1 / 3))
                           for t in (0.05, 0.11, 0.2)]),
    "edges": np.array([(-1, -1), (1, 1), (-1, 1), (1, -1), (1, 0), (0, -1), (1.0 - 1e-9, 0.2)]),
    "beyond_edges": np.array([(1.7, -0.3), (-4.0, 0.6), (0.2, 3.0)]),
}


@pytest.fixture(scope="module")
def sampled(simulation):
    """scikit-fuzzy's output at each point set (sampling costs ~0.1 s a point; the order
    test reuses the random set's)."""
    cache = {}

    def at(name):
        if name not in cache:
            cache[name] = _sampled(simulation, POINT_SETS[name])
        return cache[name]
    return at


@pytest.mark.parametrize("name", list(POINT_SETS))
def test_exact_map_agrees_with_scikit_fuzzy_within_the_sampling_bound(sampled, name):
    pts = POINT_SETS[name]
    exact = F.infer_normalised(pts[:, 0], pts[:, 1])
    assert np.max(np.abs(sampled(name) - exact)) <= F.sampled_centroid_bound(DX)


def test_the_difference_is_the_sampling_error_of_order_two(sampled):
    # halving dx divides a second-order sampling error by ~4; 2.5 leaves room for the
    # kinks' positions relative to the two grids
    pts = POINT_SETS["random"]
    exact = F.infer_normalised(pts[:, 0], pts[:, 1])
    coarse = np.max(np.abs(_sampled(_build((POINTS - 1) // 2 + 1), pts) - exact))
    fine = np.max(np.abs(sampled("random") - exact))
    assert coarse / fine > 2.5
