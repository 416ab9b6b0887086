"""Batch RK4 kernel against a per-trajectory solve_ivp loop, at matched accuracy.

One run: B trajectories over 100 s (starts in the Monte Carlo's near box, the paper's
d_q = 0.5 sin t, sigma = 0.1). Each method is set to the cheapest setting whose max
|x1 - x1_ref| on a check sample is <= 1e-6 (x1_ref: DOP853 at rtol = atol = 1e-12):
the kernel's step from STEPS for each method (RK4; DOP853's 8th-order weights at a
fixed step), solve_ivp's (DOP853, rtol, atol = rtol/100) from RTOLS.
The kernel runs the whole batch; the solve_ivp loop runs LOOP trajectories of the same
batch (its time per trajectory does not depend on the batch). Prints the time per
trajectory of each and the ratio (target >= 1000 on 2 cores).
Run: python benchmarks/bench_simulation.py [batch] [loop]
"""
from __future__ import annotations

import sys
import time

import numba
import numpy as np
from scipy.integrate import solve_ivp

from analysis import sim_scenarios as SC
from analysis import simulation as S
from analysis.params import paper

STEPS = {  # candidate fixed steps per method, largest first; 1/dt integer: samples each second
    "rk4": (0.02, 0.015625, 0.0125, 0.01, 0.008),
    "dop853": (0.25, 0.2, 0.125, 0.1, 0.0625, 0.05),
}
RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
TARGET = 1e-6   # matched accuracy: max |dx1| [m]
CHECK = 5       # trajectories of the accuracy check


def _ivp(b, i, rtol, atol, times):
    sol = solve_ivp(S.closed_loop_rhs(b, i), (0.0, b.t_final), b.x0[i], method="DOP853",
                    t_eval=times, rtol=rtol, atol=atol)
    return sol.y[0]


def main(batch: int = 10_000, loop: int = 20) -> float:
    p = paper()
    x0 = SC.initial_states(np.random.default_rng(0), batch, SC.NEAR_BOX, p)
    times = np.arange(101.0)
    probe = S.batch(p, x0=x0[:CHECK], save_every=100)
    ref = np.array([_ivp(probe, i, 1e-12, 1e-12, times) for i in range(CHECK)])

    chosen = {}
    for method, steps in STEPS.items():
        for dt in steps:
            b = S.batch(p, x0=x0[:CHECK], dt=dt, save_every=int(round(1.0 / dt)), method=method)
            err = np.abs(S.simulate(b).x[:, :, 0] - ref).max()
            if err <= TARGET:
                chosen[method] = (dt, err)
                break
    for rtol in RTOLS:
        err = np.abs(np.array([_ivp(probe, i, rtol, rtol / 100, times) for i in range(CHECK)])
                     - ref).max()
        if err <= TARGET:
            break
    ivp_rtol, ivp_err = rtol, err

    kernel = {}
    for method, (dt, _) in chosen.items():
        full = S.batch(p, x0=x0, dt=dt, save_every=int(round(1.0 / dt)), method=method)
        S.simulate(full.take(np.arange(2)))  # load the compiled kernel outside the timing
        start = time.perf_counter()
        S.simulate(full)
        kernel[method] = (time.perf_counter() - start) / batch
    start = time.perf_counter()
    for i in range(loop):
        _ivp(full, i, ivp_rtol, ivp_rtol / 100, times)
    ivp = (time.perf_counter() - start) / loop

    print(f"threads: {numba.get_num_threads()}; batch {batch} x 100 s; matched max |dx1| <= {TARGET}")
    for method, (dt, err) in chosen.items():
        print(f"kernel {method:7s} dt = {dt:<9g} check error {err:.2e}   "
              f"{kernel[method] * 1e6:10.1f} us/trajectory   ratio {ivp / kernel[method]:7.0f}x")
    print(f"solve_ivp      rtol = {ivp_rtol:<7g} check error {ivp_err:.2e}   {ivp * 1e6:10.1f} "
          f"us/trajectory (loop of {loop})")
    best = min(kernel.values())
    print(f"best ratio: {ivp / best:.0f}x (target 1000x)")
    return ivp / best


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
