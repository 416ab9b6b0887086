"""The tolerant comparison of tests/tolerant.py, which judges the committed report on a
platform other than its own: it passes last-bit noise and fails every real change."""
import json
import re

import pytest

from reproduce.paths import DEFAULT_OUT
from tests import tolerant


@pytest.mark.parametrize("token, expected", [
    ("1.53135×10⁻⁵", 1.53135e-5), ("−1.19×10<sup>−26</sup>", -1.19e-26), ("2.73×10^3", 2730.0),
    ("-4025011622035391/2251799813685248", -4025011622035391 / 2251799813685248), ("1.5e-05", 1.5e-5),
    ("−0.3375", -0.3375), ("264", 264.0)])
def test_printed_numbers_are_read_in_every_form_the_report_uses(token, expected):
    assert tolerant.NUMBER.fullmatch(token) and tolerant.value(token) == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize("a, b, same", [
    ("margin 1.52366×10⁻⁵ of 3 LMIs", "margin 1.53135×10⁻⁵ of 3 LMIs", True),     # SDP margin, 8e-8 apart
    ("K = 0.9598420657593565", "K = 0.9598420657593549", True),                    # last bits
    ("pole −2.0597", "pole −2.0598", True),                                          # one unit of the last digit
    ("pole −2.0597", "pole −2.0599", False),                                         # two units
    ("264 solves", "265 solves", False),                                             # a count
    ("holds: 0.25", "refuted: 0.25", False),                                         # a word
    ("[−0.3375, 0.3585] m", "[−0.3375, 0.3585, 0.4] m", False),                      # another number of numbers
    ("peak 3.35×10<sup>4</sup>°", "peak 3.36×10<sup>4</sup>°", True),
    ("peak 3.35×10<sup>4</sup>°", "peak 3.38×10<sup>4</sup>°", False),
])
def test_text_passes_last_digit_noise_and_fails_a_change(a, b, same):
    assert (tolerant.text_differences(a, b) == []) is same


def _committed():
    return json.loads((DEFAULT_OUT / "claims.json").read_text())["claims"]


def _number_paths(doc, path=()):
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _number_paths(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _number_paths(v, path + (i,))
    elif isinstance(doc, float) and abs(doc) > 1e-3:
        yield path


def _set(doc, path, value):
    for step in path[:-1]:
        doc = doc[step]
    doc[path[-1]] = value


def _get(doc, path):
    for step in path:
        doc = doc[step]
    return doc


def test_the_committed_records_pass_against_themselves_with_last_bit_noise():
    committed, noisy = _committed(), _committed()
    for path in list(_number_paths(noisy)):
        _set(noisy, path, _get(noisy, path) * (1 + 4e-16))
    assert tolerant.json_differences(committed, noisy) == []


@pytest.mark.parametrize("change", ["number", "status", "word in a string", "number in a string", "key"])
def test_a_changed_committed_record_is_found(change):
    committed, changed = _committed(), _committed()
    record = next(r for r in changed if r["id"] == "region-certified")
    if change == "number":
        path = next(_number_paths(record))
        _set(record, path, _get(record, path) * (1 + 1e-4))
    elif change == "status":
        record["status"] = "holds" if record["status"] != "holds" else "refuted"
    elif change == "word in a string":
        record["evidence"]["finding"] = record["evidence"]["finding"].replace(" ", " not ", 1)
    elif change == "number in a string":
        record["evidence"]["finding"] = re.sub(r"\d+\.\d+", lambda m: f"{float(m.group()) * 1.01:.4f}",
                                               record["evidence"]["finding"], count=1)
    else:
        record["evidence"]["added"] = 1
    assert tolerant.json_differences(committed, changed) != []


def _svg():
    return (DEFAULT_OUT / "figures" / "region_certified.svg").read_text()


def test_a_figure_passes_with_its_hashed_ids_renamed_and_coordinates_moved_a_millionth():
    svg = _svg()
    ids = tolerant.HASHED_ID.findall(svg)
    assert ids   # the figure has content-hashed ids to rename
    renamed = svg
    for i, name in enumerate(dict.fromkeys(ids)):
        renamed = renamed.replace(name, name[:-10] + f"{i:010x}")
    nudged = re.sub(r"(L \d+\.\d+) ", lambda m: m.group(1) + "1 ", renamed)   # one more decimal digit
    assert nudged != svg and tolerant.svg_differences(svg, nudged) == []


@pytest.mark.parametrize("change", ["coordinate", "embedded image", "description", "colour"])
def test_a_changed_figure_is_found(change):
    svg = _svg()
    if change == "coordinate":
        changed = re.sub(r"L (\d+\.\d+) ", lambda m: f"L {float(m.group(1)) + 0.05:f} ", svg, count=1)
    elif change == "embedded image":
        changed = re.sub(r"(base64,\s*)(\S)", lambda m: m.group(1) + ("A" if m.group(2) != "A" else "B"), svg, count=1)
    elif change == "description":
        changed = svg.replace("certified [", "certified [−0.0001 ", 1)
    else:
        changed = svg.replace("fill: #", "fill: #0", 1)
    assert changed != svg and tolerant.svg_differences(svg, changed) != []


def test_the_platform_names_the_kernels_in_use_not_the_ones_the_cpu_could_run():
    """OPENBLAS_CORETYPE steers the BLAS dispatch at run time; the recorded platform
    follows it (so it tells when byte identity can be expected)."""
    import os
    import platform
    import subprocess
    import sys
    from reproduce.provenance import floating_point_platform
    here = floating_point_platform()
    if platform.machine() != "x86_64" or not here["blas_kernels"]:
        pytest.skip("the override is an x86_64 OpenBLAS one")
    env = {**os.environ, "OPENBLAS_CORETYPE": "Prescott"}
    done = subprocess.run([sys.executable, "-c", "import json; from reproduce.provenance import "
                           "floating_point_platform as f; print(json.dumps(f()))"],
                          env=env, capture_output=True, text=True, check=True)
    there = json.loads(done.stdout)
    assert there["blas_kernels"] != here["blas_kernels"]   # Prescott's kernels (OpenBLAS names them Katmai)
