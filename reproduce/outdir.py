"""The output folders of `reproduce all` and `reproduce sweep`: which folders they may
replace, and how (docs/safety.md says it for users; the manifest itself is
reproduce._manifest).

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
import functools
import json
import os
import pwd
import re
import shutil
import site
import stat
import sysconfig
import time
from pathlib import Path
from typing import Callable

from reproduce._manifest import (  # noqa: F401  (the guard's names, importable from here)
    LEGACY_TEXT, MARKER, OLD_MARKER, PENDING, REPORT, STAGING_MARKER, SWEEP, WRITTEN_BY, Kind,
    discard, foreign, is_report, listing, write_manifest)

# test hooks: seconds to sleep before the swap / between the two renames of the fallback,
# and a switch forcing the two-rename fallback (tests/unit/test_outdir.py kills a child there)
PAUSE_BEFORE_SWAP = "REPRODUCE_TEST_PAUSE_BEFORE_SWAP"
PAUSE_BETWEEN_RENAMES = "REPRODUCE_TEST_PAUSE_BETWEEN_RENAMES"
NO_EXCHANGE = "REPRODUCE_NO_RENAME_EXCHANGE"


class OutDirError(ValueError):
    """`--out` names a folder reproduce must not replace (the message says why)."""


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
