"""(22a)-(22e), (23d), (23e), (43)-(44) and the example's constants
"sigma = 0.1, m11 = 1.75, tau = 0.4, N1 = 0.125, N2 = 1.75"."""
import sympy as sp

from analysis.symbolic import bounds
from analysis.symbolic.constants import vehicle_constants
from analysis.symbolic.model import exact, vehicle
from analysis.symbolic.printed import agrees, half_unit
from claims import Status, Verdict, claim
from claims._audit import NOT_COMPARABLE as NOT_COMPARABLE_NOTE
from claims._audit import (DISTURBANCE, THEOREM_CONSTANTS, comparable, disturbance_text, for_design,
                           not_comparable, printed_comparison, require, resting_on, suite_choices)
from claims.model.eq3_normal_form import _rd, closed_loop
from claims.model.eq62_lyapunov import P_PRINTED, _matrix

M11_PRINTED = 1.75
N2_PRINTED = 1.75
N1_PRINTED = 0.125
TAU_PRINTED = 0.4


def constants(ctx):
    return ctx.memo("constants", lambda: vehicle_constants(ctx.params))


def _delta_note(k):
    return (f"delta = {k.delta:.6g} ({k.delta_rule}); the paper never states delta "
            "(params.proof.delta: a number, 'reproduce_m11' or 'maximise_N2')")


@claim(id="phi-xi-22d", equations=["22d"],
       statement="Phi_xi(sigma) of (22d) for the vehicle, and its supremum over the suite's domain.",
       printed=None)
def phi_xi(ctx):
    k = constants(ctx)
    residual, _ = closed_loop(ctx)  # (34b) with this Phi_xi plugged in
    same = residual == sp.zeros(*residual.shape)
    return Verdict(
        Status.HOLDS if same else Status.REFUTED,
        recomputed={"Phi_xi": [str(v) for v in k.phi_xi], "sup": str(k.phi_xi_sup),
                    "sup_float": float(k.phi_xi_sup)},
        finding=(f"Phi_xi = {list(k.phi_xi)}, sup ||Phi_xi|| = {k.phi_xi_sup} = {float(k.phi_xi_sup):.4g} "
                 f"on |x2| <= {ctx.params.domain.pitch_max:.4g}; with it the closed-loop residual of (34b) vanishes"
                 if same else "with (22d) the closed-loop residual of (34b) does not vanish"),
        evidence={"exact": True, "domain": f"|x2| <= {ctx.params.domain.pitch_max:.4g}",
                  "note": "the p = 1 disturbance enters only the x3 equation, so only row r is nonzero"})


@claim(id="phi-eta-22e", equations=["22e", "7", "8"],
       statement="Phi_eta(sigma) of (22e) for the vehicle.", printed=None)
def phi_eta(ctx):
    system = vehicle(ctx.params)
    r = _rd(ctx).r
    empty = system.n - r == 0
    return Verdict(
        Status.HOLDS if empty else Status.INCONCLUSIVE,
        recomputed={"n_minus_r": system.n - r, "Phi_eta_shape": [system.n - r, system.q.shape[1]]},
        finding=("n = r = 3: there are no eta coordinates, Phi_eta is the empty 0 x 1 matrix and every "
                 "term with Phi_eta, L_k, m1..m4 in (22c), (39), (40) is vacuous" if empty else
                 "zero dynamics present: see the zero-dynamics claims"),
        evidence={"exact": True})


@claim(id="m11-22b", equations=["22b"], statement="m11 = delta - (2 delta ||Phi_xi|| ||P_pd||)^2 - 0.25 = 1.75.",
       printed=M11_PRINTED,
       render=for_design(THEOREM_CONSTANTS, lambda ctx: "m11 = delta - (2 delta ||Phi_xi|| ||P_pd||)^2 - 0.25 "
                                                        "for the design's parameters (the paper prints 1.75 for its own)."))
def m11(ctx, printed=M11_PRINTED):
    require(ctx, "hurwitz", "lyapunov_pd")  # (22b) needs ||P_pd|| of a positive definite P
    k = constants(ctx)
    ok = agrees(printed, k.m11)
    if not comparable(ctx, THEOREM_CONSTANTS):
        return not_comparable(k.m11, f"m11 = {k.m11:.6g} at {_delta_note(k)}",
                              printed_comparison(ctx, THEOREM_CONSTANTS, None),
                              p_norm=k.p_norm, phi_xi_sup=float(k.phi_xi_sup))
    phi_sup, p_norm = k.phi_xi_sup, sp.Rational(k.p_norm)
    window = [bounds.delta_for_m11(sp.Rational(repr(printed)) + s * sp.Rational(repr(half_unit(printed))), phi_sup, p_norm)
              for s in (-1, 1)]
    printed_p = vehicle_constants(ctx.params, P=_matrix(P_PRINTED))
    return Verdict(
        Status.CONDITIONAL if ok else Status.REFUTED, recomputed=k.m11,
        finding=(f"m11 = {k.m11:.6g} at {_delta_note(k)}; it rounds to the printed {printed} exactly for "
                 f"delta in [{float(window[0]):.6g}, {float(window[1]):.6g}]" if ok and None not in window else
                 f"m11 = {k.m11:.6g} at {_delta_note(k)}, not the printed {printed}"),
        evidence={"delta_window_for_printed": [float(w) for w in window if w is not None],
                  "with_printed_P": printed_p.m11, "p_norm": k.p_norm, "phi_xi_sup": float(phi_sup),
                  "tolerance": f"{half_unit(printed)}: half a unit of the last printed digit",
                  "printed_comparison": printed_comparison(ctx, THEOREM_CONSTANTS, ok)})


@claim(id="n2-22a", equations=["22a"], statement="N2 = min{m11, m22} = 1.75 > 0.", printed=N2_PRINTED,
       render=for_design(THEOREM_CONSTANTS, lambda ctx: "N2 = min{m11, m22} > 0 for the design's parameters "
                                                        "(the paper prints N2 = 1.75 for its own)."))
def n2(ctx, printed=N2_PRINTED):
    d = require(ctx, "hurwitz", "lyapunov_pd")  # N2 of (22a) is defined for a positive definite P
    k = constants(ctx)
    positive = k.N2 > 0
    agree = agrees(printed, k.N2)
    against_print = comparable(ctx, THEOREM_CONSTANTS)
    ok = positive and (agree or not against_print)
    chosen = suite_choices(ctx, "proof.delta")
    best = vehicle_constants(ctx.params.replace({"proof": {"delta": "maximise_N2"}}))
    lo_hi = d.delta_interval
    window = (f"; N2 > 0 for delta in ({lo_hi[0]:.4g}, {lo_hi[1]:.4g}) at sigma = {d.sigma:g}"
              if lo_hi else f"; no delta gives N2 > 0 at sigma = {d.sigma:g}")
    return Verdict(
        (Status.CONDITIONAL if chosen else Status.HOLDS) if ok else Status.REFUTED, recomputed=k.N2,
        finding=(f"m22 is vacuous (n = r), so N2 = m11 = {k.N2:.6g} > 0 at {_delta_note(k)}"
                 + ("" if against_print else f"{window} (printed 1.75: {NOT_COMPARABLE_NOTE})")
                 if ok else f"N2 = {k.N2:.6g} at {_delta_note(k)}: "
                 + (f"not the printed {printed}" if positive else
                    f"N2 <= 0 (margin {k.N2:.4g}), Theorem 4 does not apply{window}")),
        evidence={"N2_max_over_delta": best.N2, "delta_maximising_N2": best.delta,
                  "delta_interval_N2_positive": list(lo_hi) if lo_hi else None,
                  "note": "N2 is bounded by 1/(16 ||Phi_xi||^2 ||P||^2) - 1/4 for fixed sigma",
                  **({"conditional_on": resting_on(chosen)} if chosen else {}),
                  "printed_comparison": printed_comparison(ctx, THEOREM_CONSTANTS, agree)})


@claim(id="n1-23e", equations=["23e"], statement="N1 = (1/2)(sup ||theta_d + theta_u||)^2 = 0.125.", printed=N1_PRINTED,
       render=for_design(DISTURBANCE, lambda ctx: "N1 = (1/2)(sup ||theta_d + theta_u||)^2 for the design's "
                                                  f"{disturbance_text(ctx.params)} (the paper prints 0.125 for "
                                                  "d_q = 0.5 sin t)."))
def n1(ctx, printed=N1_PRINTED):
    value = bounds.n1(exact(ctx.params.disturbance.bound))
    ok = value == sp.Rational(repr(printed))
    zero = (": no disturbance, so r = 0 and the attractor of (50) is the origin"
            if value == 0 else "")
    if not comparable(ctx, DISTURBANCE):
        return not_comparable(float(value), f"N1 = {value} exactly for sup|d| = "
                                            f"{ctx.params.disturbance.bound}{zero}",
                              printed_comparison(ctx, DISTURBANCE, None), exact=True)
    return Verdict(Status.HOLDS if ok else Status.REFUTED, recomputed=float(value),
                   finding=f"N1 = {value} exactly for sup|d| = {ctx.params.disturbance.bound}"
                           + ("" if ok else f", not the printed {printed}"),
                   evidence={"exact": True, "disturbance": f"{disturbance_text(ctx.params)}, theta_u = 0 (no model uncertainty stated)",
                             "printed_comparison": printed_comparison(ctx, DISTURBANCE, ok)})


@claim(id="rate-23d", equations=["23d", "52"],
       statement="The tracking error converges to B_r, r = sqrt(N1/N2), at the rate alpha*/2 of (23d).",
       printed={"r": "sqrt(N1/N2)", "alpha*": "N2/omega2 - N1/(omega2 r^2)"}, expect="corrected")
def rate(ctx):
    require(ctx)
    k = constants(ctx)
    n1_, n2_, w2 = (sp.Rational(v) for v in (k.N1, k.N2, k.omega2))
    if n1_ == 0:
        return Verdict(
            Status.CORRECTED, recomputed={"r": 0.0, "alpha_star": None},
            finding=(f"no disturbance (N1 = 0): r = 0 and (23d)'s N1/(omega2 r^2) is 0/0, "
                     f"undefined; corrected: V' <= -N2 ||y||^2 <= -(N2/omega2) V, so V decays at "
                     f"alpha* = N2/omega2 = {float(n2_ / w2):.4g}/s toward the origin"),
            evidence={"exact": True, "corrected": "alpha* = N2/omega2 when N1 = 0",
                      "alpha_star_corrected": float(n2_ / w2)})
    alpha_r = sp.simplify(bounds.alpha_star(*sp.symbols("N1 N2 omega2", positive=True),
                                            bounds.radius(*sp.symbols("N1 N2", positive=True))))
    ball = 2 * sp.sqrt(n1_ / n2_)
    alpha_2r = bounds.alpha_star(n1_, n2_, w2, ball)
    return Verdict(
        Status.HOLDS if alpha_r != 0 else Status.CORRECTED,
        recomputed={"r": k.r, "alpha_star": k.alpha_star},
        finding=(f"with r = sqrt(N1/N2) = {k.r:.4g}, alpha* = N2/omega2 - N1/(omega2 r^2) is identically "
                 f"{alpha_r}: no rate; corrected: outside any B_R, R > r, V decays at alpha*(R) = "
                 f"(N2 - N1/R^2)/omega2 (e.g. R = 2r: {float(alpha_2r):.4g}/s)"),
        evidence={"exact": True, "alpha_star_symbolic": str(alpha_r),
                  "corrected": "alpha*(R) = (N2 - N1/R^2)/omega2 > 0 for R > r, valid while ||y_total|| >= R",
                  "corrected_check": "claim proof-52-55 verifies the ratio step for every Y > N1/N2",
                  "alpha_star_at_2r": float(alpha_2r)})


@claim(id="omega-43-44", equations=["43", "44"],
       statement="omega1 = min{sigma delta lam_min, k1}, omega2 = min{sigma delta lam_max, mu k2} bound V.",
       printed={"omega1": "min{sigma delta lambda_min, k1}", "omega2": "min{sigma delta lambda_max, mu k2}"},
       expect="corrected")
def omegas(ctx):
    from analysis.symbolic.proof import omega_44
    require(ctx, "hurwitz", "lyapunov_pd")  # omega1 = sigma delta lambda_min > 0 needs P > 0
    k = constants(ctx)
    # the counterexample needs only mu m2 < sigma delta lam_max; 6-digit rationals keep it readable
    derived, printed = omega_44(*(sp.Rational(str(round(v, 6))) for v in (k.lam_min, k.lam_max)))
    status = Status.HOLDS if printed.holds else (Status.CORRECTED if derived.holds else Status.REFUTED)
    return Verdict(
        status, recomputed={"omega1": k.omega1, "omega2": k.omega2},
        finding=(f"the printed omega2 = min{{...}} fails ({printed.detail.split(';')[0]}); corrected: "
                 f"omega1 = min{{sigma delta lam_min, mu m1}}, omega2 = max{{sigma delta lam_max, mu m2}}; "
                 f"vehicle (no eta): omega1 = {k.omega1:.6g}, omega2 = {k.omega2:.6g}"),
        evidence={"printed_step": printed.detail, "corrected_step": derived.detail,
                  "corrected_holds": derived.holds, "exact": True,
                  "undefined": "k1, k2 are not defined in the theorem (Definition 2 uses k1, k2 for other constants)"})


@claim(id="tau-example", equations=["64a"],
       statement="The example's constant tau = 0.4.", printed=TAU_PRINTED)
def tau(ctx, printed=TAU_PRINTED):
    k = constants(ctx)
    s, d = ctx.params.controller.sigma, k.delta
    candidates = {"2 sigma delta": 2 * s * d, "4 sigma": 4 * s, "r = sqrt(N1/N2)": k.r,
                  "omega1": k.omega1, "omega2": k.omega2, "sigma delta": s * d,
                  "alpha*/2": k.alpha_star / 2}
    if k.omega1 > 0 and k.omega2 > 0:
        candidates["sqrt(omega2/omega1) r"] = (k.omega2 / k.omega1) ** 0.5 * k.r
    matching = sorted(n for n, v in candidates.items() if agrees(printed, v))
    return Verdict(
        Status.INCONCLUSIVE, recomputed=candidates,
        finding=("tau appears nowhere in Theorem 4 or its proof (only as an integration variable); "
                 f"of the natural candidates, {matching or 'none'} evaluate to {printed}"),
        evidence={"candidates": candidates, "matching": matching,
                  "tolerance": "half a unit of the last printed digit (0.05)"})
