"""Audits of other parameters: each file in tests/fixtures/audits/ -> the kind of verdict
expected per claim. A printed value whose inputs changed is "not comparable"; a claim
whose hypothesis fails is "not applicable" (naming it); a condition that holds for the
audited parameters "holds" (holds or conditional); "fails" is refuted or corrected.

Only the claims that need no Monte Carlo are tabled, plus the one-trajectory Fig. 5 run.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from analysis.params import load
from claims import Context, Status, get, run

AUDITS = Path(__file__).parents[1] / "fixtures" / "audits"
ROOT = Path(__file__).parents[2]
pytest_plugins = "pytester"
FILES = ("hurwitz_gains", "sigma_0.3_best_delta", "not_hurwitz", "no_disturbance", "sigma_0.05",
         "repeated_root", "not_hurwitz_negative", "other_disturbance", "other_input_gain")
H, F, NA, NC = "holds", "fails", "not applicable", "not comparable"
TABLE = {  # claim: expected kind per file, in the order of FILES (None: not tabled)
    "hurwitz-62":             (H, H, F, H, H, H, F, H, H),
    "lambda-16":              (H, H, F, H, H, H, F, H, H),
    "lyapunov-63":            (NC, F, NC, F, F, NC, NC, F, F),
    "m11-22b":                (NC, NC, NA, H, NC, NC, NA, H, H),
    "n2-22a":                 (H, H, NA, H, H, H, NA, H, H),
    "n1-23e":                 (H, H, H, NC, H, H, H, NC, H),
    "rate-23d":               (F, F, NA, F, F, F, NA, F, F),
    "sigma-example":          (H, H, NA, H, H, H, NA, H, H),
    "iss-41":                 (H, H, NA, H, H, H, NA, H, H),
    "attenuation-47-algebra": (H, H, NA, NA, H, H, NA, H, H),
    "proof-50-51":            (F, F, NA, H, F, F, NA, F, F),
    "lie-64b":                (H, H, H, H, H, H, H, H, NC),
    "no-small-pitch":         (H, H, NA, H, H, H, NA, H, H),
    "sim-fig5-tracking":      (None, None, F, H, None, H, F, H, H),
    # practice findings: a loop that is not Hurwitz makes them not applicable (never holds)
    "practice-poles":         (None, None, None, None, None, H, F, H, H),
    "practice-gain-ratio":    (None, None, None, None, None, H, NA, H, H),
    "practice-noise-gain":    (None, None, None, None, None, F, NA, F, F),
    "practice-def2-global":   (None, None, None, None, None, F, NA, F, F),
    "practice-56-theorem":    (None, None, None, None, None, F, NA, F, F),
    # the design's own input gain is not the printed one: not comparable
    "coef-61c-input-gain":    (None, None, None, None, None, F, F, F, NC),
}
CASES = [(f, cid, kinds[i]) for cid, kinds in TABLE.items() for i, f in enumerate(FILES)
         if kinds[i] is not None]
_CONTEXTS: dict[str, Context] = {}


def _ctx(name: str) -> Context:
    if name not in _CONTEXTS:
        _CONTEXTS[name] = Context(load(AUDITS / f"{name}.toml"))
    return _CONTEXTS[name]


def verdict_kind(record) -> str:
    comparison = record.evidence.get("printed_comparison") or {}
    if record.not_applicable:
        return NA
    if record.status is Status.INCONCLUSIVE and comparison.get("applies") is False:
        return NC
    if record.status.passes:
        return H
    return F if record.status in (Status.REFUTED, Status.CORRECTED) else "inconclusive"


@pytest.mark.parametrize("audit, claim_id, expected", CASES, ids=[f"{f}-{c}" for f, c, _ in CASES])
def test_audit_table(audit, claim_id, expected):
    assert verdict_kind(run(get(claim_id), _ctx(audit))) == expected


def test_not_applicable_names_the_failing_hypothesis_with_its_margin():
    record = run(get("n2-22a"), _ctx("not_hurwitz"))
    failing = record.evidence["not_applicable"]["failing_hypotheses"]
    assert [(h["name"], h["margin"] < 0) for h in failing] == [("hurwitz", True), ("lyapunov_pd", True)]


def test_a_not_comparable_record_keeps_what_it_recomputed():
    record = run(get("m11-22b"), _ctx("sigma_0.3_best_delta"))
    assert (record.evidence["printed_comparison"]["applies"], round(record.recomputed, 4)) == (False, 0.0312)


def test_no_disturbance_gives_finite_verdicts():
    record = run(get("rate-23d"), _ctx("no_disturbance"))
    json.dumps(record.to_json(), allow_nan=False)
    assert "N1 = 0" in record.finding


def _pytest(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-n", "0", *args],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("design", ["hurwitz_gains", "repeated_root"])
def test_pytest_params_passes_a_good_design(design, pytester):
    """In this process (the claim modules are already imported; the next test runs pytest
    as a user does, in a process of its own)."""
    done = pytester.runpytest_inprocess(
        "-q", "-p", "no:cacheprovider", "-n", "0", "--rootdir", str(ROOT), "-c", str(ROOT / "pyproject.toml"),
        "--params", str(AUDITS / f"{design}.toml"),
        *(str(ROOT / f) for f in ("claims/model/eq62_lyapunov.py", "claims/proof/eq22_constants.py",
                                  "claims/proof/eq41_iss.py")))
    last = done.outlines[-1]
    assert (done.ret, re.search(r"\b\d+ failed", last), "passed" in last) == (0, None, True), \
        done.stdout.str()[-2000:]


def test_pytest_params_fails_only_where_the_condition_fails():
    done = _pytest("--params", str(AUDITS / "not_hurwitz.toml"), "claims/model/eq62_lyapunov.py",
                   "claims/proof/eq22_constants.py", "-k", "hurwitz or lambda or n2")
    failed = sorted(line.split("::")[-1].split()[0] for line in done.stdout.splitlines()
                    if line.startswith("FAILED"))
    assert (failed, "claims by kind" in done.stdout) == (["hurwitz-62", "lambda-16"], True), done.stdout[-2000:]


# The class fixtures of the start-set work (each file's comment carries the oracle's numbers):
# claims that need no Monte Carlo, per file.
CLASS_TABLE = {
    "fast_reference": {"hurwitz-62": H, "n2-22a": H, "no-small-pitch": H},
    "small_input_gain": {"hurwitz-62": H, "n2-22a": H, "no-small-pitch": H},
    "repeated_roots": {"no-small-pitch": H},
}
CLASS_CASES = [(f, cid, kind) for f, row in CLASS_TABLE.items() for cid, kind in row.items()]


@pytest.mark.parametrize("audit, claim_id, expected", CLASS_CASES,
                         ids=[f"{f}-{c}" for f, c, _ in CLASS_CASES])
def test_class_fixture_table(audit, claim_id, expected):
    assert verdict_kind(run(get(claim_id), _ctx(audit))) == expected
