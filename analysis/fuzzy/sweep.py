"""Feedback-only (21) against the composite (56) over a sweep of fuzzy scalings.

Every configuration is run on the same initial states, once with the paper's
disturbance (ISE and settling after t1) and once undisturbed (the decay rate
of ||e_bar|| toward 0, which the disturbance's forced response would floor).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from analysis.fuzzy import composite as C
from analysis.simulation import disturbances as D
from analysis.simulation.disturbances import of_params
from analysis.fuzzy.inference import FuzzyParams, slope_at_origin
from analysis.params import Params

# Chosen initial states besides params.simulation.initial_state (the paper gives
# none for Figure 5 beyond the plot): depth offsets inside B_r, and pitch-rate
# offsets that start outside B_r (||e_bar(0)|| ~ 0.31 > r ~ 0.27). Depth offsets
# |x1(0)| >= 0.27 m with x2 = x3 = 0 leave the controller's domain before reaching
# B_r under (21) alone (the depth rate is capped at 1.54 m/s), so no state with a
# larger depth error can be compared.
EXTRA_STATES = ((-0.15, 0.0, 0.0), (0.2, 0.0, 0.0), (0.0, 0.0, 20.0), (0.0, 0.0, -20.0),
                (0.2, 0.2, -10.0))


REFERENCE_SIGMA = 0.1   # the sigma (the paper's) for which EXTRA_STATES and FuzzyParams were set


def comparison_states(params: Params, radius: float | None = None,
                      reference_radius: float | None = None) -> np.ndarray:
    """Initial states of the comparison, shape (B, 3): params.simulation.initial_state and
    EXTRA_STATES rescaled for the parameters' sigma and radius r of B_r.

    Depth offsets scale by min(r / r0, sigma / 0.1) (they must stay inside B_r and inside
    the depth region of attraction, which shrinks about as sigma); pitch rates scale so
    that sigma^2 |x3| / r, hence ||e_bar(0)|| / r, is unchanged. The identity on the
    paper's sigma and r (r0 = reference_radius; no rescaling when either is None).
    """
    sigma = params.controller.sigma
    extra = np.array(EXTRA_STATES, float)
    if radius is not None and reference_radius and (sigma, radius) != (REFERENCE_SIGMA, reference_radius):
        extra[:, 0] *= min(radius / reference_radius, sigma / REFERENCE_SIGMA)
        extra[:, 2] *= (radius / reference_radius) * (REFERENCE_SIGMA / sigma) ** 2
    return np.vstack([np.array(params.simulation.initial_state, float)[None], extra])


def scaled_fuzzy(base: FuzzyParams, sigma: float, radius: float, reference_radius: float) -> FuzzyParams:
    """The default universes rescaled for other parameters: e_range with r (it is chosen
    about r), edot_range = e_range / sigma (on B_r, |e2| <= r / sigma); `base` itself on
    the paper's sigma and r."""
    if (sigma, radius) == (REFERENCE_SIGMA, reference_radius):
        return base
    e_range = base.e_range * radius / reference_radius
    return replace(base, e_range=e_range,
                   edot_range=e_range / sigma * (base.edot_range * REFERENCE_SIGMA / base.e_range))


@dataclass(frozen=True)
class SweepSpec:
    """The grid of fuzzy scalings, relative to a base FuzzyParams.

    e_range = base.e_range * e_factor; edot_range = base.edot_range * e_factor * edot_factor.
    rate_gain : a configuration "improves convergence" when, on every initial state,
        it stays in the domain, its decay rate is >= rate_gain x the feedback-only
        rate ("significantly": 10 %), and its ISE after t1 is not larger.
    """
    signs: tuple[int, ...] = (1, -1)
    u_ranges: tuple[float, ...] = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
    e_factors: tuple[float, ...] = (0.5, 1.0, 2.0)
    edot_factors: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0)
    window: float = 8.0
    t_final: float = 10.0
    dt: float = 0.005
    rate_gain: float = 1.10

    def configs(self, base: FuzzyParams) -> tuple[FuzzyParams, ...]:
        return tuple(replace(base, sign=s, u_range=u, e_range=base.e_range * ef,
                             edot_range=base.edot_range * ef * df)
                     for s in self.signs for u in self.u_ranges
                     for ef in self.e_factors for df in self.edot_factors)


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Measures of the baseline and of every configuration (C configurations, B states).

    baseline, baseline_still : Measures of (21) with / without the disturbance
    disturbed, still : tuple of C Measures of (56)
    linear : ndarray, shape (C,), decay rate of the loop linearised at e = 0
    baseline_linear : the same for (21) alone
    """
    spec: SweepSpec
    states: np.ndarray
    configs: tuple[FuzzyParams, ...]
    baseline: C.Measures
    baseline_still: C.Measures
    disturbed: tuple[C.Measures, ...]
    still: tuple[C.Measures, ...]
    linear: np.ndarray
    baseline_linear: float

    def completed(self) -> np.ndarray:
        """(C,) every trajectory stayed in the domain, disturbed and undisturbed."""
        return np.array([d.completed.all() and s.completed.all()
                         for d, s in zip(self.disturbed, self.still)])

    def rate_ratio(self) -> np.ndarray:
        """(C, B) composite decay rate / feedback-only decay rate (0 where not comparable)."""
        return np.array([_ratio(s.rate, self.baseline_still.rate, s.completed & self.baseline_still.completed)
                         for s in self.still])

    def ise_ratio(self) -> np.ndarray:
        """(C, B) composite ISE after t1 / feedback-only ISE (0 where not comparable)."""
        return np.array([_ratio(d.ise, self.baseline.ise, d.completed & self.baseline.completed)
                         for d in self.disturbed])

    def settle_ratio(self) -> np.ndarray:
        """(C, B) composite settling time / feedback-only settling time (0 where not comparable)."""
        return np.array([_ratio(d.settle, self.baseline.settle, d.completed & self.baseline.completed)
                         for d in self.disturbed])

    def incomparable(self) -> int:
        """Runs where (21) alone left the domain or its measure is 0: no ratio is defined there,
        and the rate ratio 0 keeps such a configuration from counting as an improvement."""
        base = self.baseline.completed & self.baseline_still.completed
        return int((~base | (self.baseline_still.rate <= 0) | (self.baseline.ise <= 0)
                    | (self.baseline.settle <= 0)).sum())

    def improves(self) -> np.ndarray:
        """(C,) the configuration improves convergence in the sense of SweepSpec."""
        return (self.completed() & (self.rate_ratio().min(axis=1) >= self.spec.rate_gain)
                & (self.ise_ratio().max(axis=1) <= 1.0))

    def exits(self) -> np.ndarray:
        """(C,) total number of exits from B_r after t1, over all runs."""
        return np.array([int(d.exits.sum() + s.exits.sum())
                         for d, s in zip(self.disturbed, self.still)])


def _ratio(num: np.ndarray, den: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """num / den where ok and den > 0, else 0 (finite everywhere)."""
    return np.divide(num, den, out=np.zeros(np.shape(num)), where=ok & (den > 0))


def run_sweep(params: Params, radius: float, spec: SweepSpec | None = None,
              base: FuzzyParams | None = None, table: C.NormalisedMap | None = None,
              states: np.ndarray | None = None) -> SweepResult:
    """Run the baseline and every configuration of `spec` (and `base`) on the comparison states."""
    spec = SweepSpec() if spec is None else spec
    base = FuzzyParams() if base is None else base
    table = C.tabulate() if table is None else table
    x0 = comparison_states(params) if states is None else np.atleast_2d(states)
    configs = spec.configs(base)
    if base not in configs:  # the base (e.g. a [fuzzy] section's choice) is always measured
        configs = (base,) + configs
    runs = _measured(params, (None,) + configs, x0, radius, spec, table)
    base_d, base_s = runs[0]
    runs = runs[1:]
    slopes = slope_at_origin()
    linear = np.array([C.linear_rate(params, fp, slopes) for fp in configs])
    base_linear = C.linear_rate(params, None, slopes)
    return SweepResult(spec, x0, configs, base_d, base_s, tuple(r[0] for r in runs),
                       tuple(r[1] for r in runs), linear, base_linear)


CALL_ROWS = 512  # trajectories per kernel call: 8 chunks of 64 lanes, ~30 MB of samples


def _rows(m: C.Measures, rows: slice) -> C.Measures:
    return C.Measures(*(getattr(m, f.name)[rows] for f in fields(C.Measures)))


def _measured(params: Params, fps, x0: np.ndarray, radius: float, spec: SweepSpec,
              table) -> list:
    """[(disturbed, undisturbed) Measures] per configuration of fps (None = feedback
    only), from a few large kernel calls: each holds several configurations, each from
    every state with the paper's disturbance and without one (CALL_ROWS trajectories)."""
    n = len(x0)
    both = D.concatenate([of_params(params, n), C.zero_disturbance(n)])
    per_call = max(1, CALL_ROWS // (2 * n))
    out = []
    for start in range(0, len(fps), per_call):
        group = fps[start:start + per_call]
        tr = C.simulate_configs(params, group, np.concatenate([x0, x0]), radius, table=table,
                                disturbance=D.concatenate([both] * len(group)),
                                t_final=spec.t_final, dt=spec.dt)
        m = C.measures(tr, radius, spec.window)
        out += [(_rows(m, slice(2 * n * i, 2 * n * i + n)),
                 _rows(m, slice(2 * n * i + n, 2 * n * (i + 1)))) for i in range(len(group))]
    return out


def depth_starts(params: Params, radius: float, offsets=(1.01, 1.2, 1.5)) -> list[dict]:
    """Under (21) alone, from x1(0) = offset * r (x2 = x3 = 0, outside B_r): does the
    trajectory touch B_r before leaving the controller's domain? One dict per offset."""
    x0 = np.array([[k * radius, 0.0, 0.0] for k in offsets])
    tr = C.simulate(params, None, x0, radius, t_final=2.0)
    t1 = tr.monitor("switch_time")
    return [{"x0": x0[i].tolist(), "t1": float(t1[i]), "touched": bool(t1[i] >= 0),
             "exit": tr.exit(i).reason, "exit_time": tr.exit(i).time} for i in range(len(x0))]
