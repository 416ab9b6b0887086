"""Answers that are already on disk: `reproduce all` when its folder holds what it would
write, `reproduce audit` when the same file was audited with the same code.

The key of such an answer is everything the answer is a function of, computed from the
sources alone (no claim, figure or numerical library is imported to compute it):

- every file of `analysis/`, `claims/` and `reproduce/` (sources and data): any edit, in
  any module, misses; the per-claim keys of `reproduce.cache` then recompute only the
  claims the edit reaches;
- the parameters and whether they are the paper's;
- the versions of Python and the numerical libraries;
- for a build, its provenance (the source commit, whether the source is modified, the
  lock file), which the report prints.

A build's entry holds the files its folder's manifest lists (size and sha256 of each);
the folder is up to date when its manifest lists the same and the folder is exactly its
manifest (the check reads every file once), so an edited, added or removed file rebuilds. An audit's entry holds its text and
exit code. Entries live in the result cache (`reproduce.cache.Store`: verified on read).
"""
from __future__ import annotations

import hashlib
import functools
from pathlib import Path

from reproduce import cache as C
from reproduce._manifest import REPORT, foreign, recorded
from reproduce.paths import ROOT

SCHEMA = 1   # bump when an entry's layout or a key's ingredients change


@functools.lru_cache(maxsize=1)
def sources_digest() -> str:
    """sha256 over the path and bytes of every file of the suite's packages (compiled
    files and caches excluded): sources and data alike."""
    digest = hashlib.sha256()
    for package in C.PACKAGES:
        for path in sorted((ROOT / package).rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                digest.update(path.relative_to(ROOT).as_posix().encode() + b"\0")
                digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def _key(what: str, params, is_default: bool, **extra) -> str:
    return C._digest({"schema": SCHEMA, "what": what, "sources": sources_digest(),
                      "params": params.to_dict(), "is_default": bool(is_default),
                      "versions": C.versions(), **extra})


def build_key(params, is_default: bool) -> str:
    from reproduce.provenance import provenance
    return _key("build", params, is_default, provenance=provenance(params, {}, is_default, platform_fp=False))


def audit_key(params, is_default: bool, simulate: bool, as_json: bool) -> str:
    return _key("audit", params, is_default, simulate=bool(simulate), as_json=bool(as_json))


def _build_shape(value) -> bool:
    return (isinstance(value, dict) and set(value) == {"files", "line", "readme"}
            and isinstance(value["files"], dict) and isinstance(value["line"], str)
            and (value["readme"] is None or isinstance(value["readme"], str)))


def _audit_shape(value) -> bool:
    return (isinstance(value, dict) and set(value) == {"text", "code"}
            and isinstance(value["text"], str) and value["code"] in (0, 1))


def built(out: Path, key: str, root: Path) -> dict | None:
    """The entry of the build `out` holds when it holds exactly the files that build wrote
    under `key`: its manifest lists them, and the folder is exactly its manifest (`foreign`
    reads every file's size and sha256), else None."""
    entry = C.Store(root, "builds", _build_shape).get(key)
    if entry is None or recorded(out, REPORT) != entry["files"] or foreign(out, REPORT) is not None:
        return None
    return entry


def remember_build(out: Path, key: str, root: Path, line: str, readme: str | None) -> None:
    """Remember the build just written to `out`: the files its manifest lists."""
    files = recorded(out, REPORT)
    if files is not None:
        C.Store(root, "builds", _build_shape).put(key, {"files": files, "line": line, "readme": readme})


def audited(key: str, root: Path) -> dict | None:
    return C.Store(root, "audits", _audit_shape).get(key)


def remember_audit(key: str, root: Path, text: str, code: int) -> None:
    C.Store(root, "audits", _audit_shape).put(key, {"text": text, "code": int(code)})


README_START, README_END = "<!-- findings:start -->", "<!-- findings:end -->"


def put_table(table: str, readme: Path) -> bool:
    """Replace the findings table between the README markers (rewriting the file only when
    it changes); False if the markers are absent."""
    text = readme.read_text()
    if README_START not in text or README_END not in text:
        return False
    head, rest = text.split(README_START, 1)
    _, tail = rest.split(README_END, 1)
    new = f"{head}{README_START}\n{table}\n{README_END}{tail}"
    if new != text:
        readme.write_text(new)
    return True
