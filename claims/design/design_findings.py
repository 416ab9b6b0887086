"""Findings of the design search on the default spec: the paper's vehicle, a +-20 deg stern
plane, the suite's practice defaults, the true input gain between the ratio (60) implies and
the model's. The stored design and search (claims/design/*.json) are inputs to re-verify:
the certificates (the stored design's, and the widest of each controller in the search: (21)
on (34b), the LQR on the nonlinear (61)) are re-checked in exact arithmetic, the simulations
and the Routh-Hurwitz sets are recomputed; a stored number is only ever quoted as what the
search reported."""
import json
import math
from pathlib import Path

import numpy as np

from analysis.certify.saturated import reverify
from analysis.certify.saturated_linear import reverify_linear
from analysis.design import default_spec, judge, linear_gain
from analysis.design.local import simulated_saturated_starts
from analysis.params import paper
from claims import Inapplicable, Status, Verdict, claim
from claims._format import count, interval, num, start_set

HERE = Path(__file__).parent
VEHICLE = ("physical", "model", "disturbance", "reference", "domain")


def _stored(name):
    return json.loads((HERE / name).read_text())


def _same_vehicle(ctx):
    """The stored design was searched for the paper's vehicle; for another, say so."""
    mine, theirs = ctx.params.to_dict(), paper().to_dict()
    differ = [s for s in VEHICLE if mine[s] != theirs[s]]
    if differ or ctx.params.simulation.actuator_limit_deg != paper().simulation.actuator_limit_deg:
        raise Inapplicable("the stored design search is for the paper's vehicle and limit; "
                           f"these parameters change [{', '.join(differ) or 'simulation'}]: run "
                           "`reproduce design SPEC.toml` with `params` = your file")


def certified(ctx):
    def build():
        d = _stored("certified_design.json")
        params = ctx.params.replace({"controller": {"gains": d["gains"], "sigma": d["sigma"]}})
        region = reverify(d["certificate"], params, d["limit_deg"], tuple(d["gain_ratio"]))
        lo, hi = (region.depth_interval or (-0.1, 0.1))
        span = max(hi - lo, 0.05)
        sim = simulated_saturated_starts(params, d["gain_ratio"], lo - 2 * span, hi + 2 * span,
                                         n=25, t_final=40.0, tol=1e-3)
        return d, params, region, sim
    return ctx.memo("design.certified", build)


@claim(id="design-certified-saturated", equations=["21", "34b", "61"], kind="finding",
       statement="Not a claim of the paper: a design of (21) whose region of convergence is "
                 "certified with the stern-plane limit binding (generalized sector condition), "
                 "for every true input gain in a range and every |d_q| <= its bound, re-verified "
                 "exactly, and compared with the simulated saturated region.",
       printed={"claim_of_paper": False})
def certified_saturated(ctx):
    _same_vehicle(ctx)
    d, params, region, sim = certified(ctx)
    lo_k, hi_k = d["gain_ratio"]
    gains = ", ".join(num(g) for g in d["gains"])
    head = (f"(21) with n = ({gains}), sigma = {num(d['sigma'])}, |u| <= {num(d['limit_deg'])} deg, "
            f"true input gain {num(lo_k)}-{num(hi_k)} x the model's")
    evidence = {"certificate": region.to_json(), "simulated_level_starts": sim.to_json(),
                "assumptions": "magnitude limit only: no rate limit, sampling or noise (the "
                               "design search's Monte Carlo has them); plant = model but the input gain",
                "source": "analysis/certify/saturated.py; stored claims/design/certified_design.json, "
                          "re-verified exactly here",
                "rerun": "reproduce claim design-certified-saturated"}
    if not region.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed=None,
                       finding=f"{head}: the stored certificate does not re-verify: {region.reason}",
                       evidence=evidence)
    ci = region.depth_interval
    inside = ci is not None and all(sim.contains(x) for x in np.linspace(ci[0], ci[1], 5))
    evidence["certified_inside_simulated"] = inside
    status = Status.HOLDS if inside and ci is not None else Status.INCONCLUSIVE
    certified_text = ("no level start" if ci is None else
                      f"level starts e1(0) in {interval(ci[0], ci[1], unit='m')}")
    return Verdict(
        status, recomputed={"certified_interval_m": None if ci is None else list(ci),
                            "simulated": sim.to_json()["intervals"],
                            "limit_binds": region.limit_binds},
        finding=(f"{head}: certified invariant set with the limit "
                 f"{'binding' if region.limit_binds else 'possibly not binding'} containing "
                 f"{certified_text} (exact re-verification passed); simulated, the level starts "
                 f"that track at both ends of the gain range form {start_set(sim)}"
                 + ("" if inside else "; the certified interval is NOT inside the simulated set")),
        evidence=evidence)


def _best(rows, controller):
    """The feasible row with the least tail error, else the row that tracked most often."""
    mine = [r for r in rows if r["controller"] == controller]
    ok = [r for r in mine if r["feasible"]]
    if ok:
        return min(ok, key=lambda r: r["mc_tail_error_m"])
    return max(mine, key=lambda r: r["mc_tracked_fraction"] or 0.0, default=None)


def comparison(ctx):
    def build():
        data = _stored("default_search.json")
        spec = default_spec()
        settings = {**data["settings"], "checks": {"certificate": False, "monte_carlo": True,
                                                   "theorem4": True, "sampled": True}}
        rows = data["rows"]
        out = {"data": data, "settings": settings}
        lqr = _best(rows, "LQR")
        if lqr is not None:
            p = spec.base.replace({"practice": {"lqr_q": [lqr["q[0]"], lqr["q[1]"], lqr["q[2]"]],
                                                "lqr_r": lqr["r"]}})
            out["lqr"] = (lqr, judge(p, "lqr", settings))
        best21 = _best(rows, "(21)")
        if best21 is not None:
            p = spec.base.replace({"controller": {"gains": [best21[f"gains[{i}]"] for i in range(3)],
                                                  "sigma": best21["sigma"]}})
            out["feedback"] = (best21, judge(p, "feedback", settings))
        out["certs"] = {kind: _widest(rows, kind, spec, data["settings"]) for kind in ("LQR", "(21)")}
        c = ctx.params.controller
        out["paper"] = judge(spec.base.replace({"controller": {"gains": list(c.gains), "sigma": c.sigma},
                                                "proof": {"delta": ctx.params.proof.delta}}),
                             "feedback", settings)
        return out
    return ctx.memo("design.comparison", build)


@claim(id="design-default-spec", equations=["21", "61"], kind="finding",
       statement="Not a claim of the paper: on the default design spec (the paper's vehicle, "
                 "+-20 deg stern plane at 40 deg/s, 50 Hz sampling, the practice sensor noise, the "
                 "true input gain anywhere from the ratio (60) implies to the model's), which of "
                 "(21), the paper's own design and the LQR baseline meet the spec; answers the "
                 "introduction's 'the traditional linear control approach cannot resolve' under "
                 "the vehicle's limits.",
       printed={"claim_of_paper": False})
def default_spec_finding(ctx):
    _same_vehicle(ctx)
    c = comparison(ctx)
    rows = c["data"]["rows"]
    n21 = sum(r["controller"] == "(21)" for r in rows)
    f21 = sum(r["controller"] == "(21)" and r["feasible"] for r in rows)
    nl = sum(r["controller"] == "LQR" for r in rows)
    fl = sum(r["controller"] == "LQR" and r["feasible"] for r in rows)
    paper_row = c["paper"]
    lo_k = c["settings"]["gain_ratio"][0]
    parts = [f"the search evaluated {count(n21, 'design')} of (21) and {count(nl, 'LQR weighting')}: {f21} and {fl} "
             f"met the spec (as the search reported, design.csv)"]
    ev = {"stored_search": "claims/design/default_search.json (reproduce design examples/design.toml)",
          "settings": c["settings"], "paper_design": _slim(paper_row)}
    own = ctx.params.controller == paper().controller
    name = "the paper's design" if own else "the design in force"
    gains = ", ".join(num(g) for g in ctx.params.controller.gains)
    lower = paper_row["gain_ratio_lower"]
    if not math.isfinite(lower):
        robust = "is Hurwitz for no input-gain ratio (exact Routh-Hurwitz)"
    elif paper_row["robust_stable"]:
        robust = (f"is Hurwitz over the whole range: for ratios above {num(lower, against=lo_k)} "
                  f"(exact Routh-Hurwitz)")
    else:
        robust = (f"is Hurwitz only for input-gain ratios above {num(lower, against=lo_k)} "
                  f"(exact Routh-Hurwitz), so not down to the spec's lower end {num(lo_k)} (rounded down "
                  f"to cover the ratio (60) implies)")
    parts.append(f"{name} (n = {gains}, sigma = {num(ctx.params.controller.sigma)}) {robust}, and "
                 f"tracks in {num(100 * paper_row['mc_tracked_fraction'])} % of the Monte-Carlo runs")
    agree = True
    if "lqr" in c:
        stored, fresh = _recheck(c["lqr"], ev, "lqr")
        agree &= fresh["feasible"] == stored["feasible"]
        parts.append(f"the {'best' if stored['feasible'] else 'most often tracking'} LQR (Q = diag({num(stored['q[0]'])}, {num(stored['q[1]'])}, "
                     f"{num(stored['q[2]'])}), R = {num(stored['r'])}) recomputed: "
                     f"{'stable' if fresh['robust_stable'] else 'not stable'} over the whole input-gain range, "
                     f"tracks {num(100 * fresh['mc_tracked_fraction'])} % "
                     f"of runs ({_fails(fresh['fails'])}), worst tail |e1| "
                     f"{_tail(fresh['mc_tail_error_m'])}, RMS stern plane "
                     f"{num(fresh['mc_rms_u_deg'], unit='deg')} (same limit, rate limit, ZOH and noise)")
    if "feedback" in c:
        stored, fresh = _recheck(c["feedback"], ev, "best_feedback")
        agree &= fresh["feasible"] == stored["feasible"]
        parts.append(f"the {'best' if stored['feasible'] else 'most often tracking'} (21) design "
                     f"(n = ({', '.join(num(stored[f'gains[{i}]']) for i in range(3))}), "
                     f"sigma = {num(stored['sigma'])}) "
                     f"recomputed tracks {num(100 * fresh['mc_tracked_fraction'])} % of runs"
                     f" ({_fails(fresh['fails'])}); its saturated certificate over the "
                     f"whole range was {stored['cert_status']} in the search")
    text, ok = _certificate_part(c["certs"], ev)
    parts.append(text)
    agree &= ok
    ev["rerun"] = "reproduce claim design-default-spec; the search: reproduce design examples/design.toml"
    return Verdict(Status.HOLDS if agree else Status.INCONCLUSIVE,
                   recomputed={"feedback_feasible": f21, "lqr_feasible": fl,
                               "paper_gain_ratio_lower": paper_row["gain_ratio_lower"]},
                   finding="; ".join(parts) + ("" if agree else
                                              "; a recomputed verdict differs from the stored search"),
                   evidence=ev, figures=("design_pareto",))


def _widest(rows, kind, spec, settings):
    """The stored row of `kind` with the widest verified certificate, its certificate
    re-verified exactly for the design the row names (the LQR's K recomputed from its
    weights), and the count of each certificate status; row and region None if none."""
    mine = [r for r in rows if r["controller"] == kind]
    counts = {}
    for r in mine:
        counts[r["cert_status"]] = counts.get(r["cert_status"], 0) + 1
    certified = [r for r in mine if r["cert_status"] == "verified" and r.get("certificate")]
    if not certified:
        return None, None, counts
    row = max(certified, key=lambda r: r["cert_width_m"])
    limit, ratio = spec.base.simulation.actuator_limit_deg, tuple(settings["gain_ratio"])
    if kind == "LQR":
        p = spec.base.replace({"practice": {"lqr_q": [row[f"q[{i}]"] for i in range(3)],
                                            "lqr_r": row["r"]}})
        region = reverify_linear(row["certificate"], p, list(linear_gain(p, "lqr")[0]), limit, ratio)
    else:
        p = spec.base.replace({"controller": {"gains": [row[f"gains[{i}]"] for i in range(3)],
                                              "sigma": row["sigma"]}})
        region = reverify(row["certificate"], p, limit, ratio)
    return row, region, counts


def _certificate_part(certs: dict, ev: dict) -> tuple[str, bool]:
    """The certificate axis in words: each controller's widest certified level-start
    interval (re-verified here), or how many designs were certified; ok False when a stored
    certificate does not re-verify."""
    words, ok = [], True
    for kind, (row, region, counts) in certs.items():
        total = sum(counts.values())
        tally = ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
        ev[f"certificate_{'lqr' if kind == 'LQR' else 'feedback'}"] = {
            "statuses": counts, "widest": None if region is None else region.to_json()}
        name = "LQR weightings" if kind == "LQR" else "(21) designs"
        if row is None:
            words.append(f"none of the {total} {name} was certified ({tally})")
            continue
        design = (f"Q = diag({num(row['q[0]'])}, {num(row['q[1]'])}, {num(row['q[2]'])}), "
                  f"R = {num(row['r'])}" if kind == "LQR" else
                  f"n = ({', '.join(num(row[f'gains[{i}]']) for i in range(3))}), "
                  f"sigma = {num(row['sigma'])}")
        if not region.verified:
            ok = False
            words.append(f"the widest stored certificate of the {name} ({design}) does not "
                         f"re-verify: {region.reason}")
            continue
        iv = region.depth_interval
        inside = "no level start" if iv is None else f"level starts e1(0) in {interval(iv[0], iv[1], unit='m')}"
        words.append(f"{counts['verified']} of {total} "
                     f"{name} certified, the widest ({design}) containing {inside}")
    return ("on the certificate axis (stern-plane limit binding, the whole gain range, every "
            "|d_q| <= its bound; the widest stored certificate of each controller re-verified "
            "exactly here): " + "; ".join(words) + ". Each certificate is a set the tracking "
            "error never leaves; without disturbance and at the model's gain (21) converges to "
            "the reference inside it, while the LQR, whose reference is the small-angle one, is "
            "only ultimately bounded there; neither covers the rate limit, ZOH or noise (the "
            "Monte Carlo does)"), ok


def _recheck(pair, ev: dict, key: str):
    """(stored, recomputed) rows of one controller, both recorded in ev[key]."""
    stored, fresh = pair
    ev[key] = {"stored": _slim(stored), "recomputed": _slim(fresh)}
    return stored, fresh


def _fails(criteria) -> str:
    """The spec's criteria a design failed, in words ('track' is the tracking criterion)."""
    words = {"track": "every Monte-Carlo run tracks", "robust": "stable over the whole gain range",
             "sampled": "the sample period below the critical one", "theorem4": "Theorem 4 applies"}
    missed = [words.get(c.strip(), c.strip()) for c in criteria.split(",") if c.strip()]
    return f"misses the spec's requirement: {'; '.join(missed)}" if missed else "meets every requirement of the spec"


def _tail(value) -> str:
    """The worst tail error in words: infinite means some run never tracked."""
    if value is None or math.isnan(value):
        return num(None)
    return num(value, unit="m") if math.isfinite(value) else "unbounded (some run never settles)"


def _slim(row):
    """The row as finite JSON (an infinite tail error, 'never tracked', becomes None)."""
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in row.items() if k not in ("certificate",)}
