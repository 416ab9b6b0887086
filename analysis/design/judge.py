"""One candidate design judged by the suite's own machinery, into one tidy row.

For (21) ("feedback": sigma, n1..n3, delta) and for the LQR baseline ("lqr": weights on
the linearisation, analysis.practice.lqr), with the vehicle's limits in the Params:
- Theorem 4's hypotheses with margins (analysis.symbolic.design; (21) only);
- robust stability of the linearised loop over the whole input-gain range: the exact
  Routh-Hurwitz set in the ratio (analysis.practice.gain_margin), the range inside it;
- the critical zero-order-hold period (analysis.practice.critical_period) at both ends of
  the gain range, against the spec's sample period;
- the noise-to-command transfer: the instantaneous gain from sensor noise to the command
  (analysis.practice.noise_gain), as the RMS command the spec's noise std drives [deg];
- the certified region with the limit binding, by the generalized sector condition, robust
  over the gain range: for (21) on its error dynamics (34b) (analysis.certify.saturated), for
  the LQR as the linear law u = u_ref - K x~ on the nonlinear plant (61)
  (analysis.certify.saturated_linear); both re-verified exactly, both with `cert_interval`
  the level starts' depth errors inside the set;
- a Monte Carlo of the saturated, rate-limited, sampled, noisy loop over the spec's level
  starts x both ends of the gain range x the disturbance and its sign (the batch kernel for
  (21); analysis.practice.baseline_sim for the LQR, with the same limit, rate limit, ZOH and
  noise draws; its rate limiter holds the angle over a step where the kernel ramps it).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
import sympy as sp

from analysis.certify.saturated import saturated_region
from analysis.certify.saturated_linear import linear_saturated_region
from analysis.params import Params
from analysis.practice import (critical_period, gain_21, gain_margin, lqr, model_coefficients,
                               noise_gain, plant)
from analysis.practice import baseline_sim as BS
from analysis.practice import scenarios as PS
from analysis.simulation import core as S
from analysis.simulation.disturbances import sinusoids
from analysis.symbolic.design import theorem4_design

DT = 0.01            # RK4 step of the Monte Carlo [s] (the practice table's step)
TS_MAX = 10.0        # critical-period scan ceiling [s] (the spec's periods are <= 10 s)


def linear_gain(params: Params, controller: str):
    """(K as sympy (1, 3), the LqrDesign or None): u = -K x on the model's linearisation."""
    co = model_coefficients(params)
    if controller == "lqr":
        d = lqr(co, params.practice.lqr_q, params.practice.lqr_r)
        return d.k_row, d
    return gain_21(co, params.controller.gains, params.controller.sigma), None


def _robust(co, k_row, ratio) -> dict[str, Any]:
    gm = gain_margin(co, k_row)
    lo, hi = (sp.nsimplify(v) for v in ratio)
    inside = bool(gm.stable.is_superset(sp.Interval(lo, hi)))
    lower = float(gm.lower) if gm.stable != sp.S.EmptySet else math.inf
    upper = float(gm.upper) if gm.upper != sp.oo else math.inf
    # margin: how far the range may widen (both ends) and stay inside the stable set
    margin = min(ratio[0] / lower if lower > 0 else math.inf,
                 upper / ratio[1]) if inside else 0.0
    return {"gain_ratio_lower": lower, "gain_ratio_upper": upper, "robust_stable": inside,
            "gain_margin_factor": margin}


def _sampled(co, k_row, ratio, period) -> dict[str, Any]:
    k = np.array(k_row.evalf(), dtype=float)
    worst, verified = math.inf, True
    for kp in sorted(set(ratio)):
        a, b = plant(co.scaled(k=sp.nsimplify(kp)))
        cp_ = critical_period(np.array(a.evalf(), float), np.array(b.evalf(), float), k, ts_max=TS_MAX)
        if cp_.ts is not None:
            worst = min(worst, cp_.ts)
            verified &= cp_.verified
        elif cp_.scan and cp_.scan[0][1] >= 1.0:
            worst, verified = 0.0, True   # unstable already at the shortest period
    return {"critical_ts_s": worst, "critical_ts_verified": verified,
            "ts_margin": worst / period if period > 0 else math.inf}


def _noise(k_row, std) -> dict[str, Any]:
    g = noise_gain(k_row)
    per = [float(g.depth_rad_per_m), float(g.pitch_deg_per_deg), float(g.rate_deg_per_deg_s)]
    rms = math.sqrt(sum((gi * si) ** 2 for gi, si in zip(per, std)))
    return {"noise_command_deg": math.degrees(rms), "noise_deg_per_cm": float(g.depth_deg_per_cm)}


def _theorem4(params: Params) -> dict[str, Any]:
    d = theorem4_design(params)
    h = {x.name: x for x in d.hypotheses()}
    return {"theorem4_applies": d.applies, "hurwitz_margin": h["hurwitz"].margin,
            "lam_min": d.lam_min, "N2": d.N2}


def _certificate(params: Params, ratio, controller: str = "feedback", k_row=None) -> dict[str, Any]:
    limit = params.simulation.actuator_limit_deg
    r = (saturated_region(params, limit, tuple(ratio)) if controller == "feedback" else
         linear_saturated_region(params, list(k_row), limit, tuple(ratio)))
    return {"cert_status": r.status, "cert_width_m": r.width,
            "cert_interval": None if r.depth_interval is None else list(r.depth_interval),
            "cert_limit_binds": r.limit_binds, "cert_reason": r.reason,
            "certificate": r.to_json() if r.verified else None}


def mc_batch(params: Params, settings: dict) -> tuple[S.Batch, np.ndarray]:
    """The Monte-Carlo scenario: level starts x gain-ratio ends x disturbance sign, with the
    limit, rate limit, ZOH at the sensor period and sensor noise; and each run's ratio."""
    lo, hi = settings["depth_errors"]
    depths = np.linspace(lo, hi, settings["count"])
    ratios = sorted(set(settings["gain_ratio"]))
    rows = [(d, kp, sgn) for d in depths for kp in ratios for sgn in (1.0, -1.0)]
    x0 = np.array([[d, 0.0, 0.0] for d, _, _ in rows])
    m = params.model
    plant_rows = np.array([[m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain * kp]
                           for _, kp, _ in rows])
    dist = params.disturbance
    disturbance = sinusoids(np.array([[sgn * dist.amplitude] for *_, sgn in rows]),
                            np.full((len(rows), 1), dist.frequency))
    t_final = float(settings["t_final"])
    pr = params.practice
    b = S.batch(params, x0=x0, plant=plant_rows, disturbance=disturbance, t_final=t_final, dt=DT,
                t_tail=t_final / 2, save_every=int(round(t_final / DT)),
                actuator_limit=math.radians(params.simulation.actuator_limit_deg),
                actuator_rate=math.radians(pr.rate_limit_deg_s), sample_period=pr.sensor_period,
                noise_std=pr.noise_std, noise_seed=int(params.simulation.mc_seed))
    return b, np.array([kp for _, kp, _ in rows])


def _monte_carlo(params: Params, controller: str, k_row, settings: dict) -> dict[str, Any]:
    b, _ = mc_batch(params, settings)
    tol = settings["track_tol"]
    if controller == "lqr":
        run = BS.simulate(b, BS.linear_law(np.array(k_row.evalf(), dtype=float), b.model))
        ok, tail, peak = run.tracks(tol), run.tail_max_abs_e1, run.max_abs_u_applied
        rms = run.steady_rms
    else:
        tr = S.simulate(b)
        ok, tail = PS.tracked(tr, tol), tr.monitor("tail_max_abs_e1")
        rms, peak = PS.steady_rms(tr), tr.monitor("max_abs_u_applied")
    tail = np.where(ok, tail, np.inf)
    return {"mc_runs": int(b.size), "mc_tracked_fraction": float(np.mean(ok)),
            "mc_tail_error_m": float(np.max(tail)) if ok.all() else math.inf,
            "mc_rms_u_deg": float(np.degrees(np.max(np.where(np.isfinite(rms), rms, np.inf)))),
            "mc_peak_u_deg": float(np.degrees(np.max(peak))),
            "mc_rate_limit_modelled": True}


def judge(params: Params, controller: str, settings: dict) -> dict[str, Any]:
    """The row of one candidate (see the module docstring); settings = DesignSpec.settings()."""
    co = model_coefficients(params)
    k_row, design = linear_gain(params, controller)
    ratio = tuple(settings["gain_ratio"])
    row: dict[str, Any] = {"controller": "(21)" if controller == "feedback" else "LQR",
                           "K": [float(v) for v in k_row]}
    if design is not None:
        row["lqr_certified"] = design.certified
    row.update(_robust(co, k_row, ratio))
    checks = settings["checks"]
    row.update(_sampled(co, k_row, ratio, params.practice.sensor_period) if checks["sampled"] else
               {"critical_ts_s": None, "critical_ts_verified": False, "ts_margin": math.inf})
    row.update(_noise(k_row, params.practice.noise_std))
    row.update(_theorem4(params) if controller == "feedback" and checks["theorem4"] else
               {"theorem4_applies": None, "hurwitz_margin": None, "lam_min": None, "N2": None})
    if checks["certificate"]:
        row.update(_certificate(params, ratio, controller, k_row))
    else:
        row.update({"cert_status": "not computed",
                    "cert_width_m": 0.0, "cert_interval": None, "cert_limit_binds": None,
                    "cert_reason": "", "certificate": None})
    if checks["monte_carlo"]:
        row.update(_monte_carlo(params, controller, k_row, settings))
    row["robust_margin"] = min(row["gain_margin_factor"], row["ts_margin"])
    row.update(feasibility(row, settings["requirements"]))
    return row


def feasibility(row: dict, requirements: dict) -> dict[str, Any]:
    """Which requirements the row meets; feasible when every required one does."""
    tests = {"robust": row["robust_stable"],
             "sampled": row["critical_ts_verified"] and row["ts_margin"] > 1.0,
             "track": row.get("mc_tracked_fraction") == 1.0,
             "theorem4": bool(row.get("theorem4_applies"))}
    failed = [k for k, on in requirements.items() if on and not tests[k]]
    return {"feasible": not failed, "fails": ", ".join(failed)}
