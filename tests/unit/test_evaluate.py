"""reproduce.evaluate: claims in parallel worker processes and from the result cache give
the records a serial, uncached run gives (claims.json and report.md byte-identical), and
a rerun recomputes only what changed."""
from __future__ import annotations

import json

import pytest

from analysis.params import paper
from claims import Context, all_claims
from reproduce import writers
from reproduce.evaluate import evaluate, group_of_claim
from reproduce.provenance import provenance

TITLE = "t"


@pytest.fixture(scope="module")
def subset():
    """Cheap claims of two subjects (two groups, so two workers run at once)."""
    wanted = ("claims.model.eq3_normal_form", "claims.model.eq64_lie_derivatives",
              "claims.proof.eq22_constants")
    chosen = [c for c in all_claims() if c.module in wanted]
    assert len({group_of_claim(c) for c in chosen}) == 2
    return chosen


def _texts(records):
    params = paper()
    prov = provenance(params, {}, True)
    return (writers.claims_json(records, params, prov),
            writers.markdown(records, (), params, prov, TITLE))


@pytest.fixture(scope="module")
def serial(subset):
    return evaluate(subset, (), Context(paper()), contain=False, jobs=1).records


def test_parallel_records_equal_the_serial_ones(subset, serial):
    parallel = evaluate(subset, (), Context(paper()), contain=False, jobs=2).records
    assert _texts(parallel) == _texts(serial)


def test_cached_records_render_byte_identically(subset, serial, tmp_path):
    first = evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    again = evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    assert first.computed == len(subset) and first.counts.hits == 0
    assert again.computed == 0 and again.counts.hits == len(subset)
    assert _texts(again.records) == _texts(serial)


def test_fresh_recomputes_everything(subset, tmp_path):
    evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    fresh = evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path, fresh=True)
    assert fresh.computed == len(subset) and fresh.counts.hits == 0


def test_an_entry_that_does_not_verify_is_recomputed_and_counted(subset, serial, tmp_path):
    evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    entry = next((tmp_path / "claims").rglob("*.json"))
    data = json.loads(entry.read_text())
    data["value"]["status"] = "refuted" if data["value"]["status"] != "refuted" else "holds"
    entry.write_text(json.dumps(data))
    again = evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    assert again.counts.invalid == 1 and again.computed == 1
    assert _texts(again.records) == _texts(serial)


def test_a_changed_module_recomputes_only_its_claims(subset, tmp_path, monkeypatch):
    """Editing analysis.symbolic.diffeo (its digest changes) recomputes exactly the claims
    of the subset whose code reaches it."""
    from reproduce import cache as C
    evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    reaching = [c for c in subset if "analysis.symbolic.diffeo" in C.reached(c.module)]
    assert 0 < len(reaching) < len(subset)
    real = C.file_digest
    monkeypatch.setattr(C, "file_digest", lambda m: "edited" if m == "analysis.symbolic.diffeo" else real(m))
    asked = []
    again = evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path,
                     before_compute=lambda claims, figures: asked.append([c.id for c in claims]))
    assert again.computed == len(reaching)
    assert again.counts.hits == len(subset) - len(reaching)
    assert asked == [[c.id for c in reaching]]   # the budget and warm-up see only these


def test_nothing_to_compute_asks_for_no_budget_or_warm_up(subset, tmp_path):
    evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path)
    asked = []
    evaluate(subset, (), Context(paper()), contain=False, store_root=tmp_path,
             before_compute=lambda *a: asked.append(a))
    assert asked == []


def test_every_cached_record_of_the_report_renders_byte_identically(fresh_report):
    """The records of the session's report that the cache would keep (reproduce.evaluate.
    _cacheable), stored and read back as the cache does, with the others as computed,
    render claims.json and report.md byte-identically."""
    from reproduce.evaluate import _cacheable, _record_shape, record_from_json
    back = []
    for r in fresh_report.records:
        if _cacheable(r):
            stored = json.loads(json.dumps(r.to_json(), allow_nan=False))
            assert _record_shape(stored)
            back.append(record_from_json(stored))
        else:
            back.append(r)
    params = paper()
    prov = provenance(params, {}, True)
    back = tuple(back)
    figures = fresh_report.figures
    assert writers.claims_json(back, params, prov) == writers.claims_json(fresh_report.records, params, prov)
    assert (writers.markdown(back, figures, params, prov, TITLE)
            == writers.markdown(fresh_report.records, figures, params, prov, TITLE))


def test_a_cached_figure_keeps_the_alt_text_its_drawing_generated(tmp_path):
    """The alt text a drawing generates travels inside its SVG: an image read back from the
    result cache (or drawn in a worker) gets the same text, not the registered fallback;
    its narrow rendering comes back with it, byte for byte."""
    from reproduce.figures import _DRAWN_ALT, _NARROW, all_figures
    fig = next(f for f in all_figures() if f.name == "sim_fig5_panels")
    first = evaluate((), (fig,), Context(paper()), contain=False, store_root=tmp_path, jobs=1)
    drawn = fig.alt_text
    assert drawn != (fig.alt or fig.caption)
    kept = dict(_DRAWN_ALT), set(_NARROW)   # the session's report reads them afterwards
    _DRAWN_ALT.clear()
    _NARROW.clear()
    try:
        again = evaluate((), (fig,), Context(paper()), contain=False, store_root=tmp_path, jobs=1)
    finally:
        _DRAWN_ALT.update(kept[0])
        _NARROW.update(kept[1])
    assert again.counts.hits == 1
    assert (fig.alt_text, fig.narrow, again.images) == (drawn, True, first.images)
    assert sorted(again.images) == ["sim_fig5_panels", "sim_fig5_panels.narrow"]


def test_every_record_of_the_paper_reads_back_equal_so_every_one_is_cached():
    """A record whose evidence held tuples read back from JSON as lists, was never cached
    and was recomputed by every warm build (the Monte Carlo among them)."""
    from claims import run, shared_context
    from reproduce.evaluate import _cacheable
    ctx = shared_context(None)   # the session's records (tests/conftest.py fresh_report)
    assert [c.id for c in all_claims() if not _cacheable(run(c, ctx))] == []
