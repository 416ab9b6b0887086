"""The design summary: what Theorem 4 guarantees for one parameter set, on one screen.

`design_summary(records, params)` reads Theorem 4's hypotheses, constants and bounds
from analysis.symbolic.design and the run's records (the certified region from
`region-certified`, the simulated one from `sim-global-solvable` or, without the
simulations, the linear threshold of `no-small-pitch`, the actuator demand from
`finding-actuator-limit`); it types in no number. `audit(path)` evaluates only the
claims the summary reads (AUDIT_CLAIMS, a few seconds; SIMULATED_CLAIMS add the
Monte Carlo when asked).
"""
from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field
from typing import Any

from analysis.params import Params, load
from analysis.symbolic.design import Design, theorem4_design

AUDIT_CLAIMS = ("hurwitz-62", "lambda-16", "n2-22a", "sigma-example", "reldeg-3", "diffeo-5-8",
                "rate-23d", "proof-50-51", "no-small-pitch", "region-certified")
SIMULATED_CLAIMS = ("sim-global-solvable", "finding-actuator-limit", "sim-fig5-tracking")


def _num(value, unit: str = "", digits: int = 4) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float) and not math.isfinite(value):
        return "n/a"
    return f"{value:.{digits}g}{' ' + unit if unit else ''}"


def _interval(pair, unit: str) -> str:
    return "n/a" if not pair else f"[{pair[0]:.3g}, {pair[1]:.3g}]" + (f" {unit}" if unit else "")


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


def _certified(rec) -> dict:
    if rec is None:
        return {"available": False}
    ev = rec.evidence
    return {"available": True, "status": rec.status.value,
            "depth_interval_m": ev.get("depth_interval_m"),
            "pitch_extent_deg": ev.get("pitch_extent_deg"),
            "simulated_depth_interval_m": ev.get("simulated_depth_interval_m"),
            "certified_over_simulated": ev.get("certified_over_simulated"),
            "certificate": ev.get("certificate"), "per_sigma": ev.get("per_sigma"),
            "finding": ev.get("finding")}


def _simulated(by_id) -> dict:
    sim = by_id.get("sim-global-solvable")
    if sim is not None and isinstance(sim.recomputed, dict) and "depth_error_limits_m" in sim.recomputed:
        return {"depth_interval_m": sim.recomputed["depth_error_limits_m"],
                "source": "sim-global-solvable: level starts x0 = (e1, 0, 0), 30 s, paper's d_q"}
    lin = by_id.get("no-small-pitch")
    if lin is not None and isinstance(lin.recomputed, dict):
        value = lin.recomputed.get("depth_offset_threshold_m")
        return {"depth_upper_m": value,
                "source": "no-small-pitch: exact linear (34b), theta = 0, level start "
                          "(upper limit only; --simulate for the simulated interval)"}
    return {}


def _practical(by_id) -> dict:
    act = by_id.get("finding-actuator-limit")
    if act is None or not isinstance(act.recomputed, dict):
        return {}
    rc = act.recomputed
    return {"fig5_peak_deg": rc.get("fig5_peak_deg"),
            "fig5_peak_after_10s_deg": rc.get("fig5_peak_after_10s_deg"),
            "mc_completed_within_limit": rc.get("mc_completed_within_limit"),
            "mc_completed": rc.get("mc_completed"),
            "condition": act.evidence.get("condition")}


def _verdict(d: Design, certified: dict, simulated: dict) -> str:
    if not d.applies:
        return "the guarantee does NOT apply: " + "; ".join(
            f"{h.label} fails ({h.detail})" for h in d.failing())
    where = (f"certified for level-start depth errors in {_interval(certified['depth_interval_m'], 'm')}"
             if certified.get("available") and certified.get("depth_interval_m") else
             f"simulated for level-start depth errors in {_interval(simulated['depth_interval_m'], 'm')}"
             if simulated.get("depth_interval_m") else
             f"the linear loop stays there from level-start depth errors below "
             f"{_num(simulated.get('depth_upper_m'), 'm', 3)}" if simulated.get("depth_upper_m") else
             "region not computed")
    return (f"the guarantee applies while |x2| < {math.degrees(d.pitch_domain):.0f} deg (not globally): "
            f"|e1| -> at most {_num(d.ultimate_e1_47, 'm', 3)}; {where}")


@functools.lru_cache(maxsize=4)
def _design(params: Params) -> Design:
    """theorem4_design, once per parameter set (the report's pages both print the summary)."""
    return theorem4_design(params)


def design_summary(records, params: Params) -> DesignSummary:
    """The one-screen summary for `params` from the run's `records` (Records)."""
    d = _design(params)
    by_id = _records_by_id(records)
    certified = _certified(by_id.get("region-certified"))
    simulated = _simulated(by_id)
    practical = _practical(by_id)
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
              "attractor_50_radius_m": d.attractor_radius}
    regions = {"certified": certified, "simulated": simulated}
    verdict = _verdict(d, certified, simulated)
    lines = _lines(params, d, constants, bounds, certified, simulated, practical, verdict, by_id)
    return DesignSummary(d.applies, verdict, hyps, constants, bounds, regions, practical, tuple(lines))


def _lines(params, d: Design, k, b, certified, simulated, practical, verdict, by_id) -> list[str]:
    c = params.controller
    out = [f"Theorem 4 for gains n = {list(c.gains)}, sigma = {c.sigma:g} s, delta = "
           f"{d.delta:.4g} ({d.delta_rule}), sup|theta| = {d.disturbance_bound:g}",
           "", "Hypotheses (margin > 0: holds)"]
    for h in d.hypotheses():
        out.append(f"  [{'ok' if h.holds else 'FAIL'}] {h.label}: margin {_num(h.margin)}; {h.detail}")
    if k["sigma_max_best_delta"] is not None and d.p_positive_definite:
        out.append(f"       N2 > 0 for sigma < {_num(k['sigma_max_at_delta'], 's')} at this delta, "
                   f"< {_num(k['sigma_max_best_delta'], 's')} with the best delta; for delta in "
                   f"{_interval(k['delta_interval_N2_positive'], '')} at this sigma")
    rd = by_id.get("reldeg-3")
    out.append(f"  [local] (3) relative degree {d.relative_degree} and (5) the diffeomorphism hold "
               f"only on |x2| < {_num(k['pitch_domain_deg'], 'deg', 3)} (u_d = 0 beyond; "
               f"globally: {rd.status.value if rd else 'refuted'}, claims reldeg-3, diffeo-5-8)")
    if not d.applies:
        return out + ["", "Guaranteed constants and bounds: none (a hypothesis fails)",
                      *_region_lines(certified, simulated, hurwitz=d.hurwitz), "",
                      f"Verdict: {verdict}"]
    out += ["", "Guaranteed constants"]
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
               "(B_r itself is not invariant)")
    out += _region_lines(certified, simulated)
    if practical:
        out += ["", "Practical figures"]
        out.append(f"  peak stern-plane demand on the Fig. 5 run {_num(practical['fig5_peak_deg'], 'deg', 3)}, "
                   f"{_num(practical['fig5_peak_after_10s_deg'], 'deg', 2)} after 10 s; within "
                   f"+-{params.simulation.actuator_limit_deg:g} deg: "
                   f"{practical.get('mc_completed_within_limit', 'n/a')} of "
                   f"{practical.get('mc_completed', 'n/a')} completed Monte-Carlo runs")
    out += ["", f"Verdict: {verdict}"]
    return out


def _region_lines(certified, simulated, hurwitz: bool = True) -> list[str]:
    """The certified and simulated level-start regions; with A_pvc not Hurwitz no linear
    threshold (the linear loop (34b) then diverges from every start)."""
    out = ["", "Regions (level start x0 = (e1, 0, 0))"]
    if certified.get("available") and not certified.get("depth_interval_m"):
        out.append(f"  certified: none ({certified.get('finding') or certified.get('status')})")
    elif certified.get("available"):
        out.append(f"  certified: e1(0) in {_interval(certified['depth_interval_m'], 'm')}, pitch extent "
                   f"{_num(certified.get('pitch_extent_deg'), 'deg', 3)}; certificate "
                   f"{certified.get('certificate')}; certified/simulated "
                   f"{_num(certified.get('certified_over_simulated'), '', 3)}")
        for row in certified.get("per_sigma") or ():
            out.append(f"    sigma = {row.get('sigma')} s: {_interval(row.get('depth_interval_m'), 'm')}")
    else:
        out.append("  certified region: not computed in this build")
    if simulated.get("depth_interval_m"):
        out.append(f"  simulated: e1(0) in {_interval(simulated['depth_interval_m'], 'm')} ({simulated['source']})")
    elif simulated and not hurwitz:
        out.append("  linear (34b): no threshold (A_pvc is not Hurwitz: the linear loop diverges "
                   "from every start off the reference)")
    elif simulated:
        out.append(f"  linear (34b): e1(0) below {_num(simulated.get('depth_upper_m'), 'm', 3)} ({simulated['source']})")
    return out


def audit_records(params_path: str | None, simulate: bool = False, progress=None):
    """(params, records) of the claims the summary reads, evaluated once each; from the
    result cache where an entry for these parameters verifies (reproduce.cache), so
    auditing a file again costs only reading it."""
    from claims import Context, all_claims
    from claims._registry import silent
    from reproduce.cache import default_dir
    from reproduce.evaluate import evaluate
    params = load(params_path)
    ctx = Context(params, progress=progress or silent)
    wanted = set(AUDIT_CLAIMS) | (set(SIMULATED_CLAIMS) if simulate else set())
    chosen = [c for c in all_claims() if c.id in wanted]
    done = evaluate(chosen, (), ctx, contain=True, store_root=default_dir(), progress=progress)
    return params, done.records


def audit(params_path: str | None, simulate: bool = False, as_json: bool = False,
          progress=None) -> tuple[str, int]:
    """(text, exit code): 0 when the guarantee applies, 1 when it does not."""
    params, records = audit_records(params_path, simulate, progress)
    summary = design_summary(records, params)
    text = json.dumps(summary.to_json(), indent=2, allow_nan=False) if as_json else summary.to_text()
    return text, 0 if summary.applies else 1
