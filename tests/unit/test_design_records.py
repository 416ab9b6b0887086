"""The design findings re-verify their stored inputs: a tampered certificate or another
vehicle changes the verdict."""
import json


from analysis.params import paper
from claims import Context, get, run, shared_context
from claims.design import design_findings as F


def test_the_certified_design_record_holds_on_the_paper():
    rec = run(get("design-certified-saturated"), shared_context(None))
    assert rec.status.value == "holds", rec.finding
    assert "limit binding" in rec.finding


def test_a_tampered_stored_certificate_is_not_trusted(monkeypatch):
    good = F._stored("certified_design.json")
    bad = json.loads(json.dumps(good))
    bad["certificate"]["T"] = "-" + bad["certificate"]["T"]
    monkeypatch.setattr(F, "_stored", lambda name: bad if name == "certified_design.json" else good)
    rec = run(get("design-certified-saturated"), Context(paper()))
    assert rec.status.value == "inconclusive" and "does not re-verify" in rec.finding


def test_another_vehicle_is_not_answered_by_the_stored_search():
    other = paper().replace({"model": {"input_gain": 10.0}})
    rec = run(get("design-certified-saturated"), Context(other), contain=True)
    assert rec.not_applicable and "reproduce design" in rec.finding


def _lqr_rows(tamper):
    data = F._stored("default_search.json")
    rows = json.loads(json.dumps(data["rows"]))
    if tamper:
        for r in rows:
            if r["controller"] == "LQR" and r.get("certificate"):
                r["certificate"]["T"] = "-" + r["certificate"]["T"]
    return rows, data["settings"]


def test_the_stored_lqr_certificate_is_reverified_exactly():
    from analysis.design import default_spec
    rows, settings = _lqr_rows(tamper=False)
    row, region, counts = F._widest(rows, "LQR", default_spec(), settings)
    assert row is not None and region.verified, region.reason
    text, ok = F._certificate_part({"LQR": (row, region, counts)}, {})
    assert ok and "LQR weightings certified" in text


def test_a_tampered_stored_lqr_certificate_is_not_trusted():
    from analysis.design import default_spec
    rows, settings = _lqr_rows(tamper=True)
    row, region, counts = F._widest(rows, "LQR", default_spec(), settings)
    text, ok = F._certificate_part({"LQR": (row, region, counts)}, {})
    assert not ok and "does not re-verify" in text
