"""The committed report/ is what `reproduce all` produces on the paper's defaults."""
import json
import re

import pytest

from reproduce.paths import DEFAULT_OUT, FIGURE_SUFFIX
from reproduce.writers import VOLATILE_END, VOLATILE_START

# commit, modified flag, package versions and the rebuild command (it names the commit)
VOLATILE = re.compile(re.escape(VOLATILE_START) + ".*?" + re.escape(VOLATILE_END), re.S)


def _doc(path):
    doc = json.loads(path.read_text())
    return {"claims": doc["claims"], "parameters": doc["parameters"]}


def _stable(path):
    return VOLATILE.sub("", path.read_text())


def test_committed_claims_json_matches_a_fresh_build(fresh_report):
    assert _doc(DEFAULT_OUT / "claims.json") == _doc(fresh_report.layout.claims_json)


def test_committed_report_text_matches_a_fresh_build(fresh_report):
    assert _stable(DEFAULT_OUT / "report.md") == _stable(fresh_report.layout.report_md)


def _figures(folder):
    return {p.name: p.read_bytes() for p in (folder / "figures").glob(f"*{FIGURE_SUFFIX}")}


def test_committed_figures_match_a_fresh_build(fresh_report):
    assert sorted(_figures(DEFAULT_OUT)) == sorted(_figures(fresh_report.layout.out))


def _lock(path):
    return json.loads(path.read_text())["provenance"]["lock"]


def test_the_committed_report_was_built_with_the_lock_file(fresh_report):
    committed = _lock(DEFAULT_OUT / "claims.json")
    assert (committed["sha256"], committed["installed_match"]) == (_lock(fresh_report.layout.claims_json)["sha256"], True)


def test_committed_figures_are_byte_identical_when_installed_from_the_lock(fresh_report):
    if not _lock(fresh_report.layout.claims_json)["installed_match"]:
        pytest.skip("this environment was not installed from constraints.txt: other packages draw other bytes")
    committed, fresh = _figures(DEFAULT_OUT), _figures(fresh_report.layout.out)
    assert sorted(n for n in committed if committed[n] != fresh.get(n)) == []   # names, not bytes: a diff of SVG bytes is slow to print


def test_committed_page_matches_a_fresh_build_apart_from_the_commit(fresh_report):
    import hashlib
    commit = re.compile(r"[0-9a-f]{40}")
    digest = [hashlib.sha256(commit.sub("", p.read_text()).encode()).hexdigest()
              for p in (DEFAULT_OUT / "index.html", fresh_report.layout.index_html)]
    assert digest[0] == digest[1]   # digests: a diff of the one-line page takes minutes to print


def test_committed_report_carries_the_marker_a_fresh_build_writes(fresh_report):
    from reproduce.outdir import MARKER
    assert (DEFAULT_OUT / MARKER).read_text() == (fresh_report.layout.out / MARKER).read_text()
