"""ISS from (41), the design constant sigma = 0.1, and "the influence of disturbances on
the tracking error can be arbitrarily attenuated by adjusting N2" (the algebra; the
simulated sweep is in the dynamic claims)."""
import sympy as sp

from analysis.symbolic import bounds
from analysis.symbolic.constants import vehicle_constants
from claims import Status, Verdict, claim
from claims.proof.eq22_constants import constants

SIGMA_PRINTED = 0.1


def _sigma_limits(ctx):
    """sigma above which N2 <= 0 for the chosen delta, and for the best delta (exact)."""
    k = constants(ctx)
    s = sp.Symbol("s", positive=True)
    c = k.phi_xi_sup / sp.Rational(repr(ctx.params.controller.sigma)) ** 3  # ||Phi_xi|| = c s^3
    p = sp.Rational(k.p_norm)
    delta = sp.Rational(k.delta)
    chosen = sp.solve(sp.Eq(bounds.m11(delta, c * s**3, p), 0), s)
    best = sp.solve(sp.Eq(2 * c * s**3 * p, 1), s)  # max_delta m11 > 0  <=>  2 ||Phi_xi|| ||P|| < 1
    return [float(v) for v in chosen], [float(v) for v in best]


@claim(id="sigma-example", equations=["11", "22b", "64a"],
       statement="sigma = 0.1 (or the audited sigma) is an admissible choice: Theorem 4's N2 > 0 holds with it.",
       printed=SIGMA_PRINTED)
def sigma(ctx, printed=SIGMA_PRINTED):
    k = constants(ctx)
    chosen, best = _sigma_limits(ctx)
    ok = k.N2 > 0
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED, recomputed={"N2": k.N2, "sigma": ctx.params.controller.sigma},
        finding=(f"sigma = {ctx.params.controller.sigma} gives N2 = {k.N2:.4g} > 0; N2 > 0 needs "
                 f"sigma < {min(chosen, default=0.0):.4g} at delta = {k.delta:.4g} and "
                 f"sigma < {min(best, default=0.0):.4g} for the best delta"),
        evidence={"sigma_limit_chosen_delta": chosen, "sigma_limit_best_delta": best, "exact": True,
                  "note": "sigma is a design choice the paper makes; it is not derived"})


@claim(id="iss-41", equations=["41", "20a"],
       statement="(41) with ([29], Theorem 5.2) gives input-to-state stability of the closed loop.",
       printed="input-to-state stability")
def iss(ctx):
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
    k = constants(ctx)
    kappa = k.lam_max / k.lam_min
    s = sp.Symbol("sigma", positive=True)
    c = k.phi_xi_sup / sp.Rational(repr(ctx.params.controller.sigma)) ** 3
    n2_best = 1 / (16 * (c * s**3 * sp.Rational(k.p_norm)) ** 2) - sp.Rational(1, 4)
    limit = sp.limit(n2_best, s, 0, "+")
    fixed = vehicle_constants(ctx.params.replace({"proof": {"delta": "maximise_N2"}}))
    if k.lam_min <= 0 or fixed.N2 <= 0:
        return Verdict(Status.REFUTED, recomputed={"kappa_P": kappa, "N2_best_at_sigma": fixed.N2},
                       finding=("P_pd is not positive definite (A_pvc not Hurwitz)" if k.lam_min <= 0 else
                                f"N2 <= 0 for every delta at sigma = {ctx.params.controller.sigma}")
                       + ": (47) gives no bound to attenuate", evidence={"exact": False})
    floor = (kappa / (2 * fixed.N2)) ** 0.5 * ctx.params.disturbance.bound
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
