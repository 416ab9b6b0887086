"""The value checkers of the parameter sets (private; `analysis.params` builds on them).

Each checker takes (key, value), returns the value converted, or raises
`ParameterError` naming the key, what was expected and what was given. The ranges and
the step constants the checks need sit beside them, each with its reason.
`ParameterError` is defined here and re-exported by `analysis.params`, where callers
import it from.
"""
from __future__ import annotations

import math
from typing import Any

from analysis._reader import quote

DELTA_RULES = ("reproduce_m11", "maximise_N2")


class ParameterError(ValueError):
    """A parameter file or value is malformed (names the key)."""



def _finite(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{key} must be a number, got {quote(value)}")
    try:
        value = float(value)
    except OverflowError:
        raise ParameterError(f"{key} must be a number below 1e308 in size, got an integer "
                             f"of {len(str(abs(value)))} digits") from None
    if not math.isfinite(value):
        raise ParameterError(f"{key} must be finite, got {quote(value)}")
    return value


def _positive(key: str, value: Any) -> float:
    value = _finite(key, value)
    if value <= 0:
        raise ParameterError(f"{key} must be > 0, got {quote(value)}")
    return value


def _nonnegative(key: str, value: Any) -> float:
    value = _finite(key, value)
    if value < 0:
        raise ParameterError(f"{key} must be >= 0, got {quote(value)}")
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
                                 f"got {quote(value)}")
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
            raise ParameterError(f"{key} must be a list of {length} numbers, got {quote(value)}")
        if len(value) != length:
            raise ParameterError(
                f"{key} must have {length} entries, got {len(value)}: {quote(list(value))}")
        return tuple(element(f"{key}[{i}]", v) for i, v in enumerate(value))
    return check


def _list_of(element, longest: int = 20):
    """A list of 2..`longest` values, each checked by `element` (a grid of a sweep: its
    length bounds the run time)."""
    def check(key: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)) or not 2 <= len(value) <= longest:
            raise ParameterError(f"{key} must be a list of 2 to {longest} numbers, got "
                                 f"{quote(value)}")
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
                                 f"practice runs), got {quote(value)}")
        return value
    return check


def _period(step: float):
    """A zero-order-hold period: a whole multiple of `step`, at most 10 s (beyond, the
    loop's ~1 s modes are unsampled and the runs' horizons hold a handful of samples)."""
    return _bounded(_multiple_of(step), step, 10.0, "whole steps, at most 10 s")


def _fraction(key: str, value: Any) -> float:
    value = _finite(key, value)
    if not 0 <= value < 1:
        raise ParameterError(f"{key} must be in [0, 1), got {quote(value)}")
    return value


def _delta(key: str, value: Any) -> float | str:
    if isinstance(value, str):
        if value not in DELTA_RULES:
            raise ParameterError(f"{key} must be > 0 or one of {DELTA_RULES}, got {quote(value)}")
        return value
    return _size(key, value)


def _whole(lo: int, hi: int, why: str = ""):
    def check(key: str, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            shown = value if not isinstance(value, int) or abs(value) < 10**30 else \
                f"an integer of {len(str(abs(value)))} digits"
            raise ParameterError(f"{key} must be a whole number in [{lo}, {hi}]"
                                 f"{f' ({why})' if why else ''}, got {quote(shown)}")
        return value
    return check


# Monte-Carlo trajectories: at least 100 so each part keeps the 50 runs of its accuracy
# estimate; at most 1e6 (~3 h on two cores at the default t_final; reproduce asks for
# --force above an hour anyway)
_mc_size = _whole(100, 1_000_000, "each part needs 50 runs for its accuracy estimate")
_seed = _whole(0, 2**64 - 1)


def _sign(key: str, value: Any) -> int:
    if isinstance(value, bool) or value not in (1, -1):
        raise ParameterError(f"{key} must be 1 or -1, got {quote(value)}")
    return int(value)


def _pitch(key: str, value: Any) -> float:
    value = _positive(key, value)
    if value >= math.pi / 2:
        raise ParameterError(f"{key} must be < pi/2 (cos x2 = 0 is singular), got {quote(value)}")
    if value < 0.01:
        raise ParameterError(f"{key} must be >= 0.01 rad (a narrower domain leaves no room "
                             f"for the reference), got {quote(value)}")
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
                             f"(the runs step at 0.01-0.001 s and sample every 1 s), got {quote(value)}")
    return value


def _cos_min(key: str, value: Any) -> float:
    value = _positive(key, value)
    if not 1e-12 <= value < 1:
        raise ParameterError(f"{key} must be in [1e-12, 1) (a cosine), got {quote(value)}")
    return value


def _u_max(key: str, value: Any) -> float:
    value = _positive(key, value)
    if not 1 <= value <= 1e12:
        raise ParameterError(f"{key} must be in [1, 1e12] (a blow-up guard on |u| in rad, "
                             f"not the actuator limit), got {quote(value)}")
    return value


def _actuator(key: str, value: Any) -> float:
    value = _positive(key, value)
    if value > 90:
        raise ParameterError(f"{key} must be in (0, 90] degrees, got {quote(value)}")
    return value
