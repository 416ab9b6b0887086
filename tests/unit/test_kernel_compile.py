"""The kernel compiles small: warmup compiles the plain specialisation (or every one), the
others on first use, each announced once by a KernelCompiling warning naming it."""
from __future__ import annotations

import warnings

import pytest

from analysis.simulation import core as S

PLAIN, OPTIONS, LOOKUP = (False, False), (False, True), (True, False)


@pytest.fixture
def cached(monkeypatch):
    def set_cached(kinds):
        monkeypatch.setattr(S, "_cached_kinds", lambda: set(kinds))
        S.announce_compile.cache_clear()
    yield set_cached
    S.announce_compile.cache_clear()


def _announced(kind):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        S.announce_compile(kind)
    return [str(w.message) for w in seen if issubclass(w.category, S.KernelCompiling)]


def test_a_specialisation_not_cached_is_announced_by_name(cached):
    cached({PLAIN})
    (message,) = _announced(LOOKUP)
    assert "lookup-term" in message


def test_a_cached_specialisation_is_not_announced(cached):
    cached({PLAIN, OPTIONS})
    assert _announced(OPTIONS) == []


def test_it_is_announced_once_per_process(cached):
    cached(set())
    assert len(_announced(PLAIN)) == 1
    assert _announced(PLAIN) == []


def test_a_batch_names_its_specialisation():
    from analysis.params import paper
    assert S._kind(S.batch(paper(), t_final=0.02)) == PLAIN
    assert S._kind(S.batch(paper(), t_final=0.02, actuator_limit=1.0)) == OPTIONS


@pytest.mark.parametrize("every, named", [(False, ["plain"]), (True, ["plain", "lookup-term"])])
def test_warmup_compiles_only_what_is_asked(cached, every, named):
    cached({OPTIONS})
    notes = []
    S.warmup(notify=notes.append, every=every)
    (note,) = notes
    assert all(n in note for n in named) and "practical-options" not in note
