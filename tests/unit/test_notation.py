"""The findings' ASCII mathematics rendered for people (reproduce.notation)."""
import json

import pytest

from reproduce import notation
from reproduce.paths import DEFAULT_OUT

UNICODE = [
    ("sqrt(N1/N2)", "√(N₁/N₂)"),
    ("||e_bar||^2", "‖ē‖²"),
    ("x2**2 + x3**(1-r)", "x₂² + x₃¹⁻ʳ"),
    ("+-pi/2", "±π/2"),
    ("N2 -> oo as sigma -> 0", "N₂ → ∞ as σ → 0"),
    ("lambda_min <= lam_max != 0", "λₘᵢₙ ≤ λₘₐₓ ≠ 0"),
    ("omega2 = max{sigma delta, mu m2}", "ω₂ = max{σ δ, μ m₂}"),
    ("A^T P + P A", "Aᵀ P + P A"),
    ("-77*cos(x2)/50000", "−77·cos(x₂)/50000"),
    ("1.46e-08 and 1e-9", "1.46×10⁻⁸ and 10⁻⁹"),
    ("x1 - sin 0.1t", "x₁ − sin 0.1t"),
    ("(51)-(55) Macvicar-Whelan", "(51)–(55) Macvicar-Whelan"),
    ("int_0^t theta^2", "∫₀ᵗ θ²"),
    ("alpha*(R) = 0", "α*(R) = 0"),
    ("rate x0.933, 0 x 1 matrix", "rate ×0.933, 0 × 1 matrix"),
    ("324 deg at t = 0", "324° at t = 0"),
    ("sigma^3.01", "σ^(3.01)"),
    ("Phi_xi and u_fuzzy", "Φ_ξ and u_fuzzy"),
    ("L_k, y_total, B_r", "Lₖ, yₜₒₜₐₗ, Bᵣ"),
]
VERBATIM = ["params.proof.delta", "pitch_singular", "u_range", "mc_seed",
            "tests/property/test_sim_bounds.py", "'maximise_N2'", "Routh-Hurwitz", "e.g. fig5"]
REPRS = [
    ("['2 sigma delta', '4 sigma']", "[2 σ δ, 4 σ]"),
    ("at {'sigma': '1/10', 'delta': '2'}: V", "at (σ = 1/10, δ = 2): V"),
    ("r*['183/250', '-1567/5000']", "r·[183/250, −1567/5000]"),
]


@pytest.mark.parametrize("text, expected", UNICODE + REPRS, ids=[t for t, _ in UNICODE + REPRS])
def test_unicode(text, expected):
    assert notation.unicode(text) == expected


@pytest.mark.parametrize("text", VERBATIM)
def test_code_names_and_prose_are_kept(text):
    assert notation.unicode(text) == text


def test_claim_ids_are_kept_and_linked():
    text = "see claims n2-22a and hurwitz-62"
    ids = ["n2-22a", "hurwitz-62"]
    assert (notation.unicode(text, ids),
            notation.html(text, ids).count("<a href='#n2-22a'><code>n2-22a</code></a>")) == (text, 1)


def test_html_marks_scripts_and_escapes():
    assert notation.html("N2 < x3**2 & y_total") == \
        "N<sub>2</sub> &lt; x<sub>3</sub><sup>2</sup> &amp; y<sub>total</sub>"


def test_numbers_to_six_significant_digits():
    assert (notation.number(0.46645008405), notation.number(-1.7e-26)) == ("0.46645", "−1.7×10⁻²⁶")


def _findings():
    doc = json.loads((DEFAULT_OUT / "claims.json").read_text())
    return [c["evidence"]["finding"] for c in doc["claims"]]


@pytest.mark.parametrize("marker", ["**", "sqrt(", "||", "+-", " oo", "['", "{'", "<="])
def test_no_ascii_markers_survive_in_the_reports_findings(marker):
    assert [f for f in _findings() if marker in notation.unicode(f)] == []
