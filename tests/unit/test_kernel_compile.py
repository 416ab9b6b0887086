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


def test_side_by_side_the_due_specialisations_compile_in_children_then_load(monkeypatch):
    # the two asked for are in the cache already, so each child only loads its own: the
    # mechanism, not a minute of compiling (benchmarks/bench_end_to_end.py --compile times that)
    from reproduce import compile as RC
    S.warmup(every=True)
    monkeypatch.setattr(S, "due_kinds", lambda every=True: [PLAIN, LOOKUP])
    started, real = [], RC.subprocess.Popen

    def popen(args, **kw):
        started.append(args[-1])
        return real(args, **kw)
    monkeypatch.setattr(RC.subprocess, "Popen", popen)
    notes = []
    assert RC.warmup(notify=notes.append) is True
    assert (started, len(notes), "plain, lookup-term, side by side" in notes[0]) == (["0", "2"], 1, True)


def test_one_due_specialisation_compiles_here(monkeypatch):
    from reproduce import compile as RC
    monkeypatch.setattr(S, "due_kinds", lambda every=True: [PLAIN])
    monkeypatch.setattr(RC.subprocess, "Popen", lambda *a, **k: pytest.fail("no child for one"))
    assert RC.warmup(every=False) is True


def test_cache_saves_take_turns_at_the_lock(monkeypatch, tmp_path):
    import fcntl
    import threading
    from numba.core.caching import IndexDataCacheFile
    saved = []
    monkeypatch.setattr(IndexDataCacheFile, "save", lambda self, key, data: saved.append(key))
    lock = tmp_path / "lock"
    assert S.serialised_cache_saves(str(lock)) is True
    with open(lock, "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX)      # another process saving
        saver = threading.Thread(target=IndexDataCacheFile.save, args=(None, "k", b""))
        saver.start()
        saver.join(0.3)
        assert saved == [] and saver.is_alive()
    saver.join(10)
    assert saved == ["k"]
