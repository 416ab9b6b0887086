"""Is (61) the diving dynamics of a real vehicle? (61c) against REMUS 100 (Prestero 2001)
and against the assumptions (57)-(59) it is derived under."""
from analysis.practice import compare, gravity_terms, of_model, remus
from analysis.practice.plausibility import remus_heave_pitch
from analysis.symbolic.model import X2, vehicle
from claims import Status, Verdict, claim
from claims.practice._practice_common import model


def _fmt(values):
    from claims._format import poles
    return poles(values, 3)


@claim(id="practice-61-remus", equations=["61c", "60c"], kind="finding",
       statement="Not a claim of the paper: (61c)'s pitch plane has the signs of a published vehicle "
                 "of this class (REMUS 100, the coefficients the suite's heave-pitch system uses): "
                 "dissipative pitch damping and a restoring moment, so a stable open-loop pitch mode "
                 "(in the pitch plane with w = 0, as (58) assumes).",
       printed={"claim_of_paper": False}, expect="refuted")
def remus_comparison(ctx):
    ours, ref = of_model(model(ctx)), remus()
    heave = remus_heave_pitch()
    growing = [z for z in heave.poles if z.real > 0]
    table = compare(ours, ref)
    wrong = [k for k in ("damping", "restoring") if table[k]["same_sign"] is False]
    status = Status.HOLDS if not wrong else Status.REFUTED
    words = {"damping": "negative damping (+q/a: energy fed into the pitch motion)",
             "restoring": "an anti-restoring moment (+sin(theta)/b: an inverted pendulum)"}
    return Verdict(
        status,
        recomputed={"table": table, "poles_61c": [[z.real, z.imag] for z in ours.poles_float],
                    "poles_remus": [[z.real, z.imag] for z in ref.poles_float]},
        finding=(("(61c) has " + " and ".join(words[k] for k in wrong) + "; " if wrong else
                  "(61c)'s damping and restoring signs agree with REMUS 100; ")
                 + f"open-loop pitch poles {_fmt(ours.poles_float)} 1/s "
                 f"({'stable' if ours.open_loop_stable else 'unstable'}) against REMUS "
                 f"{_fmt(ref.poles_float)} 1/s; input gain per unit inertia "
                 f"{table['input_gain']['size_ratio']:.3g}x REMUS's (w = 0, as (58)); with heave kept, REMUS's "
                 f"coupled (w, q, theta) linearisation is "
                 + (f"itself unstable, mode {_fmt(growing)} 1/s (growth rate {heave.growth_rate:.3g} 1/s, "
                    f"through the Munk moment M_uw u0 w; without it poles {_fmt(heave.without_munk_poles)}), "
                    "which leaves the comparison of (61c)'s signs and gain with the pitch plane unchanged"
                    if growing else f"stable (poles {_fmt(heave.poles)} 1/s)")),
        evidence={"form": "q' = D q + R theta + G delta per unit pitch inertia, linearised at theta = 0",
                  "remus": "D = M_uq u0/I, R = -z_g W/I, G = M_uuds u0^2/I, I = I_yy - M_qdot "
                           "(analysis/practice/remus_pitch.toml, Prestero 2001)",
                  "61c": "D = 1/a, R = 1/b, G = k (params.model)",
                  "heave_kept": {
                      "state": "(w, q, theta); (m - Z_wdot) w' - Z_qdot q' = Z_uw u0 w + (m + Z_uq) u0 q, "
                               "(I_yy - M_qdot) q' - M_wdot w' = M_uw u0 w + M_uq u0 q - z_g W theta",
                      "coefficients": "analysis/practice/remus_pitch.toml [remus_heave] (Prestero 2001)",
                      "A": [[str(v) for v in heave.a.row(i)] for i in range(3)],
                      "hurwitz_minors_exact": [str(m) for m in heave.minors], "stable": heave.stable,
                      "poles": [[z.real, z.imag] for z in heave.poles],
                      "growth_rate_1_s": heave.growth_rate,
                      "unstable_mode_abs_w_q_theta": list(heave.mode) if growing else None,
                      "eigen_residual": heave.residual,
                      "poles_without_munk_moment": [[z.real, z.imag] for z in heave.without_munk_poles],
                      "scope": "(58) and the paper's model drop w; the comparison above is of the pitch "
                               "plane at w = 0, which is what (61c) claims to be"},
                  "input_gain_sign": "depends on the fin's sign convention: only the size is compared",
                  "resemblance": "the paper's m_q = 3.495 is near REMUS's rigid-body I_yy = 3.45 (without "
                                 "the added inertia 4.88) and F_q = 6.51 near |M_uuds| = 6.15; a "
                                 "resemblance only, the paper cites no vehicle",
                  "rerun": "reproduce claim practice-61-remus"})


@claim(id="practice-57-59-assumptions", equations=["57", "58", "59", "60c", "61c"],
       statement="(61) follows from (57) under the paper's assumptions: the restoring vector g(eta) is "
                 "zero and the heave velocity w is negligible.",
       printed="the terms in g(eta) are all zero; z' = -u sin theta + w cos theta cos phi ~ -u0 sin theta",
       expect="refuted")
def assumptions(ctx, system=None):
    system = vehicle(ctx.params) if system is None else system
    g = gravity_terms(system.f[2], X2)
    ok = g.consistent
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED,
        recomputed={"sin_coefficient": str(g.sin_coefficient), "cos_coefficient": str(g.cos_coefficient),
                    "free_of_w": g.w_free},
        finding=("(61c)'s terms are consistent with g(eta) = 0 and w = 0" if ok else
                 f"(61c) keeps {g.sin_coefficient} sin x2 (and {g.cos_coefficient} cos x2): the pitch "
                 "entry of g(eta) is (z_g W - z_b B) sin(theta) + (x_g W - x_b B) cos(theta) cos(phi), so "
                 "a sin(theta) moment is gravitational and g(eta) = 0 removes it; with w = 0 the Munk "
                 "moment M_uw u w vanishes too, so no sin x2 term is left to keep"),
        evidence={"g_eta_pitch_entry": "(z_g W - z_b B) sin(theta) + (x_g W - x_b B) cos(theta) cos(phi) "
                                       "(Fossen 1994, restoring forces and moments)",
                  "w_assumption": "(61) is free of w: consistent with w ~ 0 in (58)" if g.w_free
                                  else "(61) contains w",
                  "without_the_term": "x3' = x3/a + k u + d: open-loop pitch poles 0 and 1/a",
                  "see_also": "coef-61c-sin: (60d) has no sin(theta) regressor either",
                  "rerun": "reproduce claim practice-57-59-assumptions"})
