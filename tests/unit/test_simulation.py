"""The batch integrator: accuracy against DOP853, order, domain exits, derived quantities."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analysis.simulation import disturbances as D
from analysis.simulation import measures as C
from analysis.simulation import core as S
from analysis.simulation import scenarios as SC
from analysis.symbolic.constants import vehicle_constants
from analysis.params import ParameterError, paper

P = paper()
T_SHORT = 30.0  # covers the transient (slowest closed-loop pole ~1/s at sigma = 0.1) and beyond

CASES = {  # the default step for moderate starts; a violent start (e_bar2(0) = -0.15) needs
    # the Monte Carlo's near-box step 0.005 s (at 0.01 s its e_bar error is 3.5e-6)
    "paper": dict(),
    "sinusoid-sum": dict(disturbance=D.sinusoids([[0.2, -0.2, 0.1]], [[0.3, 2.0, 4.5]],
                                                 [[0.0, 1.0, 2.0]])),
    "sigma-0.2-pitched": dict(sigma=0.2, x0=[0.05, 0.4, -0.5]),
    "steep-pitch": dict(x0=[0.0, 1.2, 0.0], dt=0.005),
}


def _batch(name):
    case = CASES[name]
    every = int(round(0.1 / case.get("dt", S.DEFAULT_DT)))
    return S.batch(P, t_final=T_SHORT, save_every=every, **case)


@pytest.mark.parametrize("name", CASES)
def test_ebar_agrees_with_dop853_within_state_tol(name):
    b = _batch(name)
    tr = S.simulate(b)
    ref = S.reference_solution(b, 0)
    ref_tr = dataclasses.replace(tr, x=ref[None])
    assert np.abs(tr.ebar() - ref_tr.ebar()).max() <= C.STATE_TOL


@pytest.mark.parametrize("name", CASES)
def test_depth_agrees_with_dop853_to_1e_6(name):
    b = _batch(name)
    assert np.abs(S.simulate(b).x[0, :, 0] - S.reference_solution(b, 0)[:, 0]).max() <= 1e-6


ORDER_CASES = [  # (method, steps, allowed deviation of the fitted order)
    # RK4 over 0.04 .. 0.01 s is asymptotic (|lambda| dt <= 0.5): within 0.3 of 4;
    # DOP853's weights over 0.1 .. 0.025 s: errors fall to ~1e-12, near the reference's
    # own accuracy, and the first step is pre-asymptotic: within 1 of 8
    ("rk4", [0.04, 0.02, 0.01], 0.3),
    ("dop853", [0.1, 0.05, 0.025], 1.0),
]


@pytest.mark.parametrize("method,steps,slack", ORDER_CASES, ids=[c[0] for c in ORDER_CASES])
def test_error_shrinks_at_the_theoretical_order(method, steps, slack):
    errors = []
    for dt in steps:
        b = S.batch(P, t_final=10.0, dt=dt, save_every=int(round(0.1 / dt)), method=method)
        ref = S.reference_solution(b, 0, rtol=1e-13, atol=1e-13)
        errors.append(np.abs(S.simulate(b).x[0] - ref).max())
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(slope - S.ORDERS[method]) <= slack


def test_dop853_weights_agree_with_solve_ivp():
    b = S.batch(P, t_final=T_SHORT, dt=0.05, save_every=2, method="dop853")
    tr = S.simulate(b)
    ref = dataclasses.replace(tr, x=S.reference_solution(b, 0)[None])
    assert np.abs(tr.ebar() - ref.ebar()).max() <= C.STATE_TOL


EXITS = [  # (id, x0, u_max, expected reason, exits at t = 0)
    ("singular-start", [0.0, np.pi / 2, 0.0], 1e6, "pitch_singular", True),
    ("large-depth-error", [1.0, 0.0, 0.0], 1e6, "pitch_singular", False),
    ("control-bound", [0.1, 0.0, 0.0], 1.0, "control_bound", True),
    ("overflow", [0.0, 0.0, 1e160], np.inf, "nonfinite", True),
    ("overflow-in-step", [0.0, 0.0, 1e100], np.inf, "nonfinite", True),
]


def _exit_run(x0, u_max):
    return S.simulate(dataclasses.replace(S.batch(P, x0=x0, t_final=5.0), u_max=u_max))


@pytest.mark.parametrize("x0,u_max,reason,at_zero", [e[1:] for e in EXITS], ids=[e[0] for e in EXITS])
def test_exit_reason(x0, u_max, reason, at_zero):
    assert _exit_run(x0, u_max).exit(0).reason == reason


@pytest.mark.parametrize("x0,u_max,reason,at_zero", [e[1:] for e in EXITS], ids=[e[0] for e in EXITS])
def test_exit_time(x0, u_max, reason, at_zero):
    assert (_exit_run(x0, u_max).exit(0).time == 0.0) == at_zero


@pytest.mark.parametrize("x0,u_max,reason,at_zero", [e[1:] for e in EXITS], ids=[e[0] for e in EXITS])
def test_no_nan_or_inf_in_any_output(x0, u_max, reason, at_zero):
    tr = _exit_run(x0, u_max)
    arrays = (tr.x, tr.u, tr.theta, tr.t_exit, tr.x_exit, tr.integrals, tr.monitors)
    assert all(np.isfinite(a).all() for a in arrays)


def test_exit_state_is_the_last_valid_sample():
    tr = _exit_run([1.0, 0.0, 0.0], 1e6)
    last = np.nonzero(tr.valid[0])[0][-1]
    assert np.array_equal(tr.x[0, last], tr.x_exit[0]) and tr.times[last] == tr.t_exit[0]


def test_dVdt_matches_the_closed_form_of_38():
    # along (21) alone, dV/dt = delta (-||e_bar||^2 + 2 theta Phi_xi^T P e_bar) exactly (38), with
    # Phi_xi = (0, 0, -c sigma^3 cos x2) (22d); only rounding separates the two evaluations
    tr = S.simulate(S.batch(P, t_final=T_SHORT))
    vc = vehicle_constants(P)
    Pm, delta, s, c = np.array(vc.P.evalf(), float), vc.delta, P.controller.sigma, P.model.depth_coef
    _, vdot = tr.lyapunov(Pm, delta)
    eb = tr.ebar()[0]
    phi = np.zeros_like(eb)
    phi[:, 2] = -c * s**3 * np.cos(tr.x[0, :, 1])
    closed = delta * (-np.sum(eb**2, axis=1) + 2 * tr.theta[0] * np.einsum("si,ij,sj->s", phi, Pm, eb))
    assert np.abs(vdot[0] - closed).max() <= 1e-9 * np.abs(closed).max()


def test_dVdt_integrates_to_the_change_of_V():
    # trapezoid rule over dt on t in [5, 30] s: its error is at most T dt^2/12 max|d2V/dt2|,
    # with d2V/dt2 estimated by differencing dV/dt (factor 2 for that estimate's own error)
    tr = S.simulate(S.batch(P, t_final=T_SHORT))
    v, vdot = tr.lyapunov(np.array(vehicle_constants(P).P.evalf(), float), 2.0)
    m = tr.times >= 5.0
    t, vd = tr.times[m], vdot[0, m]
    integral = np.cumsum(0.5 * (vd[1:] + vd[:-1]) * np.diff(t))
    dt = t[1] - t[0]
    quad = 2 * (t[-1] - t[0]) * dt**2 / 12 * np.abs(np.gradient(vd, dt)).max()
    assert np.abs(integral - (v[0, m][1:] - v[0, m][0])).max() <= quad


def test_restart_at_t0_continues_the_run():
    # [0, 10] then a restart from its end state at t0 = 10 equals one run over [0, 20]; only
    # the exact re-evaluation of the rotated trigonometry (every RESYNC steps) differs: rounding
    whole = S.simulate(S.batch(P, t_final=20.0, save_every=100))
    first = S.simulate(S.batch(P, t_final=10.0, save_every=100))
    second = S.simulate(dataclasses.replace(
        S.batch(P, x0=first.x[0, -1], t_final=10.0, save_every=100), t0=10.0))
    assert np.abs(second.x[0] - whole.x[0, 10:]).max() <= 1e-12


def test_saved_theta_is_the_disturbance():
    rng = np.random.default_rng(0)
    d = D.random_mix(rng, 8, 0.5, T_SHORT, S.DEFAULT_DT)
    tr = S.simulate(S.batch(P, x0=np.zeros((8, 3)), disturbance=d, t_final=T_SHORT))
    assert np.abs(tr.theta - d(tr.times)).max() <= 1e-12


def test_random_mix_respects_its_declared_bound():
    rng = np.random.default_rng(1)
    d = D.random_mix(rng, 40, 0.5, 100.0, S.DEFAULT_DT)
    t = np.linspace(0.0, 100.0, 20001)
    assert np.abs(d(t)).max() <= 0.5 and d.declared_bound.max() <= 0.5 + 1e-12


def test_constant_lookup_term_matches_dop853_with_the_same_term():
    # table == u_c everywhere, switched on at t = 0 (radius huge): the loop is (21) + u_c
    u_c = 0.01
    table = S.LookupTable(np.array([-1.0, 1.0]), np.array([-1.0, 1.0]), np.full((2, 2), u_c))
    b = S.batch(P, t_final=10.0, lookup=table, switch_radius=1e9)
    base = S.closed_loop_rhs(b, 0)
    k = P.model.input_gain
    from scipy.integrate import solve_ivp
    ref = solve_ivp(lambda t, x: np.add(base(t, x), [0.0, 0.0, k * u_c]), (0, 10.0), b.x0[0],
                    method="DOP853", rtol=1e-12, atol=1e-12, t_eval=np.arange(1001) * 0.01).y.T
    tr = S.simulate(b)
    assert np.abs(tr.ebar() - dataclasses.replace(tr, x=ref[None]).ebar()).max() <= C.STATE_TOL


def test_lookup_never_switched_on_changes_nothing():
    table = S.LookupTable(np.array([-1.0, 1.0]), np.array([-1.0, 1.0]), np.ones((2, 2)))
    plain = S.simulate(S.batch(P, t_final=10.0))
    off = S.simulate(S.batch(P, t_final=10.0, lookup=table, switch_radius=-1.0))
    assert np.array_equal(plain.x, off.x)


def test_switch_time_is_the_first_entry_into_the_ball():
    radius = 0.05
    tr = S.simulate(S.batch(P, t_final=10.0, switch_radius=radius))
    assert tr.monitor("switch_time")[0] == C.entry_time(tr, radius)[0]


def test_suite_constants_match_vehicle_constants():
    k = C.constants(P, [P.controller.sigma], P.disturbance.bound)
    vc = vehicle_constants(P)
    got = (k.N2[0], k.omega1[0], k.omega2[0], k.r[0])
    assert np.allclose(got, (vc.N2, vc.omega1, vc.omega2, vc.r), rtol=1e-12)


BAD_BATCHES = [  # (id, change to the default batch's fields)
    ("x0-shape", dict(x0=np.zeros((1, 2)))),
    ("x0-nan", dict(x0=np.array([[np.nan, 0.0, 0.0]]))),
    ("sigma-nonpositive", dict(ctrl=np.array([[1.5, 1.5, 1.5, 0.0]]))),
    ("steps-not-integer", dict(t_final=1.005, dt=0.01)),
    ("save-every-not-dividing", dict(save_every=7)),
    ("envelope-shape", dict(envelopes=np.zeros((1, 1, 3)))),
    ("disturbance-size", dict(disturbance=D.of_params(P, 2))),
    ("zero-input-gain", dict(model=np.array([[1.54, 3.495, 3.495, 0.0]]))),
    ("unknown-method", dict(method="euler")),
]


@pytest.mark.parametrize("change", [c for _, c in BAD_BATCHES], ids=[i for i, _ in BAD_BATCHES])
def test_bad_batch_is_rejected(change):
    with pytest.raises(ParameterError):
        dataclasses.replace(S.batch(P), **change)


@pytest.mark.parametrize("grid_e,values", [
    (np.array([1.0, -1.0]), np.zeros((2, 2))),
    (np.array([-1.0, 1.0]), np.zeros((3, 2))),
    (np.array([-1.0, 1.0]), np.full((2, 2), np.inf)),
], ids=["decreasing-grid", "values-shape", "values-inf"])
def test_bad_lookup_table_is_rejected(grid_e, values):
    with pytest.raises(ParameterError):
        S.LookupTable(grid_e, np.array([-1.0, 1.0]), values)


def _starts(violent: int, mild: int) -> np.ndarray:
    """Wide-box starts (steep pitch, fast pitch rate: most leave the domain, their
    ||e_bar(0)|| the largest) and a few near the reference (all complete)."""
    rng = np.random.default_rng(0)
    sign = lambda n: rng.choice([-1.0, 1.0], n)  # noqa: E731
    return np.vstack([np.column_stack([rng.uniform(-0.6, 0.6, violent), sign(violent) * rng.uniform(1.2, 1.5, violent),
                                       sign(violent) * rng.uniform(10.0, 15.0, violent)]),
                      np.column_stack([rng.uniform(-0.05, 0.05, mild), rng.uniform(-0.1, 0.1, mild),
                                       rng.uniform(-0.2, 0.2, mild)])])


def test_the_accuracy_estimate_covers_every_completed_start():
    """scenarios.accuracy against the same Richardson difference taken here over every start
    of the batch that completes at both steps (no selection, no early-exit filter): the
    same runs and the same estimate. A selection by the largest ||e_bar(0)|| would leave
    out the starts near the reference, which complete."""
    b = S.batch(P, x0=_starts(150, 40), t_final=30.0, dt=0.001, save_every=30000)
    est, used = SC.accuracy(b)
    none = dict(envelopes=np.zeros((b.size, 0, 4)), lyapunov=np.zeros((b.size, 0, S.N_LY)),
                monitor_every=None)
    coarse = S.simulate(b.take(np.arange(b.size), t_final=20.0, save_every=100, **none))
    fine = S.simulate(b.take(np.arange(b.size), t_final=20.0, dt=0.0005, save_every=200, **none))
    both = coarse.completed & fine.completed
    expected = 16 / 15 * np.abs(coarse.ebar()[both] - fine.ebar()[both]).max()
    assert (used, est, bool(both[150:].all())) == (int(both.sum()), pytest.approx(expected, rel=1e-12), True)


def test_a_part_without_an_estimate_is_accurate_only_if_none_of_its_runs_completed():
    from types import SimpleNamespace
    from claims.dynamic._sim_common import MonteCarlo
    acc = {"near": {"estimate": 2e-7, "dt": 0.005}, "wide": {"estimate": None, "dt": 0.001}}
    part = np.array(["near", "near", "wide", "wide"])

    def mc(completed):
        return MonteCarlo(SimpleNamespace(completed=np.array(completed)), part, acc, np.array([], int), None)
    assert (mc([True, True, False, False]).accurate, mc([True, True, True, False]).accurate,
            mc([True, True, True, False]).unchecked) == (True, False, ["wide"])


def test_monte_carlo_starts_lie_in_the_pitch_domain():
    # every start lies in the domain the parameters declare, |x2| <= pitch_max: the boxes are
    # cut to the domain, and on the defaults (1.5 rad < pitch_max) they are MC_PARTS itself
    p = paper()
    assert SC.mc_parts(p) == SC.MC_PARTS
    narrow = p.replace({"domain": {"pitch_max": 0.2}})
    assert all(box[1] == (-0.2, 0.2) for _, box, *_ in SC.mc_parts(narrow))
    x0 = np.concatenate([b.x0 for _, b in SC.montecarlo_batches(narrow, size=50, chunk=25)])
    assert len(x0) == 50 and np.abs(x0[:, 1]).max() <= 0.2 and np.abs(x0[:, 1]).max() > 0.15


def test_packing_the_early_exits_changes_no_number():
    # scenarios.simulate_packed reorders the kernel's chunks only: every output of every
    # trajectory equals S.simulate's, bit for bit, in the batch's order; the wide box's
    # starts (most leave the domain within a second) with envelopes, Lyapunov rows and
    # measurement noise (its key comes from the start, not the row)
    rng = np.random.default_rng(7)
    x0 = SC.initial_states(rng, 3 * S.LANES + 5, SC.WIDE_BOX, P)
    b = SC.with_envelopes(S.batch(P, x0=x0, t_final=6.0, dt=0.002, save_every=500,
                                  monitor_every=50, noise_std=[1e-3, 1e-4, 1e-4]),
                          [C.constants(P, np.full(len(x0), 0.1), P.disturbance.bound)])
    plain, packed = S.simulate(b), SC.simulate_packed(b, probe=1.0)
    assert S.LANES <= (~plain.completed).sum() < b.size   # a chunk of exits, and runs that complete
    assert packed.batch is b
    for f in ("x", "u", "theta", "valid", "reason", "t_exit", "x_exit", "integrals", "monitors",
              "envelope_ratio", "u_applied", "lyapunov_monitors"):
        assert np.array_equal(getattr(plain, f), getattr(packed, f), equal_nan=True), f
