"""ISS from (41), the design constant sigma = 0.1, and "the influence of disturbances on
the tracking error can be arbitrarily attenuated by adjusting N2" (the algebra; the
simulated sweep is in the dynamic claims)."""
import sympy as sp

from analysis.symbolic.constants import vehicle_constants
from claims import Inapplicable, Status, Verdict, claim
from claims._audit import for_design, require
from claims.proof.eq22_constants import constants

SIGMA_PRINTED = 0.1


@claim(id="sigma-example", equations=["11", "22b", "64a"],
       statement="sigma = 0.1 is an admissible choice: Theorem 4's N2 > 0 holds with it.",
       printed=SIGMA_PRINTED,
       render=for_design(("controller.sigma",), lambda ctx: f"The design's sigma = {ctx.params.controller.sigma:g} "
                                                            "is an admissible choice: Theorem 4's N2 > 0 holds with it "
                                                            "(the paper's sigma is 0.1)."))
def sigma(ctx, printed=SIGMA_PRINTED):
    d = require(ctx, "hurwitz", "lyapunov_pd")  # N2 is defined for a positive definite P
    k = constants(ctx)
    at, best = d.sigma_max_at_delta, d.sigma_max_best_delta
    s = ctx.params.controller.sigma
    admissible = s < best        # some delta gives N2 > 0 (Theorem 4 lets delta be chosen)
    status = (Status.HOLDS if k.N2 > 0 else Status.CONDITIONAL) if admissible else Status.REFUTED
    limits = (f"N2 > 0 needs sigma < {at if at is not None else 0.0:.4g} at delta = {k.delta:.4g} "
              f"and sigma < {best:.4g} for the best delta")
    return Verdict(
        status, recomputed={"N2": k.N2, "sigma": s},
        finding=(f"sigma = {s} gives N2 = {k.N2:.4g} > 0; {limits}" if k.N2 > 0 else
                 f"sigma = {s} gives N2 = {k.N2:.4g} <= 0 at delta = {k.delta:.4g}, but another "
                 f"delta makes it positive: {limits}" if admissible else
                 f"sigma = {s} is too large: no delta gives N2 > 0 ({limits})"),
        evidence={"sigma_limit_chosen_delta": [at] if at is not None else [],
                  "sigma_limit_best_delta": [best], "exact": True,
                  "admissible_for_some_delta": admissible,
                  "note": "sigma is a design choice the paper makes; it is not derived"})


@claim(id="iss-41", equations=["41", "20a"],
       statement="(41) with ([29], Theorem 5.2) gives input-to-state stability of the closed loop.",
       printed="input-to-state stability")
def iss(ctx):
    require(ctx)
    k = constants(ctx)
    ok = k.N2 > 0 and k.omega1 > 0
    gain = (k.omega2 / (2 * k.N2 * k.omega1)) ** 0.5 if ok else None
    return Verdict(
        Status.CONDITIONAL if ok else Status.REFUTED, recomputed={"N2": k.N2, "ultimate_gain": gain},
        finding=(f"V is an ISS-Lyapunov function in (e_bar, eta): ||y_total|| <= beta + {gain:.4g} sup||theta||, "
                 "but only while the state stays where u_d != 0 (|x2| < pi/2); (34b) is not valid beyond it"
                 if ok else "N2 <= 0 or P not positive definite: (41) gives no ISS bound"),
        evidence={"gain_formula": "sqrt(omega2 / (2 N2 omega1))", "domain": "|x2| < pi/2",
                  "see": ["global-thm4-vehicle", "no-small-pitch"]})


@claim(id="attenuation-47-algebra", equations=["22a", "47"],
       statement="The influence of disturbances on the tracking error can be arbitrarily attenuated by adjusting N2.",
       printed="arbitrarily attenuated by adjusting N2")
def attenuation(ctx):
    require(ctx, "hurwitz", "lyapunov_pd")
    k = constants(ctx)
    kappa = k.lam_max / k.lam_min
    s = sp.Symbol("sigma", positive=True)
    c = k.phi_xi_sup / sp.Rational(repr(ctx.params.controller.sigma)) ** 3
    n2_best = 1 / (16 * (c * s**3 * sp.Rational(k.p_norm)) ** 2) - sp.Rational(1, 4)
    limit = sp.limit(n2_best, s, 0, "+")
    fixed = vehicle_constants(ctx.params.replace({"proof": {"delta": "maximise_N2"}}))
    if fixed.N2 <= 0:
        raise Inapplicable(f"N2 <= 0 for every delta at sigma = {ctx.params.controller.sigma} "
                           f"(best N2 = {fixed.N2:.4g}): (47) gives no bound to attenuate",
                           hypotheses=[{"name": "n2_positive", "margin": fixed.N2,
                                        "detail": "(22a) N2 > 0 for some delta"}])
    floor = (kappa / (2 * fixed.N2)) ** 0.5 * ctx.params.disturbance.bound
    if ctx.params.disturbance.bound == 0:
        raise Inapplicable("sup|theta| = 0: there is no disturbance to attenuate, and (47)'s "
                           "disturbance term is 0 for every N2",
                           hypotheses=[{"name": "disturbance", "margin": 0.0,
                                        "detail": "sup|theta_d + theta_u| > 0"}])
    ok = limit == sp.oo
    return Verdict(
        Status.CONDITIONAL if ok else Status.REFUTED,
        recomputed={"kappa_P": kappa, "N2_best_at_sigma": fixed.N2, "ultimate_e1_bound_best_delta": floor},
        finding=("the disturbance term of (47) is sqrt(kappa(P)/(2 N2)) sup||theta||; max over delta of N2 is "
                 f"1/(16 ||Phi_xi||^2 ||P||^2) - 1/4 -> {limit} as sigma -> 0, so attenuation is arbitrary by "
                 f"shrinking sigma, but at fixed sigma = {ctx.params.controller.sigma} the bound cannot go below "
                 f"{floor:.3g}"),
        evidence={"exact": True, "N2_best_symbolic": str(n2_best),
                  "note": "with omega2 = sigma delta lam_max, the sigma delta cancels in (47)'s gain",
                  "see": "the simulated sweep among the dynamic claims"})
