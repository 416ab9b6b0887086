"""The local statement that replaces the refuted global one (sim-global-solvable): the
region of initial states from which Theorem 4's guarantee is certified, by an invariant
ellipsoid of (34b) re-verified in exact arithmetic, beside the simulated region of
attraction. Not a claim of the paper."""
from __future__ import annotations

import math

from analysis.certify import certified_region
from analysis.simulation import scenarios as SC
from analysis.symbolic.lyapunov import hurwitz_minors
from analysis.symbolic.model import exact
from claims import Inapplicable, Status, Verdict, claim
from claims.dynamic._sim_common import ROA_SIGMAS, depth_limits


def sigmas(ctx) -> list[float]:
    """The sigmas of the region-of-attraction map (ROA_SIGMAS) and the parameters' own."""
    return sorted(set(ROA_SIGMAS) | {ctx.params.controller.sigma}, reverse=True)


def region(ctx, sigma=None, actuator_limit=None):
    """certified_region(ctx.params, ...), memoised per run."""
    s = ctx.params.controller.sigma if sigma is None else sigma
    return ctx.memo(f"certify.region.{s!r}.{actuator_limit!r}",
                    lambda: certified_region(ctx.params, sigma=s, actuator_limit=actuator_limit))


def simulated(ctx, sigma) -> tuple[float, float]:
    """Simulated level-start depth limits (analysis.simulation.scenarios.depth_limits) at sigma."""
    if sigma == ctx.params.controller.sigma:
        return depth_limits(ctx)
    return ctx.memo(f"sim.depth_limits.{sigma!r}", lambda: SC.depth_limits(ctx.params, sigma))


def _interval(r):
    return list(r.depth_interval) if r.verified else None


def _certificate(r) -> str:
    return "verified" if r.verified else f"inconclusive: {r.reason}"


def _strings(r) -> dict:
    if r.P is None:
        return {}
    return {"P": [[str(v) for v in row] for row in r.P], "level_c": str(r.level),
            "multiplier_lambda": str(r.multiplier),
            "least_pivots": {"P": float(r.verification.p_least_pivot),
                             "minus_lmi": (None if r.verification.invariance_least_pivot is None
                                           else float(r.verification.invariance_least_pivot))},
            "pitch_margin": float(r.verification.pitch_margin)}


def _actuator(act, limit) -> dict:
    if act is None:
        return {"limit_deg": limit, "certificate": "not computed: no region without the limit"}
    return {"limit_deg": limit, "certificate": _certificate(act), "starts": act.start,
            "depth_interval_m": _interval(act),
            "pitch_extent_deg": math.degrees(act.pitch_extent) if act.pitch_extent else None,
            "u_bound_rad": float(act.verification.actuator_bound) if act.verified else None,
            "method": "|u| of (21) bounded term by term on the set (analysis.certify.verify."
                      "actuator_bound); the SDP gives the linear term n.e_bar/(sigma^3 c k cos x2) "
                      "a share of the limit under a pitch budget, the exact bound decides; "
                      "starts 'reference' means no level start keeps |u| within the limit"}


@claim(id="region-certified", equations=["34b", "16", "5"], kind="finding",
       statement="Not a claim of the paper: the local replacement for the refuted global claim "
                 "(sim-global-solvable). An ellipsoid {e_bar' P e_bar <= c} (P found by an LMI, "
                 "not the P of (16)) is invariant under (34b) for every |theta| <= the "
                 "disturbance bound and keeps |x2| <= domain.pitch_max, so from every start in "
                 "it (21) stays defined and (34b) holds for all time: the domain on which "
                 "Theorem 4's proof runs.",
       printed={"claim_of_paper": False})
def certified(ctx):
    p = ctx.params
    minors = hurwitz_minors([exact(n) for n in p.controller.gains])
    if not all(m > 0 for m in minors):
        raise Inapplicable(f"A_pvc is not Hurwitz (Hurwitz minors {[str(m) for m in minors]}): "
                           "no invariant ellipsoid of (34b) exists (see claim hurwitz-62)")
    r = region(ctx)
    sim_lo, sim_hi = simulated(ctx, p.controller.sigma)
    per = []
    for s in ctx.progress(sigmas(ctx), "certified region"):
        rs = region(ctx, s)
        per.append({"sigma": s, "depth_interval_m": _interval(rs),
                    "simulated_depth_interval_m": list(simulated(ctx, s))})
    act = region(ctx, actuator_limit=p.simulation.actuator_limit_deg) if r.verified else None
    width = sim_hi - sim_lo
    ratio = ((r.depth_interval[1] - r.depth_interval[0]) / width
             if r.verified and width > 0 else None)
    inside = bool(r.verified and sim_lo <= r.depth_interval[0] and r.depth_interval[1] <= sim_hi)
    evidence = {
        "depth_interval_m": _interval(r),
        "pitch_extent_deg": math.degrees(r.pitch_extent) if r.pitch_extent is not None else None,
        "simulated_depth_interval_m": [sim_lo, sim_hi],
        "certified_over_simulated": ratio,
        "certificate": _certificate(r),
        "per_sigma": per,
        "per_sigma_certificate": {f"{d['sigma']:g}": _certificate(region(ctx, d["sigma"]))
                                  for d in per},
        "depth_extent_m": r.depth_extent,
        **_strings(r),
        "with_actuator_limit": _actuator(act, p.simulation.actuator_limit_deg),
        "method": "S-procedure LMI [A'P + PA + lambda P, P B; B'P, -lambda/w_bar^2] <= 0 with "
                  "w_bar = sigma^3 |c| sup|theta| ((22d): Phi_xi = (0, 0, -sigma^3 c cos x2)); "
                  "bilinear in (P, lambda): lambda searched on a 12-point geometric grid then "
                  "golden section, one clarabel SDP in Q = P^-1 each; level start segment "
                  "maximised; P and lambda rounded to 12 digits and re-verified exactly (LDL^T "
                  "in fractions, containment in rationals)",
        "domain": "|x2| <= domain.pitch_max via |e_bar2| <= sigma (|c| sin(pitch_max) - |A| w), "
                  "|y_t'| <= |A| w as in (4)",
        "simulated": "level starts x0 = (e1, 0, 0) under the parameters' d_q (one admissible "
                     "disturbance); the certificate covers every |theta| <= bound, so it must lie "
                     "inside",
        "solves": r.solves,
        "rerun": "reproduce claim region-certified"}
    if not r.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed={"certificate": _certificate(r)},
                       finding=f"no certified region: {r.reason}", evidence=evidence,
                       figures=("region_certified",))
    lo, hi = r.depth_interval
    bound = p.disturbance.bound
    against = f"every |theta| <= {bound:g}" if bound > 0 else "no disturbance"
    if not inside:
        return Verdict(Status.INCONCLUSIVE, recomputed={"depth_interval_m": [lo, hi]},
                       finding=(f"the certified level-start interval [{lo:.3g}, {hi:.3g}] m is not "
                                f"inside the simulated [{sim_lo:.3g}, {sim_hi:.3g}] m: certificate "
                                "and simulation disagree"), evidence=evidence,
                       figures=("region_certified",))
    others = ", ".join(f"{d['sigma']:g}: [{d['depth_interval_m'][0]:.3g}, {d['depth_interval_m'][1]:.3g}]"
                       for d in per if d["depth_interval_m"] and d["sigma"] != p.controller.sigma)
    return Verdict(
        Status.CONDITIONAL,
        recomputed={"depth_interval_m": [lo, hi], "pitch_extent_deg": evidence["pitch_extent_deg"],
                    "certified_over_simulated": ratio},
        finding=(f"from a level start the guarantee is certified (exactly re-verified invariant "
                 f"ellipsoid, {against}) for initial depth errors in "
                 f"[{lo:.3g}, {hi:.3g}] m against [{sim_lo:.3g}, {sim_hi:.3g}] m simulated "
                 f"({ratio:.0%} of the width; sigma = {p.controller.sigma:g}); the set keeps "
                 f"|x2| <= {evidence['pitch_extent_deg']:.1f} deg"
                 + (f"; other sigma: {others} m" if others else "")),
        evidence=evidence, figures=("region_certified",))
