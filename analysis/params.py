"""Parameters: the paper's set (shipped TOML) and validated user overrides.

Every value is validated when the parameter set is built; an error names the
key, what was expected and what was given.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import stat
import tomllib
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

DELTA_RULES = ("reproduce_m11", "maximise_N2")


class ParameterError(ValueError):
    """A parameter file or value is malformed (names the key)."""


# A parameter file is a few hundred bytes; 1 MiB refuses /dev/zero-like input early.
MAX_FILE_BYTES = 1 << 20


def _finite(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{key} must be a number, got {value!r}")
    try:
        value = float(value)
    except OverflowError:
        raise ParameterError(f"{key} must be a number below 1e308 in size, got an integer "
                             f"of {len(str(abs(value)))} digits") from None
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


def _nonzero(key: str, value: Any) -> float:
    value = _finite(key, value)
    if value == 0:
        raise ParameterError(f"{key} must be nonzero (it divides or scales the control), got 0")
    return value


def _bounded(base, lo: float, hi: float, why: str):
    """`base`, then lo <= |value| <= hi unless value is 0 (which `base` admits or not).

    Every key has such a range (analysis/paper.toml, README "Exit codes and safety"):
    outside it the exact (sympy) or numerical checks overflow, underflow or would not
    end, so a value there is refused here rather than met by a claim."""
    def check(key: str, value: Any) -> float:
        value = base(key, value)
        if value != 0 and not lo <= abs(value) <= hi:
            raise ParameterError(f"{key} must satisfy {lo:g} <= |value| <= {hi:g} ({why}), "
                                 f"got {value!r}")
        return value
    return check


_SCALE = "beyond it the exact and numerical checks overflow or underflow"
_coef = _bounded(_nonzero, 1e-3, 1e3, _SCALE)
_magnitude = _bounded(_finite, 1e-3, 1e3, _SCALE)
_size = _bounded(_positive, 1e-3, 1e3, _SCALE)
_level = _bounded(_nonnegative, 0.0, 1e3, _SCALE)
_state = _bounded(_finite, 0.0, 1e3, _SCALE)
# a disturbance or reference frequency: RK4 at dt = 0.01 s resolves up to ~100 rad/s;
# below 1e-3 rad/s the exact (sympy) Lie derivatives of y_t do not finish
_frequency = _bounded(_nonnegative, 1e-3, 100.0, "RK4 at dt = 0.01 s resolves it; "
                                                  "below 1e-3 the exact derivatives do not finish")


# sigma: the closed-loop poles scale as 1/sigma (~1.2/sigma at the paper's gains); at the
# fixed RK4 step of 0.01 s, sigma >= 0.01 keeps dt * |pole| ~ 1.2 inside RK4's stability
# interval (2.78), so the runs measure the controller, not the integrator's blow-up
_sigma = _bounded(_positive, 0.01, 10.0, "RK4 at dt = 0.01 s is stable for the poles ~1/sigma")


def _vector(length: int, element=_finite):
    def check(key: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)):
            raise ParameterError(f"{key} must be a list of {length} numbers, got {value!r}")
        if len(value) != length:
            raise ParameterError(
                f"{key} must have {length} entries, got {len(value)}: {list(value)!r}")
        return tuple(element(f"{key}[{i}]", v) for i, v in enumerate(value))
    return check


def _list_of(element, longest: int = 20):
    """A list of 2..`longest` values, each checked by `element` (a grid of a sweep: its
    length bounds the run time)."""
    def check(key: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)) or not 2 <= len(value) <= longest:
            raise ParameterError(f"{key} must be a list of 2 to {longest} numbers, got "
                                 f"{value!r}"[:200])
        return tuple(element(f"{key}[{i}]", v) for i, v in enumerate(value))
    return check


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


def _period(step: float):
    """A zero-order-hold period: a whole multiple of `step`, at most 10 s (beyond, the
    loop's ~1 s modes are unsampled and the runs' horizons hold a handful of samples)."""
    return _bounded(_multiple_of(step), step, 10.0, "whole steps, at most 10 s")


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
    return _size(key, value)


def _whole(lo: int, hi: int, why: str = ""):
    def check(key: str, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            shown = value if not isinstance(value, int) or abs(value) < 10**30 else \
                f"an integer of {len(str(abs(value)))} digits"
            raise ParameterError(f"{key} must be a whole number in [{lo}, {hi}]"
                                 f"{f' ({why})' if why else ''}, got {shown!r}")
        return value
    return check


# Monte-Carlo trajectories: at least 100 so each part keeps the 50 runs of its accuracy
# estimate; at most 1e6 (~3 h on two cores at the default t_final; reproduce asks for
# --force above an hour anyway)
_mc_size = _whole(100, 1_000_000, "each part needs 50 runs for its accuracy estimate")
_seed = _whole(0, 2**64 - 1)


def _sign(key: str, value: Any) -> int:
    if isinstance(value, bool) or value not in (1, -1):
        raise ParameterError(f"{key} must be 1 or -1, got {value!r}")
    return int(value)


def _pitch(key: str, value: Any) -> float:
    value = _positive(key, value)
    if value >= math.pi / 2:
        raise ParameterError(f"{key} must be < pi/2 (cos x2 = 0 is singular), got {value!r}")
    if value < 0.01:
        raise ParameterError(f"{key} must be >= 0.01 rad (a narrower domain leaves no room "
                             f"for the reference), got {value!r}")
    return value


# The simulations step at 0.01, 0.005, 0.0025 and 0.001 s and sample every 0.1 s (Monte
# Carlo) or 1 s (sigma sweep, global runs): a run of whole seconds fits every grid.
# 3600 s bounds one Monte-Carlo chunk's samples (1000 x 36000 x 6 doubles ~ 1.7 GB);
# 20 s is the least: claims read the Fig. 5 run after 10 s and the tails from t_final / 2,
# after the slowest closed-loop mode (~1/s) has decayed.
T_FINAL_MIN, T_FINAL_MAX = 20, 3600


def _t_final(key: str, value: Any) -> float:
    value = _positive(key, value)
    if value != round(value) or not T_FINAL_MIN <= value <= T_FINAL_MAX:
        raise ParameterError(f"{key} must be a whole number of seconds in [{T_FINAL_MIN}, {T_FINAL_MAX}] "
                             f"(the runs step at 0.01-0.001 s and sample every 1 s), got {value!r}")
    return value


def _cos_min(key: str, value: Any) -> float:
    value = _positive(key, value)
    if not 1e-12 <= value < 1:
        raise ParameterError(f"{key} must be in [1e-12, 1) (a cosine), got {value!r}")
    return value


def _u_max(key: str, value: Any) -> float:
    value = _positive(key, value)
    if not 1 <= value <= 1e12:
        raise ParameterError(f"{key} must be in [1, 1e12] (a blow-up guard on |u| in rad, "
                             f"not the actuator limit), got {value!r}")
    return value


def _actuator(key: str, value: Any) -> float:
    value = _positive(key, value)
    if value > 90:
        raise ParameterError(f"{key} must be in (0, 90] degrees, got {value!r}")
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


def _consistent(p: "Params") -> None:
    """Checks across keys, so that no claim is judged vacuously or on an undefined value."""
    x2 = p.simulation.initial_state[1]
    if abs(x2) > p.domain.pitch_max:
        raise ParameterError(f"simulation.initial_state[1] (pitch) must satisfy |x2| <= "
                             f"domain.pitch_max = {p.domain.pitch_max!r}, got {x2!r}")
    if p.simulation.cos_min >= math.cos(p.domain.pitch_max):
        raise ParameterError(f"simulation.cos_min must be < cos(domain.pitch_max) = "
                             f"{math.cos(p.domain.pitch_max):.6g} (else runs stop inside the "
                             f"domain), got {p.simulation.cos_min!r}")
    rate = abs(p.reference.amplitude * p.reference.frequency)
    if rate >= abs(p.model.depth_coef):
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
    params = Params(**built)
    _consistent(params)
    return params


def _read_toml(text: str, origin: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{origin} is not valid TOML: {str(exc).splitlines()[0]}") from None


def paper() -> Params:
    """The paper's parameter set (the shipped `paper.toml`)."""
    text = resources.files("analysis").joinpath("paper.toml").read_text()
    return from_mapping(_read_toml(text, "paper.toml"))


def read_text(path: str | Path, what: str = "parameter file",
              error: type[ValueError] = ParameterError) -> str:
    """The UTF-8 text of the regular file at `path`, at most MAX_FILE_BYTES.

    Opened non-blocking and checked with fstat before reading, so a FIFO, a device
    (/dev/zero) or a directory is refused instead of blocking or filling memory."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise error(f"cannot read {what} {path}: {exc.strerror}") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise error(f"{what} {path} is not a regular file (FIFOs, devices and "
                    f"directories are refused)")
    with os.fdopen(fd, "rb") as f:
        data = f.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise error(f"{what} {path} is larger than {MAX_FILE_BYTES} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{what} {path} is not UTF-8 text (invalid byte at offset {exc.start})") from None


def load(path: str | Path | None) -> Params:
    """The paper's set, overridden by the TOML file at `path` (if given)."""
    base = paper()
    if path is None:
        return base
    return base.replace(_read_toml(read_text(path), str(path)))
