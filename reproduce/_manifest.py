"""The manifest of an output folder (reproduce.outdir guards folders with it; docs/safety.md).

Every folder the suite writes holds a manifest file (MARKER for a report, SWEEP.marker for
a sweep): JSON listing each file it wrote with its size and sha256, and optionally the
glob patterns of files being rewritten in place (`pending`). `foreign` says why a folder
is not exactly what its manifest lists, naming the first path (sorted order) that is
not; `discard` deletes only what a manifest lists and still verifies.
"""
from __future__ import annotations

import fnmatch
import hashlib
import json
import os
import re
import shutil
import stat
from dataclasses import dataclass
from pathlib import Path

MARKER = ".reproduce-report"
PENDING = "pending"   # a manifest entry being rewritten in place (write_manifest's `pending`)
STAGING_MARKER = ".reproduce-staging"
OLD_MARKER = ".reproduce-old"
MANIFEST_BYTES = 1 << 20   # a report's manifest is a few KiB
WRITTEN_BY = ("Written by reproduce (uuv-diving-verification): every file it wrote, with "
              "size and sha256. reproduce replaces this folder only while it holds exactly "
              "these files.")
# the marker of the first pass (no manifest): such a folder is replaced only if it holds
# nothing but the names a report is made of
LEGACY_TEXT = ("Written by `reproduce all` (uuv-diving-verification). reproduce replaces "
               "this folder only while this file is in it.\n")
_LEGACY_NAMES = re.compile(r"^(claims\.json|report\.md|index\.html|figures|figures/[^/]+\.svg)$")
@dataclass(frozen=True)
class Kind:
    """What writes a folder: its manifest's file name, its name in messages, and the
    top-level folders that are its own but not in the manifest (a sweep's point cache,
    whose entries the cache verifies itself)."""
    marker: str
    what: str
    unlisted: tuple[str, ...] = ()


REPORT = Kind(MARKER, "a report of this suite")
SWEEP = Kind(".reproduce-sweep", "a sweep output of this suite", (".sweep-cache",))
_OWN = (MARKER, SWEEP.marker, STAGING_MARKER, OLD_MARKER, f"{MARKER}.tmp", f"{SWEEP.marker}.tmp")


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _entries(folder: Path, kind: Kind, skip: tuple[str, ...]):
    """(relative posix path, lstat) of everything under `folder`, sorted, not following
    links, without the top-level files named in `skip`; `kind.unlisted` folders are
    yielded, not entered."""
    stack = [""]
    while stack:
        rel = stack.pop()
        with os.scandir(folder / rel if rel else folder) as it:
            names = sorted(e.name for e in it)
        below = []
        for name in names:
            path = f"{rel}/{name}" if rel else name
            if not rel and name in skip:
                continue
            st = os.lstat(folder / path)
            yield path, st
            if stat.S_ISDIR(st.st_mode) and not (not rel and name in kind.unlisted):
                below.append(path)
        stack.extend(reversed(below))


def listing(folder: Path, kind: Kind = REPORT) -> dict[str, list]:
    """{relative path: [size, sha256]} of every regular file under `folder` (the
    manifest `write_manifest` records)."""
    return {rel: [st.st_size, _sha256(folder / rel)] for rel, st in _entries(folder, kind, _OWN)
            if stat.S_ISREG(st.st_mode)}


def write_manifest(folder: Path, kind: Kind = REPORT, pending: tuple[str, ...] = ()) -> None:
    """Record what `folder` holds now as its manifest (deterministic: a rebuild of the same
    report writes the same bytes). `pending`: glob patterns of files the caller is about
    to (re)write in place (a sweep's tables), accepted whatever they hold until the next
    manifest, so a run killed mid-write does not lock its own folder."""
    entry = {"written_by": WRITTEN_BY, "files": listing(folder, kind)}
    if pending:
        entry["pending"] = list(pending)
    text = json.dumps(entry, indent=1, sort_keys=True) + "\n"
    tmp = folder / f"{kind.marker}.tmp"
    tmp.write_text(text)
    os.replace(tmp, folder / kind.marker)


def _manifest(folder: Path, kind: Kind) -> dict[str, list] | None | str:
    """The manifest's file list; "legacy" for the first pass's marker; None when there is
    none (or it is not a regular file, or unreadable)."""
    path = folder / kind.marker
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MANIFEST_BYTES:
            return None
        text = path.read_text()
    except (OSError, UnicodeDecodeError):
        return None
    if kind is REPORT and text == LEGACY_TEXT:
        return "legacy"
    try:
        entry = json.loads(text)
        files = entry["files"]
    except (ValueError, KeyError, TypeError):
        return None
    if not isinstance(files, dict):
        return None
    pending = entry.get("pending", [])
    if isinstance(pending, list) and all(isinstance(p, str) for p in pending):
        files = {**files, **{p: PENDING for p in pending}}
    return files


def recorded(folder: Path, kind: Kind = REPORT) -> dict[str, list] | None:
    """The files `folder`'s manifest lists, {relative path: [size, sha256]} as `listing`
    gives them, or None without a manifest of that form (none, the first pass's marker, or
    files pending); whether the folder still matches it: `foreign`."""
    files = _manifest(Path(folder), kind)
    if not isinstance(files, dict) or any(e is PENDING for e in files.values()):
        return None
    return files


def is_report(folder: Path, kind: Kind = REPORT) -> bool:
    """Whether `folder` holds a manifest of this suite (whether it verifies: `foreign`)."""
    return _manifest(Path(folder), kind) is not None


def foreign(folder: Path, kind: Kind = REPORT, also: tuple[str, ...] = ()) -> str | None:
    """Why `folder` is not exactly what the suite wrote there (naming the first path that
    is not), or None when it is: missing, empty, or exactly its manifest (`also`: other
    top-level files of the suite expected there, the marker of an old folder)."""
    folder = Path(folder)
    if not folder.exists() or not any(folder.iterdir()):
        return None
    files = _manifest(folder, kind)
    if files is None and all(p.name in kind.unlisted and p.is_dir() and not p.is_symlink()
                             for p in folder.iterdir()):
        return None   # only what the run itself started (a sweep's cache, before its tables)
    if files is None:
        first = sorted(p.name for p in folder.iterdir())[0]
        return (f"is a non-empty folder that is not {kind.what} (no {kind.marker} manifest; "
                f"it holds {first}, which reproduce did not write)")
    listed = {p for p, e in files.items() if e is not PENDING} if files != "legacy" else set()
    named = set(files) if files != "legacy" else set()   # listed and pending
    dirs = {d for p in named for d in map(str, Path(p).parents)}
    for rel, st in _entries(folder, kind, (kind.marker, *also)):
        mode = st.st_mode
        if stat.S_ISLNK(mode):
            return f"holds {rel}, a symbolic link, which reproduce never writes"
        if stat.S_ISDIR(mode):
            if rel in kind.unlisted or rel in dirs or (files == "legacy" and _LEGACY_NAMES.match(rel)):
                continue
            return f"holds the folder {rel}, which reproduce did not write"
        if not stat.S_ISREG(mode):
            return f"holds {rel}, which is not a regular file and not written by reproduce"
        if files == "legacy":
            if not _LEGACY_NAMES.match(rel):
                return f"holds {rel}, which reproduce did not write"
            continue
        if any(files[p] is PENDING and fnmatch.fnmatchcase(rel, p) for p in files):
            continue
        if rel not in listed:
            return f"holds {rel}, which reproduce did not write (not in its manifest)"
        size, digest = files[rel] if isinstance(files[rel], list) and len(files[rel]) == 2 else (None, None)
        if st.st_size != size or _sha256(folder / rel) != digest:
            return f"holds {rel}, changed since reproduce wrote it"
    return None


def discard(folder: Path, kind: Kind = REPORT) -> bool:
    """Remove from `folder` exactly the files its manifest lists and that still verify,
    the suite's markers, then the folders left empty; anything else stays. True when the
    folder is gone."""
    files = _manifest(folder, kind)
    if isinstance(files, dict):
        for rel, entry in files.items():
            path = folder / rel
            try:
                st = os.lstat(path)
                if (stat.S_ISREG(st.st_mode) and isinstance(entry, list)
                        and [st.st_size, _sha256(path)] == entry):
                    path.unlink()
            except OSError:
                continue
    elif files == "legacy" and foreign(folder, kind) is None:
        shutil.rmtree(folder, ignore_errors=True)
        return not folder.exists()
    for name in _OWN:
        if (folder / name).is_file() and not (folder / name).is_symlink():
            (folder / name).unlink()
    for here, subdirs, _ in os.walk(folder, topdown=False):
        for d in subdirs:
            try:
                os.rmdir(Path(here) / d)
            except OSError:
                pass
    try:
        folder.rmdir()
    except OSError:
        return False
    return True
