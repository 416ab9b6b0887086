"""The output folders of `reproduce all` and `reproduce sweep`: which folders they may
replace, and how (docs/safety.md says it for users).

A manifest, not a marker: every folder the suite writes holds a manifest file (MARKER for
a report, SWEEP.marker for a sweep) listing every file it wrote with its size and sha256.
A folder is replaced only if it is missing, empty, or holds exactly what its manifest
lists: an added file, a changed file, a link, a FIFO or an empty folder the manifest does
not account for refuses the run with one line naming the first such path (sorted order).
`.`, the repository root, a home directory, their ancestors, site-packages, symlinks,
mount points, files and paths under a file are refused too. `check` runs before anything
is computed; `replace` checks again immediately before the swap, and once more on what
the swap took out, so a file written into the folder during the run is never deleted.

Atomicity: a report is built in the sibling staging folder `.<name>.staging-<pid>` and
swapped in. On Linux the swap is one `renameat2(RENAME_EXCHANGE)`: at every instant `out`
holds the old or the new complete report. Elsewhere (or if the filesystem refuses it) the
swap is two renames, `out -> .<name>.old-<pid>` and staging -> `out`; between them the old
report is complete at `.<name>.old-<pid>`, and `recover` (run by the next build) renames
it back if `out` is missing. Staging and old folders are recognised by a marker of their
own (STAGING_MARKER, OLD_MARKER, naming the pid) or by a manifest that verifies exactly,
never by name alone, and are removed only file by file: what a manifest lists and
verifies is deleted, anything else is left where it is. A replaced folder keeps its mode
and group.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import fnmatch
import functools
import hashlib
import json
import os
import pwd
import re
import shutil
import site
import stat
import sysconfig
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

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
# test hooks: seconds to sleep before the swap / between the two renames of the fallback,
# and a switch forcing the two-rename fallback (tests/unit/test_outdir.py kills a child there)
PAUSE_BEFORE_SWAP = "REPRODUCE_TEST_PAUSE_BEFORE_SWAP"
PAUSE_BETWEEN_RENAMES = "REPRODUCE_TEST_PAUSE_BETWEEN_RENAMES"
NO_EXCHANGE = "REPRODUCE_NO_RENAME_EXCHANGE"


class OutDirError(ValueError):
    """`--out` names a folder reproduce must not replace (the message says why)."""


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


def _protected(root: Path) -> dict[Path, str]:
    places = {Path.cwd(): "the current directory", root: "the repository root",
              Path.home(): "a home directory"}
    try:
        places.update({Path(u.pw_dir): "a home directory" for u in pwd.getpwall()
                       if u.pw_dir not in ("", "/")})
    except OSError:
        pass
    return {p.resolve(): why for p, why in places.items()}


def _site_packages() -> list[Path]:
    dirs = {sysconfig.get_paths()[k] for k in ("purelib", "platlib")}
    dirs.update(site.getsitepackages())
    user = site.getusersitepackages()
    if user:
        dirs.add(user)
    return [Path(d).resolve() for d in dirs]


def _within(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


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


def _refusal(out, why: str) -> OutDirError:
    hint = ("give an empty or new folder" if why.startswith("is a non-empty folder") else
            "move that out of the folder, or give another --out")
    return OutDirError(f"--out {out} {why}; {hint}")


def guard(out: Path, kind: Kind = REPORT, shown=None) -> None:
    """OutDirError unless `out` holds exactly what its manifest lists (or nothing)."""
    why = foreign(out, kind)
    if why:
        raise _refusal(shown if shown is not None else out, why)


def _suggest(out) -> str:
    return os.path.join(str(out), "report")


def check(out: str | Path, root: Path, kind: Kind = REPORT) -> Path:
    """The absolute folder `out` resolves to, if reproduce may write (and replace) it;
    else OutDirError naming the reason. Touches nothing."""
    given = Path(os.path.abspath(out))
    if given.is_symlink():
        raise OutDirError(f"--out {out} is a symlink; give the folder itself")
    target = given.resolve()
    for place, why in _protected(root).items():
        if _within(place, target):
            what = why if place == target else f"an ancestor of {why} ({place})"
            raise OutDirError(f"--out {out} is {what}; give a folder of its own, e.g. {_suggest(out)}")
    for folder in _site_packages():
        if _within(target, folder):
            raise OutDirError(f"--out {out} is inside site-packages ({folder}); give a folder "
                              f"outside the installation")
    existing = next(p for p in (target, *target.parents) if p.exists())
    if not existing.is_dir():
        where = "is a file" if existing == target else f"is under the file {existing}"
        raise OutDirError(f"--out {out} {where}, not a folder")
    if existing == target and os.path.ismount(target):
        raise OutDirError(f"--out {out} is a mount point, which cannot be swapped by a rename; "
                          f"give a folder inside it, e.g. {_suggest(out)}")
    if existing == target:
        why = foreign(target, kind)
        if why:
            raise _refusal(out, why)
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutDirError(f"--out {out}: {existing} is not writable")
    return target


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _leftovers(out: Path, kind: str) -> list[tuple[Path, int]]:
    pattern = re.compile(rf"^\.{re.escape(out.name)}\.{kind}-(\d+)$")
    if not out.parent.is_dir():
        return []
    found = [(p, int(m.group(1))) for p in out.parent.iterdir()
             if (m := pattern.match(p.name)) and p.is_dir() and not p.is_symlink()]
    return [(p, pid) for p, pid in found if not _alive(pid)]


def _own_marker(folder: Path, name: str, pid: int) -> bool:
    """Whether `folder` holds the marker `name` written by process `pid`."""
    try:
        if not (folder / name).is_file() or (folder / name).is_symlink():
            return False
        return json.loads((folder / name).read_text()).get("pid") == pid
    except (OSError, ValueError, AttributeError):
        return False


def _mark(folder: Path, name: str, out: Path) -> None:
    (folder / name).write_text(json.dumps({"pid": os.getpid(), "out": out.name}) + "\n")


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


def recover(out: Path) -> list[str]:
    """Undo what a killed run left beside `out`: restore a complete old report if `out`
    is missing, then remove stale staging and old folders that carry a marker of their own
    (or a manifest that verifies). Folders matching the names without it are left alone.
    Returns what it did."""
    done = []
    for old, pid in _leftovers(out, "old"):
        intact = is_report(old) and foreign(old, also=(OLD_MARKER,)) is None
        if not (_own_marker(old, OLD_MARKER, pid) or intact):
            continue
        if not out.exists() and intact:
            (old / OLD_MARKER).unlink(missing_ok=True)
            old.rename(out)
            done.append(f"restored {out} from {old.name}")
        elif discard(old):
            done.append(f"removed {old.name}")
    for staging, pid in _leftovers(out, "staging"):
        if _own_marker(staging, STAGING_MARKER, pid):
            shutil.rmtree(staging, ignore_errors=True)   # created and filled by that run alone
            done.append(f"removed {staging.name}")
        elif is_report(staging) and foreign(staging) is None and discard(staging):
            done.append(f"removed {staging.name}")
    return done


@functools.lru_cache(maxsize=1)
def _renameat2():
    """libc's renameat2, or None (find_library runs ldconfig: once per process)."""
    try:
        fn = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    return fn


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two existing paths (Linux renameat2 RENAME_EXCHANGE); False where
    unavailable, so the caller falls back to two renames."""
    if os.environ.get(NO_EXCHANGE):
        return False
    fn = _renameat2()
    if fn is None:
        return False
    at_fdcwd, rename_exchange = -100, 2
    if fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (22, 38, 95):   # EINVAL, ENOSYS, EOPNOTSUPP: the filesystem cannot exchange
        return False
    raise OSError(err, os.strerror(err), str(b))


def _pause(name: str) -> None:
    seconds = os.environ.get(name)
    if seconds:
        time.sleep(float(seconds))


def _adopt(out: Path, staging: Path) -> None:
    """Give the staging folder the mode and group of the folder it replaces."""
    st = os.stat(out)
    os.chmod(staging, stat.S_IMODE(st.st_mode))
    try:
        os.chown(staging, -1, st.st_gid)
    except OSError:   # not a member of that group: the mode is still kept
        pass


def _swap(out: Path, staging: Path, old: Path) -> None:
    """Put the complete staging folder at `out`; what was at `out` ends up at `staging`
    (exchange) or `old` (fallback), is verified once more and only then discarded."""
    if out.exists() and _exchange(staging, out):
        why = foreign(staging)
        if why:   # a file appeared between the last check and the exchange: undo
            _exchange(staging, out)
            raise _refusal(out, why)
        discard(staging)
        return
    if out.exists():
        out.rename(old)
        why = foreign(old)
        if why:
            old.rename(out)
            raise _refusal(out, why)
        _mark(old, OLD_MARKER, out)
        _pause(PAUSE_BETWEEN_RENAMES)
    staging.rename(out)
    if old.exists():
        discard(old)


def replace(out: Path, write: Callable[[Path], None]) -> Path:
    """Build with `write(staging)` in a sibling staging folder, record its manifest, check
    `out` again, swap the staging folder in at `out` (see the module docstring) and discard
    the old report. `out` must have passed `check`. On any exception (KeyboardInterrupt
    included) the staging folder is removed and the old report is left, or put back, at
    `out`."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    recover(out)
    pid = os.getpid()
    staging = out.parent / f".{out.name}.staging-{pid}"
    old = out.parent / f".{out.name}.old-{pid}"
    if staging.exists() or staging.is_symlink():
        raise OutDirError(f"{staging} exists and is not this run's; move it away")
    staging.mkdir()
    try:
        _mark(staging, STAGING_MARKER, out)
        write(staging)
        write_manifest(staging)
        (staging / STAGING_MARKER).unlink()
        _pause(PAUSE_BEFORE_SWAP)
        guard(out)   # again, immediately before the swap: a file added during the run stays
        if out.exists():
            _adopt(out, staging)
        _swap(out, staging, old)
    except BaseException as exc:
        if not out.exists() and old.exists():
            (old / OLD_MARKER).unlink(missing_ok=True)
            old.rename(out)
        if (staging / STAGING_MARKER).is_file():
            shutil.rmtree(staging, ignore_errors=True)   # still being written: all this run's
        elif staging.exists():
            discard(staging)   # only what a manifest lists and verifies
        if isinstance(exc, OSError) and exc.errno is not None:
            raise OSError(exc.errno, exc.strerror, _as_out(exc.filename, staging, out)) from None
        raise
    return out


def _as_out(filename, staging: Path, out: Path) -> str:
    """The path a failed write names for the user: under `out`, not the staging folder
    (a write that fails after opening names no file: then `out` itself)."""
    if filename is None:
        return str(out)
    text = os.fsdecode(filename)
    return str(out) + text[len(str(staging)):] if text.startswith(str(staging)) else text
