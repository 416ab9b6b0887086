"""The committed report/ is what `reproduce all` produces on the paper's defaults."""
import json
import re

import pytest

from claims import shared_context
from reproduce.build import build_all
from reproduce.paths import DEFAULT_OUT

PROVENANCE_LINE = re.compile(r"^Parameters sha256 .*$", re.M)


@pytest.fixture(scope="module")
def fresh(request, tmp_path_factory):
    if request.config.getoption("--params"):
        pytest.skip("the committed report is for the paper's defaults")
    return build_all(None, tmp_path_factory.mktemp("report") / "report", ctx=shared_context(None))


def _doc(path):
    doc = json.loads(path.read_text())
    return {"claims": doc["claims"], "parameters": doc["parameters"]}


def test_committed_claims_json_matches_a_fresh_build(fresh):
    assert _doc(DEFAULT_OUT / "claims.json") == _doc(fresh.layout.claims_json)


def test_committed_report_text_matches_a_fresh_build(fresh):
    committed = PROVENANCE_LINE.sub("", (DEFAULT_OUT / "report.md").read_text())
    assert committed == PROVENANCE_LINE.sub("", fresh.layout.report_md.read_text())


def test_committed_figures_match_a_fresh_build(fresh):
    names = sorted(p.name for p in fresh.layout.figures.glob("*.png"))
    assert names == sorted(p.name for p in (DEFAULT_OUT / "figures").glob("*.png"))


def test_committed_report_carries_the_marker_a_fresh_build_writes(fresh):
    from reproduce.outdir import MARKER
    assert (DEFAULT_OUT / MARKER).read_text() == (fresh.layout.out / MARKER).read_text()
