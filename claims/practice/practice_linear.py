"""The linearised loop (61) + (21): closed-loop character, the input-gain ratio it tolerates,
the paper's controller on the paper's own physics, sensor-noise gain and sampling.
None of these is claimed by the paper (kind = finding)."""
import sympy as sp

from analysis.practice import (character, critical_period, gain_21, gain_margin, noise_gain,
                               physics_coefficients)
from analysis.practice.linear import closed_loop, is_hurwitz
from analysis.practice.noise import GRID_POINTS, noise_transfer
from analysis.practice.sampled import CHECK_MARGIN, REL_TOL
from analysis.symbolic.model import exact
from claims import Status, Verdict, claim
from claims._audit import comparable, whose
from claims import _format as fmt
from claims._format import num
from claims.practice._practice_common import floats, k21, lqr_design, model, stable_loop

# The sensor error at which the noise gain is judged: about the resolution of a pressure
# depth sensor on a vehicle of this class (chosen; the conclusion scales linearly with it).
NOISE_REFERENCE_M = 0.01
TS_MAX = 10.0   # [s] the scan's upper end: far beyond any pole time constant of the loop


def _fmt_poles(values):
    from claims._format import poles
    return poles(values)


def loop_character(ctx):
    return ctx.memo("practice.character", lambda: character(model(ctx), k21(ctx)))


def margin_21(ctx):
    return ctx.memo("practice.margin21", lambda: gain_margin(model(ctx), k21(ctx)))


@claim(id="practice-poles", equations=["61", "21", "11", "14"], kind="finding",
       statement="Not a claim of the paper: the small-angle linearisation of (61) + (21) at the "
                 "parameters' sigma is stable; its poles, damping ratio and bandwidth.",
       printed={"claim_of_paper": False})
def poles(ctx):
    ch = loop_character(ctx)
    acl = closed_loop(model(ctx), k21(ctx))
    stable = is_hurwitz(acl)
    n1, n2, n3 = (exact(g) for g in ctx.params.controller.gains)
    sig = exact(ctx.params.controller.sigma)
    expected = [sp.Integer(1), n3 / sig, n2 / sig**2, n1 / sig**3]
    same = all(sp.simplify(a - b) == 0 for a, b in zip(ch.charpoly, expected))
    return Verdict(
        Status.HOLDS if stable else Status.REFUTED,
        recomputed={"poles": [[z.real, z.imag] for z in ch.poles_float], "damping_ratio": ch.damping,
                    "natural_frequency_rad_s": ch.natural, "bandwidth_rad_s": ch.bandwidth_float},
        finding=(f"poles {_fmt_poles(ch.poles_float)} 1/s (sigma = {ctx.params.controller.sigma:g}): "
                 f"{'stable' if stable else 'not stable'}, least damping ratio {num(ch.damping, 3)} at "
                 f"{num(ch.natural)} rad/s, bandwidth {num(ch.bandwidth_float)} rad/s"),
        evidence={"characteristic_polynomial": [str(c) for c in ch.charpoly],
                  "equals_eig_A_pvc_over_sigma": same,
                  "poles_exact": [str(p) for p in ch.poles],
                  "bandwidth_exact": str(ch.bandwidth),
                  "bandwidth_definition": "smallest omega > 0 with |T(j omega)| = |T(0)|/sqrt(2), "
                                          "T(s) = depth response to an offset in the depth measurement",
                  "routh_hurwitz": "exact minors of the closed-loop characteristic polynomial",
                  "linearisation": "x = 0, y_t = 0; the same K is the linear controller's "
                                   "(same gains on the small-angle model), see practice-baseline-table",
                  "rerun": "reproduce claim practice-poles"})


@claim(id="practice-gain-ratio", equations=["61c", "21"], kind="finding",
       statement="Not a claim of the paper: the linearised loop stays stable when the plant's input "
                 "gain is k times the model's (the controller keeps the model's), for every k in the "
                 "exact Routh-Hurwitz set.",
       printed={"claim_of_paper": False})
def gain_ratio(ctx):
    stable_loop(ctx, "no input-gain ratio is needed to destabilise it (the stable set of k is empty)")
    g = margin_21(ctx)
    nominal = g.contains(1)
    bounded = g.lower > 0 or g.upper != sp.oo
    status = Status.REFUTED if not nominal else Status.CONDITIONAL if bounded else Status.HOLDS
    upper = "oo" if g.upper == sp.oo else f"{float(g.upper):.6g}"
    return Verdict(
        status, recomputed={"lower": float(g.lower), "upper": None if g.upper == sp.oo else float(g.upper)},
        finding=(f"the linearised loop is stable iff k = k_true/k_model lies in ({float(g.lower):.6g}, "
                 f"{upper}) (its exact endpoints in claims.json); an input gain {100 * (1 - float(g.lower)):.3g}% "
                 "below the model's already destabilises it" if nominal else
                 f"the nominal loop (k = 1) is not stable; stable set {fmt.math_set(g.stable)}"),
        evidence={"hurwitz_minors_in_k": [str(m) for m in g.minors],
                  "stable_set_exact": str(g.stable),
                  "why": "with k < 1 the uncancelled part (1 - k) of the open-loop terms x3/a + sin(x2)/b "
                         "(negative damping and an anti-restoring moment) stays in the loop",
                  "rerun": "reproduce claim practice-gain-ratio"})


@claim(id="practice-60-physics-plant", equations=["60c", "61c", "21"], kind="finding",
       statement="Not a claim of the paper: the controller (21) built on (61) as printed stabilises "
                 "the plant that (60)'s own physical values imply (input gain F_q u0^2/m_q).",
       printed={"claim_of_paper": False}, expect="refuted")
def physics_plant(ctx):
    stable_loop(ctx, "the question whether (60)'s physics destabilises it does not arise")
    co, phys = model(ctx), physics_coefficients(ctx.params)
    ratio = sp.nsimplify(phys.k / co.k)
    printed_note = " (as printed in (61c))" if comparable(ctx, ("model.input_gain",)) else ""
    others_same = (phys.c, phys.a, phys.b) == (co.c, co.a, co.b)
    acl = closed_loop(phys, k21(ctx))
    stable = is_hurwitz(acl)
    ch = character(phys, k21(ctx))
    unstable = [z for z in ch.poles_float if z.real >= 0]
    design = lqr_design(ctx)
    lqr_ok = is_hurwitz(closed_loop(phys, design.k_row))
    return Verdict(
        Status.HOLDS if stable else Status.REFUTED,
        recomputed={"ratio": float(ratio), "poles": [[z.real, z.imag] for z in ch.poles_float]},
        finding=(f"{whose(ctx, ('physical',))} (60) values give input gain {num(float(phys.k), 6)} = "
                 f"{num(float(ratio))} x {whose(ctx, ('model.input_gain',))} model input gain "
                 f"{num(float(co.k), 6)}{printed_note}; with it the linearised loop has poles {_fmt_poles(ch.poles_float)} 1/s: "
                 + ("stable" if stable else
                    f"unstable (pole {_fmt_poles(unstable)}), so by Lyapunov's indirect method the "
                    "nonlinear closed loop's equilibrium is unstable too")),
        evidence={"plant_coefficients": {"c": str(phys.c), "a": str(phys.a), "b": str(phys.b),
                                         "k": str(phys.k)},
                  "ratio_exact": str(ratio), "other_coefficients_equal_the_model": others_same,
                  "stable_set_of_k": str(margin_21(ctx).stable),
                  "argument": "at y_t = 0, theta = 0 the origin is an equilibrium of the nonlinear "
                              "closed loop whose Jacobian is this linear closed loop; a pole with "
                              "Re > 0 makes the equilibrium unstable (Lyapunov's indirect method)",
                  "lqr_on_this_plant_stable": lqr_ok,
                  "rerun": "reproduce claim practice-60-physics-plant"})


@claim(id="practice-noise-gain", equations=["21", "61c", "64a"], kind="finding",
       statement="Not a claim of the paper: a depth-measurement error of 1 cm (about a pressure depth "
                 "sensor's resolution) moves the stern-plane command by less than the actuator limit "
                 "(simulation.actuator_limit_deg).",
       printed={"claim_of_paper": False}, expect="refuted")
def noise(ctx):
    stable_loop(ctx, "the transfer from depth noise to the command has no steady state (its peak is unbounded)")
    n = noise_gain(k21(ctx))
    tf = ctx.memo("practice.noise_transfer", lambda: noise_transfer(model(ctx), k21(ctx)))
    per_cm = float(n.depth_deg_per_cm)
    to_deg_cm = float(sp.deg(1)) / 100       # rad/m -> deg/cm
    peak_cm = tf.peak * to_deg_cm
    limit = ctx.params.simulation.actuator_limit_deg
    at, at_peak = per_cm * NOISE_REFERENCE_M * 100, peak_cm * NOISE_REFERENCE_M * 100
    ok = at_peak < limit and tf.verified      # every 1 cm error: a sinusoid at the peak's frequency too
    where = ("at " + num(tf.peak_omega, 4, unit="rad/s") if tf.peak_omega is not None
             else "as omega -> oo (|S| <= 1)")
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED if tf.verified else Status.INCONCLUSIVE,
        recomputed={"deg_per_cm": per_cm, "peak_deg_per_cm": peak_cm, "peak_omega_rad_s": tf.peak_omega,
                    "pitch_deg_per_deg": float(n.pitch_deg_per_deg),
                    "rate_deg_per_deg_per_s": float(n.rate_deg_per_deg_s)},
        finding=(f"the instantaneous (high-frequency) gain from depth error to stern plane is "
                 f"{num(per_cm)} deg/cm (exact: n1/(sigma^3 c k) = {n.depth_rad_per_m} rad/m); the "
                 f"transfer is 0 at DC and peaks at {num(peak_cm, against=per_cm)} deg/cm {where} "
                 f"({num(tf.sensitivity_peak, 3)} x the instantaneous gain); a {100 * NOISE_REFERENCE_M:g} cm "
                 f"error commands {num(at, 3)} deg at once and {num(at_peak, 3)} deg at the peak "
                 f"{'<' if ok else '>='} the +-{num(limit)} deg limit"),
        evidence={"exact_rad_per_m": str(n.depth_rad_per_m), "exact_deg_per_cm": str(n.depth_deg_per_cm),
                  "transfer": {"definition": "|u / n_depth|(j omega) = |K0| |S(j omega)|, S = det(sI - A) / "
                                             "det(sI - A + B K) the loop's sensitivity",
                               "dc_deg_per_cm": tf.dc * to_deg_cm, "instantaneous_deg_per_cm": per_cm,
                               "peak_deg_per_cm": peak_cm, "peak_omega_rad_s": tf.peak_omega,
                               "sensitivity_peak": tf.sensitivity_peak,
                               "method": "exact stationary points of |S|^2 in omega^2 (real-root isolation), "
                                         f"re-checked on a {GRID_POINTS}-point log grid",
                               "grid_max_relative_excess": tf.grid_max_excess, "verified": tf.verified},
                  "pitch_noise_deg_per_deg": str(n.pitch_deg_per_deg),
                  "rate_noise_deg_per_deg_per_s_in_s": str(n.rate_deg_per_deg_s),
                  "derivation": "d u / d x1 of (21) = n1 sigma^-3 / (c k cos x2): the value at level "
                                "pitch; it grows as 1/cos x2 with pitch",
                  "frequency": "u = -K (x + n): the depth error reaches the fin at once with gain |K0| "
                               "(the limit at high frequency); the loop removes it at DC (the depth "
                               "integrator) and amplifies it near the bandwidth (practice-poles)",
                  "reference_error_m": NOISE_REFERENCE_M,
                  "rerun": "reproduce claim practice-noise-gain"})


def critical(ctx, k_row, key):
    return ctx.memo(f"practice.ts.{key}", lambda: critical_period(*floats(model(ctx), k_row),
                                                                   ts_max=TS_MAX))


def ts_curve(ctx):
    """[(sigma, critical Ts)] over practice.sigma_grid for (21)'s linearisation."""
    def build():
        sym = sp.Symbol("sigma", positive=True)
        k_of = gain_21(model(ctx), ctx.params.controller.gains, sym)
        out = []
        for s in ctx.progress(ctx.params.practice.sigma_grid, "critical Ts across sigma"):
            k = k_of.subs(sym, exact(s))
            out.append((s, critical_period(*floats(model(ctx), k), ts_max=TS_MAX)))
        return out
    return ctx.memo("practice.ts_curve", build)


@claim(id="practice-critical-ts", equations=["21", "61", "11"], kind="finding",
       statement="Not a claim of the paper: a zero-order-hold implementation of (21) at period Ts "
                 "keeps the linearised loop stable for every Ts below a critical period, which "
                 "scales with sigma.",
       printed={"claim_of_paper": False})
def critical_ts(ctx, ts_max=TS_MAX):
    stable_loop(ctx, "no sample period keeps it stable (there is no critical period)")
    k = k21(ctx)
    cp = critical(ctx, k, "21") if ts_max == TS_MAX else critical_period(*floats(model(ctx), k),
                                                                          ts_max=ts_max)
    curve = ts_curve(ctx)
    if not cp.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed=None,
                       finding=f"no verified loss of stability for Ts up to {ts_max:g} s "
                               f"(scan of {len(cp.scan)} periods; re-check below/above: "
                               f"{cp.radius_below}, {cp.radius_above})",
                       evidence={"scan_max_radius": max(r for _, r in cp.scan)})
    ratios = [c.ts / s for s, c in curve if c.verified] or [cp.ts / ctx.params.controller.sigma]
    sigma = ctx.params.controller.sigma
    return Verdict(
        Status.CONDITIONAL,
        recomputed={"critical_ts_s": cp.ts, "curve": [[s, c.ts] for s, c in curve]},
        finding=(f"the sampled loop is stable only for Ts < {cp.ts:.4g} s at sigma = {sigma:g} "
                 f"(spectral radius {cp.radius_below:.6f} at -{CHECK_MARGIN:g}, {cp.radius_above:.6f} "
                 f"at +{CHECK_MARGIN:g}); across sigma in [{min(s for s, _ in curve):g}, "
                 f"{max(s for s, _ in curve):g}] the critical Ts is {min(ratios):.3g}-{max(ratios):.3g} "
                 "x sigma"),
        evidence={"bracket_s": list(cp.bracket), "tolerance": f"bisection to {REL_TOL:g} relative; "
                  "reason in analysis/practice/sampled.py",
                  "recheck": {"radius_below": cp.radius_below, "radius_above": cp.radius_above},
                  "discretisation": "exact ZOH (scipy.signal.cont2discrete, matrix exponential) of the "
                                    "small-angle plant, u[n] = -K x[n]",
                  "curve": [{"sigma": s, "critical_ts_s": c.ts, "verified": c.verified} for s, c in curve],
                  "rerun": "reproduce claim practice-critical-ts"},
        figures=("practice_ts_sigma",))
