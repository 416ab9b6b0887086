"""Provenance of a build: the lock file of exact package versions (and whether the
installed ones match it), the source commit, the parameter hash, seeds, and the commands
that rebuild it.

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
LOCK = "constraints.txt"   # exact versions of every installed package (.ci/lock writes it)
SOURCE = ("analysis", "claims", "reproduce", "pyproject.toml")


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def versions(packages=PACKAGES) -> dict[str, str]:
    """Python's version and each named package's installed version ("not installed")."""
    out = {"python": platform.python_version()}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def lock() -> dict:
    """The lock file the build's environment is meant to match: its name, its sha256, and
    whether the installed versions of the packages it pins are exactly those."""
    import hashlib
    path = ROOT / LOCK
    if not path.exists():
        return {"file": LOCK, "sha256": None, "installed_match": None}
    text = path.read_text()
    pins = dict(line.split("==", 1) for line in text.splitlines() if "==" in line and not line.startswith("#"))
    def installed(name):
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return None
    mismatched = sorted(n for n, v in pins.items() if installed(n) != v)
    return {"file": LOCK, "sha256": hashlib.sha256(text.encode()).hexdigest(),
            "installed_match": not mismatched, "mismatched": mismatched}


def rebuild_commands(commit: str | None, is_default: bool) -> list[str]:
    """The two commands that rebuild the report: check out and install the source, then
    build (with the parameters of this report saved as params.toml when not the paper's)."""
    checkout = f"git checkout {commit} && " if commit else ""
    return [f"{checkout}python3.11 -m venv .venv && . .venv/bin/activate && "
            f"pip install -q -c {LOCK} -e '.[test]'",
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
    # the environment is named by its lock file, not by versions read off this machine, so a
    # newcomer who installs with the lock rebuilds the same bytes (versions() stays for callers
    # that want the installed versions themselves)
    return {"python": ".".join(platform.python_version_tuple()[:2]), "lock": lock(),
            "source_commit": commit or "unknown",
            "source_modified": bool(dirty) if dirty is not None else None,
            "parameters_sha256": params.digest(), "seeds": seeds,
            "rebuild": rebuild_commands(commit, is_default)}
