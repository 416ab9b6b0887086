"""Batch simulation of the closed loop (61) + (21) and the measures read off it.

Data flows one way: `scenarios` builds a `Batch` (initial states x disturbances x
parameter sets, `core.batch`; disturbances from `disturbances`), `core.simulate` runs
it once in the compiled kernel (`_kernel`, fixed-step RK4 or DOP853 weights, domain
exits as outcomes) into `trajectories.Trajectories`, and `measures` reads Theorem 4's
dynamic bounds (41), (46), (47), (49), (55) off the trajectories (`Summary`); `level_starts`
finds which level starts track, stay in the domain or keep |u| within a limit, as sets
(analysis.startset). Claims turn summaries into verdicts.
`reference` is the same closed loop as scalar Python (solve_ivp), the kernel's check.
"""
from analysis.simulation.core import (DEFAULT_DT, Batch, LookupTable, batch, kernel_cached,
                                      simulate, warmup)
from analysis.simulation.reference import (closed_loop_rhs, control_law, measurement_noise,
                                           reference_solution)
from analysis.simulation.trajectories import MONITORS, REASONS, Exit, Trajectories
from analysis.simulation.disturbances import Disturbances, of_params, random_mix, sinusoids
from analysis.simulation.measures import STATE_TOL, BoundConstants, Summary, summarise
from analysis.simulation.scenarios import (MC_PARTS, accuracy, mc_parts, montecarlo_batches, roa_map,
                                           run_and_summarise)
from analysis.simulation.level_starts import LevelStarts, level_runs, level_start_set

__all__ = ["DEFAULT_DT", "MC_PARTS", "MONITORS", "REASONS", "STATE_TOL", "Batch", "BoundConstants",
           "Disturbances", "Exit", "LookupTable", "Summary", "Trajectories", "accuracy", "batch",
           "LevelStarts", "closed_loop_rhs", "control_law", "kernel_cached", "level_runs",
           "level_start_set", "measurement_noise",
           "mc_parts", "montecarlo_batches", "of_params", "random_mix",
           "reference_solution", "roa_map", "run_and_summarise", "simulate", "sinusoids", "warmup",
           "summarise"]
