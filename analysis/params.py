"""Parameters: the paper's set (shipped TOML) and validated user overrides.

Every value is validated when the parameter set is built; an error names the
key, what was expected and what was given.
"""
from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

DELTA_RULES = ("reproduce_m11", "maximise_N2")


class ParameterError(ValueError):
    """A parameter file or value is malformed (names the key)."""


def _finite(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{key} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"{key} must be finite, got {value!r}")
    return value


def _positive(key: str, value: Any) -> float:
    value = _finite(key, value)
    if value <= 0:
        raise ParameterError(f"{key} must be > 0, got {value!r}")
    return value


def _nonnegative(key: str, value: Any) -> float:
    value = _finite(key, value)
    if value < 0:
        raise ParameterError(f"{key} must be >= 0, got {value!r}")
    return value


def _vector(length: int, element=_finite):
    def check(key: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)):
            raise ParameterError(f"{key} must be a list of {length} numbers, got {value!r}")
        if len(value) != length:
            raise ParameterError(
                f"{key} must have {length} entries, got {len(value)}: {list(value)!r}")
        return tuple(element(f"{key}[{i}]", v) for i, v in enumerate(value))
    return check


def _positive_list(key: str, value: Any) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) < 2:
        raise ParameterError(f"{key} must be a list of at least 2 numbers > 0, got {value!r}")
    return tuple(_positive(f"{key}[{i}]", v) for i, v in enumerate(value))


# The RK4 steps of the practice scenarios (analysis/practice/scenarios.py): a zero-order-hold
# period must be a whole number of steps.
PRACTICE_STEP = 0.005
PRACTICE_TABLE_STEP = 0.01


def _multiple_of(step: float):
    def check(key: str, value: Any) -> float:
        value = _positive(key, value)
        if abs(value / step - round(value / step)) > 1e-9 * (value / step):
            raise ParameterError(f"{key} must be a whole multiple of {step:g} s (the step of the "
                                 f"practice runs), got {value!r}")
        return value
    return check


def _periods(key: str, value: Any) -> tuple[float, ...]:
    values = _positive_list(key, value)
    return tuple(_multiple_of(PRACTICE_STEP)(f"{key}[{i}]", v) for i, v in enumerate(values))


def _fraction(key: str, value: Any) -> float:
    value = _finite(key, value)
    if not 0 <= value < 1:
        raise ParameterError(f"{key} must be in [0, 1), got {value!r}")
    return value


def _delta(key: str, value: Any) -> float | str:
    if isinstance(value, str):
        if value not in DELTA_RULES:
            raise ParameterError(f"{key} must be > 0 or one of {DELTA_RULES}, got {value!r}")
        return value
    return _positive(key, value)


def _count(key: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ParameterError(f"{key} must be a whole number >= 1, got {value!r}")
    return value


def _seed(key: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ParameterError(f"{key} must be a whole number >= 0, got {value!r}")
    return value


def _sign(key: str, value: Any) -> int:
    if isinstance(value, bool) or value not in (1, -1):
        raise ParameterError(f"{key} must be 1 or -1, got {value!r}")
    return int(value)


def _pitch(key: str, value: Any) -> float:
    value = _positive(key, value)
    if value >= math.pi / 2:
        raise ParameterError(f"{key} must be < pi/2 (cos x2 = 0 is singular), got {value!r}")
    return value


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
    "physical": (Physical, dict(m_q=_positive, F_q=_finite, u0=_positive,
                                theta1=_finite, theta7=_finite)),
    "model": (Model, dict(depth_coef=_finite, x3_divisor=_finite, sin_divisor=_finite,
                          input_gain=_finite)),
    "disturbance": (Disturbance, dict(amplitude=_nonnegative, frequency=_nonnegative,
                                      uncertainty_bound=_nonnegative)),
    "reference": (Reference, dict(amplitude=_finite, frequency=_nonnegative)),
    "controller": (Controller, dict(gains=_vector(3), sigma=_positive)),
    "proof": (Proof, dict(delta=_delta, mu=_positive)),
    "domain": (Domain, dict(pitch_max=_pitch)),
    "simulation": (Simulation, dict(t_final=_positive, initial_state=_vector(3),
                                    cos_min=_positive, u_max=_positive,
                                    mc_size=_count, mc_seed=_seed, actuator_limit_deg=_positive)),
    "fuzzy": (Fuzzy, dict(e_range=_positive, edot_range=_positive, u_range=_positive, sign=_sign)),
    "practice": (Practice, dict(lqr_q=_vector(3, _positive), lqr_r=_positive,
                                sigma_grid=_positive_list, track_tol=_positive,
                                rate_limit_deg_s=_positive, uncertainty=_fraction,
                                mc_plants=_count, noise_std=_vector(3, _nonnegative),
                                noise_scales=_positive_list,
                                sensor_period=_multiple_of(PRACTICE_TABLE_STEP),
                                sample_periods=_periods)),
}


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
        return from_mapping(_merge(self.to_dict(), overrides))


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def _merge(base: dict, overrides: Mapping) -> dict:
    if not isinstance(overrides, Mapping):
        raise ParameterError(f"parameter file must be a table of sections, got {overrides!r}")
    merged = {k: dict(v) for k, v in base.items()}
    for section, table in overrides.items():
        if section not in _SCHEMA:
            raise ParameterError(
                f"unknown section [{section}]; expected one of {sorted(_SCHEMA)}")
        if not isinstance(table, Mapping):
            raise ParameterError(f"[{section}] must be a table of keys, got {table!r}")
        for key, value in table.items():
            if key not in _SCHEMA[section][1]:
                raise ParameterError(
                    f"unknown key {section}.{key}; expected one of {sorted(_SCHEMA[section][1])}")
            merged[section][key] = value
    return merged


def from_mapping(data: Mapping[str, Mapping[str, Any]]) -> Params:
    """Validate a complete mapping {section: {key: value}} into Params."""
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
    return Params(**built)


def _read_toml(text: str, origin: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{origin} is not valid TOML: {exc}") from None


def paper() -> Params:
    """The paper's parameter set (the shipped `paper.toml`)."""
    text = resources.files("analysis").joinpath("paper.toml").read_text()
    return from_mapping(_read_toml(text, "paper.toml"))


def load(path: str | Path | None) -> Params:
    """The paper's set, overridden by the TOML file at `path` (if given)."""
    base = paper()
    if path is None:
        return base
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ParameterError(f"cannot read parameter file {path}: {exc.strerror}") from None
    return base.replace(_read_toml(text, str(path)))
