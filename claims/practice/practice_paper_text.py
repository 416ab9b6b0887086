"""Statements of the paper not yet recorded: Definition 2 (local) against Theorem 4's
"global", the form of (47), (49) against Definition 3, backstepping and strict-feedback
form, (56)'s fuzzy term outside Theorem 4's proof, and the conclusion on model errors."""
import numpy as np
import sympy as sp

from analysis.practice import (fuzzy_as_uncertainty, gain_margin, physics_coefficients,
                               strict_feedback, zero_state_response)
from analysis.symbolic.lyapunov import companion
from analysis.symbolic.model import X1, X2, X3, vehicle
from claims import Status, Verdict, claim
from claims import _format as fmt
from claims._audit import DISTURBANCE, comparable, printed_comparison, require, whose
from claims.practice._practice_common import lqr_design, model, stable_loop
from claims.practice.practice_linear import margin_21
from claims.proof.eq22_constants import constants

# Definition 2 as printed: ||x(t0)|| < k1 and sup ||theta|| < k2 with k1, k2 positive reals.
DEF2_PRINTED = {"k1": "a positive real", "k2": "a positive real"}
# Definition 3 (20b) as printed: beta11 takes ||x(t0)||, the same beta33 appears in (20b), (20c).
DEF3_PRINTED = {"20b_argument": "||x(t0)||", "same_beta33": True}
# The example's N1 "= 0.125" (text after (63)), computed without the fuzzy term.
FUZZY_PRINTED = {"N1": 0.125}


def _a_pvc(ctx):
    return np.array(companion(list(ctx.params.controller.gains)).evalf(), dtype=float)


@claim(id="practice-def2-global", equations=["20a", "41", "Definition 2"],
       statement="Theorem 4's system is input-to-state stable in the sense of Definition 2, globally "
                 "(Theorem 4 and the conclusion say 'globally solvable').",
       printed=DEF2_PRINTED, expect="corrected")
def def2_global(ctx, printed=DEF2_PRINTED):
    stable_loop(ctx, "it is input-to-state stable for no k1 > 0, locally or globally")
    p = ctx.params
    from claims.dynamic._sim_common import linear_starts, outside_start
    starts = linear_starts(ctx)   # the same linear test as no-small-pitch, computed once per run
    whole = len(starts.intervals) == 1 and starts.open_lo and starts.open_hi
    z0 = None if whole else outside_start(starts)   # the leaving level start nearest 0
    local = all(v != "oo" for v in printed.values())
    sigma = p.controller.sigma
    k1 = None if z0 is None else float(np.hypot(z0, sigma * p.reference.amplitude * p.reference.frequency))
    if z0 is None:
        status = Status.HOLDS
        finding = (f"no level start of the scan {fmt.start_set(starts)} leaves the domain in the "
                   "linear loop: no finite k1 is forced there")
    elif local:
        status = Status.CORRECTED
        finding = (f"Definition 2 as printed is local ISS (||x(t0)|| < k1, sup||theta|| < k2); the "
                   f"vehicle satisfies it only with k1 <= {fmt.num(k1)}: a level start with depth error "
                   f"{fmt.num(z0, against=_edge(starts, z0))} m leaves the domain, and its ||e_bar(t0)|| "
                   f"= {fmt.num(k1)} (e_bar includes sigma y_t'(0) = {fmt.num(sigma * p.reference.amplitude * p.reference.frequency)}, "
                   f"not only the depth error); 'global' must read 'local, k1 <= {fmt.num(k1)}'")
    else:
        status = Status.REFUTED
        finding = (f"with k1 = k2 = oo (global ISS) the vehicle fails: a level start with depth error "
                   f"{fmt.num(z0, against=_edge(starts, z0))} m (||e_bar(0)|| = {fmt.num(k1)}) leaves the domain")
    return Verdict(status, recomputed={"k1_upper_bound": k1, "depth_error_m": z0},
                   finding=finding,
                   evidence={"definition_2": printed, "counterexample": {
                       "X0": [z0, 0.0, 0.0], "theta": 0.0,
                       "why": "the closed loop is (34b) while cos x2 != 0 and |xi2| <= c; the linear "
                              "solution demands |xi2| >= c (see no-small-pitch)"},
                       "norm": "k1 bounds ||e_bar(t0)|| = ||(z0, -sigma y_t'(0), 0)|| (n = r: no eta)",
                       "level_starts_linear": starts.to_json(),
                       "rerun": "reproduce claim practice-def2-global"})


def _edge(starts, z0):
    """The edge of the level-start set next to z0 (None when z0 = 0 is itself outside)."""
    around = starts.interval_around(0.0)
    return None if around is None else (around[1] if z0 > around[1] else around[0])


@claim(id="practice-def3-form", equations=["20b", "20c", "47", "49", "Definition 3"],
       statement="(47) and (49) have the form (20b), (20c) that Definition 3 requires.",
       printed=DEF3_PRINTED, expect="corrected")
def def3_form(ctx, printed=DEF3_PRINTED):
    require(ctx, also="(47), (49) do not exist")
    k = constants(ctx)
    p = ctx.params
    zs = zero_state_response(_a_pvc(ctx), p.controller.sigma, (p.reference.amplitude, p.reference.frequency))
    beta33_47 = float(np.sqrt(k.omega2 / (2 * p.controller.sigma * k.delta * k.lam_min)))
    # (49) in (20c)'s form: beta44 = N2, beta55(s) = omega2 s^2 (V(t0) <= omega2 ||(e_bar, eta)||^2),
    # beta33(s^2) = s^2 / 2, i.e. beta33(s) = s / 2; (47): beta22 = N2, beta33(s) = beta33_47 s.
    same = abs(beta33_47 - 0.5) <= 1e-12 * beta33_47
    problems = []
    if printed["20b_argument"] == "||x(t0)||" and zs.peak > 0:
        problems.append(f"(20b) in ||x(t0)||: from x(t0) = 0, theta = 0, |e1| reaches {zs.peak:.3g} m "
                        f"at t = {zs.peak_time:.3g} s, but beta11(0, t) = 0; (47) bounds it in "
                        "V(t0), a function of (e_bar, eta)(t0) as (20c) uses")
    if printed["same_beta33"] and not same:
        problems.append(f"(47) needs beta33(s) = {beta33_47:.4g} s, (49) needs beta33(s) = s/2: one "
                        "beta33 cannot serve both")
    status = Status.CORRECTED if problems else Status.HOLDS
    return Verdict(
        status, recomputed={"zero_state_peak_e1_m": zs.peak, "beta33_47_slope": beta33_47,
                            "beta33_49_slope": 0.5},
        finding=("; ".join(problems) + "; corrected: beta11 of ||x_e0|| and separate beta33 in (20b), (20c)"
                 if problems else "(47) and (49) have the forms (20b), (20c) with beta22 = beta44 = N2"),
        evidence={"definition_3": printed, "ebar_at_t0_for_x0_zero": list(zs.ebar0),
                  "47_in_20b_form": {"beta22": "N2", "beta11": "sqrt(V(t0)/(sigma delta lam_min)) "
                                     "e^{-N2 t/(2 omega2)}", "beta33_slope": beta33_47},
                  "49_in_20c_form": {"beta44": "N2", "beta55": "V(t0) <= omega2 ||x_e0||^2",
                                     "beta33_slope": 0.5},
                  "rerun": "reproduce claim practice-def3-form"})


def _strict(system):
    z = sp.symbols("z1:4", real=True)
    return strict_feedback(list(system.f), list(system.g), system.states,
                           [X1, sp.sin(X2), X3], [z[0], sp.asin(z[1]), z[2]],
                           {X2: sp.Interval.open(-sp.pi / 2, sp.pi / 2)})


@claim(id="practice-backstepping", equations=["61", "Introduction"],
       statement="If the pitch angle is not close to zero, the diving dynamics cannot be expressed in "
                 "strict-feedback form, so adaptive backstepping cannot be applied directly.",
       printed="cannot be expressed in the strict-feedback form", expect="refuted")
def backstepping(ctx, system=None):
    system = vehicle(ctx.params) if system is None else system
    literal = strict_feedback(list(system.f), list(system.g), system.states, list(system.states),
                              list(sp.symbols("z1:4", real=True)), {})
    sf = _strict(system)
    status = Status.REFUTED if sf.ok else Status.HOLDS
    return Verdict(
        status, recomputed={"strict_feedback_in_(z, sin theta, q)": sf.ok,
                            "strict_feedback_in_(z, theta, q)": literal.ok},
        finding=(f"on |x2| < pi/2 (the domain (21) needs too) (61) is strict-feedback in (x1, sin x2, x3): "
                 f"couplings {fmt.plain_list(sf.couplings)}, none vanishing there; in (x1, x2, x3) it is "
                 f"pure-feedback ({literal.failure})" if sf.ok else
                 f"not strict-feedback in (x1, sin x2, x3): {sf.failure}"),
        evidence={"coordinates": "z1 = x1, z2 = sin x2, z3 = x3 (a diffeomorphism of |x2| < pi/2)",
                  "couplings_nonzero_on_domain": list(sf.nonzero),
                  "literal_coordinates": literal.failure,
                  "note": "with full relative degree n = r the normal form (6) is itself a chain of "
                          "integrators; backstepping applies wherever (21) does",
                  "rerun": "reproduce claim practice-backstepping"})


@claim(id="practice-56-theorem", equations=["56", "21", "23e", "51"],
       statement="Theorem 4's guarantees (ISS, the ball B_r with r = sqrt(N1/N2)) cover the composite "
                 "controller (56), whose fuzzy term the proof never includes.",
       printed=FUZZY_PRINTED, expect="corrected")
def fuzzy_term(ctx, printed=FUZZY_PRINTED):
    require(ctx, also="B_r does not exist, with or without the fuzzy term")
    k = constants(ctx)
    p = ctx.params
    f = fuzzy_as_uncertainty(p.disturbance.amplitude, p.disturbance.uncertainty_bound,
                             p.model.input_gain, p.fuzzy.u_range, k.N2)
    # the paper's reader: the printed N1 = 0.125 (without the fuzzy term) against the N1 that
    # covers (56); a design's engineer: the design's own N1 without the fuzzy term against it
    against_print = comparable(ctx, DISTURBANCE)
    without = printed["N1"] if against_print else f.N1_without
    covered = abs(without - f.N1) <= 1e-9 * max(1.0, f.N1)
    edot = f.r / p.controller.sigma
    u0 = abs(p.model.depth_coef)
    other = f"the printed {printed['N1']:g}" if against_print else f"{f.N1_without:.4g} for the disturbance alone"
    return Verdict(
        Status.HOLDS if covered else Status.CORRECTED,
        recomputed={"N1": f.N1, "r": f.r, "theta_u_bound": f.theta_u_bound},
        finding=(f"(56) adds u_fuzzy along g = k q*, i.e. a matched theta_u = k u_fuzzy the proof omits; "
                 f"with |u_fuzzy| <= {p.fuzzy.u_range:g} the theorem covers it with sup|theta_u| = "
                 f"{f.theta_u_bound:.4g}: N1 = {f.N1:.4g} (not {other}) and r = {f.r:.4g} "
                 f"(not {f.r_without:.4g}); that ball allows |e2| up to r/sigma = {edot:.3g} m/s "
                 + (f"> u0 = {u0:g} m/s" if edot > u0 else f"<= u0 = {u0:g} m/s")
                 if not covered else f"N1 = {f.N1:.4g} as "
                 + ("printed" if against_print else "without the fuzzy term") + ": the fuzzy term is already covered"),
        evidence={"reading": "for the vehicle g = k q* exactly (both along x3), so (56) is (21) with "
                             "theta_u := k u_fuzzy; the Mamdani centroid is bounded by fuzzy.u_range",
                  "N2_unchanged": k.N2, "N1_without_fuzzy": f.N1_without, "r_without_fuzzy": f.r_without,
                  # the corrected guarantee promises nothing where its ball leaves the domain
                  **({"vacuous": f"|e2| <= r/sigma = {edot:.3g} m/s exceeds the depth rate bound u0 = "
                                 f"{u0:g}: the enlarged ball is not inside the controller's domain"}
                     if edot > u0 else {}),
                  "printed_comparison": printed_comparison(ctx, DISTURBANCE, covered if against_print else None,
                                                           "the printed N1 against the N1 that covers (56)"),
                  "rerun": "reproduce claim practice-56-theorem"})


@claim(id="practice-model-errors", equations=["61c", "60c", "21", "Conclusion"],
       statement="Because the nonlinear terms are not eliminated, 'severe model errors will not be taken "
                 "into the developing process': the design tolerates the model errors a vehicle has.",
       printed="severe model errors will not be taken into the developing process", expect="refuted")
def model_errors(ctx):
    stable_loop(ctx, "it tolerates no model error at all (the stable set of input-gain ratios is empty)")
    g = margin_21(ctx)
    co, phys = model(ctx), physics_coefficients(ctx.params)
    ratio = sp.nsimplify(phys.k / co.k)
    survives = g.contains(ratio)
    lqr_margin = gain_margin(co, lqr_design(ctx).k_row)
    return Verdict(
        Status.CONDITIONAL if survives else Status.REFUTED,
        recomputed={"k_threshold_21": float(g.lower), "k_threshold_lqr": float(lqr_margin.lower),
                    "physics_ratio": float(ratio)},
        finding=(f"(21) cancels the model's terms exactly, so an input gain below {float(g.lower):.4g} x "
                 f"the model's destabilises the linearised loop; {whose(ctx, ('physical',))} physical values (60) "
                 f"give {float(ratio):.4g} x, {'inside' if survives else 'outside'} that range "
                 f"(the LQR baseline tolerates down to {float(lqr_margin.lower):.3g} x)"),
        evidence={"threshold_exact": str(g.stable), "physics_plant": "practice-60-physics-plant",
                  "baseline": "practice-baseline-table",
                  "lqr_stable_set": f"({float(lqr_margin.lower):.6g}, oo)",
                  "rerun": "reproduce claim practice-model-errors"})
