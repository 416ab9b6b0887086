"""The local statement that replaces the refuted global one (sim-global-solvable): the
region of initial states from which Theorem 4's guarantee is certified, by an invariant
ellipsoid of (34b) re-verified in exact arithmetic, beside the simulated region of
attraction. Not a claim of the paper."""
from __future__ import annotations

import math

from analysis.certify import certified_region
from analysis.symbolic.lyapunov import hurwitz_minors
from analysis.symbolic.model import exact
from claims import Inapplicable, Status, Verdict, claim
from claims._format import EMPTY, num, plain_list, start_set, union
from claims.dynamic._sim_common import ROA_SIGMAS, at_sigma, level_starts


def sigmas(ctx) -> list[float]:
    """The sigmas of the region-of-attraction map (ROA_SIGMAS) and the parameters' own."""
    return sorted(set(ROA_SIGMAS) | {ctx.params.controller.sigma}, reverse=True)


def region(ctx, sigma=None, actuator_limit=None):
    """certified_region at sigma, computed once per process (Context.shared)."""
    s = ctx.params.controller.sigma if sigma is None else sigma
    return ctx.shared(f"certify.region.{s!r}.{actuator_limit!r}", at_sigma(ctx.params, s),
                      lambda p: certified_region(p, sigma=s, actuator_limit=actuator_limit))


def simulated(ctx, sigma):
    """The simulated set of level starts that track at sigma (one per run, shared)."""
    return level_starts(ctx, "tracks", sigma).starts


def _interval(r):
    """The certified level starts: the verified set's intersection with the level-start line."""
    return list(r.level_interval) if r.contains_level_starts else None


def inside(interval, starts) -> bool:
    """Whether [lo, hi] lies in one component of the StartSet `starts`, up to its edge error."""
    lo, hi = interval
    slack = starts.edge_error
    return any(a - slack <= lo and hi <= b + slack for a, b in starts.intervals)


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
            "level_starts_certified_m": [list(act.level_interval)] if act.contains_level_starts else [],
            "pitch_extent_deg": math.degrees(act.pitch_extent) if act.pitch_extent else None,
            "u_bound_rad": float(act.verification.actuator_bound) if act.verified else None,
            "method": "|u| of (21) bounded term by term on the set (analysis.certify.verify."
                      "actuator_bound); the SDP gives the linear term n.e_bar/(sigma^3 c k cos x2) "
                      "a share of the limit under a pitch budget, the exact bound decides; "
                      "starts 'reference' means no level start keeps |u| within the limit"}


def _ellipsoid(r) -> dict:
    return {"exists": r.verified, "certificate": _certificate(r),
            "searched_on": {"level": "the level-start line", "reference":
                            "the line through the reference (no invariant ellipsoid meets "
                            "the level-start line)"}[r.start],
            "level_line_sdp": r.level_search,
            "pitch_extent_deg": math.degrees(r.pitch_extent) if r.pitch_extent is not None else None,
            "depth_extent_m": r.depth_extent}


METHOD = ("S-procedure LMI [A'P + PA + lambda P, P B; B'P, -lambda/w_bar^2] <= 0 with "
          "w_bar = sigma^3 |c| sup|theta| ((22d): Phi_xi = (0, 0, -sigma^3 c cos x2)); "
          "bilinear in (P, lambda): lambda searched on a geometric grid then golden "
          "section, one clarabel SDP in Q = P^-1 each; the segment of the level-start "
          "line inside the set maximised, or, where no set meets that line, the segment "
          "through the reference (every set contains it: feasibility of the ellipsoid "
          "and containment of level starts are separate results); P and lambda rounded "
          "to 12 digits and re-verified exactly (LDL^T in fractions, containment in "
          "rationals); the level-start intersection computed exactly from P")


def _require_hurwitz(p) -> None:
    minors = hurwitz_minors([exact(n) for n in p.controller.gains])
    if not all(m > 0 for m in minors):
        raise Inapplicable(f"A_pvc is not Hurwitz (Hurwitz minors {plain_list(minors)}): "
                           "no invariant ellipsoid of (34b) exists (see claim hurwitz-62)")


def _shape(p, ellipsoid) -> str:
    bound = p.disturbance.bound
    against = f"every |theta| <= {num(bound)}" if bound > 0 else "no disturbance"
    return (f"an exactly re-verified invariant ellipsoid of (34b) exists ({against}) and keeps "
            f"|x2| <= {num(ellipsoid['pitch_extent_deg'], 3)} deg")


@claim(id="region-certified", equations=["34b", "16", "5"], kind="finding",
       statement="Not a claim of the paper: the local replacement for the refuted global claim "
                 "(sim-global-solvable). An ellipsoid {e_bar' P e_bar <= c} (P found by an LMI, "
                 "not the P of (16)) is invariant under (34b) for every |theta| <= the "
                 "disturbance bound and keeps |x2| <= domain.pitch_max, so from every start in "
                 "it (21) stays defined and (34b) holds for all time: the domain on which "
                 "Theorem 4's proof runs.",
       printed={"claim_of_paper": False})
def certified(ctx):
    """The certificate at the parameters' sigma, without the stern-plane limit and with it;
    no simulation (region-certified-vs-simulated compares it with the simulated starts)."""
    p = ctx.params
    _require_hurwitz(p)
    r = region(ctx)
    act = region(ctx, actuator_limit=p.simulation.actuator_limit_deg) if r.verified else None
    cert = _interval(r)
    ellipsoid = _ellipsoid(r)
    evidence = {
        "ellipsoid": ellipsoid,
        "level_starts_certified_m": [cert] if cert else [],
        "depth_interval_m": cert,
        "pitch_extent_deg": ellipsoid["pitch_extent_deg"],
        "certificate": _certificate(r),
        "depth_extent_m": r.depth_extent,
        **_strings(r),
        "with_actuator_limit": _actuator(act, p.simulation.actuator_limit_deg),
        "method": METHOD,
        "domain": "|x2| <= domain.pitch_max via |e_bar2| <= sigma (|c| sin(pitch_max) - |A| w), "
                  "|y_t'| <= |A| w as in (4)",
        "compared_with_simulation": "claim region-certified-vs-simulated",
        "solves": r.solves,
        "rerun": "reproduce claim region-certified"}
    figures = ("region_certified",)
    if not r.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed={"certificate": _certificate(r)},
                       finding=f"no certified region: {r.reason}", evidence=evidence, figures=figures)
    shape = _shape(p, ellipsoid)
    if cert is None:
        finding = (f"{shape}, but no level start lies in it (its intersection with the level-start "
                   f"line is {EMPTY}): nothing is certified from a level start (sigma = "
                   f"{num(p.controller.sigma)})")
    else:
        finding = (f"from a level start it certifies initial depth errors in "
                   f"{union([cert], unit='m')} (sigma = {num(p.controller.sigma)}); {shape}")
    return Verdict(
        Status.CONDITIONAL,
        recomputed={"depth_interval_m": cert, "level_starts_certified_m": [cert] if cert else [],
                    "ellipsoid_exists": True, "pitch_extent_deg": ellipsoid["pitch_extent_deg"]},
        finding=finding, evidence=evidence, figures=figures)


@claim(id="region-certified-vs-simulated", equations=["34b", "5"], kind="finding",
       statement="Not a claim of the paper: the certified level starts (region-certified) lie "
                 "inside the level starts that track in simulation, at the parameters' sigma "
                 "and at each sigma of the region-of-attraction map; how much of the simulated "
                 "set the certificate covers.",
       printed={"claim_of_paper": False})
def certified_vs_simulated(ctx):
    p = ctx.params
    _require_hurwitz(p)
    r = region(ctx)
    sim = simulated(ctx, p.controller.sigma)
    per = []
    for s in ctx.progress(sigmas(ctx), "certified region"):
        rs = region(ctx, s)
        per.append({"sigma": s, "depth_interval_m": _interval(rs), "ellipsoid": _certificate(rs),
                    "simulated_level_starts_m": [list(iv) for iv in simulated(ctx, s).intervals]})
    cert = _interval(r)
    ratio = ((cert[1] - cert[0]) / sim.measure if cert and sim.measure > 0 else None)
    disagree = [d["sigma"] for d in per if d["depth_interval_m"] is not None and not inside(
        d["depth_interval_m"], simulated(ctx, d["sigma"]))]
    evidence = {
        "level_starts_certified_m": [cert] if cert else [],
        "simulated_level_starts": level_starts(ctx).to_json(),
        "simulated_depth_interval_m": [list(iv) for iv in sim.intervals],
        "certified_over_simulated": ratio,
        "per_sigma": per,
        **({"disagree_at_sigma": disagree} if disagree else {}),
        "simulated": "level starts x0 = (e1, 0, 0) under the parameters' d_q (one admissible "
                     "disturbance); the certificate covers every |theta| <= bound, so it must lie "
                     "inside",
        "rerun": "reproduce claim region-certified-vs-simulated"}
    figures = ("region_certified",)
    if not r.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed={"certificate": _certificate(r)},
                       finding=f"nothing to compare: no certified region ({r.reason})",
                       evidence=evidence, figures=figures)
    if disagree:
        return Verdict(Status.INCONCLUSIVE, recomputed={"disagree_at_sigma": disagree},
                       finding=(f"certificate and simulation disagree at sigma = {plain_list(disagree)}: "
                                f"the certified level starts are not inside the simulated ones "
                                f"(at sigma = {num(p.controller.sigma)}: {union([cert] if cert else [], unit='m')} "
                                f"against {start_set(sim)})"), evidence=evidence, figures=figures)
    others = "; ".join(f"{num(d['sigma'])}: {union([d['depth_interval_m']] if d['depth_interval_m'] else [], unit='m')}"
                       for d in per if d["sigma"] != p.controller.sigma)
    if cert is None:
        finding = (f"no level start is certified, so the comparison with the simulated level "
                   f"starts {start_set(sim)} is vacuous (sigma = {num(p.controller.sigma)})")
    elif ratio is not None:
        finding = (f"the certified initial depth errors {union([cert], unit='m')} lie inside the "
                   f"{start_set(sim)} simulated ({ratio:.0%} of the simulated set's length; "
                   f"sigma = {num(p.controller.sigma)})")
    else:
        finding = (f"level starts {union([cert], unit='m')} are certified, yet none tracks in the "
                   f"simulation ({start_set(sim)})")
    if others:
        finding += f"; certified level starts at other sigma: {others}"
    return Verdict(Status.CONDITIONAL,
                   recomputed={"certified_over_simulated": ratio, "inside_at_every_sigma": True},
                   finding=finding, evidence=evidence, figures=figures)
