"""Provenance of a build: the lock file of exact package versions (and whether the
installed ones match it), the source commit, the parameter hash, seeds, and the commands
that rebuild it.

Nothing time-dependent is recorded, so reruns on the same inputs are byte-identical on
the same floating-point platform (`floating_point_platform`: the BLAS kernels, numpy's SIMD
targets, numba's CPU). On another platform numbers move in their last bits (an SDP margin
near the solver's tolerance by a little more); the committed report records its platform,
and tests/unit/test_committed_report.py compares byte for byte on the same platform and,
elsewhere, verdicts and words exactly and numbers within stated tolerances.

The commit is the last one touching the source (not report/), so committing a rebuilt
report does not change it.
"""
from __future__ import annotations

import ctypes
import functools
import json
import platform
import subprocess
from importlib import metadata
from pathlib import Path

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


_CORENAME = ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename",
             "openblas_get_corename64_", "openblas_get_corename")


def _blas_kernels() -> list[str]:
    """The kernel family each loaded OpenBLAS dispatched to at run time (numpy's and scipy's
    wheels carry one each), read from the libraries this process mapped; [] where the maps
    cannot be read (not Linux) or no OpenBLAS is loaded."""
    import numpy  # noqa: F401  (load both BLAS libraries before reading the maps)
    import scipy.linalg  # noqa: F401
    try:
        maps = Path("/proc/self/maps").read_text()
    except OSError:
        return []
    libs = sorted({line.split()[-1] for line in maps.splitlines()
                   if "openblas" in line.lower() and ".so" in line.split()[-1]})
    names = set()
    for lib in libs:
        try:
            handle = ctypes.CDLL(lib)
        except OSError:
            continue
        for symbol in _CORENAME:
            fn = getattr(handle, symbol, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                names.add(fn().decode())
                break
    return sorted(names)


@functools.lru_cache(maxsize=1)
def floating_point_platform() -> dict:
    """What decides the last bits of a result on this machine: the architecture, the
    OpenBLAS kernels (OPENBLAS_CORETYPE overrides them), the SIMD targets numpy dispatches
    to (NPY_DISABLE_CPU_FEATURES removes some) and the CPU numba compiles for."""
    import numpy
    simd = numpy.show_config(mode="dicts").get("SIMD Extensions", {}).get("found", [])
    try:
        from numba.core import config
        import llvmlite.binding as llvm
        cpu = config.CPU_NAME or llvm.get_host_cpu_name()
    except ImportError:
        cpu = "unknown"
    return {"machine": platform.machine(), "blas_kernels": _blas_kernels(),
            "numpy_simd": list(simd), "numba_cpu": cpu}


_OVERRIDES = ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "NPY_ENABLE_CPU_FEATURES", "NUMBA_CPU_NAME")


def cpu_identity() -> str:
    """What `floating_point_platform` is a function of (with the libraries' versions),
    read without importing a numerical library, for cache keys: the architecture, the
    CPU's model and feature flags, and the variables that override the dispatch."""
    import hashlib
    import os
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        lines = [platform.processor()]
    first = {}
    for line in lines:
        name, _, value = line.partition(":")
        first.setdefault(name.strip(), value.strip())
    described = {"machine": platform.machine(), "model": first.get("model name", ""),
                 "flags": first.get("flags", first.get("Features", "")),
                 **{v: os.environ.get(v, "") for v in _OVERRIDES}}
    return hashlib.sha256(json.dumps(described, sort_keys=True).encode()).hexdigest()


def platform_text(fp: dict) -> str:
    """The platform in one phrase, as the report prints it."""
    blas = ", ".join(fp["blas_kernels"]) or "unknown"
    simd = ", ".join(fp["numpy_simd"]) or "baseline only"
    return (f"{fp['machine']}; OpenBLAS kernels {blas}; numpy SIMD {simd}; "
            f"numba compiles for {fp['numba_cpu']}")


def platform_words(provenance: dict) -> str:
    """The recorded platform as the report and the page print it, with what it implies."""
    fp = provenance.get("platform")
    return (f"{platform_text(fp)} (on another, numbers may move in their last digits)" if fp
            else "not recorded")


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


def provenance(params, seeds: dict, is_default: bool = True, platform_fp: bool = True) -> dict:
    """The provenance a build records; `platform_fp=False` leaves the floating-point
    platform out (it imports numpy: the up-to-date check keys on `cpu_identity` instead)."""
    commit = _git("log", "-1", "--format=%H", "--", *SOURCE)
    dirty = _git("status", "--porcelain", "--", *SOURCE)
    # the environment is named by its lock file, not by versions read off this machine, so a
    # newcomer who installs with the lock rebuilds the same bytes (versions() stays for callers
    # that want the installed versions themselves)
    return {"python": ".".join(platform.python_version_tuple()[:2]), "lock": lock(),
            "source_commit": commit or "unknown",
            "source_modified": bool(dirty) if dirty is not None else None,
            **({"platform": floating_point_platform()} if platform_fp else {}),
            "parameters_sha256": params.digest(), "seeds": seeds,
            "rebuild": rebuild_commands(commit, is_default)}
