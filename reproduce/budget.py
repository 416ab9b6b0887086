"""What a run would cost before it starts: time and peak memory of every command that
simulates (`all`, `pytest --params`, `claim`, `audit --simulate`, `sweep`), and the
refusal beyond the thresholds (docs/safety.md) that `--force` overrides.

The Monte Carlo (the part that grows with mc_size) is linear in trajectory-steps
(mc_size x t_final / dt per part of analysis.simulation.scenarios.MC_PARTS, dt scaled
down with sigma as the runs scale it, plus each part's accuracy estimate: its first chunk
over ACCURACY_SECONDS at dt and dt/2); memory peaks at one chunk of 1000 trajectories sampled every MC_SAVE_DT. A step
the accuracy estimate halves (scenarios.montecarlo_steps) doubles its part and is not
predicted: at the defaults the wide part halves once. Calibrated on the 2-core development
machine (2026-12-17, serial and uncached: `REPRODUCE_JOBS=1 reproduce all --fresh`): the
default build took 173 s, with mc_size = 100 145 s, so everything but the Monte Carlo is
about FIXED_SECONDS = 140 s and the Monte Carlo's 2.9e8 modelled trajectory-steps about
28 s, i.e. STEPS_PER_SECOND = 1e7 (the halved wide step included). The same cores ran the
whole build in 116 s on a quieter day: the estimate is an order of magnitude for the
thresholds (a minute, an hour), and `benchmarks/bench_end_to_end.py` prints it against
the serial build it measures. A sweep costs its points times one point's audit, spread
over the workers, each worker holding its own peak.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from analysis.params import Params
from analysis.simulation.scenarios import MC_PARTS, MC_SAVE_DT, scaled_step

STEPS_PER_SECOND = 1e7      # trajectory-steps/s incl. envelopes and summaries
FIXED_SECONDS = 140.0       # everything but the Monte Carlo on the defaults (symbolic, ROA, sweep)
CLAIM_SECONDS = 5.0         # one claim without the Monte Carlo (symbolic, an LMI, a few runs)
CHUNK = 1_000               # claims._sim_common.montecarlo's chunk
ACCURACY_SECONDS = 20.0     # scenarios.accuracy's horizon (steps dt and dt/2: 3 / dt per second)
BYTES_PER_SAMPLE = 96       # x (3), u, theta, valid per sample, twice for temporaries
BASE_BYTES = 1 << 30        # interpreter, sympy, numba, matplotlib
WORKER_BYTES = 1 << 29      # one dask worker process without its Monte Carlo
MAX_SECONDS = 3600.0        # above an hour, a run asks for --force
NOTICE_SECONDS = 60.0       # above a minute, the estimate is printed before the run starts
# the claims that run params.simulation.mc_size Monte-Carlo trajectories (their modules)
MONTE_CARLO_MODULES = ("claims.dynamic.", "claims.practice.practice_nonlinear")


@dataclass(frozen=True)
class Estimate:
    seconds: float
    peak_bytes: int

    def line(self) -> str:
        """`about 12 min and 1.4 GiB`."""
        s = self.seconds
        when = f"{s:.0f} s" if s < 120 else f"{s / 60:.0f} min" if s < 7200 else f"{s / 3600:.1f} h"
        return f"about {when} and {self.peak_bytes / 2**30:.1f} GiB"


def _monte_carlo(params: Params) -> tuple[float, int]:
    """(trajectory-steps, samples per trajectory) of the Monte Carlo on `params`."""
    sim = params.simulation
    steps, samples = 0.0, 0
    for _, _, share, dt, horizon in MC_PARTS:
        t_final = sim.t_final if horizon is None else horizon
        step = scaled_step(dt, params.controller.sigma)
        runs = share * sim.mc_size
        steps += runs * t_final / step + min(runs, CHUNK) * ACCURACY_SECONDS * 3 / step
        samples = max(samples, int(t_final / MC_SAVE_DT) + 1)
    return steps, samples


def estimate(params: Params, monte_carlo: bool = True, fixed: float = FIXED_SECONDS) -> Estimate:
    """`reproduce all` (and `pytest --params`) by default; `monte_carlo=False` and a
    smaller `fixed` for a run without the Monte Carlo."""
    steps, samples = _monte_carlo(params)
    horizon = max(1.0, params.simulation.t_final / 100.0)
    if not monte_carlo:
        return Estimate(fixed * horizon, BASE_BYTES)
    return Estimate(fixed * horizon + steps / STEPS_PER_SECOND,
                    BASE_BYTES + CHUNK * samples * BYTES_PER_SAMPLE)


def runs_monte_carlo(claim) -> bool:
    """Whether a registered claim runs the Monte Carlo (by its module)."""
    return claim.module.startswith(MONTE_CARLO_MODULES)


def for_claims(params: Params, claims) -> Estimate:
    """`reproduce claim ID`, `audit --simulate`: the Monte Carlo once (memoised per run)
    if any of `claims` runs it, plus CLAIM_SECONDS per claim."""
    claims = list(claims)
    fixed = CLAIM_SECONDS * max(len(claims), 1)
    return estimate(params, any(runs_monte_carlo(c) for c in claims), fixed)


def for_build(params: Params, claims) -> Estimate:
    """`reproduce all`: the claims it still computes (those not in the result cache): the
    Monte Carlo if one of them runs it, plus CLAIM_SECONDS each, at most FIXED_SECONDS
    (every claim: the same as `estimate`)."""
    claims = list(claims)
    return estimate(params, any(runs_monte_carlo(c) for c in claims),
                    min(FIXED_SECONDS, CLAIM_SECONDS * len(claims)))


def for_sweep(point_params, claims, workers: int) -> Estimate:
    """A sweep: every point's `for_claims`, spread over `workers` processes; memory is
    the client plus each worker's peak."""
    claims = list(claims)
    seconds, peak = 0.0, 0
    for p in point_params:
        e = for_claims(p, claims)
        seconds += e.seconds
        peak = max(peak, e.peak_bytes - BASE_BYTES)
    workers = max(workers, 1)
    return Estimate(seconds / workers, BASE_BYTES + workers * (WORKER_BYTES + peak))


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


def refuse(e: Estimate, what: str, lower: str) -> str | None:
    """Why the run (`what`) should not start without --force: over MAX_SECONDS or this
    machine's available memory; `lower` names the keys that would shrink it."""
    memory = available_bytes()
    if memory is not None and e.peak_bytes > memory:
        return (f"{what} needs about {e.peak_bytes / 2**30:.1f} GiB, more than the "
                f"{memory / 2**30:.1f} GiB available (lower {lower}); --force runs it anyway")
    if e.seconds > MAX_SECONDS:
        return (f"{what} would take {e.line()} (over {MAX_SECONDS / 3600:g} h; lower {lower}); "
                f"--force runs it anyway")
    return None


def _keys(params: Params) -> str:
    sim = params.simulation
    return f"simulation.mc_size = {sim.mc_size} or t_final = {sim.t_final:g}"


def refusal(params: Params) -> str | None:
    """Why `reproduce all` / `pytest --params` should not start without --force, or None."""
    return refuse(estimate(params), "this run", _keys(params))
