"""The design spec: the vehicle's limits and uncertainties, the task, the starts that must be
covered, and which parameters are free, validated when built (one error naming the field).

Layout of a SPEC.toml (every table optional; defaults: the paper's vehicle with the suite's
practice defaults, analysis/paper.toml [simulation] and [practice]):

    params = "mine.toml"                # base parameter file, relative to the spec
    [vehicle]
    actuator_limit_deg = 20.0           # stern-plane limit           (0, 90]
    rate_limit_deg_s = 40.0             # stern-plane rate limit      [1e-3, 1e4]
    sample_period = 0.02                # ZOH period [s]              whole multiple of 0.01, <= 10
    noise_std = [0.01, 0.0017, 0.0035]  # sensor noise std (depth m, pitch rad, rate rad/s)
    gain_ratio = [0.285, 1.0]           # true input gain / the model's, [lo, hi] in [0.05, 20];
                                        # default: 1 and the ratio (60) implies, F_q u0^2/m_q / k
    [disturbance]                       # d_q = amplitude sin(frequency t), |d_q| <= amplitude
    amplitude = 0.5
    frequency = 1.0
    [reference]                         # y_t = amplitude sin(frequency t)
    amplitude = 1.0
    frequency = 0.1
    [starts]                            # level starts x2 = x3 = 0 that must track
    depth_errors = [-0.1, 0.1]          # [lo, hi] m
    count = 5                           # Monte-Carlo starts on that range, 2..50
    t_final = 60                        # s, whole, [20, 600]
    track_tol = 0.05                    # m: tail (t >= t_final/2) max |e1| at most this
    [search]
    controllers = ["feedback", "lqr"]   # (21) and the LQR baseline
    samples = 16                        # Sobol points per controller, 1..256
    refine = 2                          # rounds of coordinate steps around the Pareto set, 0..12
    seed = 0
    objectives = ["tracking", "certified", "actuator", "robustness"]   # of OBJECTIVES
    [checks]                            # which judgements run (all true by default)
    certificate = true
    monte_carlo = true
    theorem4 = true
    sampled = true                      # the critical ZOH period
    [requirements]                      # what a design must satisfy to be feasible
    robust = true                       # linearised loop Hurwitz over the whole gain range
    sampled = true                      # critical ZOH period above the spec's
    track = true                        # every Monte-Carlo run tracks
    theorem4 = false                    # Theorem 4's hypotheses (A_pvc Hurwitz, N2 > 0)
    [free.feedback]                     # ranges [lo, hi] of (21)'s free parameters
    sigma = [0.05, 0.4]
    gains = [[0.5, 3.0], [0.5, 6.0], [0.5, 6.0]]   # n1, n2, n3 (a fixed entry: lo = hi)
    delta = [1.0, 3.0]                  # optional
    [free.lqr]                          # LQR weights on the linearisation
    q = [[1.0, 1000.0], [0.1, 100.0], [0.1, 100.0]]
    r = [0.1, 100.0]
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from analysis._checks import (PRACTICE_TABLE_STEP, ParameterError, _actuator, _bounded, _finite,
                              _level, _period, _positive, _seed, _size, _vector, _whole)
from analysis._reader import read_toml
from analysis.params import Params, load

OBJECTIVES = {   # name: (row column, sense) -- "min" is better smaller
    "tracking": ("mc_tail_error_m", "min"),
    "certified": ("cert_width_m", "max"),
    "actuator": ("mc_rms_u_deg", "min"),
    "robustness": ("robust_margin", "max"),
    "noise": ("noise_command_deg", "min"),
}
CONTROLLERS = ("feedback", "lqr")
# parameter ranges of the free axes (the parameter file's own ranges, analysis/_checks.py)
FREE_RANGES = {"sigma": (0.01, 10.0), "gains": (1e-3, 1e3), "delta": (1e-3, 1e3),
               "q": (1e-3, 1e3), "r": (1e-3, 1e3)}
FREE_KEYS = {"feedback": ("sigma", "gains", "delta"), "lqr": ("q", "r")}
# the free ranges when a spec names a controller without a [free.<controller>] table (chosen:
# sigma around the paper's 0.1, gains around its 1.5, LQR weights around Bryson's rule of
# analysis/paper.toml [practice], each a decade or more either side)
DEFAULT_FREE = {"feedback": {"sigma": [0.05, 0.4], "gains": [[0.3, 3.0], [0.5, 6.0], [0.5, 6.0]]},
                "lqr": {"q": [[1.0, 1000.0], [0.1, 100.0], [0.1, 100.0]], "r": [0.3, 30.0]}}
GAIN_RATIO = (0.05, 20.0)   # beyond, the Routh set in the ratio is not the question asked


class DesignSpecError(ParameterError):
    """A design spec is malformed (names the field)."""


@dataclass(frozen=True)
class Axis:
    """One free scalar: its name in the parameter file, its range, log-scaled or not."""
    name: str
    lo: float
    hi: float
    log: bool

    @property
    def fixed(self) -> bool:
        return self.lo == self.hi


@dataclass(frozen=True)
class DesignSpec:
    """A validated design spec (see the module docstring)."""
    path: Path | None
    base: Params
    gain_ratio: tuple[float, float]
    depth_errors: tuple[float, float]
    count: int
    t_final: float
    track_tol: float
    controllers: tuple[str, ...]
    samples: int
    refine: int
    seed: int
    objectives: tuple[str, ...]
    checks: Mapping[str, bool]
    requirements: Mapping[str, bool]
    free: Mapping[str, tuple[Axis, ...]]

    @property
    def actuator_limit_deg(self) -> float:
        return self.base.simulation.actuator_limit_deg

    def settings(self) -> dict[str, Any]:
        """What a candidate's judgement depends on besides its Params (JSON-able)."""
        return {"gain_ratio": list(self.gain_ratio), "depth_errors": list(self.depth_errors),
                "count": self.count, "t_final": self.t_final, "track_tol": self.track_tol,
                "checks": dict(self.checks), "requirements": dict(self.requirements)}


TABLES = {"params": None, "vehicle": ("actuator_limit_deg", "rate_limit_deg_s", "sample_period",
                                      "noise_std", "gain_ratio"),
          "disturbance": ("amplitude", "frequency"), "reference": ("amplitude", "frequency"),
          "starts": ("depth_errors", "count", "t_final", "track_tol"),
          "search": ("controllers", "samples", "refine", "seed", "objectives"),
          "checks": ("certificate", "monte_carlo", "theorem4", "sampled"),
          "requirements": ("robust", "sampled", "track", "theorem4"),
          "free": CONTROLLERS}


def implied_ratio_range(base: Params) -> list[float]:
    """[lo, hi] spanning 1 (the model) and the ratio (60)'s physical values imply,
    F_q u0^2 / m_q over the model's input gain (0.285 for the paper's numbers)."""
    from analysis.practice import model_coefficients, physics_coefficients
    r = float(physics_coefficients(base).k / model_coefficients(base).k)
    return [min(r, 1.0), max(r, 1.0)]


def _unknown(where: str, key: str, known) -> DesignSpecError:
    near = difflib.get_close_matches(key, list(known), n=1)
    hint = f" (did you mean {near[0]!r}?)" if near else f"; expected one of {sorted(known)}"
    return DesignSpecError(f"unknown key {where}{key}{hint}")


def _table(data: Mapping, name: str) -> Mapping:
    value = data.get(name, {})
    if not isinstance(value, Mapping):
        raise DesignSpecError(f"[{name}] must be a table, got {value!r}"[:200])
    return value


def _check_keys(data: Mapping) -> None:
    for key, value in data.items():
        if key not in TABLES:
            raise _unknown("", key, TABLES)
        if TABLES[key] is None:
            continue
        table = _table(data, key)
        for sub in table:
            if sub not in TABLES[key]:
                raise _unknown(f"{key}.", sub, TABLES[key])
        if key == "free":
            for ctrl in table:
                for sub in _table(table, ctrl):
                    if sub not in FREE_KEYS[ctrl]:
                        raise _unknown(f"free.{ctrl}.", sub, FREE_KEYS[ctrl])


def _range(key: str, value: Any, lo: float, hi: float) -> tuple[float, float]:
    pair = _vector(2, _finite)(key, value)
    if not lo <= pair[0] <= pair[1] <= hi:
        raise DesignSpecError(f"{key} must be [lo, hi] with {lo:g} <= lo <= hi <= {hi:g}, "
                              f"got {list(pair)!r}")
    return pair


def _bool(key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise DesignSpecError(f"{key} must be true or false, got {value!r}")
    return value


def _names(key: str, value: Any, allowed) -> tuple[str, ...]:
    if (not isinstance(value, list) or not value or len(set(value)) != len(value)
            or not all(isinstance(v, str) for v in value)):
        raise DesignSpecError(f"{key} must be a non-empty list of distinct names, got {value!r}"[:200])
    for v in value:
        if v not in allowed:
            near = difflib.get_close_matches(v, list(allowed), n=1)
            raise DesignSpecError(f"{key}: unknown {v!r}"
                                  + (f" (did you mean {near[0]!r}?)" if near else
                                     f"; expected some of {list(allowed)}"))
    return tuple(value)


def _axes(ctrl: str, table: Mapping, base: Params) -> tuple[Axis, ...]:
    out = []
    for key in FREE_KEYS[ctrl]:
        if key not in table:
            continue
        lo, hi = FREE_RANGES[key]
        where = f"free.{ctrl}.{key}"
        if key in ("gains", "q"):
            value = table[key]
            if not isinstance(value, list) or len(value) != 3:
                raise DesignSpecError(f"{where} must be 3 ranges [lo, hi], got {value!r}"[:200])
            for i, v in enumerate(value):
                pair = _range(f"{where}[{i}]", v, lo, hi)
                out.append(Axis(f"{key}[{i}]", *pair, log=True))
        else:
            pair = _range(where, table[key], lo, hi)
            out.append(Axis(key, *pair, log=key != "sigma"))
    return tuple(out)


def _base(data: Mapping, path: Path | None) -> Params:
    ref = data.get("params")
    if ref is not None and not isinstance(ref, str):
        raise DesignSpecError(f"params must be a file name, got {ref!r}")
    where = None if ref is None else (path.parent / ref if path else Path(ref))
    base = load(where)
    v, d, r = _table(data, "vehicle"), _table(data, "disturbance"), _table(data, "reference")
    over = {"simulation": {}, "practice": {}, "disturbance": {}, "reference": {}}
    if "actuator_limit_deg" in v:
        over["simulation"]["actuator_limit_deg"] = _actuator("vehicle.actuator_limit_deg",
                                                              v["actuator_limit_deg"])
    for key, target, check in (("rate_limit_deg_s", "rate_limit_deg_s",
                                _bounded(_positive, 1e-3, 1e4, "a fin servo's range")),
                               ("sample_period", "sensor_period", _period(PRACTICE_TABLE_STEP)),
                               ("noise_std", "noise_std", _vector(3, _level))):
        if key in v:
            over["practice"][target] = check(f"vehicle.{key}", v[key])
    for key in ("amplitude", "frequency"):
        if key in d:
            over["disturbance"][key] = d[key]
        if key in r:
            over["reference"][key] = r[key]
    try:
        return base.replace({k: t for k, t in over.items() if t})
    except ParameterError as exc:   # the parameter set's own message names the key
        raise DesignSpecError(str(exc)) from None


def from_mapping(data: Mapping, path: Path | None = None) -> DesignSpec:
    """Validate a parsed spec (raises DesignSpecError naming the field)."""
    try:
        return _from_mapping(data, path)
    except DesignSpecError:
        raise
    except ParameterError as exc:   # a value checker of analysis._checks: it names the field
        raise DesignSpecError(str(exc)) from None


def _from_mapping(data: Mapping, path: Path | None) -> DesignSpec:
    if not isinstance(data, Mapping):
        raise DesignSpecError(f"a design spec must be a table, got {data!r}"[:200])
    _check_keys(data)
    base = _base(data, path)
    v, st, se = _table(data, "vehicle"), _table(data, "starts"), _table(data, "search")
    ratio = _range("vehicle.gain_ratio", v.get("gain_ratio", implied_ratio_range(base)), *GAIN_RATIO)
    depths = _range("starts.depth_errors", st.get("depth_errors", [-0.1, 0.1]), -10.0, 10.0)
    count = _whole(2, 50, "each start is a run")("starts.count", st.get("count", 5))
    t_final = _whole(20, 600, "whole seconds")("starts.t_final", st.get("t_final", 60))
    tol = _size("starts.track_tol", st.get("track_tol", base.practice.track_tol))
    controllers = _names("search.controllers", se.get("controllers", list(CONTROLLERS)), CONTROLLERS)
    samples = _whole(1, 256, "each sample is a design evaluated")("search.samples", se.get("samples", 16))
    refine = _whole(0, 12)("search.refine", se.get("refine", 2))
    seed = _seed("search.seed", se.get("seed", 0))
    objectives = _names("search.objectives", se.get("objectives", list(OBJECTIVES)[:4]), OBJECTIVES)
    ch, rq = _table(data, "checks"), _table(data, "requirements")
    checks = {k: _bool(f"checks.{k}", ch.get(k, True)) for k in TABLES["checks"]}
    defaults = {"robust": True, "sampled": True, "track": True, "theorem4": False}
    reqs = {k: _bool(f"requirements.{k}", rq.get(k, defaults[k])) for k in defaults}
    for req, check in (("track", "monte_carlo"), ("theorem4", "theorem4"), ("sampled", "sampled")):
        if reqs[req] and not checks[check]:
            raise DesignSpecError(f"requirements.{req} needs checks.{check} = true")
    free_t = _table(data, "free")
    free = {c: _axes(c, _table(free_t, c) if c in free_t else DEFAULT_FREE[c], base)
            for c in controllers}
    for c in controllers:
        if not any(not a.fixed for a in free[c]) and samples > 1:
            raise DesignSpecError(f"free.{c} has no free parameter (give a range with lo < hi)")
    return DesignSpec(path, base, ratio, depths, count, float(t_final), tol, controllers, samples,
                      refine, seed, objectives, checks, reqs, free)


def load_spec(path: str | Path) -> DesignSpec:
    """Read and validate the spec at `path` (DesignSpecError on any problem)."""
    path = Path(path)
    data = read_toml(path, "design spec", DesignSpecError)   # the nesting limit before parsing
    return from_mapping(data, path)


def default_spec() -> DesignSpec:
    """The default spec: the paper's vehicle, the practice defaults, both controllers."""
    return from_mapping({})


def log_or_linear(axis: Axis, u: float) -> float:
    """The value at fraction u in [0, 1] of the axis (geometric for log axes)."""
    if axis.log:
        return math.exp(math.log(axis.lo) + u * (math.log(axis.hi) - math.log(axis.lo)))
    return axis.lo + u * (axis.hi - axis.lo)
