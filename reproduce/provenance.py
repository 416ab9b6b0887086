"""Provenance of a build: package versions, the source commit, the parameter hash, seeds.

Nothing time-dependent is recorded, so reruns on the same inputs are byte-identical.
The commit is the last one touching the source (not report/), so committing a
rebuilt report does not change it.
"""
from __future__ import annotations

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


def provenance(params, seeds: dict) -> dict:
    commit = _git("log", "-1", "--format=%H", "--", *SOURCE)
    dirty = _git("status", "--porcelain", "--", *SOURCE)
    return {"packages": versions(), "source_commit": commit or "unknown",
            "source_modified": bool(dirty) if dirty is not None else None,
            "parameters_sha256": params.digest(), "seeds": seeds}
