"""The sweep's point cache: one JSON file per point, keyed by what the point's row
depends on, written atomically so sweeps running at once never see half a file.

key = sha256 of the canonical JSON of {the full parameter set, the claim list, the
measure function's name, the suite's source hash, the numerical libraries' versions};
the source hash covers every source file of analysis/ and claims/ and this package's
point evaluation, so any change to the suite makes earlier entries stale (they are
ignored, never deleted). Entries are verified on reading (reproduce.cache.Store).
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Callable

import analysis
import claims
from reproduce.cache import Store, versions
from reproduce.sweep import point

SUFFIXES = (".py", ".toml")


def source_hash() -> str:
    """sha256 over the relative paths and bytes of the suite's sources, in sorted order."""
    digest = hashlib.sha256()
    roots = [Path(analysis.__file__).parent, Path(claims.__file__).parent]
    files = [(f.relative_to(r.parent).as_posix(), f) for r in roots for f in r.rglob("*")
             if f.suffix in SUFFIXES and "__pycache__" not in f.parts]
    here = Path(point.__file__)
    files.append((f"reproduce/sweep/{here.name}", here))
    for name, f in sorted(files):
        digest.update(name.encode() + b"\0" + f.read_bytes() + b"\0")
    return digest.hexdigest()


def point_key(params, claim_ids, measure: Callable, source: str) -> str:
    """The cache key of one point (see the module docstring)."""
    text = json.dumps({"params": params.to_dict(), "claims": list(claim_ids),
                       "measure": f"{measure.__module__}.{measure.__qualname__}",
                       "source": source, "versions": versions()}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _row(value) -> bool:
    return isinstance(value, dict) and all(isinstance(k, str) for k in value)


class Cache(Store):
    """Rows by key under `root` (<root>/<key[:2]>/<key>.json): verified entries of the
    one result cache (reproduce.cache.Store): an entry whose hash, key or shape does not
    verify (an edited row, a changed coordinate or status, a string, list, directory or
    FIFO in its place) is recomputed and counted in `counts.invalid`, never trusted."""

    def __init__(self, root: Path):
        super().__init__(Path(root), "", _row)
