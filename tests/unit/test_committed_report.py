"""The committed report/ is what `reproduce all` produces on the paper's defaults.

Byte for byte on the floating-point platform the report was built on (its provenance
records it); on another, every word, verdict and key exactly and every number within the
tolerances of tests/tolerant.py, since other BLAS kernels and SIMD targets move results
in their last bits. Both kinds run: the tolerant ones everywhere, the byte-identical ones
where the platforms agree (skipped elsewhere, naming both)."""
import hashlib
import json
import re

import pytest

from reproduce.paths import DEFAULT_OUT, FIGURE_SUFFIX
from reproduce.provenance import platform_text
from reproduce.writers import VOLATILE_END, VOLATILE_START
from tests import tolerant

# commit, modified flag, package versions, platform and the rebuild command (it names the commit)
VOLATILE = re.compile(re.escape(VOLATILE_START) + ".*?" + re.escape(VOLATILE_END), re.S)
COMMIT = re.compile(r"[0-9a-f]{40}")


def _doc(path):
    doc = json.loads(path.read_text())
    return {"claims": doc["claims"], "parameters": doc["parameters"]}


def _platform(folder):
    return json.loads((folder / "claims.json").read_text())["provenance"].get("platform")


@pytest.fixture()
def same_platform(fresh_report):
    """Skips a byte-identity test where the fresh build's platform is not the committed one's."""
    committed, here = _platform(DEFAULT_OUT), _platform(fresh_report.layout.out)
    if committed != here:
        pytest.skip(f"the committed report was built on {platform_text(committed) if committed else 'an unrecorded platform'}, "
                    f"this machine is {platform_text(here)}: compared within tolerance instead")


def _stable(path):
    return VOLATILE.sub("", path.read_text())


def _page(folder):
    """The page without the commit and the platform (the parts that name the machine)."""
    text = COMMIT.sub("", (folder / "index.html").read_text())
    fp = _platform(folder)
    return text.replace(platform_text(fp), "") if fp else text


def _figures(folder):
    return {p.name: p.read_bytes() for p in (folder / "figures").glob(f"*{FIGURE_SUFFIX}")}


def _shown(differences, limit=8):
    return "\n".join(differences[:limit]) + (f"\n... and {len(differences) - limit} more" if len(differences) > limit else "")


def test_committed_claims_json_matches_a_fresh_build_within_tolerance(fresh_report):
    found = tolerant.json_differences(_doc(DEFAULT_OUT / "claims.json"), _doc(fresh_report.layout.claims_json))
    assert not found, _shown(found)


def test_committed_claims_json_is_byte_identical_on_its_platform(fresh_report, same_platform):
    assert _doc(DEFAULT_OUT / "claims.json") == _doc(fresh_report.layout.claims_json)


def test_committed_report_text_matches_a_fresh_build_within_tolerance(fresh_report):
    found = tolerant.text_differences(_stable(DEFAULT_OUT / "report.md"), _stable(fresh_report.layout.report_md), "report.md")
    assert not found, _shown(found)


def test_committed_report_text_is_identical_on_its_platform(fresh_report, same_platform):
    assert _stable(DEFAULT_OUT / "report.md") == _stable(fresh_report.layout.report_md)


def _lock(path):
    return json.loads(path.read_text())["provenance"]["lock"]


def test_the_committed_report_was_built_with_the_lock_file(fresh_report):
    committed = _lock(DEFAULT_OUT / "claims.json")
    assert (committed["sha256"], committed["installed_match"]) == (_lock(fresh_report.layout.claims_json)["sha256"], True)


def test_the_committed_report_records_its_platform():
    assert set(_platform(DEFAULT_OUT) or ()) == {"machine", "blas_kernels", "numpy_simd", "numba_cpu"}


def test_committed_figures_match_a_fresh_build_within_tolerance(fresh_report):
    committed, fresh = _figures(DEFAULT_OUT), _figures(fresh_report.layout.out)
    assert sorted(committed) == sorted(fresh)
    found = [d for name in sorted(committed)
             for d in tolerant.svg_differences(committed[name].decode(), fresh[name].decode(), name)]
    assert not found, _shown(found)


def test_committed_figures_are_byte_identical_on_its_platform(fresh_report, same_platform):
    if not _lock(fresh_report.layout.claims_json)["installed_match"]:
        pytest.skip("this environment was not installed from constraints.txt: other packages draw other bytes")
    committed, fresh = _figures(DEFAULT_OUT), _figures(fresh_report.layout.out)
    assert sorted(n for n in committed if committed[n] != fresh.get(n)) == []   # names, not bytes: a diff of SVG bytes is slow to print


def test_committed_page_matches_a_fresh_build_within_tolerance(fresh_report):
    found = tolerant.text_differences(_page(DEFAULT_OUT), _page(fresh_report.layout.out), "index.html")
    assert not found, _shown(found)


def test_committed_page_is_identical_on_its_platform_apart_from_the_commit(fresh_report, same_platform):
    digest = [hashlib.sha256(COMMIT.sub("", (folder / "index.html").read_text()).encode()).hexdigest()
              for folder in (DEFAULT_OUT, fresh_report.layout.out)]
    assert digest[0] == digest[1]   # digests: a diff of the one-line page takes minutes to print


def _manifest(folder):
    from reproduce.outdir import MARKER
    return json.loads((folder / MARKER).read_text())


def test_the_committed_marker_lists_exactly_the_committed_files():
    """Else `reproduce all` would refuse to replace report/ (the manifest guard)."""
    from reproduce._manifest import listing
    assert _manifest(DEFAULT_OUT)["files"] == listing(DEFAULT_OUT)


def test_committed_report_carries_the_marker_a_fresh_build_writes(fresh_report):
    committed, fresh = _manifest(DEFAULT_OUT), _manifest(fresh_report.layout.out)
    assert (sorted(committed["files"]), committed["written_by"]) == (sorted(fresh["files"]), fresh["written_by"])


def test_committed_marker_is_byte_identical_on_its_platform(fresh_report, same_platform):
    from reproduce.outdir import MARKER
    assert (DEFAULT_OUT / MARKER).read_text() == (fresh_report.layout.out / MARKER).read_text()
