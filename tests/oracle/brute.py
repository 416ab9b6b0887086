"""An independent brute-force oracle for the level-start sets, u(0) and the peak |u|.

Written from the paper's equations alone and sharing no code with the suite: nothing
here imports `analysis` or `claims`. The parameters are read as plain numbers from the
TOML (analysis/paper.toml merged with the overrides of a design, by tomllib).

Vehicle (61):   x1' = -c sin x2,   x2' = x3,   x3' = x3 / a + sin(x2) / b + k u + d(t)
with d(t) = A_d sin(w_d t) ("d_q = 0.5 sin t") and the reference y_t = A sin(w t).
Controller (21) for relative degree 3, with h = x1 and (64b)-(64f):
    L_f h = -c sin x2,  L_f^2 h = -c x3 cos x2,
    L_f^3 h = c x3^2 sin x2 - c cos x2 (x3 / a + sin(x2) / b),  L_g L_f^2 h = -c k cos x2,
    u = (-L_f^3 h + y''' - n1 s^-3 (h - y) - n2 s^-2 (L_f h - y') - n3 s^-1 (L_f^2 h - y''))
        / L_g L_f^2 h.
Integrated by scipy's solve_ivp (DOP853, rtol 1e-9, atol 1e-12), stopped by events where
|cos x2| reaches cos_min (the controller's singular set) or |u| reaches u_max.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

PAPER_TOML = Path(__file__).parents[2] / "analysis" / "paper.toml"
RTOL, ATOL = 1e-9, 1e-12


def merged(overrides: dict | None = None) -> dict:
    """The paper's TOML tables with `overrides` ({table: {key: value}}) laid over them."""
    with open(PAPER_TOML, "rb") as f:
        data = tomllib.load(f)
    for table, values in (overrides or {}).items():
        data.setdefault(table, {}).update(values)
    return data


@dataclass(frozen=True)
class Loop:
    """The numbers of one design, as plain floats."""
    c: float
    a: float
    b: float
    k: float
    n: tuple[float, float, float]
    sigma: float
    dist_amp: float
    dist_freq: float
    ref_amp: float
    ref_freq: float
    cos_min: float
    u_max: float
    track_tol: float
    limit_deg: float
    x0: tuple[float, float, float]
    t_final: float

    @classmethod
    def of(cls, overrides: dict | None = None) -> "Loop":
        d = merged(overrides)
        m, ctl, sim = d["model"], d["controller"], d["simulation"]
        return cls(float(m["depth_coef"]), float(m["x3_divisor"]), float(m["sin_divisor"]),
                   float(m["input_gain"]), tuple(float(v) for v in ctl["gains"]), float(ctl["sigma"]),
                   float(d["disturbance"]["amplitude"]), float(d["disturbance"]["frequency"]),
                   float(d["reference"]["amplitude"]), float(d["reference"]["frequency"]),
                   float(sim["cos_min"]), float(sim["u_max"]), float(d["practice"]["track_tol"]),
                   float(sim["actuator_limit_deg"]), tuple(float(v) for v in sim["initial_state"]),
                   float(sim["t_final"]))

    def u(self, t, x):
        """(21) at time t and state x (scalars, or arrays t (m,), x (3, m))."""
        c, a, b, k, s = self.c, self.a, self.b, self.k, self.sigma
        n1, n2, n3 = self.n
        A, w = self.ref_amp, self.ref_freq
        y, y1, y2, y3 = (A * np.sin(w * t), A * w * np.cos(w * t),
                         -A * w * w * np.sin(w * t), -A * w ** 3 * np.cos(w * t))
        s2, c2 = np.sin(x[1]), np.cos(x[1])
        lf1, lf2 = -c * s2, -c * x[2] * c2
        lf3 = c * x[2] ** 2 * s2 - c * c2 * (x[2] / a + s2 / b)
        v = y3 - n1 / s ** 3 * (x[0] - y) - n2 / s ** 2 * (lf1 - y1) - n3 / s * (lf2 - y2)
        return (-lf3 + v) / (-c * k * c2)

    def u_scalar(self, t: float, x) -> float:
        """(21) as `u`, in scalar math (the right-hand side's hot path)."""
        c, a, b, k, s = self.c, self.a, self.b, self.k, self.sigma
        n1, n2, n3 = self.n
        A, w = self.ref_amp, self.ref_freq
        sw, cw = math.sin(w * t), math.cos(w * t)
        s2, c2 = math.sin(x[1]), math.cos(x[1])
        lf3 = c * x[2] ** 2 * s2 - c * c2 * (x[2] / a + s2 / b)
        v = (-A * w ** 3 * cw - n1 / s ** 3 * (x[0] - A * sw) - n2 / s ** 2 * (-c * s2 - A * w * cw)
             - n3 / s * (-c * x[2] * c2 + A * w * w * sw))
        return (-lf3 + v) / (-c * k * c2)

    def rhs(self, t, x):
        u = self.u_scalar(t, x)
        d = self.dist_amp * math.sin(self.dist_freq * t)
        return [-self.c * math.sin(x[1]), x[2],
                x[2] / self.a + math.sin(x[1]) / self.b + self.k * u + d]


@dataclass(frozen=True)
class Run:
    completed: bool
    t_end: float
    tail_max_abs_e1: float | None
    peak_abs_u: float       # [rad] over the run (on the solver's steps and a 1 ms grid)
    u0: float               # [rad]
    max_abs_x2: float       # [rad] over the run (on the solver's steps and a 1 ms grid)


def simulate(loop: Loop, x0, t_final: float, peak: bool = True) -> Run:
    """One trajectory from x0 over [0, t_final]; the peak |u| on the solver's steps and a
    1 ms grid (peak=False: not evaluated, nan)."""
    def singular(t, x):
        return abs(math.cos(x[1])) - loop.cos_min
    singular.terminal = True

    def saturated(t, x):
        return loop.u_max - abs(loop.u_scalar(t, x))
    saturated.terminal = True
    sol = solve_ivp(loop.rhs, (0.0, t_final), list(x0), method="DOP853", rtol=RTOL, atol=ATOL,
                    events=(singular, saturated), dense_output=True)
    t_end = float(sol.t[-1])
    completed = sol.status == 0
    grid = np.union1d(sol.t, np.arange(0.0, t_end, 1e-3))
    states = sol.sol(grid)
    top = float(np.abs(loop.u(grid, states)).max()) if peak else float("nan")
    tail = None
    if completed:
        late = np.union1d(sol.t[sol.t >= 0.5 * t_final], np.arange(0.5 * t_final, t_final, 1e-2))
        e1 = sol.sol(late)[0] - loop.ref_amp * np.sin(loop.ref_freq * late)
        tail = float(np.abs(e1).max())
    return Run(bool(completed), t_end, tail, top, float(loop.u(0.0, np.asarray(x0, float))),
               float(np.abs(states[1]).max()))


def level_tracks(loop: Loop, e1: float, t_final: float = 30.0) -> bool:
    """The level start x0 = (e1, 0, 0) stays in the domain over t_final and its max |e1|
    over the second half is at most track_tol."""
    r = simulate(loop, (e1, 0.0, 0.0), t_final, peak=False)
    return bool(r.completed and r.tail_max_abs_e1 <= loop.track_tol)


def brute_scan(loop: Loop, lo: float, hi: float, points: int, t_final: float = 30.0):
    """(starts, tracks) on an even grid of level starts: the brute force."""
    xs = np.linspace(lo, hi, points)
    return xs, np.array([level_tracks(loop, float(x), t_final) for x in xs])
