"""Theorem 4's zero-dynamics hypotheses for the vehicle (61): which are vacuous, and why."""
from dataclasses import replace

from analysis.symbolic.constants import vehicle_constants
from analysis.symbolic.model import vehicle
from analysis.systems.files import from_system
from analysis.systems.zero_dynamics import ZeroDynamicsError, normal_form
from claims import Status, Verdict, claim

VACUOUS = {
    "17": "Assumption 1 bounds ||q22(eta, e_bar) - q22(eta, 0)||, a vector in R^(n-r) = R^0: "
          "the norm is 0 and (17) holds for every L_k > 0",
    "23a-23c": "V0 : R^0 -> R+ and its conditions quantify over the single point eta = (): "
               "every term ||eta||^2, grad V0 is zero, so any m1..m4 > 0 satisfy them",
    "22c": "m22 multiplies ||eta||^2 = 0 in (41): it does not enter the bound, so N2 = m11 (22a)",
    "22e": "Phi_eta is the empty 0 x p matrix",
}


def vacuity_verdict(system, gains, sigma) -> Verdict:
    """The verdict for a given System: holds iff n = r (empty zero dynamics)."""
    spec = from_system(system, gains, sigma, theta_bound=())
    try:
        nf = normal_form(spec)
    except ZeroDynamicsError as exc:
        return Verdict(Status.REFUTED, recomputed={"error": str(exc)},
                       finding=f"the normal form does not exist, so nothing is vacuous: {exc}",
                       evidence={"exact": True})
    n, r = system.n, nf.r
    if nf.n_eta:
        return Verdict(Status.REFUTED, recomputed={"n": n, "r": r, "n_eta": nf.n_eta},
                       finding=f"n = {n} > r = {r}: zero dynamics of dimension {nf.n_eta} exist "
                               f"and (17), (23a)-(23c) must be shown",
                       evidence={"exact": True, "eta": [str(e) for e in nf.eta]})
    return Verdict(
        Status.HOLDS,
        recomputed={"n": n, "r": r, "n_eta": 0, "Phi_eta_shape": [0, system.q.shape[1]]},
        finding=f"n = r = {r}: the zero dynamics are empty, so Assumption 1 (17), (23a)-(23c), "
                f"m22 and Phi_eta are vacuous and N2 = m11",
        evidence={"exact": True, "why": VACUOUS,
                  "method": "relative degree (3) by exact Lie derivatives (analysis.symbolic.lie)",
                  "not_vacuous": "the theorem's claims for n > r are checked on the shipped "
                                 "systems: claims zd-textbook-*, zd-heave_pitch-*"})


@claim(id="zd-vehicle-vacuous", equations=["17", "23a", "23b", "23c", "22c", "22e"],
       statement="For the vehicle (61) the hypotheses on the zero dynamics (Assumption 1, "
                 "V0 with m1..m4, m22, Phi_eta) are satisfied: the paper says the conditions "
                 "of Theorem 4 'can be verified'.",
       printed={"text": "It can be verified that the related conditions of Theorem 4 are satisfied",
                "m11": 1.75, "N2": 1.75})
def vacuous(ctx):
    c = ctx.params.controller
    verdict = vacuity_verdict(vehicle(ctx.params), c.gains, c.sigma)
    if verdict.status != Status.HOLDS:
        return verdict
    k = ctx.memo("constants", lambda: vehicle_constants(ctx.params))
    same = k.N2 == k.m11
    return replace(verdict, status=Status.HOLDS if same else Status.REFUTED,
                   recomputed={**verdict.recomputed, "m11": k.m11, "N2": k.N2},
                   evidence={**verdict.evidence, "N2_equals_m11": same,
                             "vacuous": "satisfied vacuously (n = r: nothing to satisfy); kept "
                                        "`holds` because a vacuous hypothesis costs the guarantee "
                                        "nothing, unlike a vacuous conclusion (sim-55-rate)",
                             "constants": "analysis.symbolic.constants.vehicle_constants"})
