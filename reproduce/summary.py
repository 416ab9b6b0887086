"""The design summary: what Theorem 4 guarantees for one parameter set, on one screen.

`design_summary(records, params)` reads Theorem 4's hypotheses, constants and bounds
from analysis.symbolic.design and the run's records (the certified region from
`region-certified`, its comparison with the simulated starts from
`region-certified-vs-simulated`, the simulated one from `sim-global-solvable` or, without
the simulations, the linear threshold of `no-small-pitch`, the actuator demand from
`finding-actuator-limit`); it types in no number. `audit(path)` evaluates only the
claims the summary reads (AUDIT_CLAIMS, a few seconds; SIMULATED_CLAIMS add the
Monte Carlo when asked).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

from analysis.params import Params, load
from analysis.symbolic.design import INPUT_GAIN_CANCELS, Design, theorem4_design
from claims._format import EMPTY, num, union

AUDIT_CLAIMS = ("hurwitz-62", "lambda-16", "n2-22a", "sigma-example", "reldeg-3", "diffeo-5-8",
                "rate-23d", "proof-50-51", "no-small-pitch", "region-certified")
SIMULATED_CLAIMS = ("sim-global-solvable", "finding-actuator-limit", "sim-fig5-tracking",
                    "region-certified-vs-simulated")


def _num(value, unit: str = "", digits: int = 4) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float) and not math.isfinite(value):
        return "n/a"
    return f"{value:.{digits}g}{' ' + unit if unit else ''}"


@dataclass(frozen=True)
class DesignSummary:
    """One parameter set's guarantee. `applies`: Theorem 4's hypotheses hold."""
    applies: bool
    verdict: str
    hypotheses: tuple[dict, ...]
    constants: dict
    bounds: dict
    regions: dict
    practical: dict
    lines: tuple[str, ...] = field(repr=False)

    def to_text(self) -> str:
        return "\n".join(self.lines)

    def to_json(self) -> dict[str, Any]:
        return {"applies": self.applies, "verdict": self.verdict,
                "hypotheses": list(self.hypotheses), "constants": self.constants,
                "bounds": self.bounds, "regions": self.regions, "practical": self.practical}


def _records_by_id(records) -> dict:
    return {r.id: r for r in records}


def _certified(rec, versus=None) -> dict:
    """The certificate (region-certified) and, where the run has it (--simulate, the
    report), its comparison with the simulated level starts (region-certified-vs-simulated)."""
    if rec is None:
        return {"available": False}
    ev = rec.evidence
    vs = versus.evidence if versus is not None else {}
    return {"available": True, "status": rec.status.value,
            "ellipsoid": ev.get("ellipsoid"),
            "level_starts_m": ev.get("level_starts_certified_m"),
            "depth_interval_m": ev.get("depth_interval_m"),
            "pitch_extent_deg": ev.get("pitch_extent_deg"),
            "simulated_depth_interval_m": vs.get("simulated_depth_interval_m"),
            "certified_over_simulated": vs.get("certified_over_simulated"),
            "certificate": ev.get("certificate"), "per_sigma": vs.get("per_sigma"),
            "finding": ev.get("finding")}


def _simulated(by_id, cos_min: float) -> dict:
    """The level starts that track: simulated (sim-global-solvable, with --simulate) or the
    linear loop's (no-small-pitch), each a union of intervals with its scan resolution and
    the property its starts have (`property`, words after "level starts that")."""
    sim = by_id.get("sim-global-solvable")
    if sim is not None and isinstance(sim.recomputed, dict) and "level_starts_tracked_m" in sim.recomputed:
        ev = sim.evidence.get("level_starts_tracked") or {}
        t = ev.get("t_final_s")
        return {"level_starts_m": sim.recomputed["level_starts_tracked_m"], "kind": "simulated",
                "property": (f"track: max |e1| <= {num(ev.get('track_tol_m'), unit='m')} over "
                             f"t >= {num(t / 2 if t else None, unit='s')} of {num(t, unit='s')}, "
                             f"no stop at |cos x2| < {cos_min:g}"),
                "resolution_m": (ev.get("scan") or {}).get("resolution"), **_scan_ends(ev),
                "edge_error_m": ev.get("edge_error"), "accurate": _accurate(ev),
                "source": "sim-global-solvable: the kernel under the parameters' d_q, "
                          f"edges within {num(ev.get('edge_error'), 2)} m (method in its evidence)"}
    lin = by_id.get("no-small-pitch")
    if lin is not None and isinstance(lin.recomputed, dict) and "level_starts_linear_m" in lin.recomputed:
        ev = lin.evidence.get("level_starts") or {}
        return {"level_starts_m": lin.recomputed["level_starts_linear_m"], "kind": "linear",
                "property": "the linear loop (34b) keeps off |x2| = 90 deg",
                "resolution_m": (ev.get("scan") or {}).get("resolution"), **_scan_ends(ev),
                "source": "no-small-pitch: exact linear (34b), theta = 0, scan and bisection; "
                          "--simulate for the simulated set"}
    return {}


def _scan_ends(ev: dict) -> dict:
    """The scanned range's ends that the set reaches (its true extent may go beyond them)."""
    scan = ev.get("scan") or {}
    return {"reaches_scan_ends_m": [scan[end] for end, key in (("lo", "reaches_scan_lo"),
                                                               ("hi", "reaches_scan_hi"))
                                    if ev.get(key) and end in scan]}


def _accurate(ev: dict) -> bool:
    return bool(ev.get("edges_verified", True) and ev.get("tolerance_met", True)
                and ev.get("step_verified") is not False)


def _practical(by_id, demand: dict | None, limit: float) -> dict:
    act = by_id.get("finding-actuator-limit")
    rc = act.recomputed if act is not None and isinstance(act.recomputed, dict) else {}
    if demand is None and not rc:
        return {}
    d = demand or {}
    return {"fig5_u0_deg": d.get("u0_deg", rc.get("fig5_u0_deg")),
            "fig5_peak_deg": d.get("peak_deg", rc.get("fig5_peak_deg")),
            "fig5_peak_time_s": d.get("peak_sample_time_s"),
            "fig5_peak_after_10s_deg": d.get("peak_after_10s_deg", rc.get("fig5_peak_after_10s_deg")),
            "fig5_completed": d.get("completed"), "fig5_exit": d.get("exit"),
            "limit_deg": limit,
            "exceeds_limit": (None if d.get("peak_deg", rc.get("fig5_peak_deg")) is None
                              else bool(d.get("peak_deg", rc.get("fig5_peak_deg")) > limit)),
            "mc_completed_within_limit": rc.get("mc_completed_within_limit"),
            "mc_completed": rc.get("mc_completed"),
            "level_starts_within_limit_simulated_m": rc.get("level_starts_within_limit_simulated_m"),
            "level_starts_within_limit_certified_m": rc.get("level_starts_within_limit_certified_m"),
            "method": d.get("method")}


def _starts_words(simulated: dict) -> str:
    """The level starts of `simulated` as a set, with what computed it and its resolution."""
    text = union(simulated["level_starts_m"], unit="m")
    res = simulated.get("resolution_m")
    ends = simulated.get("reaches_scan_ends_m") or []
    beyond = (f"; it reaches the end{'s' if len(ends) > 1 else ''} of the scan at "
              f"{' and '.join(num(e, 3, unit='m') for e in ends)} and may extend beyond"
              if ends else "")
    return (f"{text} ({simulated['kind']}"
            + (f", scan resolution {num(res, 3)} m" if res else "") + beyond + ")")


def _verdict_starts(simulated: dict) -> str:
    """The set in the verdict, named by what its starts do (tracking is more than staying)."""
    what = "that track" if simulated["kind"] == "simulated" else "that the linear loop keeps there"
    return f"level starts {what}: {_starts_words(simulated)}"


def _verdict(d: Design, certified: dict, simulated: dict) -> str:
    if not d.applies:
        return "the guarantee does NOT apply: " + "; ".join(
            f"{h.label} fails ({h.detail})" for h in d.failing())
    cert = certified.get("level_starts_m")
    ell = certified.get("ellipsoid") or {}
    if certified.get("available") and cert:
        where = f"certified for level-start depth errors in {union(cert, unit='m')}"
    elif certified.get("available") and ell.get("exists"):
        where = (f"an invariant ellipsoid is certified but contains no level start ({EMPTY}); "
                 + (_verdict_starts(simulated) if simulated else "level starts that stay there: not computed"))
    elif simulated:
        where = _verdict_starts(simulated)
    else:
        where = "region not computed"
    return (f"the guarantee applies while |x2| < {math.degrees(d.pitch_domain):.0f} deg (not globally): "
            f"|e1| -> at most {_num(d.ultimate_e1_47, 'm', 3)}; {where}")


def design_summary(records, params: Params, demand: dict | None = None) -> DesignSummary:
    """The one-screen summary for `params` from the run's `records` (Records) and the Fig. 5
    run's stern-plane demand (claims.dynamic.sim_global_findings.demand), if given."""
    d = theorem4_design(params)   # remembered per parameter set (the report prints it twice)
    by_id = _records_by_id(records)
    certified = _certified(by_id.get("region-certified"), by_id.get("region-certified-vs-simulated"))
    simulated = _simulated(by_id, params.simulation.cos_min)
    practical = _practical(by_id, demand, params.simulation.actuator_limit_deg)
    hyps = tuple({"name": h.name, "hypothesis": h.label, "holds": h.holds, "margin": h.margin,
                  "detail": h.detail} for h in d.hypotheses())
    r = d.r
    alpha_2r = d.alpha_star(2 * r) if r else d.alpha_star(1.0)
    ok = d.applies
    constants = {"N1": d.N1, "N2": d.N2 if ok else None, "omega1": d.omega1 if ok else None,
                 "omega2": d.omega2 if ok else None, "r_m": r,
                 "alpha_star_at_2r_per_s": alpha_2r, "delta": d.delta, "delta_rule": d.delta_rule,
                 "lambda_min_P": d.lam_min, "lambda_max_P": d.lam_max,
                 "condition_number_P": d.condition_number,
                 "sigma_max_at_delta": d.sigma_max_at_delta if d.p_positive_definite else None,
                 "sigma_max_best_delta": d.sigma_max_best_delta if d.p_positive_definite else None,
                 "delta_interval_N2_positive": (list(d.delta_interval) if d.delta_interval
                                                and d.p_positive_definite else None),
                 "relative_degree": d.relative_degree,
                 "pitch_domain_deg": math.degrees(d.pitch_domain) if d.pitch_domain else None}
    bounds = {"gain_47": d.gain_47, "ultimate_e1_47_m": d.ultimate_e1_47,
              "decay_47_per_s": d.decay_47, "mean_square_e1_49_m2": d.mean_square_49,
              "attractor_50_radius_m": d.attractor_radius,
              "ball_r_forward_invariant": _ball_invariant(by_id.get("proof-50-51")) if d.N1 > 0 else None}
    regions = {"certified": certified, "simulated": simulated}
    verdict = _verdict(d, certified, simulated)
    lines = _lines(params, d, constants, bounds, certified, simulated, practical, verdict, by_id)
    return DesignSummary(d.applies, verdict, hyps, constants, bounds, regions, practical, tuple(lines))


def _ball_invariant(rec) -> bool | None:
    """Whether B_r itself is forward invariant, as proof-50-51 computed it for these gains
    (None: not computed, or r = 0)."""
    found = getattr(rec, "recomputed", None)
    leaves = found.get("leaves_B_r") if isinstance(found, dict) else None
    return None if leaves is None else not leaves


def _ball_words(invariant: bool | None, n1: float) -> str:
    if n1 == 0:
        return "r = 0: B_r is the origin, an equilibrium without disturbance"
    if invariant is None:
        return "whether B_r itself is invariant: proof-50-51 is not in this build"
    return f"B_r itself is {'forward invariant' if invariant else 'not invariant'} for these gains: proof-50-51"


def _lines(params, d: Design, k, b, certified, simulated, practical, verdict, by_id) -> list[str]:
    c = params.controller
    out = [f"Theorem 4 for gains n = {list(c.gains)}, sigma = {c.sigma:g} s, delta = "
           f"{_num(d.delta)} ({d.delta_rule}), sup|theta| = {d.disturbance_bound:g}",
           "", "Hypotheses (margin > 0: holds)"]
    for h in d.hypotheses():
        out.append(f"  [{'ok' if h.holds else 'FAIL'}] {h.label}: margin {_num(h.margin)}; {h.detail}")
    if k["sigma_max_best_delta"] is not None and d.p_positive_definite:
        window = k["delta_interval_N2_positive"]   # N2 > 0 strictly between its roots
        at = (f"sigma < {_num(k['sigma_max_at_delta'], 's')} at this delta"
              if k["sigma_max_at_delta"] is not None else "no sigma at this delta (delta <= 1/4)")
        out.append(f"       N2 > 0 for {at}, for sigma < {_num(k['sigma_max_best_delta'], 's')} with the best delta; "
                   + (f"for delta in ({window[0]:.3g}, {window[1]:.3g}) at this sigma" if window
                      else "no delta gives N2 > 0 at this sigma"))
    rd = by_id.get("reldeg-3")
    edge = _num(k["pitch_domain_deg"], "deg", 3) if k["pitch_domain_deg"] else None
    where = (f"on |x2| < {edge} (u_d = L_g L_f^2 h first vanishes at |x2| = {edge}" if edge
             else "where u_d = L_g L_f^2 h is nonzero (")
    out.append(f"  [local] (3) relative degree {d.relative_degree} and (5) the diffeomorphism hold {where}; "
               f"globally: {rd.status.value + ', claims' if rd else 'see claims'} reldeg-3, diffeo-5-8)")
    if not d.applies:
        return out + ["", "Guaranteed constants and bounds: none (a hypothesis fails)",
                      *_region_lines(certified, simulated, hurwitz=d.hurwitz),
                      *_practical_lines(practical), "", f"Verdict: {verdict}"]
    out += ["", "Guaranteed constants" + (f" ({INPUT_GAIN_CANCELS}: {d.command_scale:.3g} x the paper's)"
                                          if d.command_scale != 1 else "")]
    out.append(f"  N1 = {_num(d.N1)} (units of theta^2), N2 = {_num(d.N2)} (dimensionless), "
               f"omega1 = {_num(d.omega1, 's')}, omega2 = {_num(d.omega2, 's')}")
    out.append(f"  r = sqrt(N1/N2) = {_num(k['r_m'], 'm')}; alpha*(R) = (N2 - N1/R^2)/omega2 = "
               f"{_num(k['alpha_star_at_2r_per_s'], '1/s')} at R = 2r" if d.N1 > 0 else
               f"  r = 0 m (no disturbance): alpha* = N2/omega2 = {_num(k['alpha_star_at_2r_per_s'], '1/s')}")
    out += ["", "Guaranteed bounds (inside the domain)"]
    out.append(f"  (47) |e1(t)| <= sqrt(V(0)/(sigma delta lambda_min)) exp(-{_num(d.decay_47)}/s * t) "
               f"+ {_num(d.ultimate_e1_47, 'm')} (reference amplitude "
               f"{params.reference.amplitude:g} m)")
    out.append(f"  (49) mean of e1^2 over [0, t] -> at most {_num(d.mean_square_49, 'm^2')} "
               f"(RMS {_num(math.sqrt(d.mean_square_49) if d.mean_square_49 is not None else None, 'm')})")
    out.append(f"  (50) attractor {{V <= omega2 r^2}}, inside ||e_bar|| <= {_num(d.attractor_radius, 'm')} "
               f"({_ball_words(b['ball_r_forward_invariant'], d.N1)})")
    out += _region_lines(certified, simulated)
    out += _practical_lines(practical)
    out += ["", f"Verdict: {verdict}"]
    return out


def _practical_lines(practical: dict) -> list[str]:
    """The Fig. 5 run's stern-plane demand from its trajectory, and a warning above the limit."""
    if not practical or practical.get("fig5_peak_deg") is None:
        return []
    limit = practical["limit_deg"]
    peak = practical["fig5_peak_deg"]
    out = ["", "Practical figures (the Fig. 5 run, no actuator limit)"]
    after = (f"{num(practical['fig5_peak_after_10s_deg'], 2)} deg after 10 s"
             if practical.get("fig5_peak_after_10s_deg") is not None else
             f"the run leaves the domain ({practical.get('fig5_exit')})" if practical.get("fig5_completed") is False
             else "")
    out.append(f"  stern-plane command u(0) = {num(practical['fig5_u0_deg'], 3, against=limit)} deg, "
               f"peak |u| = {num(peak, 3, against=limit)} deg"
               + (f" at t = {num(practical['fig5_peak_time_s'], 3)} s" if practical.get("fig5_peak_time_s") is not None else "")
               + (f", {after}" if after else ""))
    if practical.get("exceeds_limit"):
        out.append(f"  WARNING: the peak demand exceeds the actuator limit +-{num(limit)} deg "
                   f"(simulation.actuator_limit_deg): a real stern plane saturates on this task")
    if practical.get("mc_completed") is not None:
        out.append(f"  within +-{num(limit)} deg: {practical.get('mc_completed_within_limit')} of "
                   f"{practical.get('mc_completed')} completed Monte-Carlo runs")
    if practical.get("level_starts_within_limit_simulated_m") is not None:
        out.append(f"  level starts tracked with |u| <= {num(limit)} deg: simulated "
                   f"{union(practical['level_starts_within_limit_simulated_m'], unit='m')}"
                   + ("" if practical.get("level_starts_within_limit_certified_m") is None else
                      f", certified {union(practical['level_starts_within_limit_certified_m'], unit='m')}"))
    return out


def _region_lines(certified, simulated, hurwitz: bool = True) -> list[str]:
    """The certified and simulated (or linear) level-start sets; with A_pvc not Hurwitz no
    certificate (the linear loop (34b) then diverges from every start off the reference)."""
    out = ["", "Regions (level start x0 = (e1, 0, 0))"]
    ell = certified.get("ellipsoid") or {}
    if certified.get("available") and ell.get("exists"):
        out.append(f"  certified: an exactly re-verified invariant ellipsoid of (34b) keeps |x2| <= "
                   f"{num(ell.get('pitch_extent_deg'), 3)} deg; level starts inside it: "
                   f"{union(certified.get('level_starts_m') or [], unit='m')}"
                   + (f"; certified/simulated length {num(certified.get('certified_over_simulated'), 3)}"
                      if certified.get("certified_over_simulated") is not None else ""))
        for row in certified.get("per_sigma") or ():
            iv = row.get("depth_interval_m")
            out.append(f"    sigma = {row.get('sigma')} s: {union([iv] if iv else [], unit='m')}")
    elif certified.get("available"):
        out.append(f"  certified: none ({certified.get('finding') or certified.get('status')})")
    else:
        out.append("  certified region: not computed in this build")
    if not hurwitz and simulated.get("kind") != "simulated":   # no-small-pitch is not applicable then
        out.append("  linear (34b): no level start (A_pvc is not Hurwitz: the linear loop diverges "
                   "from every start off the reference)")
    elif simulated:
        out.append(f"  {simulated['kind']}: level starts that {simulated['property']}: e1(0) in "
                   f"{_starts_words(simulated)}; {simulated['source']}")
        if simulated.get("accurate") is False:
            out.append("  WARNING: an edge of the simulated set did not pass its accuracy check "
                       "(see sim-global-solvable's evidence)")
    return out


def audit_records(params_path: str | None, simulate: bool = False, progress=None):
    """(params, records) of the claims the summary reads, evaluated once each; from the
    result cache where an entry for these parameters verifies (reproduce.cache), so
    auditing a file again costs only reading it."""
    from claims import Context, some_claims
    from claims._registry import silent
    from reproduce.cache import default_dir
    from reproduce.evaluate import evaluate
    params = load(params_path)
    ctx = Context(params, progress=progress or silent)
    chosen = some_claims(AUDIT_CLAIMS + (SIMULATED_CLAIMS if simulate else ()))
    done = evaluate(chosen, (), ctx, contain=True, store_root=default_dir(), progress=progress)
    return params, done.records, ctx


def fig5_demand(ctx) -> dict:
    """The Fig. 5 run's stern-plane demand (one trajectory: cheap), for the plain audit."""
    from claims.dynamic.sim_global_findings import demand
    return demand(ctx)


def audit(params_path: str | None, simulate: bool = False, as_json: bool = False,
          progress=None) -> tuple[str, int, bool]:
    """(text, exit code, complete): the code 0 when the guarantee applies, 1 when it does
    not; complete unless a claim's exception was contained into its record (an answer
    that may not recur, which reproduce.uptodate does not remember)."""
    params, records, ctx = audit_records(params_path, simulate, progress)
    summary = design_summary(records, params, fig5_demand(ctx))
    text = json.dumps(summary.to_json(), indent=2, allow_nan=False) if as_json else summary.to_text()
    return text, 0 if summary.applies else 1, not any(r.contained for r in records)
