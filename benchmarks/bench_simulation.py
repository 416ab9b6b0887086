"""The batch kernel against a per-trajectory solve_ivp loop at matched accuracy, and
against this machine's flop floor.

One run: B trajectories over 100 s (starts in the Monte Carlo's near box, the paper's
d_q = 0.5 sin t, sigma = 0.1). Each method gets the cheapest setting whose max
|x1 - x1_ref| (1-s samples) on a check sample, the CHECK most violent starts plus CHECK
others, is <= 1e-6 (x1_ref: DOP853 at rtol = atol = 1e-12):
- kernel, RK4 and DOP853's 8th-order weights at a fixed step from STEPS;
- kernel, DOP853 weights with a step schedule: the fixed step on [0, T1], then restarts
  (Batch.t0) from the states at each switch time with a larger step, built greedily: at
  each switch time in SWITCHES the largest step from STEPS that still passes the check
  (the violent transient sets the small step, the forced response after it does not
  need it; the fast closed-loop poles, |lambda| ~ 11/s at sigma = 0.1, bound every
  explicit step near DOP853's stability limit);
- solve_ivp (DOP853, adaptive), rtol from RTOLS, atol = rtol/100, scalar Python RHS
  (simulation.closed_loop_rhs), over the first LOOP trajectories of the same batch.

Flop floor. Achieved GFLOP/s = flops_per_step (counted from the kernel's source, per
lane and step: FMA = 2, add/sub/mul/div = 1; compares, abs, min/max and selects not
counted) x steps x trajectories / time. The floor is the time the same flops take at
this machine's measured peak: a numba loop of independent fused multiply-adds, compiled
like the kernel (same vector width, fastmath) and run on every thread (`fma_peak`).
Ratio to the floor = kernel time / floor time per busy core, both from CPU time (1 would
be every cycle an FMA pair), so other users of the shared cores do not enter it.
Timings: least of REPEATS runs (the machine is shared), the same for every method; the
ratios to the solve_ivp loop in wall time (the kernel uses every core, the loop one) and
in CPU time.
Prints the ratios (targets: >= 2000x the solve_ivp loop, <= 4x the floor).
Run: python benchmarks/bench_simulation.py [batch] [loop]
"""
from __future__ import annotations

import dataclasses
import os
import platform
import sys
import time

import numba
import numpy as np
from numba import njit, prange
from scipy.integrate import solve_ivp

from analysis.simulation import core as S
from analysis.simulation import scenarios as SC
from analysis.simulation._kernel import LANES
from analysis.simulation.measures import initial_ebar
from analysis.params import paper

STEPS = {  # candidate fixed steps per method, largest first; 1/dt integer: samples each second
    "rk4": (0.02, 0.015625, 0.0125, 0.01, 0.008, 0.00625, 0.005, 0.004),
    "dop853": (0.5, 1 / 3, 0.25, 0.2, 0.125, 0.1, 0.0625, 0.05, 0.04, 0.03125, 0.025, 0.02),
}
SWITCHES = (1.0, 2.0, 3.0, 5.0, 10.0, 20.0)  # step schedule: restart times after which a larger step may do
RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
TARGET = 1e-6   # matched accuracy: max |dx1| [m]
REPEATS = 3     # timings: least of this many runs, for every method alike
CHECK = 5       # accuracy check: the CHECK most violent starts (largest ||e_bar(0)||) + CHECK random


def flops_per_step(stages: int, nonzero_a: int, sinusoids: int = 1, envelopes: int = 0) -> int:
    """Flops per lane and step of the kernel (plain specialisation), counted from
    analysis/simulation/_kernel.py:
    step start 35 (pitch rotation by the Taylor series of the increment 29, reference 6)
    + 8 per sinusoid (rotation 6, sum 2); accepted state 55 (errors 9, ||e_bar||^2 8,
    L_f^3 h 9, v 9, u 3, monitors 4, stage-0 derivatives 8, weighted sum 5) + 6 per
    envelope; each further stage 84 (pitch 28, reference 6, (21) 30, derivatives 10,
    weighted sum 10) + 5 per sinusoid; 6 per nonzero tableau entry below the diagonal
    (stage states); step end 35 (update 10, end pitch 25)."""
    return (35 + 8 * sinusoids + 55 + 6 * envelopes + (stages - 1) * (84 + 5 * sinusoids)
            + 6 * nonzero_a + 35)


def method_flops(method: str) -> int:
    a, b, _ = S.METHODS[method]
    return flops_per_step(len(b), int(np.count_nonzero(a)))


@njit(fastmath={"contract"}, error_model="numpy", parallel=True)
def _fma_loop(reps, out):
    """Per thread: 512 values, each through a dependent chain of 16 fused multiply-adds
    per repetition; the loop over the values vectorises and out-of-order execution
    overlaps the chains of successive vectors, so the FMA units, not loads, stores or
    latency, bound it (one load and one store per 16 FMAs)."""
    for c in prange(out.shape[0]):
        a = np.empty(512)
        for i in range(512):
            a[i] = 1.0 + i * 1e-4
        for _ in range(reps):
            for i in range(512):
                x = a[i]
                for _ in range(16):  # unrolled: the chain is straight-line code
                    x = x * 0.9999999 + 1e-7
                a[i] = x
        out[c] = a.sum()


FMA_FLOPS = 2 * 16 * 512  # per thread and repetition


def fma_peak(seconds: float = 0.5) -> tuple[float, float]:
    """Measured peak of fused multiply-adds on every numba thread (best of REPEATS):
    (GFLOP/s of wall time, GFLOP/s per CPU-second, i.e. per busy core)."""
    threads = numba.get_num_threads()
    out = np.zeros(threads)
    _fma_loop(1, out)  # compile outside the timing
    reps = 1000
    while True:  # runs of about `seconds`: CPU clocks tick coarsely
        start = time.perf_counter()
        _fma_loop(reps, out)
        if time.perf_counter() - start >= 0.2 * seconds:
            break
        reps *= 4
    wall = cpu = 0.0
    for _ in range(REPEATS):
        start, start_cpu = time.perf_counter(), time.process_time()
        _fma_loop(reps, out)
        took, took_cpu = time.perf_counter() - start, time.process_time() - start_cpu
        flops = FMA_FLOPS * reps * threads / 1e9
        wall, cpu = max(wall, flops / took), max(cpu, flops / took_cpu)
    return wall, cpu


def cpu_model() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _ivp(b, i, rtol, atol, times):
    sol = solve_ivp(S.closed_loop_rhs(b, i), (0.0, b.t_final), b.x0[i], method="DOP853",
                    t_eval=times, rtol=rtol, atol=atol)
    return sol.y[0]


def main(batch: int = 10_000, loop: int = 20) -> float:
    p = paper()
    S.warmup(notify=lambda m: print(m, file=sys.stderr, flush=True))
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
        """Least wall time and least CPU time (all threads) per item over `repeats` runs:
        the machine is shared, so the least-disturbed run is the fair measure; applied
        to every method alike."""
        wall = cpu = np.inf
        for _ in range(repeats):
            start, start_cpu = time.perf_counter(), time.process_time()
            work()
            wall = min(wall, (time.perf_counter() - start) / count)
            cpu = min(cpu, (time.process_time() - start_cpu) / count)
        return wall, cpu

    timed = {m: best_of(REPEATS, lambda m=m, dt=dt: run(m, dt, x0), batch)
             for m, (dt, _) in chosen.items()}
    timed["dop853 schedule"] = best_of(REPEATS, lambda: scheduled(stages, x0), batch)
    kernel = {m: wall for m, (wall, _) in timed.items()}
    kernel_cpu = {m: cpu for m, (_, cpu) in timed.items()}
    full = S.batch(p, x0=x0, save_every=100)
    ivp, ivp_cpu = best_of(REPEATS, lambda: [_ivp(full, i, ivp_rtol, ivp_rtol / 100, times)
                                             for i in range(loop)], loop)
    peak, peak_core = fma_peak()
    steps = {m: 100.0 / dt for m, (dt, _) in chosen.items()}
    steps["dop853 schedule"] = sum((end - start) / dt for (start, dt), end in
                                   zip(stages, [t for t, _ in stages[1:]] + [100.0]))
    flops = {m: method_flops("rk4" if m == "rk4" else "dop853") * steps[m] for m in kernel}

    print(f"machine: {cpu_model()}; nproc {os.cpu_count()}; numba threads "
          f"{numba.get_num_threads()}; kernel lanes {LANES} per chunk")
    print(f"floor: measured FMA peak {peak:.1f} GFLOP/s on {numba.get_num_threads()} threads, "
          f"{peak_core:.1f} GFLOP/s per busy core (numba loop of fused multiply-adds compiled "
          f"like the kernel); 'x floor' = per busy core, from CPU time (other users of the "
          f"shared cores do not count)")
    print(f"batch {batch} x 100 s, paper's d_q, sigma = 0.1; matched max |dx1| <= {TARGET}")
    rows = {**{m: (f"dt = {dt:g}", err) for m, (dt, err) in chosen.items()},
            "dop853 schedule": (", ".join(f"{dt:g} from {t:g} s" for t, dt in stages), schedule_err)}
    for method, (setting, err) in rows.items():
        sec = kernel[method]
        gflops, core = flops[method] / sec / 1e9, flops[method] / kernel_cpu[method] / 1e9
        print(f"kernel {method:16s} {setting:40s} error {err:.2e}  {sec * 1e6:8.1f} us/traj  "
              f"{1 / sec:9.0f} traj/s  {method_flops('rk4' if method == 'rk4' else 'dop853'):4d} "
              f"flop/step  {gflops:5.1f} GFLOP/s ({core:4.1f} per core)  "
              f"{peak_core / core:4.1f}x floor  {ivp / sec:6.0f}x solve_ivp "
              f"({ivp_cpu / kernel_cpu[method]:6.0f}x in CPU time)")
    print(f"solve_ivp DOP853  rtol = {ivp_rtol:<34g} error {ivp_err:.2e}  {ivp * 1e6:8.1f} "
          f"us/traj  {1 / ivp:9.1f} traj/s  (loop of {loop})")
    best = min(kernel, key=kernel.get)
    rk4_core = flops["rk4"] / kernel_cpu["rk4"] / 1e9
    print(f"best: {best}, {ivp / kernel[best]:.0f}x the solve_ivp loop in wall time (target "
          f"2000x); RK4 fixed step {peak_core / rk4_core:.1f}x the flop floor (target 4x)")
    return ivp / kernel[best]


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
