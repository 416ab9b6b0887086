"""The result cache (reproduce.cache): entries verify or are recomputed, never trusted; keys
follow the code a claim reaches, so changing one analysis module recomputes exactly the
claims whose code reaches it; a cached record renders the same report as a fresh one."""
from __future__ import annotations

import json
import os
import threading

import pytest

from analysis.params import paper
from claims import all_claims
from reproduce import cache as C
from reproduce.sweep.cache import Cache

KEY = "ab" * 32
ROW = {"point": 0, "controller.sigma": 0.1, "n2-22a.status": "conditional"}


@pytest.fixture
def store(tmp_path):
    s = Cache(tmp_path)
    s.put(KEY, ROW)
    return s


def test_a_written_entry_reads_back(store):
    assert store.get(KEY) == ROW and store.counts.hits == 1


def _edit(path, change):
    entry = json.loads(path.read_text())
    change(entry)
    path.write_text(json.dumps(entry))


@pytest.mark.parametrize("change", [
    lambda e: e["value"].update({"controller.sigma": 0.2}),          # a changed coordinate
    lambda e: e["value"].update({"n2-22a.status": "holds"}),         # a changed status
    lambda e: e.update(key="cd" * 32),                                # another key
    lambda e: e.update(sha256="0" * 64),                              # a forged hash
], ids=["coordinate", "status", "key", "hash"])
def test_an_edited_entry_is_recomputed_and_counted(store, change):
    _edit(store.path(KEY), change)
    assert store.get(KEY) is None
    assert store.counts.invalid == 1 and store.counts.hits == 0


@pytest.mark.parametrize("content", ['"a string"', "[1, 2, 3]", "{", "", "\xff".encode("latin-1")],
                         ids=["string", "list", "truncated", "empty", "not-utf8"])
def test_a_non_row_in_place_of_an_entry_is_recomputed(store, content):
    path = store.path(KEY)
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    assert store.get(KEY) is None and store.counts.invalid == 1


def test_a_row_that_is_a_list_with_a_valid_hash_is_refused(tmp_path):
    s = Cache(tmp_path)
    s.put(KEY, [1, 2])       # hash and key verify; the shape does not
    assert s.get(KEY) is None and s.counts.invalid == 1


def test_a_directory_in_place_of_an_entry_is_recomputed_and_not_overwritten(tmp_path):
    s = Cache(tmp_path)
    s.path(KEY).mkdir(parents=True)
    assert s.get(KEY) is None and s.counts.invalid == 1
    s.put(KEY, ROW)
    assert s.path(KEY).is_dir()


def test_a_fifo_in_place_of_an_entry_never_blocks(tmp_path):
    s = Cache(tmp_path)
    s.path(KEY).parent.mkdir(parents=True)
    os.mkfifo(s.path(KEY))
    result = {}
    reader = threading.Thread(target=lambda: result.setdefault("row", s.get(KEY)), daemon=True)
    reader.start()
    reader.join(timeout=5)
    assert not reader.is_alive(), "reading a FIFO entry blocked"
    assert result["row"] is None and s.counts.invalid == 1
    s.put(KEY, ROW)           # the FIFO is replaced by a verified entry
    assert s.get(KEY) == ROW


def test_a_symlinked_entry_is_not_followed(tmp_path):
    s = Cache(tmp_path / "cache")
    other = Cache(tmp_path / "other")
    other.put(KEY, ROW)
    s.path(KEY).parent.mkdir(parents=True)
    s.path(KEY).symlink_to(other.path(KEY))
    assert s.get(KEY) is None and s.counts.invalid == 1


def test_the_default_folder_is_outside_the_repository(monkeypatch, tmp_path):
    monkeypatch.delenv("REPRODUCE_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert C.default_dir() == tmp_path / "uuv-diving-verification"
    monkeypatch.setenv("REPRODUCE_CACHE_DIR", str(tmp_path / "mine"))
    assert C.default_dir() == tmp_path / "mine"


# ---- keys follow the code ------------------------------------------------------------

def _keys(digest_of=None, params=None):
    params = params or paper()
    return {c.id: C.result_key(f"claim:{c.id}", [c.module], params, True, digest_of)
            for c in all_claims()}


def _reaching(module):
    return {c.id for c in all_claims() if module in C.reached(c.module)}


@pytest.mark.parametrize("module", ["analysis.fuzzy.inference", "analysis.certify.lmi",
                                    "analysis.practice.lqr", "analysis.symbolic.interval"])
def test_changing_one_analysis_module_changes_exactly_the_keys_of_its_claims(module):
    """An edit of `module` (its digest changed) recomputes the claims whose code reaches
    it, which are some but not all of them, and keeps every other key."""
    before = _keys()
    after = _keys(lambda m: "edited" if m == module else C.file_digest(m))
    changed = {cid for cid in before if before[cid] != after[cid]}
    assert changed == _reaching(module)
    assert 0 < len(changed) < len(before)


def test_a_claim_reaches_the_module_defining_what_it_imports():
    """claims.fuzzy.fuzzy_composite imports from analysis.fuzzy (a package re-exporting its
    modules): the walk resolves to the defining modules, and not to unrelated ones."""
    reached = C.reached("claims.fuzzy.fuzzy_composite")
    assert "analysis.fuzzy.inference" in reached
    assert "analysis.certify.lmi" not in reached


def test_imports_inside_functions_count(tmp_path, monkeypatch):
    """The walk reads every import statement of a file, not only the top-level ones."""
    reached = C.reached("reproduce.build")     # imports reproduce.evaluate inside build_all
    assert "reproduce.evaluate" in reached


def test_a_changed_parameter_changes_every_key():
    from dataclasses import replace
    p = paper()
    other = replace(p, controller=replace(p.controller, sigma=0.2))
    before, after = _keys(), _keys(params=other)
    assert all(before[c] != after[c] for c in before)


def test_library_versions_are_part_of_the_key(monkeypatch):
    before = _keys()
    monkeypatch.setattr(C, "versions", lambda: {"numpy": "0.0"})
    after = _keys()
    assert all(before[c] != after[c] for c in before)


def test_the_import_walk_read_from_the_cache_equals_a_fresh_parse(tmp_path, monkeypatch):
    """Each file's imports are remembered under its module and sha256: the walk read back
    reaches the same modules as parsing every file again."""
    monkeypatch.setenv("REPRODUCE_CACHE_DIR", str(tmp_path))
    modules = [c.module for c in all_claims()] + ["reproduce.build"]
    walks = []
    for _ in range(2):
        for f in (C._parsed, C.reached):
            f.cache_clear()
        walks.append({m: C.reached(m) for m in modules})
    for f in (C._parsed, C.reached):
        f.cache_clear()
    assert walks[0] == walks[1] and any((tmp_path / "imports").rglob("*.json"))


def test_a_cache_that_cannot_be_written_warns_and_the_result_still_comes(tmp_path):
    (tmp_path / "file").write_text("not a folder")
    store = C.Store(tmp_path / "file" / "cache", "claims")
    with pytest.warns(C.CacheNotWritten, match="cannot be written"):
        store.put(KEY, ROW)
    assert store.get(KEY) is None and (store.counts.misses, store.counts.invalid, store.counts.unwritten) == (1, 0, 1)
