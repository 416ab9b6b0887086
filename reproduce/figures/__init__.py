"""Figure registry: every module here defines figures with `@figure`.

A figure function takes a `claims.Context` and returns a matplotlib Figure; the
build writes it to report/figures/<name>.svg. Figures read the same analysis
(and ctx.memo caches) as the claims. `alt` says what the figure shows for a reader who
cannot see it; `claims` names the claims it illustrates (besides those whose verdict
names the figure). Figures are drawn in the house style (`_style.STYLE`: a
colour-blind-safe palette, readable type).
"""
from __future__ import annotations

import functools
import importlib
import pkgutil
from dataclasses import dataclass
from typing import Callable

import matplotlib

from reproduce.figures._style import STYLE


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str
    draw: Callable
    alt: str = ""
    claims: tuple[str, ...] = ()

    @property
    def alt_text(self) -> str:
        return self.alt or self.caption


_FIGURES: dict[str, Figure] = {}


def figure(name: str, caption: str, *, alt: str = "", claims: tuple[str, ...] = ()):
    def register(draw):
        @functools.wraps(draw)   # keeps draw's module: the result cache keys figures by it
        def styled(ctx):
            with matplotlib.rc_context(STYLE):
                return draw(ctx)
        _FIGURES[name] = Figure(name, caption, styled, alt, tuple(claims))
        return draw
    return register


def all_figures() -> list[Figure]:
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if not info.name.startswith("_"):
            importlib.import_module(f"{__name__}.{info.name}")
    return list(_FIGURES.values())
