"""The design fuzz: Hypothesis-drawn designs (gains Hurwitz and not, repeated and
near-boundary roots, sigma, disturbance, reference, the model's input gain, delta) through
the claims of the design summary (`reproduce audit`, contained as an audit runs them) and
the cheap claims whose texts depend on the design:

- no record carries a Python error, a NaN or a non-finite number (in JSON or in words);
- no statement or finding names a value of the paper that the design changed, unless it
  names it as the paper's (printed) value;
- for a design whose loop is not Hurwitz (14), no record of a simulated or practical
  claim is holds, corrected or conditional;
- for a design whose hypotheses hold, the claims that decide them pass (what
  `pytest --params FILE` counts).

The `ci` profile runs a few derandomized examples (the kept @examples first); `dev`
explores more. Shrunk counterexamples stay here as @example.
"""
from __future__ import annotations

import json
import os
import re

from hypothesis import example, given, settings

from analysis.params import paper
from analysis.symbolic.design import theorem4_design
from claims import Context, Status, get, run
from reproduce.summary import AUDIT_CLAIMS

from tests.property.strategies import designs

# the design summary's claims but the certified region, whose LMI line search (seconds per
# design) has its own oracle tests (tests/property/test_certified_region.py)
SUMMARY = tuple(c for c in AUDIT_CLAIMS if c != "region-certified")
# a few derandomized examples in `ci` (the @examples run first), more in `dev`
EXAMPLES = 1 if os.environ.get("HYPOTHESIS_PROFILE", "ci") == "ci" else 60
# cheap claims (no Monte Carlo) whose statements, findings or applicability depend on the design
CHEAP = ("lyapunov-63", "m11-22b", "n1-23e", "ref-64d-64e", "coef-61c-x3", "coef-61c-input-gain",
         "practice-poles", "practice-gain-ratio", "practice-model-errors",
         "practice-def3-form", "practice-56-theorem", "practice-def2-global")
# claims decided on the closed loop's behaviour (simulated, certified or linearised)
LOOP = ("no-small-pitch", "practice-gain-ratio",
        "practice-model-errors", "practice-def3-form", "practice-56-theorem", "practice-def2-global")
# the claims that decide Theorem 4's hypotheses: pass for a design where they hold
DECIDING = ("hurwitz-62", "lambda-16", "n2-22a")
PASSING = (Status.HOLDS, Status.CORRECTED, Status.CONDITIONAL)

# (phrase of the paper's value, parameter keys that change it)
PAPER_PHRASES = (("n1 = n2 = n3 = 1.5", ("controller", "gains")),
                 ("0.5 sin t", ("disturbance", None)),
                 ("paper's d_q", ("disturbance", None)),
                 ("sin 0.1t", ("reference", None)),
                 ("15.5126", ("model", "input_gain")))
# a phrase may stay where the text names it as the paper's or as printed
_AS_PRINTED = re.compile(r"\((?:the paper prints|the paper's|printed)[^()]*(?:\([^()]*\)[^()]*)*\)")
_NON_FINITE = re.compile(r"\b(?:nan|inf|-inf|NaN|Infinity)\b")


def _changed(params, section, key) -> bool:
    mine, base = params.to_dict()[section], paper().to_dict()[section]
    return mine != base if key is None else mine[key] != base[key]


def _records(overrides):
    ctx = Context(paper().replace(overrides))
    ids = tuple(dict.fromkeys(SUMMARY + CHEAP))
    return ctx, {cid: run(get(cid), ctx, contain=True) for cid in ids}


def _check(overrides, hurwitz):
    ctx, records = _records(overrides)
    problems = []
    for cid, rec in records.items():
        text = f"{rec.statement} | {rec.finding}"
        if rec.contained:
            problems.append(f"{cid}: Python error: {rec.finding}")
        json.dumps(rec.to_json(), allow_nan=False)       # raises on NaN / inf
        if _NON_FINITE.search(text):
            problems.append(f"{cid}: non-finite number in words: {text}")
        stripped = _AS_PRINTED.sub("", text)
        for phrase, (section, key) in PAPER_PHRASES:
            if phrase in stripped and _changed(ctx.params, section, key):
                problems.append(f"{cid}: names the paper's {phrase!r} for a design that changed it: {text}")
        if not hurwitz and cid in LOOP and rec.status in PASSING:
            problems.append(f"{cid}: {rec.status.value} on a loop that is not Hurwitz: {rec.finding}")
    if theorem4_design(ctx.params).applies:
        problems += [f"{cid}: {records[cid].status.value} for a design whose hypotheses hold"
                     for cid in DECIDING if not records[cid].status.passes]
    assert not problems, "\n".join(problems)


@settings(max_examples=EXAMPLES)
@given(design=designs())
@example(design=({"controller": {"gains": [1.0, 3.0, 3.0]}}, True))            # (s + 1)^3
@example(design=({"controller": {"gains": [1.5, 1.5, -1.0]}, "disturbance": {"amplitude": 0.2,
                  "frequency": 3.0}}, False))
@example(design=({"controller": {"gains": [1.0, 1.0, 1.0]}}, False))             # roots -1, +-i
@example(design=({"model": {"input_gain": 4.41749}, "reference": {"amplitude": 2.0, "frequency": 0.3}},
                 True))
def test_design_records_are_finite_true_to_the_design_and_applicable(design):
    overrides, hurwitz = design
    _check(overrides, hurwitz)
