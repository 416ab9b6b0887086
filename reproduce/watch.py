"""`reproduce audit FILE --watch`: answer again each time the file's bytes change, in one
process, so an engineer iterating on a design pays the imports, the kernel and the
per-system symbolic work once (docs/benchmarks.md: a new design costs a few seconds
instead of a fresh process's ten), and a design audited before is read from the result
cache. Ends with Ctrl-C."""
from __future__ import annotations

import hashlib
import os
import sys
import time
from pathlib import Path
from typing import Callable

POLL = 0.5   # seconds between looks at the file


def _fingerprint(path: Path):
    """(inode, size, mtime) of the file, or None while it is missing."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return st.st_ino, st.st_size, st.st_mtime_ns


def _digest(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def watch(path: Path, answer: Callable[[], str], error: Callable[[BaseException], str | None], *,
          wait: Callable[[], None] = lambda: time.sleep(POLL), out=None) -> None:
    """Print answer() under a header naming the file's sha256, then again whenever the
    file's bytes change; a bad input (error(exc) gives its line; None: not one, raised)
    prints that line and waits for the next change. Runs until KeyboardInterrupt."""
    out = out or sys.stdout
    seen, shown = object(), None
    while True:
        now = _fingerprint(path)
        if now != seen:
            seen = now
            digest = _digest(path) if now is not None else None
            if digest is None and shown != "missing":
                shown = "missing"
                print(f"reproduce: {path} cannot be read; waiting for it", file=out, flush=True)
            elif digest is not None and digest != shown:
                shown = digest
                print(f"== audit of {path} (sha256 {digest[:12]}) ==", file=out, flush=True)
                try:
                    text = answer()
                except Exception as exc:
                    line = error(exc)
                    if line is None:
                        raise
                    text = f"reproduce: error: {line}"
                print(text, f"== watching {path} for changes (Ctrl-C ends) ==", sep="\n",
                      file=out, flush=True)
        wait()
