"""A human title for every claim: its statement shortened to what a reader scans for.

One table, id -> title, so the decorators stay as they are; `title(id)` looks a claim up,
and the claims about the suite's other systems (ids `zd-<system>-<topic>`) share one
title per topic with the system's name in front. `tests/unit/test_titles.py` keeps the
table complete and free of stale ids.
"""
from __future__ import annotations

import re

TITLES = {
    "phi-xi-22d": "Φ_ξ of (22d) for the vehicle and its supremum",
    "phi-eta-22e": "Φ_η of (22e) for the vehicle",
    "m11-22b": "m11 of (22b) equals the printed 1.75",
    "n2-22a": "N2 = min{m11, m22} is the printed 1.75 > 0",
    "n1-23e": "N1 of (23e) is the printed 0.125",
    "rate-23d": "The error converges to B_r at the rate alpha*/2 of (23d)",
    "omega-43-44": "omega1 and omega2 of (43)-(44) bound V",
    "tau-example": "The example's constant tau = 0.4",
    "reldeg-3": "The vehicle has relative degree 3 everywhere",
    "diffeo-5-8": "The normal-form map (5)-(8) is a global diffeomorphism",
    "errdyn-34b": "The closed loop obeys the error dynamics (34b)",
    "sigma-example": "sigma = 0.1 is an admissible choice (N2 > 0)",
    "iss-41": "(41) gives input-to-state stability",
    "attenuation-47-algebra": "Disturbances can be attenuated arbitrarily by adjusting N2 (algebra)",
    "coef-61c-x3": "The x3 coefficient of (61c) follows from (60c)",
    "coef-61c-sin": "The sin x2 coefficient of (61c) follows from (60c)-(60e)",
    "coef-61c-input-gain": "The input gain 15.5126 of (61c) follows from (60c)",
    "coef-61c-disturbance": "The disturbance enters (61c) with coefficient 1",
    "hurwitz-62": "A_pvc of (62) is Hurwitz",
    "lyapunov-63": "The printed P_pd of (63) solves the Lyapunov equation",
    "lambda-16": "P_pd is positive definite (lambda_min, lambda_max)",
    "lie-64b": "The decoupling term L_g L_f^2 h of (64b)",
    "lie-64e": "The Lie derivative L_f h of (64e)",
    "lie-64f": "The Lie derivative L_f^2 h of (64f)",
    "lie-64c": "The Lie derivative L_f^3 h of (64c)",
    "ref-64d-64e": "The reference derivatives of (64d)-(64e)",
    "fuzzy-56-ball": "The composite controller (56) keeps the error in B_r after t1",
    "fuzzy-56-convergence": "The fuzzy term of (56) improves convergence",
    "fuzzy-table1-macvicar-whelan": "Table 1 is the Macvicar-Whelan rule base",
    "practice-lqr-design": "An LQR design on the small-angle model",
    "practice-baseline-table": "(21) against linear controllers on one practical task",
    "practice-intro-linear": "Linear control cannot resolve the vehicle",
    "practice-poles": "Poles, damping and bandwidth of the linearised loop",
    "practice-gain-ratio": "How much input-gain error the linearised loop tolerates",
    "practice-60-physics-plant": "(21) on the plant that (60)'s physical values imply",
    "practice-noise-gain": "Stern-plane command per centimetre of depth-sensor error",
    "practice-critical-ts": "The longest stable sample period (zero-order hold)",
    "practice-saturation-fig5": "The Figure 5 run with the stern plane saturated",
    "practice-saturation-region": "Which starts the saturated loop still tracks",
    "practice-sigma-tradeoff": "A sigma that tracks within the actuator limit",
    "practice-gain-nonlinear": "The nonlinear loop across input-gain errors",
    "practice-47-uncertain": "(47) under model uncertainty",
    "practice-noise": "The stern-plane command under sensor noise",
    "practice-sampled-nonlinear": "The nonlinear loop under a sampled controller",
    "practice-def2-global": "Definition 2's input-to-state stability holds globally",
    "practice-def3-form": "(47) and (49) have the form Definition 3 requires",
    "practice-backstepping": "Large pitch rules out strict-feedback form and backstepping",
    "practice-56-theorem": "Theorem 4 covers the composite controller (56)",
    "practice-model-errors": "Severe model errors do not enter the design",
    "practice-61-remus": "(61c)'s pitch plane against a published vehicle (REMUS 100)",
    "practice-57-59-assumptions": "(61) follows from (57) under the stated assumptions",
    "proof-38": "The derivative bound (38) on V1",
    "proof-39-40": "The derivative bounds (39)-(40) on mu V0",
    "proof-41": "(38) and (40) give (41) with m22 of (22c)",
    "proof-45-47": "(41) and (44) give (45), (46) and the pointwise bound (47)",
    "proof-49": "Integrating (48) gives the integral bound (49)",
    "proof-50-51": "V' < 0 outside B_r makes B_r a global final attractor",
    "proof-52-55": "Outside B_r the error decays at the rate alpha*/2 (52)-(55)",
    "region-certified": "The certified region of level starts (invariant ellipsoid)",
    "region-certified-vs-simulated": "The certified level starts lie inside the simulated ones",
    "design-certified-saturated": "A design certified with the stern-plane limit binding",
    "design-default-spec": "Which controller meets the vehicle's limits (design search)",
    "global-thm4-vehicle": "Theorem 4's conditions hold for the vehicle, globally",
    "no-small-pitch": "The design needs no small-pitch assumption",
    "sim-47-pointwise": "The pointwise bound (47) along simulated trajectories",
    "sim-49-integral": "The integral bound (49) along simulated trajectories",
    "sim-41-derivative": "The derivative bound (41) along simulated trajectories",
    "sim-46-lyapunov": "The Lyapunov bound (46) along simulated trajectories",
    "sim-attractor-50-51": "Every trajectory ends in the ball B_r",
    "sim-55-rate": "The decay (55) toward B_r along simulated trajectories",
    "sim-global-solvable": "The tracking problem is globally solvable for the vehicle",
    "sim-pitch-unrestricted": "The controller tracks without restricting the pitch",
    "sim-attenuation-N2": "Disturbances can be attenuated arbitrarily (simulated)",
    "finding-actuator-limit": "The stern-plane command within a realistic limit",
    "sim-fig5-tracking": "Figure 5: the depth tracks sin 0.1t",
    "finding-tightness": "How tight the bounds are along trajectories",
    "zd-vehicle-vacuous": "The zero-dynamics hypotheses are vacuous for the vehicle",
}

# the claims on the suite's other systems: zd-<system>-<topic>
SYSTEM_TITLES = {
    "normal-form": "the normal form (5)-(8) and (34b)",
    "v0-23abc": "a V0 with the constants m1..m4 of (23a)-(23c)",
    "lk-17": "Assumption 1's constant L_k (17)",
    "n2": "N2 > 0, r and the rate",
    "41-m22": "(41) with m22 as printed in (22c)",
    "23b-tracking": "(23b) along the paper's reference",
    "47-49": "the bounds (47) and (49) along trajectories",
}
_SYSTEM = re.compile(r"zd-(?P<system>[a-z_]+)-(?P<topic>" + "|".join(map(re.escape, SYSTEM_TITLES)) + r")")


def title(claim_id: str) -> str | None:
    """The claim's title, or None when the table has none (a test keeps that from happening)."""
    if claim_id in TITLES:
        return TITLES[claim_id]
    m = _SYSTEM.fullmatch(claim_id)
    if m:
        name = m["system"].replace("_", "-")
        return f"{name[:1].upper()}{name[1:]} system: {SYSTEM_TITLES[m['topic']]}"
    return None
