"""The simulation kernel's specialisations compiled side by side, one child process each.

numba compiles on one core, most of a minute per specialisation; `reproduce warmup` and the
test session need all three, so with more than one core the due ones compile at once and
this process then loads them from numba's cache (on 2 cores about 1.6x faster than one
after another; docs/benchmarks.md). The children take turns at numba's cache index
(`analysis.simulation.core.serialised_cache_saves`). Whatever they did not leave in the
cache (a child that failed, a cache that cannot be written) is compiled here afterwards,
one at a time, as without them.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile

_CHILD = ("import sys; from analysis.simulation import core as S; "
          "S.serialised_cache_saves(sys.argv[1]) and S.compile_kind(S.WARMUP_KINDS[int(sys.argv[2])])")


def usable_cores() -> int:
    """The cores this process may run on (its affinity where the system says)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def warmup(notify=None, every: bool = True) -> bool:
    """analysis.simulation.core.warmup, with the due specialisations compiled side by side
    first when there are two or more and more than one core. Returns whether a compilation
    was due."""
    from analysis.simulation import core as S
    due = S.due_kinds(every)
    if len(due) < 2 or usable_cores() < 2:
        return S.warmup(notify=notify, every=every)
    if notify is not None:
        notify(f"compiling the simulation kernel ({', '.join(S.KINDS[k] for k in due)}, side "
               "by side; once, numba caches it) ...")
    with tempfile.TemporaryDirectory(prefix="uuv-compile-") as tmp:
        lock = os.path.join(tmp, "cache.lock")
        children = [subprocess.Popen([sys.executable, "-c", _CHILD, lock, str(S.WARMUP_KINDS.index(k))],
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL) for k in due]
        try:
            for child in children:
                child.wait()
        finally:   # interrupted: no child left compiling on its own
            for child in children:
                if child.poll() is None:
                    child.kill()
                    child.wait()
    S.warmup(every=every)   # loads them; compiles, one at a time, what is still missing
    return True
