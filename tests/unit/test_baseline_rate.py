"""The baseline integrator's rate limit (used by reproduce design for the LQR) against the
kernel's: (21) itself through both, same scenario; and the limiter changes the run."""
import math

import numpy as np

from analysis.params import paper
from analysis.practice import baseline_sim as BS
from analysis.simulation import core as S


def _batch(rate_deg_s):
    p = paper().replace({"controller": {"gains": [1.0, 3.0, 3.0], "sigma": 0.3}})
    return S.batch(p, x0=[[0.05, 0.0, 0.0], [-0.05, 0.0, 0.0]], t_final=20.0, t_tail=10.0,
                   save_every=2000, actuator_limit=math.radians(20.0), sample_period=0.02,
                   actuator_rate=None if rate_deg_s is None else math.radians(rate_deg_s))


def test_the_rate_limited_baseline_run_agrees_with_the_kernel():
    """At 40 deg/s one start tracks and the other loses pitch, in both integrators."""
    b = _batch(40.0)
    tr = S.simulate(b)
    run = BS.simulate(b, BS.law_21(b))
    ok_kernel = tr.completed & (tr.monitor("tail_max_abs_e1") <= 0.05)
    assert ok_kernel.tolist() == run.tracks(0.05).tolist() == [True, False]
    # held over a step (baseline) vs ramped inside it (kernel): rate x dt ~ 0.007 rad apart at
    # most; where both track, the tails and RMS agree far within that
    assert np.allclose(run.tail_max_abs_e1[0], tr.monitor("tail_max_abs_e1")[0], atol=1e-3)
    assert np.allclose(run.rms_u[0], tr.monitor("rms_u")[0], atol=1e-3)


def test_the_rate_limit_changes_the_baseline_run():
    free = BS.simulate(_batch(None), BS.law_21(_batch(None)))
    slow = BS.simulate(_batch(2.0), BS.law_21(_batch(2.0)))
    assert not np.allclose(free.max_abs_x2, slow.max_abs_x2)
