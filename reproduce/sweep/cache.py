"""The sweep's point cache: one JSON file per point, keyed by what the point's row
depends on, written atomically so sweeps running at once never see half a file.

key = sha256 of the canonical JSON of {the full parameter set, the claim list, the
measure function's name, the suite's source hash}; the source hash covers every
source file of analysis/ and claims/ and this package's point evaluation, so any
change to the suite makes earlier entries stale (they are ignored, never deleted).
"""
from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any, Callable

import analysis
import claims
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
                       "source": source}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


class Cache:
    """Rows by key under `root` (<root>/<key[:2]>/<key>.json)."""

    def __init__(self, root: Path):
        self.root = Path(root)

    def path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        try:
            entry = json.loads(self.path(key).read_text())
        except (OSError, ValueError):
            return None
        return entry["row"] if isinstance(entry, dict) and entry.get("key") == key else None

    def put(self, key: str, row: dict[str, Any]) -> None:
        """Write to a temporary file in the entry's folder, then os.replace it into place:
        a reader sees the old entry, the new one or none, never a partial file."""
        target = self.path(key)
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key[:8]}-", suffix=".tmp", dir=target.parent)
        try:
            with os.fdopen(fd, "w") as f:
                json.dump({"key": key, "row": row}, f, sort_keys=True, allow_nan=True)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
