"""Section 3's claims in words: no small-pitch assumption, and Theorem 4's
conditions "can be verified to be satisfied" for the vehicle."""
import numpy as np

from analysis.symbolic.linear_response import first_exit, linear_interval
from analysis.symbolic.lyapunov import companion, hurwitz_minors
from analysis.symbolic.model import exact
from claims import Status, Verdict, claim, get, run
from claims._audit import require
from claims._format import point
from claims.proof.eq22_constants import constants


def _linear(ctx):
    p = ctx.params
    a = np.array(companion(list(p.controller.gains)).evalf(), dtype=float)
    return a, p.controller.sigma, p.reference.amplitude, p.reference.frequency, p.model.depth_coef


def _exit(ctx, z0):
    a, sigma, amp, freq, c = _linear(ctx)
    e0 = np.array([z0, -amp * freq, 0.0])  # X0 = (z0, 0, 0): level, no pitch rate, at t = 0
    return first_exit(a, sigma, e0, amp, freq, abs(c))


@claim(id="global-thm4-vehicle", equations=["3", "5", "62", "22a", "21"],
       statement="The conditions of Theorem 4 can be verified for the vehicle, so the tracking problem "
                 "is globally solvable by (21).",
       printed="It can be verified that the related conditions of Theorem 4 are satisfied", expect="refuted")
def conditions(ctx):
    k = constants(ctx)
    c = ctx.params.model.depth_coef
    hurwitz = all(m > 0 for m in hurwitz_minors([exact(n) for n in ctx.params.controller.gains]))
    rd = run(get("reldeg-3"), ctx).status
    dif = run(get("diffeo-5-8"), ctx).status
    z0 = 1.0
    exit_ = _exit(ctx, z0)
    checks = {"(3) relative degree for all X": rd.passes, "(5) global diffeomorphism": dif.passes,
              "(14) A_pvc Hurwitz": hurwitz, "(22a) N2 > 0": k.N2 > 0,
              "(17), (23a)-(23c)": "vacuous: n = r, no zero dynamics"}
    failed = [name for name, ok in checks.items() if ok is False]
    counter = exit_.time is not None
    status = Status.HOLDS if not failed and not counter else Status.REFUTED
    return Verdict(
        status, recomputed=checks,
        finding=(f"fails {', '.join(failed)}; counterexample: from X0 = {point([z0, 0, 0])} the closed loop "
                 f"(34b) demands a depth rate |xi2| = |z'| of {exit_.peak_xi2:.3g} m/s > u0 = "
                 f"{abs(ctx.params.model.depth_coef)} at t = {exit_.peak_time:.3g} s (first reaches u0 at "
                 f"t = {exit_.time:.3g} s), so x2 reaches +-pi/2 and u is undefined before then"
                 if counter else f"fails {', '.join(failed)}") if status is Status.REFUTED else
                "all conditions hold",
        evidence={"counterexample": {"X0": [z0, 0.0, 0.0], "t0": 0.0, "theta": 0.0,
                                     "first_time_xi2_reaches_u0": exit_.time,
                                     "peak_demanded_depth_rate": exit_.peak_xi2,
                                     "rerun": "reproduce claim global-thm4-vehicle"},
                  "argument": "while u_d != 0 the closed loop is exactly the linear (34b) (claim errdyn-34b); "
                              f"xi2 = {-c:g} sin x2 cannot exceed {abs(c):g} (claim diffeo-5-8); theta = 0 is an "
                              "admissible bounded disturbance",
                  "tolerance": "grid dt = 1e-3 s; the linear solution's rounding error is ~1e-13, "
                               "far below the margin to u0"})


@claim(id="no-small-pitch", equations=["58", "61", "64b"],
       statement="The design needs no small-pitch assumption: the diving dynamics are handled without "
                 "restricting the pitch angle.",
       printed="without restricting constraint on the small pitch angle")
def pitch(ctx):
    require(ctx, "hurwitz", also="the loop (34b) is not asymptotically stable and level starts leave the "
                                 "pitch domain from every nonzero depth error")
    from claims._format import num, start_set
    from claims.dynamic._sim_common import linear_starts
    a, sigma, amp, freq, c = _linear(ctx)
    starts = linear_starts(ctx)
    closed = linear_interval(a, sigma, amp, freq, abs(c))
    whole = len(starts.intervals) == 1 and starts.open_lo and starts.open_hi
    around = starts.interval_around(0.0)
    # the scan must reproduce the closed-form intersection (one interval, convex in z0)
    agree = (closed is None and starts.empty) or (
        closed is not None and len(starts.intervals) == 1
        and all(abs(x - y) <= starts.resolution for x, y in zip(
            (max(closed[0], starts.lo), min(closed[1], starts.hi)), starts.intervals[0])))
    text = start_set(starts)
    finding = ("the model keeps sin x2 and cos x2 unlinearised, but (21) divides by cos x2: pitch must "
               "stay inside (-90, 90) degrees, and from a level start the linear loop (34b) keeps it "
               f"there only for initial depth errors in {text} (sigma = {num(sigma)}"
               + ("; e1(0) = 0 itself is not in it: the reference's initial rate "
                  f"{num(amp * freq)} m/s already demands a pitch past 90 deg" if not starts.contains(0.0) else "")
               + ")" if not whole else
               "the model keeps sin x2 and cos x2, but (21) is singular at |x2| = pi/2; every level "
               f"start of the scan {text} stays inside it in the linear loop")
    return Verdict(
        Status.CONDITIONAL if agree else Status.INCONCLUSIVE,
        recomputed={"pitch_domain": "|x2| < pi/2",
                    "depth_offset_threshold_m": None if around is None or starts.open_hi else around[1],
                    "level_starts_linear_m": [list(iv) for iv in starts.intervals],
                    "closed_form_interval_m": None if closed is None else list(closed)},
        finding=finding if agree else f"the scan {text} and the closed form {closed} disagree",
        evidence={"domain": f"|x2| < pi/2 (u_d = {-ctx.params.model.depth_coef * ctx.params.model.input_gain:.5g} cos x2 != 0)",
                  "level_starts": starts.to_json(),
                  "depth_offset_threshold_m": "the upper edge of the component containing 0 "
                                              "(none when 0 is not in the set)",
                  "threshold_method": "linear closed loop (34b), theta = 0, from X0 = (z0, 0, 0): "
                                      "the z0 with |xi2(t; z0)| < |c| on a 1e-3 s grid on [0, 30] s, "
                                      "by analysis.startset.start_set (scan and bisection); xi2 is "
                                      "affine in z0, so the set is one interval, also found in "
                                      "closed form (closed_form_interval_m) as a check",
                  "threshold_depends_on": "sigma, gains, reference; try --params with larger sigma"})
