"""(56): the composite controller u_feedback + u_fuzzy after t1, against (21) alone."""
import numpy as np

from analysis.fuzzy import composite as C
from analysis.fuzzy.sweep import SweepSpec, comparison_states, depth_starts, run_sweep, scaled_fuzzy
from analysis.params import paper
from analysis.symbolic.constants import vehicle_constants
from analysis.fuzzy.inference import FuzzyParams, fuzzy_params
from claims import Inapplicable, Status, Verdict, claim
from claims._audit import disturbance_text, paper_inputs, require
from claims._format import num

RERUN = "reproduce claim {}"
_D = FuzzyParams()
CHOICES = (f"fuzzy scalings are not in the paper (Figure 2 is lost): FuzzyParams defaults "
           f"e_range {num(_D.e_range)} m (about r), edot_range {num(_D.edot_range)} m/s (e_range / sigma), "
           f"u_range {num(_D.u_range)}, sign {_D.sign:+d} (as printed in (56)); the sweep multiplies "
           "them (SweepSpec); initial states: params.simulation.initial_state and "
           "analysis.fuzzy.sweep.EXTRA_STATES; under other sigma or r both the default universes "
           "and EXTRA_STATES are rescaled (analysis.fuzzy.sweep.scaled_fuzzy, comparison_states)")


def radius(ctx) -> float:
    return ctx.memo("constants", lambda: vehicle_constants(ctx.params)).r


def table(ctx) -> C.NormalisedMap:
    return ctx.memo("fuzzy.table", C.tabulate)


def _reference_radius(ctx) -> float:
    return ctx.memo("fuzzy.reference_radius", lambda: vehicle_constants(paper()).r)


def base_fuzzy(ctx) -> FuzzyParams:
    """The fuzzy universes: the user's [fuzzy] section as given, else the defaults rescaled
    for these parameters' sigma and r (identical on the paper's parameters)."""
    fp = fuzzy_params(ctx.params)
    if not paper_inputs(ctx.params, ("fuzzy",)):
        return fp
    return scaled_fuzzy(fp, ctx.params.controller.sigma, radius(ctx), _reference_radius(ctx))


def states(ctx):
    return comparison_states(ctx.params, radius(ctx), _reference_radius(ctx))


def _applicable(ctx):
    require(ctx)
    if radius(ctx) == 0:
        raise Inapplicable("no disturbance: r = 0, B_r is the origin, which the error does not "
                           "touch in finite time, so (56)'s fuzzy term never switches on",
                           hypotheses=[{"name": "disturbance", "hypothesis": "sup|theta| > 0",
                                        "margin": 0.0, "detail": "r = sqrt(N1/N2) = 0"}])


def sweep(ctx, spec: SweepSpec | None = None, base: FuzzyParams | None = None):
    _applicable(ctx)
    if spec is not None or base is not None:
        return run_sweep(ctx.params, radius(ctx), spec, base or base_fuzzy(ctx),
                         table(ctx), states=states(ctx))
    return ctx.memo("fuzzy.sweep", lambda: run_sweep(
        ctx.params, radius(ctx), SweepSpec(), base_fuzzy(ctx), table(ctx), states=states(ctx)))


def _incomparable(ctx, res) -> str:
    """Why the comparison says nothing here: (21) alone leaves the domain from a chosen state."""
    left = res.states[~(res.baseline.completed & res.baseline_still.completed)]
    if not len(left):
        return ""
    return (f"not comparable: (21) alone leaves the controller's domain from {len(left)} of "
            f"{len(res.states)} comparison states ({left.round(4).tolist()}), which were chosen "
            f"for the paper's sigma and rescaled for sigma = {ctx.params.controller.sigma}")


def _sign_note(ctx) -> str:
    """How Table 1's servo sign (e > 0 -> u < 0) meets the sign of u_d = -c k cos x2 for the
    model in force."""
    m = ctx.params.model
    ud = -m.depth_coef * m.input_gain
    lowers, raises = ("lowers", "raises") if ud < 0 else ("raises", "lowers")
    return (f"L_g L_f^2 h = {ud:.5g} cos x2 {'<' if ud < 0 else '>'} 0 while Table 1 has the servo sign "
            f"(e > 0 -> u < 0): with sign +1 the fuzzy term {lowers} the loop's gains on e1 and e1', "
            f"with sign -1 it {raises} them")


def _config(fp: FuzzyParams) -> dict:
    return {"sign": fp.sign, "u_range": fp.u_range, "e_range": fp.e_range,
            "edot_range": fp.edot_range}


def default_index(res, base: FuzzyParams) -> int | None:
    return next((i for i, fp in enumerate(res.configs) if fp == base), None)


@claim(id="fuzzy-56-ball", equations=["56", "51"],
       statement="Once the tracking error touches B_r at t1, the composite controller (56) keeps "
                 "it in B_r (Theorem 4's proof covers u_feedback alone), without repeated "
                 "crossings of the ball's boundary.",
       printed={"switch": "u_s(t - t1), t1 = first time the error touches B_r",
                "radius": "r = sqrt(N1/N2)"})
def ball(ctx, spec: SweepSpec | None = None, base: FuzzyParams | None = None):
    res = sweep(ctx, spec, base)
    r = radius(ctx)
    base = base or base_fuzzy(ctx)
    i = default_index(res, base)
    exits, done = res.exits(), res.completed()
    fail = [k for k in range(len(res.configs)) if exits[k] or not done[k]]
    base_exits = int(res.baseline.exits.sum() + res.baseline_still.exits.sum())
    base_done = bool(res.baseline.completed.all() and res.baseline_still.completed.all())
    traj = C.simulate(ctx.params, base, res.states, r, table=table(ctx), t_final=res.spec.t_final,
                      dt=res.spec.dt)
    jump = C.switch_jump(traj, base)
    examples = [{**_config(res.configs[k]), "exits_of_B_r": int(exits[k]),
                 "left_domain": bool(not done[k]),
                 "states_left_domain": res.states[~(res.disturbed[k].completed
                                                    & res.still[k].completed)].tolist()}
                for k in fail[:12]]
    default_ok = i is not None and not fail.count(i)
    if not base_done:
        status = Status.INCONCLUSIVE
    elif base_exits:
        status = Status.REFUTED
    elif default_ok:
        status = Status.CONDITIONAL if fail else Status.HOLDS
    else:
        status = Status.REFUTED
    n = len(res.configs)
    finding = (f"t1 <= {res.baseline.t1.max():.3f} s on all {len(res.states)} states; (21) alone "
               f"{'never leaves' if not base_exits and base_done else 'leaves'} B_r after t1; "
               f"(56) with the default scaling {'keeps' if default_ok else 'does not keep'} it "
               f"in B_r; of {n} swept scalings {int((exits > 0).sum())} leave B_r after t1 and "
               f"{int((~done).sum())} leave the controller's domain")
    if not base_done:
        finding = f"{_incomparable(ctx, res)}; {finding}"
    return Verdict(
        status,
        recomputed={"t1": res.baseline.t1.tolist(), "baseline_exits": base_exits,
                    "default_exits": int(exits[i]) if i is not None else None,
                    "failing_scalings": len(fail), "scalings": n},
        finding=finding,
        evidence={"radius": r, "choices": CHOICES,
                  "switch_detection": f"first RK4 step end with ||e_bar|| <= r: t1 late by < dt = "
                                      f"{res.spec.dt} s; (21) and (56) coincide before t1",
                  "chattering": "(56) switches once (u_s(t - t1) stays on), so the input has one "
                                "step at t1 and no chattering; repeated crossings are the exits",
                  "default_jump_at_t1_max": float(jump.max()),
                  "baseline_peak_ratio_after_t1": float(res.baseline.peak_ratio.max()),
                  "depth_starts_outside_B_r": depth_starts(ctx.params, r),
                  "counterexamples": examples, "rerun": RERUN.format("fuzzy-56-ball")})


@claim(id="fuzzy-56-convergence", equations=["56"],
       statement="Adding the fuzzy controller after t1 gives a better convergence rate of the "
                 "tracking error than the feedback-linearization controller (21) alone.",
       printed={"claim": "the fuzzy controller can be significantly utilized to obtain the better "
                         "convergence rate of tracking error dynamics"})
def convergence(ctx, spec: SweepSpec | None = None, base: FuzzyParams | None = None):
    res = sweep(ctx, spec, base)
    base = base or base_fuzzy(ctx)
    i = default_index(res, base)
    better = res.improves()
    rate, ise, settle = res.rate_ratio(), res.ise_ratio(), res.settle_ratio()
    rows = [{**_config(fp), "improves": bool(better[k]), "completed": bool(res.completed()[k]),
             "min_rate_ratio": float(rate[k].min()), "max_ise_ratio": float(ise[k].max()),
             "max_settle_ratio": float(settle[k].max()),
             "axis_linear_model_rate": float(res.linear[k])}
            for k, fp in enumerate(res.configs)]
    signs = np.array([fp.sign for fp in res.configs])
    n_plus, n_minus = int(better[signs == 1].sum()), int(better[signs == -1].sum())
    fitted = float(res.baseline_still.rate.mean())
    # the fitted rate of (21) alone must match its linear theory; the window holds the
    # lightly damped oscillation ~14 periods, so the regression is good to ~2 %
    theory_gap = abs(fitted / res.baseline_linear - 1)
    incomparable = _incomparable(ctx, res)
    if theory_gap > 0.05 or incomparable:
        status = Status.INCONCLUSIVE
    elif better.any():
        status = Status.CONDITIONAL
    else:
        status = Status.REFUTED
    best = int(np.argmax(np.where(better, rate.min(axis=1), -1.0)))
    default = rows[i] if i is not None else None
    finding = (f"better convergence (decay rate >= {res.spec.rate_gain}x, ISE after t1 not larger, "
               f"all {len(res.states)} states) for {n_plus + n_minus} of {len(rows)} scalings: "
               f"{n_plus} with (56)'s printed sign, {n_minus} with u_fuzzy subtracted; "
               f"default scaling {'improves' if default and default['improves'] else 'does not'}"
               + (f" (rate x{default['min_rate_ratio']:.3f})" if default else ""))
    if incomparable:
        finding = f"{incomparable}; {finding}"
    elif theory_gap > 0.05:
        finding = (f"not decided: the fitted decay rate of (21) alone is {theory_gap:.0%} off its "
                   f"linear theory (tolerance 5 %); {finding}")
    return Verdict(
        status,
        recomputed={"improving_printed_sign": n_plus, "improving_flipped_sign": n_minus,
                    "scalings": len(rows), "default": default,
                    "best": rows[best] if better.any() else None},
        finding=finding,
        evidence={"measures": "decay rate: least-squares slope of -log||e_bar|| on [t1, t1 + "
                              f"{num(res.spec.window)}] s, undisturbed; ISE: int e1^2 on the same window "
                              f"with {disturbance_text(ctx.params)}; settling: time to stay within 5 % of r",
                  "baseline_rate_fitted": fitted, "baseline_rate_linear": res.baseline_linear,
                  "baseline_ise": res.baseline.ise.tolist(), "choices": CHOICES,
                  "incomparable_runs": res.incomparable(),
                  "axis_linear_model": "decay rate of the loop with u_fuzzy replaced by its axis "
                                       "slopes at e = 0; a heuristic only: the Mamdani map is "
                                       "conewise linear there, not differentiable",
                  "table": "the exact map tabulated on a uniform grid plus geometric points "
                           "toward 0 (analysis.fuzzy.composite.grid); rates checked against the exact "
                           "map by solve_ivp in tests/unit/test_fuzzy_composite.py",
                  "sign_note": _sign_note(ctx),
                  "scalings": rows, "rerun": RERUN.format("fuzzy-56-convergence")},
        figures=("fuzzy_tracking", "fuzzy_sweep"))
