"""What a run would cost before it starts: time and peak memory of `reproduce all`.

The Monte Carlo dominates and is linear in trajectory-steps (mc_size x t_final / dt per
part of analysis.simulation.scenarios.MC_PARTS); memory peaks at one chunk of 1000 trajectories
sampled every MC_SAVE_DT. Calibrated on a 2-core machine, where the whole default build
takes ~30 s and the RK4 kernel alone runs 1.5e7 trajectory-steps/s; the rates below are
a little slower, so the estimate errs long.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from analysis.params import Params
from analysis.simulation.scenarios import MC_PARTS, MC_SAVE_DT

STEPS_PER_SECOND = 1e7      # trajectory-steps/s incl. envelopes and summaries
FIXED_SECONDS = 20.0        # everything but the Monte Carlo on the defaults (symbolic, ROA, sweep)
CHUNK = 1_000               # claims._sim_common.montecarlo's chunk
BYTES_PER_SAMPLE = 96       # x (3), u, theta, valid per sample, twice for temporaries
BASE_BYTES = 1 << 30        # interpreter, sympy, numba, matplotlib
MAX_SECONDS = 3600.0


@dataclass(frozen=True)
class Estimate:
    seconds: float
    peak_bytes: int


def estimate(params: Params) -> Estimate:
    sim = params.simulation
    steps, samples = 0.0, 0
    for _, _, share, dt, horizon in MC_PARTS:
        t_final = sim.t_final if horizon is None else horizon
        steps += share * sim.mc_size * t_final / dt
        samples = max(samples, int(t_final / MC_SAVE_DT) + 1)
    seconds = FIXED_SECONDS * max(1.0, sim.t_final / 100.0) + steps / STEPS_PER_SECOND
    return Estimate(seconds, BASE_BYTES + CHUNK * samples * BYTES_PER_SAMPLE)


def available_bytes() -> int | None:
    """MemAvailable of /proc/meminfo, else physical memory, else None (unknown)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (OSError, ValueError, AttributeError):
        return None


def refusal(params: Params) -> str | None:
    """Why the run should not start without --force (over an hour or this machine's
    memory), or None."""
    e = estimate(params)
    memory = available_bytes()
    if memory is not None and e.peak_bytes > memory:
        return (f"this run needs about {e.peak_bytes / 2**30:.1f} GiB, more than the "
                f"{memory / 2**30:.1f} GiB available (lower simulation.t_final); --force runs it anyway")
    if e.seconds > MAX_SECONDS:
        return (f"this run would take about {e.seconds / 3600:.1f} h (simulation.mc_size = "
                f"{params.simulation.mc_size}, t_final = {params.simulation.t_final:g}); "
                f"--force runs it anyway")
    return None
