"""The design search: a seeded space-filling design over the free parameters (scipy.stats.qmc
Sobol), refined by coordinate steps around the non-dominated designs, and the Pareto set.

Candidates live in unit coordinates u in [0, 1]^d of the free axes (geometric for log axes,
`spec.log_or_linear`); `candidate_params` turns one into a validated Params. The search
does not evaluate anything itself: it hands lists of candidates to `evaluate(cands) ->
rows` (the caller's: in-process, or Dask tasks in reproduce/design), so it stays pure.

Refinement (chosen): round j steps each coordinate of each Pareto design by +-h_j,
h_j = 0.25 / 2^j of the axis (clipped to [0, 1]); a step that stays non-dominated is kept
and the next round steps half as far around it. On a one-parameter family whose best
design lies on a feasibility edge (a Routh bound), this is a bisection of that edge.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any, Callable

from analysis.design.spec import OBJECTIVES, DesignSpec, log_or_linear
from analysis.params import Params


@dataclass(frozen=True)
class Candidate:
    """One design to evaluate: the controller and its unit coordinates on the free axes."""
    controller: str
    u: tuple[float, ...]

    def values(self, spec: DesignSpec) -> dict[str, float]:
        axes = spec.free[self.controller]
        return {a.name: (a.lo if a.fixed else log_or_linear(a, x)) for a, x in zip(axes, self.u)}


def candidate_params(spec: DesignSpec, controller: str, values: dict[str, float]) -> Params:
    """The base parameters with the candidate's values in their keys (validated)."""
    b = spec.base
    if controller == "lqr":
        q = [values.get(f"q[{i}]", b.practice.lqr_q[i]) for i in range(3)]
        return b.replace({"practice": {"lqr_q": q, "lqr_r": values.get("r", b.practice.lqr_r)}})
    gains = [values.get(f"gains[{i}]", b.controller.gains[i]) for i in range(3)]
    over = {"controller": {"gains": gains, "sigma": values.get("sigma", b.controller.sigma)}}
    if "delta" in values:
        over["proof"] = {"delta": values["delta"]}
    return b.replace(over)


def initial(spec: DesignSpec) -> list[Candidate]:
    """spec.samples Sobol points (scrambled, seeded) per controller."""
    out = []
    for k, ctrl in enumerate(spec.controllers):
        d = len(spec.free[ctrl])
        if d == 0:
            out.append(Candidate(ctrl, ()))
            continue
        from scipy.stats import qmc   # scipy.stats: half a second to import, only for a search
        sampler = qmc.Sobol(d, scramble=True, seed=spec.seed + k)
        with warnings.catch_warnings():   # balance of a non-power-of-2 count: fine here
            warnings.simplefilter("ignore", UserWarning)
            pts = sampler.random(spec.samples)
        out += [Candidate(ctrl, tuple(float(v) for v in p)) for p in pts]
    return out


def _score(row: dict, name: str) -> float:
    """The objective as 'smaller is better' (NaN/None -> +inf: worst)."""
    col, sense = OBJECTIVES[name]
    v = row.get(col)
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return math.inf
    return float(v) if sense == "min" else -float(v)


def pareto(rows: list[dict], objectives) -> list[int]:
    """Indices of the feasible rows no other feasible row dominates (<= everywhere, < once)."""
    idx = [i for i, r in enumerate(rows) if r.get("feasible") and not r.get("error")]
    scores = {i: [_score(rows[i], o) for o in objectives] for i in idx}
    front = []
    for i in idx:
        si = scores[i]
        dominated = any(all(a <= b for a, b in zip(scores[j], si)) and
                        any(a < b for a, b in zip(scores[j], si)) for j in idx if j != i)
        if not dominated:
            front.append(i)
    # one representative per identical score vector (a refinement step can land on a point twice)
    seen, out = set(), []
    for i in front:
        key = tuple(scores[i])
        if key not in seen:
            seen.add(key)
            out.append(i)
    return out


def steps(spec: DesignSpec, around: list[Candidate], round_: int) -> list[Candidate]:
    """Coordinate steps +-0.25 / 2^round_ of every free axis around each candidate."""
    h = 0.25 / 2**round_
    out = []
    for c in around:
        axes = spec.free[c.controller]
        for j, a in enumerate(axes):
            if a.fixed:
                continue
            for sgn in (1.0, -1.0):
                u = list(c.u)
                u[j] = min(1.0, max(0.0, u[j] + sgn * h))
                if tuple(u) != c.u:
                    out.append(Candidate(c.controller, tuple(u)))
    return out


@dataclass(frozen=True)
class SearchResult:
    """Every candidate evaluated (in order), its row, and the Pareto set (indices)."""
    candidates: tuple[Candidate, ...]
    rows: tuple[dict[str, Any], ...]
    front: tuple[int, ...]


def search(spec: DesignSpec, evaluate: Callable[[list[Candidate]], list[dict]]) -> SearchResult:
    """Sobol design, then spec.refine rounds of coordinate steps around the Pareto set."""
    cands = initial(spec)
    rows = list(evaluate(cands))
    seen = set(cands)
    for j in range(spec.refine):
        front = pareto(rows, spec.objectives)
        new = [c for c in steps(spec, [cands[i] for i in front], j) if c not in seen]
        if not new:
            continue
        seen.update(new)
        cands += new
        rows += list(evaluate(new))
    return SearchResult(tuple(cands), tuple(rows), tuple(pareto(rows, spec.objectives)))
