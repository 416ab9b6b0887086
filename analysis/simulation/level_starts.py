"""Which level starts work: the sets of initial depth errors e1(0) of x0 = (y_t(0) + e1, 0, 0)
from which the closed loop (61) under (21) tracks, stays in the controller's domain, or
tracks with |u| within an actuator limit, on the compiled kernel.

Each set is `analysis.startset.start_set` of a batch predicate that simulates every start
of a scan at once: a union of intervals (possibly empty, possibly not containing 0,
possibly one-sided), its scan resolution and an accuracy check of its edges, including
the predicate re-run at half the step (`StartSet.step_verified`). No set is assumed to
be an interval around 0: with a fast reference e1(0) = 0 itself may fail while a band of
positive errors tracks.

"Tracks" (chosen, as in analysis.practice.scenarios): the run stays in the domain to
t_final and max |e1| over t >= t_final / 2 is at most `track_tol` (params.practice.track_tol).
"Domain": the run stays in the domain (|cos x2| >= cos_min, |u| <= u_max) to t_final.
"Actuator": tracks, and the unsaturated command keeps max |u| <= limit over the run (so a
limiter at that angle would never act).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis.params import Params
from analysis.simulation import core as S
from analysis.startset import StartSet, start_set

T_LEVEL = 30.0     # [s] by then the slowest closed-loop mode (~1/s at sigma = 0.1) has decayed e^-30
SPAN = 2.0         # [m] the scan covers e1(0) in [-SPAN, SPAN]
POINTS = 201       # scan points: resolution 2 SPAN / (POINTS - 1) = 0.02 m
EDGE_TOL = 1e-5    # [m] each edge bisected to this
WHAT = ("tracks", "domain", "actuator")


def level_step(sigma: float) -> float:
    """RK4 step [s] for level starts: the default 0.01 s at sigma >= 0.1, scaled with sigma
    below (the closed-loop poles are eig(A_pvc) / sigma), so dt |pole| stays as at the
    defaults; 3000 steps divide T_LEVEL whatever the scale."""
    return S.DEFAULT_DT * min(1.0, float(sigma) / 0.1)


def _steps(t_final: float, dt: float) -> tuple[float, int]:
    n = int(np.ceil(t_final / dt - 1e-9))
    return t_final / n, n


def level_runs(params: Params, e1, *, sigma=None, t_final=T_LEVEL, dt=None) -> S.Trajectories:
    """One kernel batch of level starts x0 = (e1, 0, 0) (y_t(0) = 0), first and last state saved."""
    s = params.controller.sigma if sigma is None else sigma
    step, n = _steps(t_final, level_step(s) if dt is None else dt)
    e1 = np.atleast_1d(np.asarray(e1, float))
    x0 = np.column_stack([e1, np.zeros(len(e1)), np.zeros(len(e1))])
    return S.simulate(S.batch(params, x0=x0, sigma=s, t_final=n * step, dt=step, save_every=n,
                              t_tail=0.5 * n * step))


def judge(tr: S.Trajectories, what: str, track_tol: float, limit: float | None) -> np.ndarray:
    """(B,) whether each run has the property `what` (module docstring)."""
    ok = tr.completed.copy()
    if what in ("tracks", "actuator"):
        ok &= tr.monitor("tail_max_abs_e1") <= track_tol
    if what == "actuator":
        ok &= tr.monitor("max_abs_u") <= limit
    return ok


def predicate(params: Params, what: str = "tracks", *, sigma=None, t_final=T_LEVEL,
              dt=None, limit_rad: float | None = None):
    """The batch predicate ok(e1: (m,)) -> (m,) bool of `what`, one kernel batch per call."""
    if what not in WHAT:
        raise ValueError(f"what must be one of {WHAT}, got {what!r}")
    if what == "actuator" and limit_rad is None:
        limit_rad = float(np.radians(params.simulation.actuator_limit_deg))
    tol = params.practice.track_tol

    def ok(e1):
        return judge(level_runs(params, e1, sigma=sigma, t_final=t_final, dt=dt), what, tol, limit_rad)
    return ok


@dataclass(frozen=True)
class LevelStarts:
    """A level-start set and how it was found: what, sigma, horizon, step, tolerance."""
    what: str
    starts: StartSet
    sigma: float
    t_final: float
    dt: float
    track_tol: float
    limit_deg: float | None

    def method(self) -> str:
        s = self.starts
        tracks = (f"stays in the domain for {self.t_final:g} s and max |e1| <= "
                  f"{self.track_tol:g} m over t >= {self.t_final / 2:g} s")
        rule = (f"stays in the domain for {self.t_final:g} s" if self.what == "domain" else
                tracks if self.what == "tracks" else
                f"{tracks}, with max |u| <= {self.limit_deg:g} deg over the run")
        return (f"level starts x0 = (e1, 0, 0), sigma = {self.sigma:g}, the parameters' d_q; "
                f"{rule}; scan of {s.n} points on [{s.lo:g}, {s.hi:g}] m (resolution "
                f"{s.resolution:.3g} m), each edge bisected to {s.tol:g} m and re-checked, "
                f"again at half the RK4 step {self.dt:g} s")

    def to_json(self) -> dict:
        return {**self.starts.to_json(), "property": self.what, "sigma": self.sigma,
                "t_final_s": self.t_final, "dt_s": self.dt, "track_tol_m": self.track_tol,
                "limit_deg": self.limit_deg, "method": self.method()}


def level_start_set(params: Params, what: str = "tracks", *, sigma=None, span: float = SPAN,
                    points: int = POINTS, tol: float = EDGE_TOL, t_final: float = T_LEVEL,
                    limit_deg: float | None = None, include=()) -> LevelStarts:
    """The set of level-start depth errors with property `what` on [-span, span] m (the
    scan also probes the depth errors of `include`: analysis.startset.start_set)."""
    s = float(params.controller.sigma if sigma is None else sigma)
    dt = _steps(t_final, level_step(s))[0]
    limit = None if what != "actuator" else float(
        params.simulation.actuator_limit_deg if limit_deg is None else limit_deg)
    lim_rad = None if limit is None else float(np.radians(limit))
    ok = predicate(params, what, sigma=s, t_final=t_final, dt=dt, limit_rad=lim_rad)
    fine = predicate(params, what, sigma=s, t_final=t_final, dt=dt / 2, limit_rad=lim_rad)
    found = start_set(ok, -span, span, points, tol, unit="m", fine=fine, include=include)
    return LevelStarts(what, found, s, t_final, dt, params.practice.track_tol, limit)
