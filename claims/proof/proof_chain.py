"""The proof of Theorem 4, (38)-(55), step by step (analysis.symbolic.proof)."""
import dataclasses

import sympy as sp

from analysis.symbolic import bounds, proof
from analysis.symbolic.lyapunov import lyapunov_exact
from analysis.symbolic.model import exact
from claims import Status, Verdict, claim
from claims._audit import require
from claims.proof.eq22_constants import constants
from claims.model.eq62_lyapunov import P_PRINTED, _matrix, a_pvc


def _verdict(steps, finding_ok, corrected=None):
    failed = [s for s in steps if not s.holds]
    status = Status.HOLDS if not failed else (Status.CORRECTED if corrected else Status.REFUTED)
    # a failed step in words: what was computed, and which statement of the proof it breaks
    finding = finding_ok if not failed else "; ".join(
        f"{s.detail.split(chr(10))[0]}, so the step of ({'), ('.join(s.equations)}) fails: {s.statement}"
        for s in failed)
    evidence = {"steps": [{"label": s.label, "equations": list(s.equations), "statement": s.statement,
                           "holds": s.holds, "method": s.method, "detail": s.detail} for s in steps]}
    if corrected:
        evidence["corrected"] = corrected
    return Verdict(status, recomputed={s.label: s.holds for s in steps}, finding=finding.split("\n")[0],
                   evidence=evidence)


@claim(id="proof-38", equations=["38", "37", "34b"],
       statement="V1 = sigma delta e'Pe satisfies V1' <= -(delta - (2 delta ||Phi_xi|| ||P||)^2)||e||^2 + ||theta||^2/4.",
       printed="(38)")
def p38(ctx):
    a = a_pvc(ctx)
    sigma = exact(ctx.params.controller.sigma)
    with_solution = proof.v1_identity(a, lyapunov_exact(a), sigma)
    with_printed = proof.v1_identity(a, _matrix(P_PRINTED), sigma)
    identity = proof.Step("38-identity", ("38",), "V1' = -delta ||e||^2 + 2 delta theta' Phi' P e",
                          with_solution == 0, "exact: symbolic residual with the P solving (16)",
                          f"residual {with_solution}; with the printed P (63) the residual is {with_printed}")
    return _verdict([identity, proof.young_38()],
                    "the identity (exact, with the P that solves (16)) and the Cauchy-Schwarz/Young "
                    "steps hold; with the printed P of (63) the first equality fails")


@claim(id="proof-39-40", equations=["39", "40"],
       statement="mu V0' <= [-mu m3 + (mu m4 L_k)^2 + (mu m4 ||Phi_eta||)^2] ||eta||^2 + ||e||^2/4 + ||theta||^2/4.",
       printed="(39)-(40)")
def p39(ctx):
    return _verdict([proof.young_39_lk(), proof.young_39_phieta()],
                    "both Young steps hold exactly (general systems; vacuous for the vehicle, n = r)")


@claim(id="proof-41", equations=["41", "22c"],
       statement="(38) + (40) give (41) with N2 = min{m11, m22} and m22 as in (22c).",
       printed="(41)", expect="corrected")
def p41(ctx):
    return _verdict(proof.sum_41(), "(41) follows and matches (22c)",
                    corrected="m22 = mu m3 - (mu m4 L_k)^2 - (mu m4 ||Phi_eta||)^2, as (41) derives "
                              "(bounds.m22 default); vacuous for the vehicle")


@claim(id="proof-45-47", equations=["45", "46", "47"],
       statement="(41) and (44) give (45); the comparison lemma gives (46); (46) gives the pointwise bound (47).",
       printed="(45)-(47)")
def p45(ctx):
    steps = [s for s in proof.comparison_46_47_49() if s.label != "49-integral"]
    return _verdict(steps, "(45) -> (46) -> (47) hold exactly, with the printed constants "
                           "omega2/(2 N2) and sqrt(omega2/(2 N2 sigma delta lambda_min)) (given a valid omega2)")


@claim(id="proof-49", equations=["48", "49"],
       statement="Integrating (48) gives the integral bound (49).", printed="(49)")
def p49(ctx):
    steps = [s for s in proof.comparison_46_47_49() if s.label == "49-integral"]
    return _verdict(steps, "(49) follows exactly from (48), V >= 0 and e1^2 <= ||y_total||^2")


@claim(id="proof-50-51", equations=["50", "51"],
       statement="V' <= -N2 ||y||^2 + N1 < 0 outside B_r, hence B_r is a global final attractor.",
       printed="(50)-(51)", expect="corrected")
def p50(ctx):
    require(ctx)
    k = constants(ctx)
    a = a_pvc(ctx)
    if k.N1 == 0:  # r = 0: B_r is the origin, an equilibrium of (34b) without disturbance
        return Verdict(
            Status.HOLDS, recomputed={"r": 0.0, "rate": k.N2 / k.omega2},
            finding=(f"no disturbance (N1 = 0): r = 0, B_r is the origin, an equilibrium of (34b); "
                     f"V' <= -N2 ||y||^2 <= -(N2/omega2) V makes it attract at the rate "
                     f"N2/omega2 = {k.N2 / k.omega2:.4g}/s (within the domain |x2| < pi/2)"),
            evidence={"exact": True, "note": "with theta = 0 the closed loop (34b) is linear and "
                      "Hurwitz; the invariance gap of B_r for r > 0 does not arise"})
    found = proof.attractor_51(a, exact(ctx.params.controller.sigma), sp.Rational(k.r) ** 2,
                               sp.Rational(k.omega1), sp.Rational(k.omega2))
    status = Status.CORRECTED if found["leaves_B_r"] else Status.HOLDS
    return Verdict(
        status, recomputed=found,
        finding=(f"B_r is not forward invariant: at e_bar = r*{found['direction']}/|.| (theta = 0) "
                 f"d||e_bar||^2/dt = {found['d_norm2_dt_at_direction']}*r^2/|.|^2 > 0, so V' < 0 outside B_r "
                 f"does not keep trajectories in B_r; (50) gives the invariant, attracting set "
                 f"{{V <= omega2 r^2}}, inside the ball of radius r sqrt(omega2/omega1) = "
                 + (f"{found['corrected_radius']:.4g}" if found["corrected_radius"] is not None
                    else "(undefined: N2 <= 0 or P_pd indefinite)")
                 if found["leaves_B_r"] else "B_r is forward invariant for these gains"),
        evidence={"exact": True, "corrected": "every B_R, R > r, is reached in finite time "
                  "(at most V(t0)/(N2 R^2 - N1)); the global final attractor that (50) proves is "
                  "{V <= omega2 r^2}, contained in B_{r sqrt(omega2/omega1)}",
                  "corrected_check": "on V = omega2 r^2, ||y||^2 >= V/omega2 = r^2, so V' <= -N2 r^2 + N1 = 0",
                  "rerun": "reproduce claim proof-50-51"})


@claim(id="proof-52-55", equations=["52", "53", "54", "55"],
       statement="Outside B_r, V'/V <= -alpha*, so ||y_total|| decays at alpha*/2 toward B_r.",
       printed="(52)-(55)", expect="corrected")
def p52(ctx):
    steps = proof.rate_52(*sp.symbols("N1 N2 omega2", positive=True))
    verdict = _verdict(steps, "(52)-(55) hold with a positive rate",
                       corrected="the ratio step (52) is valid for every ||y|| > r, but at r = sqrt(N1/N2) "
                                 "it yields alpha* = 0; use alpha*(R) = (N2 - N1/R^2)/omega2 for R > r, "
                                 "valid while ||y_total|| >= R (claim rate-23d)")
    if bounds.n1(exact(ctx.params.disturbance.bound)) == 0:   # the symbolic step assumes N1 > 0
        verdict = dataclasses.replace(verdict, finding=verdict.finding + (
            " (a step of the proof for N1 > 0; with these parameters N1 = 0: r = 0 and (52)'s "
            "N1/(omega2 r^2) is 0/0, and V decays at N2/omega2 toward the origin, claim rate-23d)"))
    return verdict
