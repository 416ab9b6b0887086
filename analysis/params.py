"""Parameters: the paper's set (shipped TOML) and validated user overrides.

Every value is validated when the parameter set is built; an error names the
key, what was expected and what was given.
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

# the value checkers and their ranges live in analysis._checks; every name stays importable here
from analysis._checks import (  # noqa: F401
    DELTA_RULES, PRACTICE_STEP, PRACTICE_TABLE_STEP, T_FINAL_MAX, T_FINAL_MIN,
    ParameterError, _SCALE, _actuator, _bounded, _coef, _cos_min, _delta, _finite,
    _fraction, _frequency, _level, _list_of, _magnitude, _mc_size, _multiple_of,
    _nonnegative, _nonzero, _period, _pitch, _positive, _seed, _sigma, _sign, _size, _state,
    _t_final, _u_max, _vector, _whole)

from analysis._reader import MAX_FILE_BYTES, parse_toml, quote  # noqa: F401
from analysis._reader import read_text as _reader_text


@dataclass(frozen=True)
class Physical:
    """Eq. (60): physical values of the diving model."""
    m_q: float
    F_q: float
    u0: float
    theta1: float
    theta7: float


@dataclass(frozen=True)
class Model:
    """Eq. (61) as printed: x1' = -c sin x2, x2' = x3, x3' = x3/a + sin(x2)/b + k u + d."""
    depth_coef: float
    x3_divisor: float
    sin_divisor: float
    input_gain: float


@dataclass(frozen=True)
class Disturbance:
    """theta_d = amplitude * sin(frequency * t); |theta_u| <= uncertainty_bound."""
    amplitude: float
    frequency: float
    uncertainty_bound: float

    @property
    def bound(self) -> float:
        """sup |theta_d + theta_u| used by (23e), (46)-(49)."""
        return self.amplitude + self.uncertainty_bound


@dataclass(frozen=True)
class Reference:
    """y_t = amplitude * sin(frequency * t)."""
    amplitude: float
    frequency: float


@dataclass(frozen=True)
class Controller:
    """Gains n_1..n_r of (14) and the scaling sigma of (11)."""
    gains: tuple[float, ...]
    sigma: float


@dataclass(frozen=True)
class Proof:
    """Constants of the proof of Theorem 4 the paper does not state."""
    delta: float | str
    mu: float


@dataclass(frozen=True)
class Domain:
    """The suite's state domain: |x2| <= pitch_max."""
    pitch_max: float


@dataclass(frozen=True)
class Simulation:
    """Scenario constants for the dynamic claims."""
    t_final: float
    initial_state: tuple[float, ...]
    cos_min: float
    u_max: float
    mc_size: int
    mc_seed: int
    actuator_limit_deg: float


@dataclass(frozen=True)
class Fuzzy:
    """Section 2.2's Mamdani controller; the universes (Figure 2) are lost, so all chosen."""
    e_range: float
    edot_range: float
    u_range: float
    sign: int


@dataclass(frozen=True)
class Practice:
    """Constants of the practical checks (baseline weights, grids, limits, noise); all chosen."""
    lqr_q: tuple[float, ...]
    lqr_r: float
    sigma_grid: tuple[float, ...]
    track_tol: float
    rate_limit_deg_s: float
    uncertainty: float
    mc_plants: int
    noise_std: tuple[float, ...]
    noise_scales: tuple[float, ...]
    sensor_period: float
    sample_periods: tuple[float, ...]


_SCHEMA: dict[str, tuple[type, dict[str, Any]]] = {
    "physical": (Physical, dict(m_q=_size, F_q=_coef, u0=_size,
                                theta1=_magnitude, theta7=_magnitude)),
    "model": (Model, dict(depth_coef=_coef, x3_divisor=_coef, sin_divisor=_coef,
                          input_gain=_coef)),
    "disturbance": (Disturbance, dict(amplitude=_level, frequency=_frequency,
                                      uncertainty_bound=_level)),
    "reference": (Reference, dict(amplitude=_magnitude, frequency=_frequency)),
    "controller": (Controller, dict(gains=_vector(3, _coef), sigma=_sigma)),
    "proof": (Proof, dict(delta=_delta, mu=_bounded(_positive, 1e-6, 1e6, _SCALE))),
    "domain": (Domain, dict(pitch_max=_pitch)),
    "simulation": (Simulation, dict(t_final=_t_final, initial_state=_vector(3, _state),
                                    cos_min=_cos_min, u_max=_u_max, mc_size=_mc_size,
                                    mc_seed=_seed, actuator_limit_deg=_actuator)),
    "fuzzy": (Fuzzy, dict(e_range=_size, edot_range=_size, u_range=_size, sign=_sign)),
    "practice": (Practice, dict(lqr_q=_vector(3, _size), lqr_r=_size,
                                sigma_grid=_list_of(_sigma), track_tol=_size,
                                rate_limit_deg_s=_bounded(_positive, 1e-3, 1e4, _SCALE),
                                uncertainty=_fraction,
                                mc_plants=_whole(10, 10_000, "each plant is a run; time grows with it"),
                                noise_std=_vector(3, _level), noise_scales=_list_of(_size),
                                sensor_period=_period(PRACTICE_TABLE_STEP),
                                sample_periods=_list_of(_period(PRACTICE_STEP), 30))),
}


def _consistent(p: "Params", given: frozenset[str] = frozenset()) -> None:
    """Checks across keys, so that no claim is judged vacuously or on an undefined value.
    Each message names the key the user set (`given`, dotted): a pitch_max that leaves no
    room for the default cos_min is refused as domain.pitch_max, not as simulation.cos_min."""
    x2, pitch = p.simulation.initial_state[1], p.domain.pitch_max
    if abs(x2) > pitch:
        if "domain.pitch_max" in given and "simulation.initial_state" not in given:
            raise ParameterError(f"domain.pitch_max must be >= |simulation.initial_state[1]| "
                                 f"= {abs(x2)!r} (the start must lie in the domain), got {pitch!r}")
        raise ParameterError(f"simulation.initial_state[1] (pitch) must satisfy |x2| <= "
                             f"domain.pitch_max = {pitch!r}, got {x2!r}")
    cos_min = p.simulation.cos_min
    if cos_min >= math.cos(pitch):
        if "domain.pitch_max" in given and "simulation.cos_min" not in given:
            raise ParameterError(f"domain.pitch_max must be < acos(simulation.cos_min) = "
                                 f"{math.acos(cos_min)!r} (runs stop where cos x2 < cos_min = "
                                 f"{cos_min:g}, inside the domain otherwise), got {pitch!r}")
        raise ParameterError(f"simulation.cos_min must be < cos(domain.pitch_max) = "
                             f"{math.cos(pitch):.6g} (else runs stop inside the "
                             f"domain), got {cos_min!r}")
    rate = abs(p.reference.amplitude * p.reference.frequency)
    if rate >= abs(p.model.depth_coef):
        if "model.depth_coef" in given and not {"reference.amplitude", "reference.frequency"} & given:
            raise ParameterError(f"model.depth_coef must satisfy |depth_coef| > reference.amplitude "
                                 f"* reference.frequency = {rate!r} (|x1'| <= |depth_coef|), "
                                 f"got {p.model.depth_coef!r}")
        raise ParameterError(f"reference.amplitude * reference.frequency must be below "
                             f"|model.depth_coef| = {abs(p.model.depth_coef)!r} (|x1'| <= "
                             f"|depth_coef|, so no faster reference can be tracked), got {rate!r}")


@dataclass(frozen=True)
class Params:
    """A complete, validated parameter set."""
    physical: Physical
    model: Model
    disturbance: Disturbance
    reference: Reference
    controller: Controller
    proof: Proof
    domain: Domain
    simulation: Simulation
    fuzzy: Fuzzy
    practice: Practice

    def to_dict(self) -> dict[str, dict[str, Any]]:
        out = {}
        for f in fields(self):
            section = getattr(self, f.name)
            out[f.name] = {g.name: _plain(getattr(section, g.name)) for g in fields(section)}
        return out

    def digest(self) -> str:
        """sha256 of the canonical JSON of the parameters."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def replace(self, overrides: Mapping[str, Mapping[str, Any]]) -> "Params":
        """A new validated set with `overrides` ({section: {key: value}}) applied."""
        given = frozenset(f"{s}.{k}" for s, t in overrides.items() if isinstance(t, Mapping)
                          for k in t) if isinstance(overrides, Mapping) else frozenset()
        return from_mapping(_merge(self.to_dict(), overrides), given)


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def _merge(base: dict, overrides: Mapping) -> dict:
    if not isinstance(overrides, Mapping):
        raise ParameterError(f"parameter file must be a table of sections, got {quote(overrides)}")
    merged = {k: dict(v) for k, v in base.items()}
    for section, table in overrides.items():
        if section not in _SCHEMA:
            raise ParameterError(
                f"unknown section [{section}]; expected one of {sorted(_SCHEMA)}")
        if not isinstance(table, Mapping):
            raise ParameterError(f"[{section}] must be a table of keys, got {quote(table)}")
        for key, value in table.items():
            if key not in _SCHEMA[section][1]:
                raise ParameterError(
                    f"unknown key {section}.{key}; expected one of {sorted(_SCHEMA[section][1])}")
            merged[section][key] = value
    return merged


def from_mapping(data: Mapping[str, Mapping[str, Any]],
                 given: frozenset[str] = frozenset()) -> Params:
    """Validate a complete mapping {section: {key: value}} into Params (`given`: the dotted
    keys the user set, which the cross-key messages name)."""
    built = {}
    for section, (cls, checks) in _SCHEMA.items():
        table = data.get(section)
        if not isinstance(table, Mapping):
            raise ParameterError(f"missing section [{section}]")
        unknown = sorted(set(table) - set(checks))
        if unknown:
            raise ParameterError(f"unknown key {section}.{unknown[0]}")
        values = {}
        for key, check in checks.items():
            if key not in table:
                raise ParameterError(f"missing key {section}.{key}")
            values[key] = check(f"{section}.{key}", table[key])
        built[section] = cls(**values)
    params = Params(**built)
    _consistent(params, given)
    return params


def _read_toml(text: str, origin: str) -> dict:
    return parse_toml(text, origin, ParameterError, expected="a parameter file (TOML)")


def paper() -> Params:
    """The paper's parameter set (the shipped `paper.toml`)."""
    text = resources.files("analysis").joinpath("paper.toml").read_text()
    return from_mapping(_read_toml(text, "paper.toml"))


def read_text(path: str | Path, what: str = "parameter file",
              error: type[ValueError] = ParameterError) -> str:
    """The UTF-8 text of the regular file at `path` (analysis._reader.read_text)."""
    return _reader_text(path, what, error)


def load(path: str | Path | None) -> Params:
    """The paper's set, overridden by the TOML file at `path` (if given)."""
    base = paper()
    if path is None:
        return base
    return base.replace(_read_toml(read_text(path), str(path)))
