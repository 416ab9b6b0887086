"""A small stderr progress bar for long runs (silent when stderr is not a terminal
unless forced), so `reproduce all` shows where it is without extra dependencies."""
from __future__ import annotations

import sys
import time
from typing import Iterable, Iterator, TypeVar

T = TypeVar("T")


def progress(items: Iterable[T], label: str, total: int | None = None, *, stream=None,
             force: bool = False, width: int = 30) -> Iterator[T]:
    """Yield from `items`, drawing `label [#####.....] k/n elapsed eta` on stderr (the ETA
    extrapolates the mean time per item so far)."""
    stream = stream or sys.stderr
    items = list(items) if total is None else items
    total = len(items) if total is None else total
    show = force or getattr(stream, "isatty", lambda: False)()
    start = time.monotonic()
    for k, item in enumerate(items, 1):
        yield item
        if show:
            done = int(width * k / max(total, 1))
            elapsed = time.monotonic() - start
            eta = f" eta {elapsed / k * (total - k):5.1f}s" if 0 < k < total else ""
            stream.write(f"\r{label} [{'#' * done}{'.' * (width - done)}] {k}/{total} "
                         f"{elapsed:5.1f}s{eta}")
            stream.flush()
    if show:
        stream.write("\n")
        stream.flush()
