"""Read and validate a sweep spec (TOML) into a `Spec`: nothing is computed or written here.

Layout (every key optional but `vary`):

    params = "mine.toml"          # base parameter file, relative to the spec (default: the paper's)
    claims = ["hurwitz-62", ...]  # the measures of each point (default: point.DEFAULT_CLAIMS)
    chart = ["controller.gains.scale", "controller.sigma"]   # x, y of the heat maps
    [base.simulation]             # overrides on top of the base file, as in a parameter file
    mc_size = 100
    [vary.controller]             # the swept keys (analysis.grid.coordinates: lists, ranges, samples)
    sigma = {start = 0.05, stop = 0.25, num = 5}
    gains = {scale = [0.5, 1.0, 2.0]}   # a vector key: scale * direction (default: the base gains)
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from analysis import grid
from analysis._reader import quote, read_toml
from analysis.params import ParameterError, Params, load
from reproduce.sweep.point import DEFAULT_CLAIMS

TOP_LEVEL = ("params", "claims", "chart", "base", "vary")
# Points of one sweep: without --force at most MAX_POINTS (each point is an audit, seconds
# to minutes: 10^4 points is hours on a few cores); with --force at most MAX_POINTS_FORCED
# (every point's Params is built up front; 10^6 of them is ~GBs before any task runs).
MAX_POINTS = 10_000
MAX_POINTS_FORCED = 1_000_000


class SpecError(ParameterError):
    """A sweep spec is malformed (names the field)."""


@dataclass(frozen=True)
class Spec:
    """A validated sweep: the base parameters, the axes, one validated Params per point."""
    path: Path
    base: Params
    axes: tuple[grid.Axis, ...]
    points: tuple[grid.Point, ...]
    params: tuple[Params, ...]
    claims: tuple[str, ...]
    chart: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        return {"spec": str(self.path), "claims": list(self.claims), "chart": list(self.chart),
                "axes": [{"name": a.name, "coords": list(a.coords),
                          "direction": list(a.direction) if a.direction else None}
                         for a in self.axes],
                "points": len(self.points), "base_parameters_sha256": self.base.digest()}


def _fail(path: Path, message: str):
    raise SpecError(f"sweep spec {path}: {message}") from None


def _claims(path: Path, value: Any) -> tuple[str, ...]:
    from claims import get
    if value is None:
        return DEFAULT_CLAIMS
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        _fail(path, f"claims must be a non-empty list of claim ids, got {quote(value)}")
    for i, cid in enumerate(value):
        try:
            get(cid)
        except KeyError:
            _fail(path, f"claims[{i}]: no claim {quote(cid)} (`reproduce list` shows the ids)")
    if len(set(value)) != len(value):
        _fail(path, f"claims repeats an id: {quote(value)}")
    return tuple(value)


def _axes(path: Path, vary: Any, base: Params) -> tuple[grid.Axis, ...]:
    if not isinstance(vary, Mapping) or not vary:
        _fail(path, "vary must be a table naming at least one key to sweep, e.g. "
                    "[vary.controller] sigma = [0.05, 0.1]")
    known = base.to_dict()
    axes = []
    for section, table in vary.items():
        if section not in known:
            _fail(path, f"unknown section vary.{section}; expected one of {sorted(known)}")
        if not isinstance(table, Mapping):
            _fail(path, f"vary.{section} must be a table of keys, got {quote(table)}")
        for key, spec in table.items():
            if key not in known[section]:
                _fail(path, f"unknown key vary.{section}.{key}; expected one of "
                            f"{sorted(known[section])}")
            value = getattr(getattr(base, section), key)
            if isinstance(value, str):
                _fail(path, f"vary.{section}.{key} is not a number here ({quote(value)}): "
                            "set a number in the base parameters to sweep it")
            try:
                axes.append(grid.axis(section, key, spec, value))
            except grid.GridError as exc:
                _fail(path, str(exc))
    return tuple(axes)


def _chart(path: Path, value: Any, axes: tuple[grid.Axis, ...]) -> tuple[str, ...]:
    names = [a.name for a in axes]
    if value is None:
        return tuple(names[:2])
    if (not isinstance(value, list) or not 1 <= len(value) <= 2
            or not all(isinstance(v, str) for v in value)):
        _fail(path, f"chart must list one or two swept axes (x, y), got {quote(value)}")
    for i, name in enumerate(value):
        if name not in names:
            _fail(path, f"chart[{i}]: {quote(name)} is not a swept axis; swept: {names}")
    return tuple(value)


def _count(path: Path, axes: tuple[grid.Axis, ...], force: bool) -> None:
    """Refuse a sweep with too many points before a single point is built."""
    n = grid.size(axes)
    if n > MAX_POINTS_FORCED:
        _fail(path, f"vary spans {n} points, more than {MAX_POINTS_FORCED} (even with --force); "
                    f"sweep fewer values or split the spec")
    if n > MAX_POINTS and not force:
        _fail(path, f"vary spans {n} points, more than {MAX_POINTS} (each point is an audit); "
                    f"--force runs it anyway")


def load_spec(path: str | Path, force: bool = False) -> Spec:
    """Validate the whole sweep (every point's parameters too) before anything runs; more
    than MAX_POINTS points is refused unless `force`."""
    path = Path(path)
    data = read_toml(path, "sweep spec", SpecError)
    unknown = sorted(set(data) - set(TOP_LEVEL))
    if unknown:
        _fail(path, f"unknown key {unknown[0]}; expected {list(TOP_LEVEL)}")
    params_file = data.get("params")
    if params_file is not None and not isinstance(params_file, str):
        _fail(path, f"params must be a file name, got {quote(params_file)}")
    try:
        base = load(None if params_file is None else path.parent / params_file)
    except ParameterError as exc:
        _fail(path, f"params: {exc}")
    try:
        base = base.replace(data.get("base", {}))
    except ParameterError as exc:
        _fail(path, f"base: {exc}")
    claim_ids = _claims(path, data.get("claims"))
    axes = _axes(path, data.get("vary"), base)
    _count(path, axes, force)
    points = grid.points(axes)
    built = []
    for p in points:
        try:
            built.append(base.replace(p.overrides))
        except ParameterError as exc:
            _fail(path, f"vary: at {p.coords}: {exc}")
    return Spec(path, base, axes, points, tuple(built), claim_ids, _chart(path, data.get("chart"), axes))
