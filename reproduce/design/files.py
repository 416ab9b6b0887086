"""A parameter file per design that `reproduce audit FILE` accepts: the sections a design
search sets (the controller, the proof's delta, the vehicle's limits in [simulation] and
[practice], the disturbance and the reference), written as TOML."""
from __future__ import annotations

import math

from analysis.params import Params

SECTIONS = ("disturbance", "reference", "controller", "proof", "simulation", "practice")


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"not a TOML number: {v!r}")
        return repr(v)
    return str(v)


def parameter_file(params: Params, header: str) -> str:
    """The TOML text (header lines as comments first)."""
    lines = [f"# {h}" for h in header.splitlines()]
    data = params.to_dict()
    for section in SECTIONS:
        lines.append(f"\n[{section}]")
        lines += [f"{k} = {_value(v)}" for k, v in data[section].items()]
    return "\n".join(lines) + "\n"
