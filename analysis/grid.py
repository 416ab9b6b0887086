"""The points of a parameter sweep: axes (lists, ranges, seeded samples) and their product.

Pure: a mapping in, frozen values out. An axis varies one key `section.key` of the
parameter files (analysis/paper.toml); a vector key (controller.gains) is varied by a
scalar that multiplies a fixed direction, so every axis has one scalar coordinate to
chart. Validation names the field: `vary.controller.sigma.num must be ...`.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from analysis._reader import quote
from analysis.params import ParameterError

# The most values one axis may hold: a list, a range or a sample longer than this is refused
# before numpy allocates it (10^6 floats is 8 MB; a sweep of that many points is refused
# anyway by reproduce's point limit unless forced).
MAX_AXIS = 1_000_000


class GridError(ParameterError):
    """A sweep axis is malformed (names the field)."""


@dataclass(frozen=True)
class Axis:
    """One swept key.

    coords : the scalar charted for each value (the value itself, or the multiplier of
        `direction` for a vector key).
    values : the parameter value at each coordinate (float, or tuple for a vector key).
    """
    section: str
    key: str
    coords: tuple[float, ...]
    values: tuple[Any, ...]
    direction: tuple[float, ...] | None = None

    @property
    def name(self) -> str:
        """The column of the coordinate: `controller.sigma`, or `controller.gains.scale`."""
        return f"{self.section}.{self.key}" + (".scale" if self.direction is not None else "")

    def coordinate_of(self, value: Any) -> float | None:
        """The coordinate at which the axis passes through `value`, if it does."""
        if self.direction is None:
            return float(value)
        v, d = np.asarray(value, float), np.asarray(self.direction, float)
        scale = float(v @ d / (d @ d))
        return scale if np.allclose(v, scale * d, rtol=1e-12, atol=0.0) else None


@dataclass(frozen=True)
class Point:
    """One sweep point: its coordinates {axis name: scalar} and its parameter overrides
    {section: {key: value}} (the shape `Params.replace` takes)."""
    coords: dict[str, float]
    overrides: dict[str, dict[str, Any]]


def _number(field: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise GridError(f"{field} must be a finite number, got {quote(value)}")
    return float(value)


def _whole(field: str, value: Any, least: int, most: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise GridError(f"{field} must be a whole number >= {least}, got {quote(value)}")
    if most is not None and value > most:
        raise GridError(f"{field} must be at most {most} (values of one axis; a sweep's "
                        f"points are the product of its axes), got {quote(value)}")
    return value


def _only(field: str, table: Mapping, allowed: set[str]) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise GridError(f"unknown key {field}.{unknown[0]}; expected {sorted(allowed)}")


def coordinates(field: str, spec: Any) -> tuple[float, ...]:
    """The scalar coordinates an axis table describes.

    spec : a list of numbers; {start, stop, num[, log]} (num evenly spaced values, both
        ends included; log = true spaces them geometrically); or {low, high, count, seed}
        (count uniform samples from numpy's PCG64 seeded with `seed`, sorted).
    """
    if isinstance(spec, list):
        if not spec:
            raise GridError(f"{field} must list at least one value")
        if len(spec) > MAX_AXIS:
            raise GridError(f"{field} must list at most {MAX_AXIS} values, got {len(spec)}")
        out = tuple(_number(f"{field}[{i}]", v) for i, v in enumerate(spec))
    elif isinstance(spec, Mapping) and "start" in spec:
        _only(field, spec, {"start", "stop", "num", "log"})
        for k in ("stop", "num"):
            if k not in spec:
                raise GridError(f"missing key {field}.{k}")
        start, stop = _number(f"{field}.start", spec["start"]), _number(f"{field}.stop", spec["stop"])
        num = _whole(f"{field}.num", spec["num"], 1, MAX_AXIS)
        log = spec.get("log", False)
        if not isinstance(log, bool):
            raise GridError(f"{field}.log must be true or false, got {quote(log)}")
        if log and (start <= 0 or stop <= 0):
            raise GridError(f"{field}: a log range needs start, stop > 0, got {quote(start)}, {quote(stop)}")
        values = np.geomspace(start, stop, num) if log else np.linspace(start, stop, num)
        # 12 significant digits: 0.15, not linspace's 0.15000000000000002, in tables and keys
        out = tuple(float(f"{v:.12g}") for v in values)
    elif isinstance(spec, Mapping) and "low" in spec:
        _only(field, spec, {"low", "high", "count", "seed"})
        for k in ("high", "count", "seed"):
            if k not in spec:
                raise GridError(f"missing key {field}.{k}")
        low, high = _number(f"{field}.low", spec["low"]), _number(f"{field}.high", spec["high"])
        if not high > low:
            raise GridError(f"{field}.high must be > low, got low {quote(low)}, high {quote(high)}")
        count = _whole(f"{field}.count", spec["count"], 1, MAX_AXIS)
        seed = _whole(f"{field}.seed", spec["seed"], 0)
        rng = np.random.Generator(np.random.PCG64(seed))
        out = tuple(float(v) for v in np.sort(rng.uniform(low, high, count)))
    else:
        raise GridError(f"{field} must be a list of values, {{start, stop, num}} or "
                        f"{{low, high, count, seed}}, got {quote(spec)}")
    if len(set(out)) != len(out):
        raise GridError(f"{field} repeats a value: {quote(list(out))}")
    return out


def axis(section: str, key: str, spec: Any, base_value: Any) -> Axis:
    """The axis of `section.key`; a vector key (base_value a tuple) takes
    {scale = <coordinates>, direction = [...]} (direction defaults to base_value), and its
    values are scale * direction."""
    field = f"vary.{section}.{key}"
    if not isinstance(base_value, tuple):
        coords = coordinates(field, spec)
        return Axis(section, key, coords, coords)
    if not isinstance(spec, Mapping) or "scale" not in spec:
        raise GridError(f"{field} is a vector: vary it as {{scale = <list or range>, "
                        f"direction = [{len(base_value)} numbers]}}, got {quote(spec)}")
    _only(field, spec, {"scale", "direction"})
    coords = coordinates(f"{field}.scale", spec["scale"])
    direction = spec.get("direction", list(base_value))
    if not isinstance(direction, list) or len(direction) != len(base_value):
        raise GridError(f"{field}.direction must be a list of {len(base_value)} numbers, "
                        f"got {quote(direction)}")
    direction = tuple(_number(f"{field}.direction[{i}]", v) for i, v in enumerate(direction))
    values = tuple(tuple(c * d for d in direction) for c in coords)
    return Axis(section, key, coords, values, direction)


def size(axes: tuple[Axis, ...]) -> int:
    """How many points `points(axes)` would build (the product of the axes' lengths)."""
    return math.prod(len(a.coords) for a in axes)


def points(axes: tuple[Axis, ...]) -> tuple[Point, ...]:
    """The Cartesian product of the axes, the last axis varying fastest."""
    out = []
    for combo in itertools.product(*(range(len(a.coords)) for a in axes)):
        coords, overrides = {}, {}
        for a, i in zip(axes, combo):
            coords[a.name] = a.coords[i]
            value = a.values[i]
            overrides.setdefault(a.section, {})[a.key] = list(value) if isinstance(value, tuple) else value
        out.append(Point(coords, overrides))
    return tuple(out)
