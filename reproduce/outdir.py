"""The output folder of `reproduce all`: which folders it may replace, and how.

Safety: `--out` never deletes what this suite did not write. A folder is replaced only
if it is missing, empty, or a previous report (it holds the MARKER file every build
writes). `.`, the repository root, a home directory, their ancestors, site-packages
and symlinks are refused, as are paths that are files or lie under a file. `check`
runs before any claim is computed.

Atomicity: a report is built in the sibling staging folder `.<name>.staging-<pid>`
and swapped in. On Linux the swap is one `renameat2(RENAME_EXCHANGE)`: at every
instant `out` holds the old or the new complete report. Elsewhere (or if the
filesystem refuses it) the swap is two renames, `out -> .<name>.old-<pid>` and
staging -> `out`; between them the old report is complete at `.<name>.old-<pid>`,
and `recover` (run by the next build) renames it back if `out` is missing.
Staging and old folders left by a killed run (their pid is gone) are removed then.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import pwd
import re
import shutil
import site
import sysconfig
import time
from pathlib import Path
from typing import Callable

MARKER = ".reproduce-report"
MARKER_TEXT = ("Written by `reproduce all` (uuv-diving-verification). reproduce replaces "
               "this folder only while this file is in it.\n")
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


def is_report(folder: Path) -> bool:
    """Whether `folder` is a report written by this suite (it holds the marker)."""
    return (folder / MARKER).is_file()


def check(out: str | Path, root: Path) -> Path:
    """The absolute folder `out` resolves to, if reproduce may write (and replace) it;
    else OutDirError naming the reason. Touches nothing."""
    given = Path(os.path.abspath(out))
    if given.is_symlink():
        raise OutDirError(f"--out {out} is a symlink; give the folder itself")
    target = given.resolve()
    for place, why in _protected(root).items():
        if _within(place, target):
            what = why if place == target else f"an ancestor of {why} ({place})"
            raise OutDirError(f"--out {out} is {what}; give a folder of its own, e.g. {out}/report")
    for folder in _site_packages():
        if _within(target, folder):
            raise OutDirError(f"--out {out} is inside site-packages ({folder}); give a folder "
                              f"outside the installation")
    existing = next(p for p in (target, *target.parents) if p.exists())
    if not existing.is_dir():
        where = "is a file" if existing == target else f"is under the file {existing}"
        raise OutDirError(f"--out {out} {where}, not a folder")
    if existing == target and any(target.iterdir()) and not is_report(target):
        raise OutDirError(f"--out {out} is a non-empty folder that is not a report of this suite "
                          f"(no {MARKER} file); give an empty or new folder")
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


def recover(out: Path) -> list[str]:
    """Undo what a killed run left beside `out`: restore a complete old report if `out`
    is missing, then remove stale staging and old folders. Returns what it did."""
    done = []
    for old, _ in _leftovers(out, "old"):
        if not out.exists() and is_report(old):
            old.rename(out)
            done.append(f"restored {out} from {old.name}")
        else:
            shutil.rmtree(old, ignore_errors=True)
            done.append(f"removed {old.name}")
    for staging, _ in _leftovers(out, "staging"):
        shutil.rmtree(staging, ignore_errors=True)
        done.append(f"removed {staging.name}")
    return done


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two existing paths (Linux renameat2 RENAME_EXCHANGE); False where
    unavailable, so the caller falls back to two renames."""
    if os.environ.get(NO_EXCHANGE):
        return False
    try:
        fn = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (22, 38, 95):   # EINVAL, ENOSYS, EOPNOTSUPP: the filesystem cannot exchange
        return False
    raise OSError(err, os.strerror(err), str(a))


def _pause(name: str) -> None:
    seconds = os.environ.get(name)
    if seconds:
        time.sleep(float(seconds))


def replace(out: Path, write: Callable[[Path], None]) -> Path:
    """Build with `write(staging)` in a sibling staging folder, mark it, swap it in at
    `out` (see the module docstring) and remove the old report. `out` must have passed
    `check`. On any exception (KeyboardInterrupt included) the staging folder is removed
    and the old report is left, or put back, at `out`."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    recover(out)
    pid = os.getpid()
    staging = out.parent / f".{out.name}.staging-{pid}"
    old = out.parent / f".{out.name}.old-{pid}"
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir()
    try:
        write(staging)
        (staging / MARKER).write_text(MARKER_TEXT)
        _pause(PAUSE_BEFORE_SWAP)
        if out.exists() and _exchange(staging, out):
            shutil.rmtree(staging)          # it now holds the old report
            return out
        if out.exists():
            out.rename(old)
            _pause(PAUSE_BETWEEN_RENAMES)
        staging.rename(out)
        shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        if not out.exists() and old.exists():
            old.rename(out)
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return out
