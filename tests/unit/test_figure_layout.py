"""Figures at phone width: a figure of several panels has a narrow rendering with its panels
stacked in one column and its text readable at phone width; a figure of one panel has one
image; the narrow image reaches the report's folder and manifest like the wide one.

The images are the session's fresh report (tests/conftest.py), read as SVG: each top-level
`axes_N` group of matplotlib's SVG starts with its background rectangle."""
from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

import pytest

from reproduce.figures._style import NARROW_WIDTH, PHONE_PX, PHONE_TEXT_PX
from reproduce.paths import narrow_name

SVG = "{http://www.w3.org/2000/svg}"
THIN = 0.15   # a panel narrower than this relative to its height (or flatter) is a colorbar


def _svg(path):
    return ET.parse(path).getroot()


def _width(root) -> float:
    return float(root.get("viewBox").split()[2])


def _boxes(root):
    """(x0, y0, x1, y1) of each top-level axes' background, in the SVG's units."""
    figure = root.find(f"{SVG}g[@id='figure_1']")
    out = []
    for g in figure.findall(f"{SVG}g"):
        if not g.get("id", "").startswith("axes_"):
            continue
        path = g.find(f".//{SVG}path")
        xy = [float(v) for v in re.findall(r"[-\d.]+", path.get("d"))]
        xs, ys = xy[0::2], xy[1::2]
        out.append((min(xs), min(ys), max(xs), max(ys)))
    return out


def _panels(root):
    return [b for b in _boxes(root) if THIN < (b[2] - b[0]) / max(b[3] - b[1], 1e-9) < 1 / THIN]


def _font_sizes(root):
    """Of every text and text span (a mathtext exponent is a span of its own)."""
    return [float(m) for t in root.iter() for m in re.findall(r"font-size: ([\d.]+)px", t.get("style", ""))]


@pytest.fixture(scope="module")
def report(fresh_report):
    return fresh_report


def _narrow(report):
    """The figures with a narrow image in the report's folder."""
    return [f for f in report.figures if report.layout.figure(narrow_name(f.name)).is_file()]


def test_some_figures_have_a_narrow_rendering_and_single_panels_do_not(report):
    narrow = _narrow(report)
    single = [f.name for f in report.figures if f not in narrow
              and len(_panels(_svg(report.layout.figure(f.name)))) != 1]
    assert (len(narrow) >= 10, single) == (True, [])


def test_every_narrow_rendering_stacks_its_panels_in_one_column(report):
    bad = {}
    for f in _narrow(report):
        boxes = sorted(_boxes(_svg(report.layout.figure(narrow_name(f.name)))), key=lambda b: b[1])
        overlap_down = [a for a, b in zip(boxes, boxes[1:]) if b[1] < a[3] - 0.5]
        apart_across = [b for b in boxes if b[0] > boxes[0][2] or b[2] < boxes[0][0]]
        if len(boxes) < 2 or overlap_down or apart_across:
            bad[f.name] = boxes
    assert bad == {}


def test_every_narrow_rendering_reads_at_phone_width(report):
    """Its smallest text shown NARROW_WIDTH wide on a phone is at least PHONE_TEXT_PX."""
    small = {}
    for f in _narrow(report):
        root = _svg(report.layout.figure(narrow_name(f.name)))
        shown = min(_font_sizes(root)) * PHONE_PX / _width(root)
        if _width(root) != pytest.approx(NARROW_WIDTH * 72) or shown < PHONE_TEXT_PX - 0.05:
            small[f.name] = (_width(root), shown)
    assert small == {}


def test_a_narrow_rendering_carries_the_alt_text_of_its_figure(report):
    pattern = re.compile(rb"<dc:description>(.*?)</dc:description>", re.S)
    def alt(path):
        m = pattern.search(path.read_bytes())
        return m and m.group(1)
    differ = [f.name for f in _narrow(report)
              if alt(report.layout.figure(narrow_name(f.name))) != alt(report.layout.figure(f.name))]
    assert differ == []


def test_the_manifest_lists_every_narrow_image(report):
    from reproduce.outdir import MARKER
    files = json.loads((report.layout.out / MARKER).read_text())["files"]
    missing = [f.name for f in _narrow(report) if f"figures/{narrow_name(f.name)}.svg" not in files]
    assert missing == []


def test_report_md_keeps_the_wide_image(report):
    assert ".narrow.svg" not in report.layout.report_md.read_text()
