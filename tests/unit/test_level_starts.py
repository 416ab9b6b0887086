"""Sets of level starts: analysis.startset on predicates whose answer is known, the linear
(34b) set against its closed form, the kernel's set for a fast reference (0 fails, a band
of positive errors tracks), the certified region's separate results, and the records that
print them (a wrong parameter changes the verdict)."""
import numpy as np
import pytest

from analysis.certify import certified_region
from analysis.params import load, paper
from analysis.startset import start_set
from analysis.symbolic.linear_response import linear_interval, linear_start_set
from analysis.symbolic.lyapunov import companion
from claims import Context, get, run
from claims._format import num, start_set as words
from claims.dynamic._sim_common import level_starts, outside_start
from claims.dynamic.region_certified import simulated
from tests.unit.test_audits import AUDITS

FAST = load(AUDITS / "fast_reference.toml")


def band(lo, hi):
    return lambda x: (np.asarray(x) >= lo) & (np.asarray(x) <= hi)


@pytest.mark.parametrize("ok, expected", [
    (band(0.05, 0.17), [(0.05, 0.17)]),                      # does not contain 0
    (band(5.0, 6.0), []),                                    # empty
    (band(-9.0, 0.3), [(-1.0, 0.3)]),                        # one-sided: reaches the scan's end
    (lambda x: band(-0.5, -0.2)(x) | band(0.1, 0.4)(x), [(-0.5, -0.2), (0.1, 0.4)]),
])
def test_start_set_finds_the_set_as_it_is(ok, expected):
    s = start_set(ok, -1.0, 1.0, 201, 1e-6)
    assert (len(s.intervals), all(abs(a - c) <= 1e-6 and abs(b - d) <= 1e-6
                                  for (a, b), (c, d) in zip(s.intervals, expected)),
            s.accurate) == (len(expected), True, True)


def test_every_edge_is_bisected_in_the_same_predicate_calls():
    """Four edges, each to 1e-6 from a scan step of 0.01: one scan call, the joint bisection
    (16 points per edge per call: 0.01 / 17^k <= 1e-6 needs k = 4), one re-check call;
    edge by edge it would be 4 x 5 calls of 8 points."""
    calls = []
    two = lambda x: (calls.append(len(x)), band(-0.5, -0.2)(x) | band(0.1, 0.4)(x))[1]
    s = start_set(two, -1.0, 1.0, 201, 1e-6)
    assert (len(calls), max(calls[1:]) <= 64, s.accurate,
            [abs(a - c) <= 1e-6 and abs(b - d) <= 1e-6 for (a, b), (c, d) in
             zip(s.intervals, [(-0.5, -0.2), (0.1, 0.4)])]) == (6, True, True, [True, True])


def test_a_band_narrower_than_the_scan_step_is_found_where_another_method_points():
    """A 0.004-wide band between two grid points: the grid alone misses it; probing its
    middle (as the actuator finding probes the certified band's) finds it, edges to tol."""
    narrow = band(0.0231, 0.0271)
    missed = start_set(narrow, -1.0, 1.0, 101, 1e-6)
    found = start_set(narrow, -1.0, 1.0, 101, 1e-6, include=[0.025])
    (a, b), = found.intervals
    assert (missed.empty, abs(a - 0.0231) <= 1e-6, abs(b - 0.0271) <= 1e-6, found.accurate,
            "also probed 0.025" in found.notes[-1]) == (True, True, True, True, True)


def test_the_simulated_actuator_set_holds_the_certified_band_of_a_repeated_root_design():
    """repeated_root.toml: the certified |u| <= 20 deg band is about 0.012 m wide, under the
    0.02 m scan step; the simulated set must still contain it."""
    rec = run(get("finding-actuator-limit"), Context(load(AUDITS / "repeated_root.toml")))
    (c0, c1), = rec.recomputed["level_starts_within_limit_certified_m"]
    assert any(a <= c0 and c1 <= b for a, b in rec.recomputed["level_starts_within_limit_simulated_m"])


def test_a_wrong_predicate_changes_the_set():
    right = start_set(band(0.05, 0.17), -1.0, 1.0, 201, 1e-6)
    wrong = start_set(band(0.05, 0.27), -1.0, 1.0, 201, 1e-6)
    assert words(right) != words(wrong)


def test_a_finer_step_that_moves_an_edge_fails_the_step_check():
    s = start_set(band(0.05, 0.17), -1.0, 1.0, 201, 1e-6, fine=band(0.05, 0.19))
    assert (s.step_verified, s.accurate, s.step_shift > s.step_tol) == (False, False, True)


def test_the_nearest_start_outside_is_zero_when_zero_fails():
    assert outside_start(start_set(band(0.05, 0.17), -1.0, 1.0, 201, 1e-6)) == 0.0


def test_the_nearest_start_outside_lies_beyond_the_nearer_edge():
    s = start_set(band(-0.19, 0.23), -1.0, 1.0, 201, 1e-6)
    x = outside_start(s)
    assert (x < -0.19, s.contains(x), num(x, against=s.intervals[0][0]) != num(s.intervals[0][0], against=x)) \
        == (True, False, True)


def _linear(params):
    a = np.array(companion(list(params.controller.gains)).evalf(), dtype=float)
    p = params
    return a, p.controller.sigma, p.reference.amplitude, p.reference.frequency, abs(p.model.depth_coef)


@pytest.mark.parametrize("params, contains_zero", [(paper(), True), (FAST, False)])
def test_the_linear_set_matches_its_closed_form(params, contains_zero):
    s = linear_start_set(*_linear(params))
    lo, hi = linear_interval(*_linear(params))
    (a, b), = s.intervals
    assert (abs(a - lo) <= 1e-5, abs(b - hi) <= 1e-5, s.contains(0.0)) == (True, True, contains_zero)


def test_a_non_hurwitz_linear_loop_keeps_no_level_start():
    bad = paper().replace({"controller": {"gains": [2.0, 0.5, 1.0]}})
    assert (linear_start_set(*_linear(bad)).empty, linear_interval(*_linear(bad))) == (True, None)


@pytest.mark.parametrize("params, phrase", [(paper(), "[−0.19"), (FAST, "is not in it")])
def test_no_small_pitch_prints_the_set_of_the_parameters(params, phrase):
    record = run(get("no-small-pitch"), Context(params))
    assert (phrase in record.finding, "[0, 0]" in record.finding) == (True, False)


@pytest.fixture(scope="module")
def fast_ctx():
    return Context(FAST)


def test_the_kernel_set_for_a_fast_reference_excludes_zero(fast_ctx):
    s = level_starts(fast_ctx).starts
    assert (s.contains(0.0), s.empty, s.intervals[0][0] > 0.0, s.accurate) == (False, False, True, True)


def test_one_boundary_is_computed_once_and_cited_by_every_record(fast_ctx):
    assert simulated(fast_ctx, FAST.controller.sigma) is level_starts(fast_ctx).starts


def test_an_invariant_ellipsoid_without_level_starts_is_not_infeasible():
    r = certified_region(FAST)
    assert (r.verified, r.contains_level_starts, r.start, r.level_search) == \
        (True, False, "reference", "infeasible")


def test_a_certificate_through_the_reference_is_repaired_on_its_own_line(monkeypatch):
    """When rounding breaks the ellipsoid found through the reference, the margin re-solve
    must be the same SDP (the line through e_bar = 0), not the level-start line's, which
    had no solution: the repair then verifies a set through the reference."""
    from dataclasses import replace
    from analysis.certify import region as R
    real, broken = R._rounded_region, []

    def first_breaks(problem, point, solves, sigma, start):
        found = real(problem, point, solves, sigma, start)
        if start == "reference" and found.verified and not broken:
            broken.append(found)
            return replace(found, status="inconclusive", reason="rounding broke it (test)")
        return found
    monkeypatch.setattr(R, "_rounded_region", first_breaks)
    r = certified_region(FAST)
    assert (len(broken), r.verified, r.start, r.level_search) == (1, True, "reference", "infeasible")


def test_a_start_on_the_reference_flips_the_actuator_finding():
    # from (0.1, 0, 0) the paper's Fig. 5 run asks u(0) = 324 deg (refuted on the defaults);
    # started on the reference (e_bar(0) ~ 0) the loop's demand is a few degrees: the verdict
    # follows the trajectory, not an estimate from the gains
    params = paper().replace({"simulation": {"initial_state": [0.0, -0.065, 0.0], "mc_size": 100}})
    record = run(get("finding-actuator-limit"), Context(params))
    assert (record.status.value, record.recomputed["fig5_peak_deg"] <= 20.0,
            "<= +-20 deg" in record.finding) == ("conditional", True, True)


def test_the_oracle_shares_no_code_with_the_suite():
    import ast
    from pathlib import Path
    tree = ast.parse((Path(__file__).parents[1] / "oracle" / "brute.py").read_text())
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    names += [n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert [m for m in names if m.split(".")[0] in ("analysis", "claims", "reproduce")] == []
