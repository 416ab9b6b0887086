"""Provenance of a build: package versions, the source commit, the parameter hash, seeds,
and the commands that rebuild it.

Nothing time-dependent is recorded, so reruns on the same inputs are byte-identical.
The commit is the last one touching the source (not report/), so committing a
rebuilt report does not change it.
"""
from __future__ import annotations

import json
import platform
import subprocess
from importlib import metadata

from reproduce.paths import ROOT

PACKAGES = ("numpy", "scipy", "sympy", "cvxpy", "clarabel", "matplotlib", "numba", "hypothesis")
SOURCE = ("analysis", "claims", "reproduce", "pyproject.toml")


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def rebuild_commands(commit: str | None, is_default: bool) -> list[str]:
    """The two commands that rebuild the report: check out and install the source, then
    build (with the parameters of this report saved as params.toml when not the paper's)."""
    checkout = f"git checkout {commit} && " if commit else ""
    return [f"{checkout}python3.11 -m venv .venv && . .venv/bin/activate && pip install -q -e '.[test]'",
            "reproduce all" if is_default else "reproduce all --params params.toml --out report/"]


def toml_text(mapping: dict) -> str:
    """{section: {key: value}} as TOML (the parameter sets are flat tables of numbers,
    strings, booleans and lists of numbers)."""
    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)
    blocks = []
    for section, table in mapping.items():
        blocks.append(f"[{section}]\n" + "".join(f"{k} = {value(v)}\n" for k, v in table.items()))
    return "\n".join(blocks)


def provenance(params, seeds: dict, is_default: bool = True) -> dict:
    commit = _git("log", "-1", "--format=%H", "--", *SOURCE)
    dirty = _git("status", "--porcelain", "--", *SOURCE)
    return {"packages": versions(), "source_commit": commit or "unknown",
            "source_modified": bool(dirty) if dirty is not None else None,
            "parameters_sha256": params.digest(), "seeds": seeds,
            "rebuild": rebuild_commands(commit, is_default)}
