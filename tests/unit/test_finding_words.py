"""The words of findings on designs where runs leave the domain (a comparison needs two
runs, an RMS a run that completes, a count its own grammar) and of system records (each
names its own system's claims); cheap: the wording functions alone."""
from __future__ import annotations

import numpy as np
import pytest

from claims.dynamic.sim_global_findings import _family_words
from claims.practice.practice_nonlinear import _rms_span

STAY, EXIT = {"tail_max_abs_e1": 0.001}, {"exit": "pitch_singular", "t_exit": 0.2}


@pytest.mark.parametrize("family, words", [
    ({"0": STAY, "0.1": STAY, "0.2": EXIT}, "tails within 5% of each other where the run stays in "
                                           "the domain, domain exits from 0.2 m"),
    ({"0": EXIT, "0.1": STAY, "0.2": EXIT}, "only e1(0) = 0.1 m stays in the domain"),
    ({"0": EXIT, "0.1": EXIT}, "none stays in the domain")], ids=["two-stay", "one-stays", "none"])
def test_a_spread_of_tails_is_named_only_between_two_runs(family, words):
    assert _family_words(family, 0.05) == words


def test_tails_equal_to_the_last_digit_are_called_equal_not_within_0_percent():
    assert _family_words({"0": STAY, "0.1": STAY}, 0.0) == "equal tails where the run stays in the domain"


def test_scales_without_a_steady_rms_are_named_never_zero():
    text = _rms_span(np.array([0.25, 1.0, 4.0]), np.array([11.4, 45.4, np.nan]))
    assert text == ("RMS 11.4 deg at noise scale 0.25 to 45.4 deg at 1; at noise scale 4 a seed leaves "
                    "the domain (no steady RMS)")
    assert _rms_span(np.array([1.0, 4.0]), np.array([np.nan, np.nan])) == (
        "no steady RMS at any noise scale; at noise scales 1, 4 a seed leaves the domain (no steady RMS)")


@pytest.mark.parametrize("n, k, words", [
    (1, 1, "of the saturated map's 1 tracked cell, 1 still tracks under theta = 0.5 sin(1 t)"),
    (3, 0, "of the saturated map's 3 tracked cells, 0 still track under theta = 0.5 sin(1 t)")])
def test_the_phase_check_counts_read_as_counts(n, k, words):
    from claims.practice.practice_nonlinear import _phase_words
    assert _phase_words({"tracked_cells": n, "still_tracked": k, "disturbance": "0.5 sin(1 t)"}) == words


def test_a_system_record_names_its_own_claims():
    from types import SimpleNamespace
    from claims.systems.zd_systems import _claim_of, _rerun
    heave = SimpleNamespace(origin="analysis/systems/heave_pitch.toml")
    mine = SimpleNamespace(origin="mine/heave_pitch.toml")
    assert (_claim_of(heave, "v0-23abc"), _rerun(heave, "23b-tracking")) == (
        "zd-heave_pitch-v0-23abc", "reproduce claim zd-heave_pitch-23b-tracking")
    assert (_claim_of(mine, "v0-23abc"), _rerun(mine, "41-m22")) == (None, "reproduce system mine/heave_pitch.toml")
