"""Theorem 4 for a parameter set (analysis.symbolic.design), the design summary and the
audit / compare commands."""
import json

import pytest
import sympy as sp

from analysis.params import paper
from analysis.symbolic import bounds
from analysis.symbolic.design import theorem4_design
from claims import Kind, Record, Status
from claims._audit import paper_inputs
from claims._registry import count_by_kind
from reproduce.cli import main
from reproduce.compare import headline
from reproduce.summary import design_summary

from tests.unit.test_audits import AUDITS

PAPER = theorem4_design(paper())


def _design(overrides):
    return theorem4_design(paper().replace(overrides))


def test_hurwitz_margin_is_minus_the_spectral_abscissa():
    h = {x.name: x for x in PAPER.hypotheses()}["hurwitz"]
    assert (h.holds, round(h.margin, 4)) == (True, 0.1218)


def test_not_hurwitz_gains_fail_with_negative_margins():
    d = _design({"controller": {"gains": [2.0, 0.5, 1.0]}})
    assert [(h.name, h.margin < 0) for h in d.failing()] == [("hurwitz", True), ("lyapunov_pd", True)]


def test_delta_interval_ends_where_m11_vanishes():
    lo, hi = PAPER.delta_interval
    phi, p = 1.54 * 0.1**3, PAPER.lam_max
    assert [abs(float(bounds.m11(d, phi, p))) < 1e-9 for d in (lo, hi)] == [True, True]


def test_sigma_limit_is_where_n2_vanishes():
    just_below = _design({"controller": {"sigma": PAPER.sigma_max_at_delta * (1 - 1e-6)}})
    just_above = _design({"controller": {"sigma": PAPER.sigma_max_at_delta * (1 + 1e-6)}})
    assert (just_below.n2_positive, just_above.n2_positive) == (True, False)


def test_no_disturbance_gives_the_origin_and_a_positive_rate():
    d = _design({"disturbance": {"amplitude": 0.0}})
    assert (d.r, d.ultimate_e1_47, d.alpha_star(1.0) == pytest.approx(d.N2 / d.omega2)) == (0.0, 0.0, True)


def test_paper_inputs_see_a_changed_key():
    assert (paper_inputs(paper(), ["controller"]),
            paper_inputs(paper().replace({"controller": {"sigma": 0.2}}), ["controller.gains"]),
            paper_inputs(paper().replace({"controller": {"sigma": 0.2}}), ["controller"])) == (True, True, False)


def _region_record(**evidence):
    return Record(id="region-certified", equations=("34b",), statement="s", printed=None,
                  recomputed=None, status=Status.HOLDS, kind=Kind.FINDING,
                  evidence={"finding": "f", **evidence})


def _ellipsoid(**kw):
    return {"exists": True, "certificate": "verified", "pitch_extent_deg": 12.5, **kw}


def test_summary_shows_the_certified_region_when_the_record_is_there():
    rec = _region_record(depth_interval_m=[-0.05, 0.07], level_starts_certified_m=[[-0.05, 0.07]],
                         ellipsoid=_ellipsoid(), certified_over_simulated=0.29,
                         certificate="verified", per_sigma=[{"sigma": 0.2, "depth_interval_m": [-0.1, 0.1]}])
    s = design_summary([rec], paper())
    text = s.to_text()
    assert ("[−0.05, 0.07] m" in text, "re-verified" in text, "not computed" in text,
            "certified for level-start depth errors in [−0.05, 0.07] m" in s.verdict) == (True, True, False, True)


def test_an_ellipsoid_without_level_starts_is_not_called_infeasible():
    rec = _region_record(depth_interval_m=None, level_starts_certified_m=[], ellipsoid=_ellipsoid(),
                         certificate="verified")
    s = design_summary([rec], paper())
    assert ("contains no level start (∅)" in s.verdict, "infeasible" in s.to_text()) == (True, False)


@pytest.mark.parametrize("peak, warned", [(448.0, True), (12.0, False)])
def test_the_plain_summary_warns_when_the_peak_demand_exceeds_the_limit(peak, warned):
    demand = {"u0_deg": 2.4, "peak_deg": peak, "peak_sample_time_s": 0.35, "peak_after_10s_deg": 4.2,
              "completed": True, "exit": "completed"}
    text = design_summary([], paper(), demand).to_text()
    assert (f"peak |u| = {peak:g} deg" in text, "WARNING: the peak demand exceeds" in text) == (True, warned)


def _linear_record(intervals, reaches_lo, reaches_hi):
    scan = {"lo": -2.0, "hi": 2.0, "points": 201, "resolution": 0.02}
    return Record(id="no-small-pitch", equations=("58",), statement="s", printed=None,
                  recomputed={"level_starts_linear_m": intervals}, status=Status.HOLDS,
                  kind=Kind.FINDING, evidence={"level_starts": {
                      "scan": scan, "reaches_scan_lo": reaches_lo, "reaches_scan_hi": reaches_hi}})


@pytest.mark.parametrize("intervals, lo, hi, beyond", [
    ([[-2.0, 2.0]], True, True, "reaches the ends of the scan at −2 m and 2 m and may extend beyond"),
    ([[0.3, 2.0]], False, True, "reaches the end of the scan at 2 m and may extend beyond"),
    ([[-0.19, 0.23]], False, False, None)], ids=["whole-scan", "one-end", "inside"])
def test_a_set_reaching_the_scan_end_says_it_may_extend_beyond(intervals, lo, hi, beyond):
    text = design_summary([_linear_record(intervals, lo, hi)], paper()).to_text()
    line = next(t for t in text.splitlines() if t.lstrip().startswith("linear:"))
    assert "the linear loop (34b) keeps off |x2| = 90 deg" in line
    assert (beyond in line) if beyond else ("may extend beyond" not in line)


def test_a_simulated_set_is_called_tracking_in_the_verdict_not_staying():
    # tracking (in the domain and a small tail error) is more than staying in the domain
    ev = {"scan": {"lo": -2.0, "hi": 2.0, "resolution": 0.02}, "t_final_s": 30.0, "track_tol_m": 0.05}
    sim = Record(id="sim-global-solvable", equations=("23",), statement="s", printed=None,
                 recomputed={"level_starts_tracked_m": [[0.05, 0.17]]}, status=Status.REFUTED,
                 kind=Kind.PAPER, evidence={"level_starts_tracked": ev})
    rec = _region_record(depth_interval_m=None, level_starts_certified_m=[], ellipsoid=_ellipsoid())
    s = design_summary([rec, sim], paper())
    assert "level starts that track: [0.05, 0.17] m" in s.verdict and "stay there" not in s.verdict
    assert "max |e1| <= 0.05 m over t >= 15 s of 30 s" in s.to_text()


@pytest.mark.parametrize("overrides, window", [
    ({}, "for delta in (0.25, "),                                       # open: N2 = 0 at the roots
    ({"controller": {"sigma": 0.5}}, "no delta gives N2 > 0 at this sigma")])
def test_the_delta_window_is_open_or_says_there_is_none(overrides, window):
    text = design_summary([], paper().replace(overrides)).to_text()
    assert window in text and "n/a at this sigma" not in text


def test_summary_says_when_the_certified_region_is_absent():
    assert "certified region: not computed in this build" in design_summary([], paper()).to_text()


def test_summary_of_an_inapplicable_design_is_strict_json_and_says_why():
    params = paper().replace({"controller": {"gains": [2.0, 0.5, 1.0]}})
    s = design_summary([], params)
    json.dumps(s.to_json(), allow_nan=False)
    assert (s.applies, "(14) A_pvc Hurwitz fails" in s.verdict) == (False, True)


def test_summary_of_an_unstable_design_claims_no_region():
    from claims import Context, get, run
    params = paper().replace({"controller": {"gains": [2.0, 0.5, 1.0]}})
    ctx = Context(params)
    records = [run(get(i), ctx, contain=True) for i in ("region-certified", "no-small-pitch")]
    text = design_summary(records, params).to_text()
    assert ("certified: none (not applicable" in text, "no level start (A_pvc is not Hurwitz" in text,
            "below" in text.split("Regions")[1]) == (True, True, False)


def test_summary_fits_one_screen():
    assert len(design_summary([], paper()).to_text().splitlines()) <= 40


def test_counts_keep_kinds_apart():
    rec = _region_record()
    counts = count_by_kind([rec, ("paper", "holds", False, False), ("paper", "inconclusive", True, False)])
    assert counts == {"paper": {"holds": 1, "not applicable": 1}, "finding": {"holds": 1}}


def test_headline_numbers_are_the_numeric_scalars_of_recomputed():
    assert headline({"a": 1, "b": {"c": 2.5, "d": [1, 2]}, "e": True, "f": "x"}) == {"a": 1.0, "b.c": 2.5}


@pytest.mark.parametrize("argv, code", [(["audit", "paper"], 0),
                                        (["audit", str(AUDITS / "not_hurwitz.toml")], 1)])
def test_audit_exit_code_says_whether_the_guarantee_applies(capsys, argv, code):
    assert main(argv) == code
    assert capsys.readouterr().out.rstrip().splitlines()[-1].startswith("Verdict: the guarantee")


BAD = [("audit", "[controller]\nsigma = 0\n"), ("compare", "[proof]\ndelta = 'big'\n"),
       ("audit", "[controller\n"), ("compare", "[nope]\nx = 1\n")]


@pytest.mark.parametrize("command, text", BAD)
def test_bad_files_one_line_exit_2_nothing_written(tmp_path, capsys, command, text):
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    argv = [command, str(bad)] if command == "audit" else [command, "paper", str(bad)]
    code = main(argv)
    out = capsys.readouterr()
    assert (code, len(out.err.strip().splitlines()), out.out, sorted(p.name for p in tmp_path.iterdir())) == \
        (2, 1, "", ["bad.toml"])


def test_compare_lists_what_differs(capsys):
    assert main(["compare", "-", str(AUDITS / "hurwitz_gains.toml")]) == 0
    lines = capsys.readouterr().out.splitlines()
    changed = {line.split()[0] for line in lines[1:-1] if not line.startswith(" ")}
    assert ({"m11-22b", "lyapunov-63", "lambda-16"} <= changed, "n1-23e" in changed) == (True, False)


def _ball_record(leaves):
    return Record(id="proof-50-51", equations=("50", "51"), statement="s", printed=None,
                  recomputed={"leaves_B_r": leaves}, status=Status.CORRECTED if leaves else Status.HOLDS,
                  kind=Kind.PAPER, evidence={"finding": "f"})


@pytest.mark.parametrize("records, overrides, words, flag", [
    ([_ball_record(True)], {}, "B_r itself is not invariant for these gains: proof-50-51", False),
    ([_ball_record(False)], {}, "B_r itself is forward invariant for these gains: proof-50-51", True),
    ([], {}, "whether B_r itself is invariant: proof-50-51 is not in this build", None),
    ([_ball_record(True)], {"disturbance": {"amplitude": 0.0}},
     "r = 0: B_r is the origin, an equilibrium without disturbance", None)])
def test_the_attractor_line_says_what_proof_50_51_found_about_b_r(records, overrides, words, flag):
    """B_r's invariance is proof-50-51's computed answer for the gains (and with no
    disturbance B_r is the origin, an equilibrium), never a sentence typed in."""
    s = design_summary(records, paper().replace(overrides))
    line = next(x for x in s.lines if x.lstrip().startswith("(50)"))
    assert (words in line, s.bounds["ball_r_forward_invariant"]) == (True, flag)


def test_a_delta_below_a_quarter_says_no_sigma_gives_n2_positive():
    text = design_summary([], paper().replace({"proof": {"delta": 0.2}})).to_text()
    assert "N2 > 0 for no sigma at this delta (delta <= 1/4)" in text and "sigma < n/a" not in text


def test_the_local_line_names_reldeg_3s_verdict_only_from_its_record():
    rd = Record(id="reldeg-3", equations=("3",), statement="s", printed=None, recomputed=None,
                status=Status.REFUTED, kind=Kind.PAPER, evidence={"finding": "f"})
    lines = [next(x for x in design_summary(recs, paper()).lines if "[local]" in x) for recs in ([], [rd])]
    assert ("refuted" in lines[0], "globally: see claims reldeg-3" in lines[0],
            "globally: refuted, claims reldeg-3" in lines[1],
            "on |x2| < 90 deg (u_d = L_g L_f^2 h first vanishes at |x2| = 90 deg" in lines[1]) == (False, True, True, True)
