"""The composite controller (56): u = u_feedback(21) + sign * u_fuzzy(e1, e2) from t1 on.

Integrated by the batch RK4 kernel of `analysis.simulation.core`, whose additive term
is a bilinear lookup table in (e1, de1): the exact Mamdani map of
`analysis.fuzzy.inference` is tabulated once on the normalised square [-1, 1]^2, on a grid
whose lines contain the term peaks and which is refined geometrically toward 0
(see GEOMETRIC_RATIO), and scaled per `FuzzyParams` (the table's edge clamp is the
inputs' saturation). Tests check runs against the exact map integrated by solve_ivp. The kernel switches the term on at the
first step end t1 with ||e_bar(t1)|| <= r, so t1 is late by less than one step;
feedback-only and composite runs coincide up to t1, hence share it.

de1/dt = L_f h - y_t' = e2 exactly (the disturbance does not enter (61a)), so the
fuzzy inputs are e = e1 and de/dt = e2 of (9).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from analysis.simulation import core as S
from analysis.simulation.disturbances import Disturbances, sinusoids
from analysis.fuzzy.inference import FuzzyParams, RuleBase, default_rules, infer_normalised, u_fuzzy
from analysis.params import Params

# 3 * 80 + 1 points: spacing 1/120 of the unit half-width, every term peak (k/3) and
# every half-grade point (k/3 + 1/6) on a grid line; see `interpolation_error`.
GRID_POINTS = 241
# Near e = 0 the map is conewise linear, not differentiable: y ~ -(1.5 max + 2.5 min)
# of the normalised inputs when they share a sign, -1.5 (e + edot) otherwise. A
# bilinear cell around the origin would flatten that to -1.5 (e + edot), 25 % off on
# the diagonal, and decay rates probe exactly that regime. So `grid` adds the points
# x_top / GEOMETRIC_RATIO^k, x_top = step / (ratio - 1) (beyond it the uniform step is
# below (ratio - 1) x), down to GEOMETRIC_FLOOR, far below any error the measures
# resolve: the cells near 0 are self-similar, and one on the diagonal kink errs by
# ~1-2 % of |y| (`interpolation_error(relative=True)`).
GEOMETRIC_RATIO = 1.2
GEOMETRIC_FLOOR = 1e-11

# ||e_bar|| below this is not used by the rate fit: the errors are differences of
# O(1) quantities (x1 - y_t), so below ~1e-12 they are rounding noise; 1e-9 keeps
# a 1000x margin. A fast loop reaches it within the window; the fit then covers
# the samples before.
RATE_FLOOR = 1e-9


@dataclass(frozen=True, eq=False)
class NormalisedMap:
    """The exact map y(e_n, edot_n) on the grid g x g of [-1, 1]^2.

    grid : ndarray, shape (N,); values : ndarray, shape (N, N), values[i, j] = y(g_i, g_j)
    """
    grid: np.ndarray
    values: np.ndarray


def grid(points: int = GRID_POINTS, ratio: float = GEOMETRIC_RATIO,
         floor: float = GEOMETRIC_FLOOR) -> np.ndarray:
    """Uniform grid of [-1, 1] plus geometric points toward 0 (see GEOMETRIC_RATIO)."""
    uniform = np.linspace(-1.0, 1.0, points)
    top = (uniform[1] - uniform[0]) / (ratio - 1.0)  # above it the uniform step is < (ratio - 1) x
    k = np.arange(0, int(np.log(top / floor) / np.log(ratio)) + 1)
    geo = top * ratio ** -k.astype(float)
    return np.unique(np.concatenate([uniform, geo, -geo, [0.0]]))


def tabulate(rules: RuleBase | None = None, points: int = GRID_POINTS,
             ratio: float = GEOMETRIC_RATIO) -> NormalisedMap:
    """Tabulate the exact Mamdani map on `grid(points, ratio)` squared."""
    g = grid(points, ratio)
    ee, dd = np.meshgrid(g, g, indexing="ij")
    return NormalisedMap(g, infer_normalised(ee, dd, rules))


def lookup(fp: FuzzyParams, table: NormalisedMap) -> S.LookupTable:
    """The additive term sign * u_range * y(e1 / e_range, e2 / edot_range) as one table on
    the scaled grid (`simulate` passes the normalised table with per-row scales instead)."""
    return S.LookupTable(fp.e_range * table.grid, fp.edot_range * table.grid,
                         fp.sign * fp.u_range * table.values)


def bilinear(table: NormalisedMap, e_n: np.ndarray, edot_n: np.ndarray) -> np.ndarray:
    """The kernel's interpolation of `table` (numpy twin, for error estimates), shape of e_n."""
    g = table.grid
    e_n, edot_n = np.clip(e_n, g[0], g[-1]), np.clip(edot_n, g[0], g[-1])
    i = np.clip(np.searchsorted(g, e_n) - 1, 0, len(g) - 2)
    j = np.clip(np.searchsorted(g, edot_n) - 1, 0, len(g) - 2)
    se = (e_n - g[i]) / (g[i + 1] - g[i])
    sd = (edot_n - g[j]) / (g[j + 1] - g[j])
    v = table.values
    return ((1 - se) * (1 - sd) * v[i, j] + se * (1 - sd) * v[i + 1, j]
            + (1 - se) * sd * v[i, j + 1] + se * sd * v[i + 1, j + 1])


def interpolation_error(table: NormalisedMap, rules: RuleBase | None = None,
                        samples: int = 20000, seed: int = 0, relative: bool = False) -> float:
    """Estimated sup |bilinear - exact| of the normalised map (an estimate, not a bound):
    the max over uniform random points and over every cell centre, where bilinear
    interpolation errs most for smooth parts. relative=True: sup |bilinear - exact| / |exact|
    over log-uniform random points of magnitude 1e-9..1e-1 around the origin (any
    direction), where the map is conewise linear."""
    rng = np.random.default_rng(seed)
    if relative:
        rad = 10.0 ** rng.uniform(-9, -1, samples)
        ang = rng.uniform(0, 2 * np.pi, samples)
        e_n, d_n = rad * np.cos(ang), rad * np.sin(ang)
        exact = infer_normalised(e_n, d_n, rules)
        keep = np.abs(exact) > 1e-3 * rad  # away from the zero line e = -edot
        return float(np.max(np.abs(bilinear(table, e_n, d_n) - exact)[keep] / np.abs(exact[keep])))
    mid = 0.5 * (table.grid[1:] + table.grid[:-1])
    ce, cd = (a.ravel() for a in np.meshgrid(mid, mid, indexing="ij"))
    e_n = np.concatenate([rng.uniform(-1, 1, samples), ce])
    d_n = np.concatenate([rng.uniform(-1, 1, samples), cd])
    return float(np.max(np.abs(bilinear(table, e_n, d_n) - infer_normalised(e_n, d_n, rules))))


def zero_disturbance(size: int) -> Disturbances:
    """theta = 0 for `size` trajectories (for decay rates without a forcing floor)."""
    return sinusoids(np.zeros((size, 1)), np.ones((size, 1)))


def simulate(params: Params, fp: FuzzyParams | None, x0: np.ndarray, radius: float, *,
             table: NormalisedMap | None = None, disturbance: Disturbances | None = None,
             t_final: float = 10.0, dt: float = 0.005) -> S.Trajectories:
    """Trajectories from x0 (B, 3) under (56); fp None = feedback only (21).

    Both record the switch time t1 (`monitor("switch_time")`, -1 if never) for
    the ball of `radius`. dt = 0.005 s: half the simulation module's default, so t1
    is late by < 5 ms; the stiffest composite loop of the sweep has poles up to
    |lambda| ~ 64 1/s linearised at e = 0 (|lambda| dt ~ 0.32), and the map's
    steepest slope (~2.7x that at the origin) keeps |lambda| dt < 1, inside RK4's
    stability interval (2.78).
    """
    return simulate_configs(params, (fp,), x0, radius, table=table, disturbance=disturbance,
                            t_final=t_final, dt=dt)


def simulate_configs(params: Params, fps, x0: np.ndarray, radius: float, *,
                     table: NormalisedMap | None = None, disturbance: Disturbances | None = None,
                     t_final: float = 10.0, dt: float = 0.005) -> S.Trajectories:
    """Every configuration of `fps` (FuzzyParams or None = feedback only) from every state
    of x0 (B, 3), in one kernel call: row i * B + j is configuration i from state j.
    disturbance: of size B (repeated per configuration) or len(fps) * B, default the
    paper's. The table enters normalised, scaled per row (Batch.lookup_scale), so the
    configurations share one lookup table; a feedback-only row has scale 0. With no
    configuration but feedback only, the kernel runs without the lookup term."""
    x0 = np.atleast_2d(np.asarray(x0, float))
    fps = tuple(fps)
    rows = len(fps) * len(x0)
    if disturbance is not None and disturbance.size == len(x0) and len(fps) > 1:
        disturbance = disturbance.take(np.tile(np.arange(len(x0)), len(fps)))
    extra = {}
    if any(fp is not None for fp in fps):
        t = tabulate() if table is None else table
        scale = [(1.0, 1.0, 0.0) if fp is None else (fp.e_range, fp.edot_range,
                                                      fp.sign * fp.u_range) for fp in fps]
        extra = dict(lookup=S.LookupTable(t.grid, t.grid, t.values),
                     lookup_scale=np.repeat(np.array(scale, float), len(x0), axis=0))
    b = S.batch(params, x0=np.tile(x0, (len(fps), 1)), disturbance=disturbance,
                t_final=t_final, dt=dt, switch_radius=np.full(rows, float(radius)), **extra)
    return S.simulate(b)


@dataclass(frozen=True, eq=False)
class Measures:
    """Convergence measures after the switch time t1, per trajectory (shape (B,)).

    completed : stayed in the controller's domain to t_final
    touched : reached B_r (t1 >= 0); t1 : the switch time (-1 if never)
    ise : int_{t1}^{t1 + window} e1^2 dt (trapezoid on the samples)
    settle : time after t1 until ||e_bar|| stays <= band * r (window if never)
    exits : number of times ||e_bar|| leaves B_r after t1 (upward crossings of r)
    peak_ratio : max over t >= t1 of ||e_bar|| / r
    rate : least-squares slope of -log ||e_bar|| over the samples of [t1, t1 + window]
        with ||e_bar|| >= RATE_FLOOR (meaningful on undisturbed runs: the mean
        exponential decay rate toward 0)
    """
    completed: np.ndarray
    touched: np.ndarray
    t1: np.ndarray
    ise: np.ndarray
    settle: np.ndarray
    exits: np.ndarray
    peak_ratio: np.ndarray
    rate: np.ndarray


def measures(traj: S.Trajectories, radius: float, window: float, band: float = 0.05) -> Measures:
    """Measures of `traj` over [t1, t1 + window]; t1 + window must lie within t_final.

    Trajectories that never touch B_r, or leave the domain, get zeros and are
    marked by `touched` / `completed` (no NaN).
    """
    t = traj.times
    t1 = traj.monitor("switch_time")
    nrm = np.linalg.norm(traj.ebar(), axis=-1)
    e1 = traj.errors()[..., 0]
    n = len(t1)
    ise, settle, exits, peak, rate = (np.zeros(n) for _ in range(5))
    for i in range(n):
        if t1[i] < 0 or not traj.completed[i]:
            continue
        on = (t >= t1[i] - 1e-12) & (t <= t1[i] + window + 1e-12)
        tt, ni, ei = t[on], nrm[i, on], e1[i, on]
        ise[i] = np.trapezoid(ei**2, tt)
        out = np.nonzero(ni > band * radius)[0]
        settle[i] = window if len(out) and out[-1] == len(tt) - 1 else \
            (tt[out[-1] + 1] - tt[0] if len(out) else 0.0)
        inside = ni <= radius
        exits[i] = np.count_nonzero(inside[:-1] & ~inside[1:])
        peak[i] = ni.max() / radius
        rate[i] = decay_rate(tt, ni)
    return Measures(traj.completed.copy(), t1 >= 0, t1.copy(), ise, settle,
                    exits.astype(int), peak, rate)


def decay_rate(times: np.ndarray, norm: np.ndarray) -> float:
    """Least-squares slope of -log(norm) against time over the samples with
    norm >= RATE_FLOOR (0 if fewer than two). times, norm : ndarray, shape (S,)."""
    fit = norm >= RATE_FLOOR
    if fit.sum() < 2:
        return 0.0
    return float(-np.polyfit(times[fit] - times[0], np.log(norm[fit]), 1)[0])


def ebar_norm(params: Params, x: np.ndarray, times: np.ndarray) -> np.ndarray:
    """||e_bar|| of (11) from states x (S, 3) at `times` (S,) (for reference solutions)."""
    c, sig = params.model.depth_coef, params.controller.sigma
    amp, w = params.reference.amplitude, params.reference.frequency
    e1 = x[:, 0] - amp * np.sin(w * times)
    e2 = -c * np.sin(x[:, 1]) - amp * w * np.cos(w * times)
    e3 = -c * x[:, 2] * np.cos(x[:, 1]) + amp * w * w * np.sin(w * times)
    return np.sqrt(e1**2 + (sig * e2) ** 2 + (sig**2 * e3) ** 2)


def switch_jump(traj: S.Trajectories, fp: FuzzyParams, rules: RuleBase | None = None) -> np.ndarray:
    """|u(t1+) - u(t1-)| = |u_fuzzy(e1(t1), e2(t1))|, the step (56) puts into u at t1, (B,).

    0 where B_r is never touched. At t1 = 0 it is the fuzzy part of the first input.
    """
    t1 = traj.monitor("switch_time")
    idx = np.clip(np.rint(t1 / (traj.times[1] - traj.times[0])).astype(int), 0, len(traj.times) - 1)
    e = traj.errors()[np.arange(len(t1)), idx]
    jump = np.abs(u_fuzzy(e[:, 0], e[:, 1], fp, rules))
    return np.where(t1 >= 0, jump, 0.0)


def linear_rate(params: Params, fp: FuzzyParams | None, slopes: tuple[float, float],
                pitch: float = 0.0) -> float:
    """Decay rate (min -Re of the poles) of the axis-slope linear model of the loop.

    For (21) alone (fp None) this is the exact rate of the linear error dynamics.
    With the fuzzy term it is a heuristic: the map is conewise linear at e = 0, not
    differentiable, and the model keeps only its slopes along the axes,
    u_fuzzy ~ u_range (s_e e / e_range + s_d e2 / edot_range); it enters e1''' through
    L_g L_f^2 h = -c k cos(pitch), so the loop is
    e1''' = -(n3/sigma) e1'' - (n2/sigma^2 - g s_d / edot_range) e1' - (n1/sigma^3 - g s_e / e_range) e1
    with g = sign * u_range * (-c k cos(pitch)); fp None gives (21) alone (g = 0).
    """
    n1, n2, n3 = params.controller.gains
    sig = params.controller.sigma
    m = params.model
    s_e, s_d = slopes
    if fp is None:
        ge = gd = 0.0
    else:
        g = fp.sign * fp.u_range * (-m.depth_coef * m.input_gain * np.cos(pitch))
        ge, gd = g * s_e / fp.e_range, g * s_d / fp.edot_range
    poly = [1.0, n3 / sig, n2 / sig**2 - gd, n1 / sig**3 - ge]
    return float(-np.max(np.roots(poly).real))


def reference_rhs(params: Params, fp: FuzzyParams | None,
                  disturbance: Disturbances | None = None, rules: RuleBase | None = None):
    """f(t, x) of (61) under (21) plus, if fp is given, the exact fuzzy term (no table)."""
    b = S.batch(params, disturbance=disturbance)
    base = S.closed_loop_rhs(b, 0)
    c, k = params.model.depth_coef, params.model.input_gain
    amp, w = params.reference.amplitude, params.reference.frequency
    rules = default_rules() if rules is None else rules

    def rhs(t, x):
        dx = np.asarray(base(t, x), float)
        if fp is not None:
            e1 = x[0] - amp * np.sin(w * t)
            e2 = -c * np.sin(x[1]) - amp * w * np.cos(w * t)
            y = infer_normalised(np.array([e1 / fp.e_range]), np.array([e2 / fp.edot_range]), rules)
            dx[2] += k * fp.sign * fp.u_range * float(y[0])
        return dx
    return rhs


def reference_solution(params: Params, fp: FuzzyParams | None, x0, t1: float, times,
                       disturbance: Disturbances | None = None, rtol: float = 1e-10,
                       atol: float = 1e-10) -> np.ndarray:
    """One trajectory by solve_ivp (DOP853), integrated in two pieces split at t1 so
    the switch is resolved exactly; states at `times`, shape (len(times), 3)."""
    times = np.asarray(times, float)
    pieces = (reference_rhs(params, None, disturbance), reference_rhs(params, fp, disturbance))
    out = np.empty((len(times), 3))
    x = np.asarray(x0, float)
    t_prev = 0.0
    for rhs, (lo, hi) in zip(pieces, ((0.0, t1), (t1, times[-1]))):
        sel = (times >= lo) & (times <= hi) if lo == 0.0 else (times > lo) & (times <= hi)
        if hi > lo:
            sol = solve_ivp(rhs, (t_prev, hi), x, method="DOP853", t_eval=times[sel],
                            rtol=rtol, atol=atol, dense_output=True)
            if not sol.success:
                raise RuntimeError(f"solve_ivp failed: {sol.message}")
            out[sel] = sol.y.T
            x, t_prev = sol.sol(hi), hi
        elif sel.any():
            out[sel] = x
    return out
