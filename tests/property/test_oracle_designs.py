"""The suite's level-start sets, u(0) and peak |u| against the independent oracle.

tests/oracle/brute.py integrates (61) under (21) with solve_ivp (DOP853) from the paper's
equations and shares no code with the suite. On designs Hypothesis draws (strategies
`oracle_designs`: Hurwitz and not, repeated and near-boundary roots, sigma, disturbance,
reference, input gain, delta) the suite must agree with it:
- u(0) of the Fig. 5 run exactly (to rounding), its peak |u| within PEAK_RTOL (the kernel
  samples |u| at its step ends, the oracle on a 1 ms grid), the same domain exit;
- which Monte-Carlo starts lie in a drawn pitch domain and which runs pass it (the bound
  claims' count), away from the edge;
- the tracked level-start set within its stated scan resolution: each interval's middle
  tracks, one resolution beyond each edge does not, and the oracle's own brute-force scan
  agrees at every point farther than one resolution from an edge.
Kept examples: the classes the suite once got wrong (a fast reference, where 0 fails and a
band of positive errors tracks; a critically damped (s + a)^3; a non-Hurwitz design).
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from analysis.params import paper
from analysis.simulation import core as S
from analysis.simulation import scenarios as SC
from analysis.simulation.level_starts import level_start_set
from claims import Context
from claims.dynamic._sim_common import past_pitch
from claims.dynamic.sim_global_findings import demand
from tests.oracle.brute import Loop, brute_scan, level_tracks, simulate
from tests.property.strategies import oracle_designs

SPAN, POINTS = 1.0, 41          # scan of the test: resolution 0.05 m (the claims use 0.02 m)
BRUTE = 5                       # oracle brute-force points per design
PEAK_RTOL = 0.02                # step-end sampling at dt = 0.01 s against a 1 ms grid
FAST_REFERENCE = {"reference": {"frequency": 1.0}, "simulation": {"t_final": 20.0}}
REPEATED = {"controller": {"gains": [1.0, 3.0, 3.0]}, "simulation": {"t_final": 20.0}}
NOT_HURWITZ = {"controller": {"gains": [2.0, 0.5, 1.0]}, "simulation": {"t_final": 20.0}}


@settings(max_examples=3, deadline=None)
@example(FAST_REFERENCE)
@example(NOT_HURWITZ)
@given(oracle_designs())
def test_u0_peak_and_exit_agree_with_the_oracle(design):
    d = demand(Context(paper().replace(design)))
    loop = Loop.of(design)
    run = simulate(loop, loop.x0, loop.t_final)
    assert abs(math.degrees(run.u0) - d["u0_deg"]) <= 1e-9 * max(1.0, abs(d["u0_deg"]))
    assert d["completed"] == run.completed
    if run.completed:
        assert abs(math.degrees(run.peak_abs_u) - d["peak_deg"]) <= PEAK_RTOL * math.degrees(run.peak_abs_u)
    else:
        assert abs(d["t_exit"] - run.t_end) <= 2 * d["dt_s"]


@settings(max_examples=1, deadline=None)
@given(oracle_designs(), st.sampled_from([0.05, 0.1, 0.2]))
def test_the_runs_that_pass_the_pitch_domain_agree_with_the_oracle(design, pitch_max):
    design = {**design, "domain": {"pitch_max": pitch_max}}
    p, loop = paper().replace(design), Loop.of(design)
    x0 = np.concatenate([b.x0 for _, b in SC.montecarlo_batches(p, size=5, chunk=5)])
    assert np.abs(x0[:, 1]).max() <= pitch_max          # every start inside the domain
    tr = S.simulate(S.batch(p, x0=x0, t_final=loop.t_final, dt=0.005, save_every=4000))
    s = SimpleNamespace(max_x2=tr.monitor("max_abs_x2"), completed=tr.completed)   # what past_pitch reads
    beyond, clause = past_pitch(s, s.completed, pitch_max)
    assert (f"; {int(beyond.sum())} of them pass" in clause) == bool(beyond.any())
    compared = 0
    for k, x in enumerate(x0):
        run = simulate(loop, x, loop.t_final, peak=False)
        if run.completed == bool(s.completed[k]) and abs(run.max_abs_x2 - pitch_max) > 1e-3:
            compared += 1                                # away from the edge: step-end samples
            assert bool(beyond[k]) == (run.completed and run.max_abs_x2 > pitch_max)
    assert compared >= 3


def _far_from_edges(x, starts, res):
    return all(abs(x - e) > res for iv in starts.intervals for e in iv
               if starts.lo < e < starts.hi)


@settings(max_examples=1, deadline=None)
@example(FAST_REFERENCE)
@example(REPEATED)
@given(oracle_designs())
def test_the_tracked_level_starts_agree_with_the_oracle(design):
    found = level_start_set(paper().replace(design), span=SPAN, points=POINTS).starts
    loop = Loop.of(design)
    res = found.resolution
    for a, b in found.intervals:
        assert level_tracks(loop, 0.5 * (a + b))
        for beyond in (a - res, b + res):
            if found.lo <= beyond <= found.hi and not found.contains(beyond):
                assert not level_tracks(loop, beyond), (a, b, beyond)
    xs, ok = brute_scan(loop, found.lo + res / 3, found.hi - res / 3, BRUTE)
    for x, tracks in zip(xs, ok):
        if _far_from_edges(x, found, res):
            assert tracks == found.contains(x), (x, found.intervals)


def test_the_fast_reference_tracks_a_band_that_does_not_contain_zero():
    found = level_start_set(paper().replace(FAST_REFERENCE), span=SPAN, points=POINTS).starts
    loop = Loop.of(FAST_REFERENCE)
    assert (found.contains(0.0), level_tracks(loop, 0.0), len(found.intervals),
            found.intervals[0][0] > 0) == (False, False, 1, True)
