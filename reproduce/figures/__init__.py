"""Figure registry: every module here defines figures with `@figure`.

A figure function takes a `claims.Context` and returns a matplotlib Figure; the
build writes it to report/figures/<name>.png. Figures read the same analysis
(and ctx.memo caches) as the claims.
"""
from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str
    draw: Callable


_FIGURES: dict[str, Figure] = {}


def figure(name: str, caption: str):
    def register(draw):
        _FIGURES[name] = Figure(name, caption, draw)
        return draw
    return register


def all_figures() -> list[Figure]:
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if not info.name.startswith("_"):
            importlib.import_module(f"{__name__}.{info.name}")
    return list(_FIGURES.values())
