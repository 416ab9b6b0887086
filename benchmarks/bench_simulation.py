"""The batch kernel against a per-trajectory solve_ivp loop, at matched accuracy.

One run: B trajectories over 100 s (starts in the Monte Carlo's near box, the paper's
d_q = 0.5 sin t, sigma = 0.1). Each method gets the cheapest setting whose max
|x1 - x1_ref| (1-s samples) on a check sample, the CHECK most violent starts plus CHECK
others, is <= 1e-6 (x1_ref: DOP853 at rtol = atol = 1e-12):
- kernel, RK4 and DOP853's 8th-order weights at a fixed step from STEPS;
- kernel, DOP853 weights with a step schedule: the fixed step on [0, T1], then restarts
  (Batch.t0) from the states at each switch time with a larger step, built greedily: at
  each switch time in SWITCHES the largest step from STEPS that still passes the check -- the violent transient sets the small step, the forced
  response after it does not need it (the fast closed-loop poles, |lambda| ~ 11/s at
  sigma = 0.1, bound every explicit step near DOP853's stability limit);
- solve_ivp (DOP853, adaptive), rtol from RTOLS, atol = rtol/100, scalar Python RHS
  (simulation.closed_loop_rhs), over the first LOOP trajectories of the same batch.
Prints the time per trajectory of each and the ratios (target >= 1000 on 2 cores).
Run: python benchmarks/bench_simulation.py [batch] [loop]
"""
from __future__ import annotations

import dataclasses
import sys
import time

import numba
import numpy as np
from scipy.integrate import solve_ivp

from analysis.simulation import scenarios as SC
from analysis.simulation import core as S
from analysis.simulation.measures import initial_ebar
from analysis.params import paper

STEPS = {  # candidate fixed steps per method, largest first; 1/dt integer: samples each second
    "rk4": (0.02, 0.015625, 0.0125, 0.01, 0.008, 0.00625, 0.005, 0.004),
    "dop853": (0.5, 0.25, 0.2, 0.125, 0.1, 0.0625, 0.05, 0.04, 0.03125, 0.025, 0.02),
}
SWITCHES = (1.0, 2.0, 5.0, 10.0, 20.0)  # step schedule: restart times after which a larger step may do
RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
TARGET = 1e-6   # matched accuracy: max |dx1| [m]
REPEATS = 3     # timings: least of this many runs, for the kernel and the loop alike
CHECK = 5       # accuracy check: the CHECK most violent starts (largest ||e_bar(0)||) + CHECK random


def _ivp(b, i, rtol, atol, times):
    sol = solve_ivp(S.closed_loop_rhs(b, i), (0.0, b.t_final), b.x0[i], method="DOP853",
                    t_eval=times, rtol=rtol, atol=atol)
    return sol.y[0]


def main(batch: int = 10_000, loop: int = 20) -> float:
    p = paper()
    x0 = SC.initial_states(np.random.default_rng(0), batch, SC.NEAR_BOX, p)
    times = np.arange(101.0)
    violent = np.argsort(-np.linalg.norm(initial_ebar(S.batch(p, x0=x0)), axis=1))[:CHECK]
    sample = x0[np.concatenate([violent, np.arange(CHECK)])]
    probe = S.batch(p, x0=sample, save_every=100)
    ref = np.array([_ivp(probe, i, 1e-12, 1e-12, times) for i in range(len(sample))])

    def run(method, dt, x, t0=0.0, t_final=100.0):
        b = S.batch(p, x0=x, dt=dt, save_every=int(round(1.0 / dt)), method=method,
                    t_final=t_final)
        return S.simulate(dataclasses.replace(b, t0=t0))

    def scheduled(stages, x):
        """stages: ((t_start, dt), ...) from t = 0; x1 at the 1-s samples over [0, 100]."""
        ends = [t for t, _ in stages[1:]] + [100.0]
        parts = []
        for (start, dt), end in zip(stages, ends):
            tr = run("dop853", dt, x, start, end - start)
            x = tr.x[:, -1]
            parts.append(tr.x[:, :, 0] if end == 100.0 else tr.x[:, :-1, 0])
        return np.concatenate(parts, axis=1)


    chosen = {}
    for method, steps in STEPS.items():
        for dt in steps:
            err = np.abs(run(method, dt, sample).x[:, :, 0] - ref).max()
            if err <= TARGET:
                chosen[method] = (dt, err)
                break
    stages, schedule_err = ((0.0, chosen["dop853"][0]),), chosen["dop853"][1]
    for t in SWITCHES:
        for dt in [d for d in STEPS["dop853"] if d > stages[-1][1]]:  # largest first
            trial = stages + ((t, dt),)
            err = np.abs(scheduled(trial, sample) - ref).max()
            if err <= TARGET:
                stages, schedule_err = trial, err
                break
    for rtol in RTOLS:
        err = np.abs(np.array([_ivp(probe, i, rtol, rtol / 100, times) for i in range(len(sample))])
                     - ref).max()
        if err <= TARGET:
            break
    ivp_rtol, ivp_err = rtol, err

    def best_of(repeats, work, count):
        """Least time per item over `repeats` runs: the machine is shared, so the
        least-disturbed run is the fair measure; applied to both methods alike."""
        best = np.inf
        for _ in range(repeats):
            start = time.perf_counter()
            work()
            best = min(best, (time.perf_counter() - start) / count)
        return best

    run(next(iter(chosen)), 0.1, x0[:2], 0.0, 1.0)  # load the compiled kernel outside the timing
    kernel = {m: best_of(REPEATS, lambda m=m, dt=dt: run(m, dt, x0), batch)
              for m, (dt, _) in chosen.items()}
    kernel["dop853 schedule"] = best_of(REPEATS, lambda: scheduled(stages, x0), batch)
    full = S.batch(p, x0=x0, save_every=100)
    ivp = best_of(REPEATS, lambda: [_ivp(full, i, ivp_rtol, ivp_rtol / 100, times)
                                    for i in range(loop)], loop)

    print(f"threads: {numba.get_num_threads()}; batch {batch} x 100 s; matched max |dx1| <= {TARGET}")
    rows = {**{m: (f"dt = {dt:g}", err) for m, (dt, err) in chosen.items()},
            "dop853 schedule": (", ".join(f"{dt:g} from {t:g} s" for t, dt in stages), schedule_err)}
    for method, (steps, err) in rows.items():
        print(f"kernel {method:16s} {steps:44s} check error {err:.2e}  "
              f"{kernel[method] * 1e6:9.1f} us/trajectory  ratio {ivp / kernel[method]:6.0f}x")
    print(f"solve_ivp DOP853  rtol = {ivp_rtol:<38g} check error {ivp_err:.2e}  {ivp * 1e6:9.1f} "
          f"us/trajectory (loop of {loop})")
    best = min(kernel.values())
    print(f"best ratio: {ivp / best:.0f}x (target 1000x)")
    return ivp / best


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
