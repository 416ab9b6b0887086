"""(60c) -> (61c): the printed coefficients of (61c) from the physical values of (60)."""
import sympy as sp

from analysis.symbolic.model import exact, vehicle, vehicle_from_physical
from analysis.symbolic.printed import agrees
from claims import Status, Verdict, claim
from claims._audit import comparable, for_design, not_comparable, printed_comparison, whose
from claims._format import num

INPUT_GAIN_PRINTED = 15.5126   # (61c)'s "15.5126 u"
PHYSICS_AND_MODEL = ("physical", "model")   # (61c) is printed for (60)'s printed values


def _x3_row(ctx):
    printed = vehicle(ctx.params)
    derived = vehicle_from_physical(ctx.params)
    return printed, derived


def _coefficient(expr, term):
    return sp.expand(expr).coeff(term)


@claim(id="coef-61c-x3", equations=["60c", "61c"],
       statement="The x3 coefficient of (61c) is theta1/m_q from (60c) with theta1 = 1, m_q = 3.495.",
       printed="1/3.495",
       render=for_design(PHYSICS_AND_MODEL, lambda ctx: (
           f"The x3 coefficient 1/{num(ctx.params.model.x3_divisor)} of the design's (61c) is theta1/m_q from "
           f"the design's (60c) values theta1 = {num(ctx.params.physical.theta1)}, m_q = "
           f"{num(ctx.params.physical.m_q)} (the paper prints 1/3.495 for theta1 = 1, m_q = 3.495).")))
def x3(ctx):
    printed, derived = _x3_row(ctx)
    x3s = printed.states[2]
    a, b = _coefficient(printed.f[2], x3s), _coefficient(derived.f[2], x3s)
    ok = sp.simplify(a - b) == 0
    return Verdict(Status.HOLDS if ok else Status.REFUTED, recomputed=float(b),
                   finding=f"theta1/m_q = {sp.nsimplify(b)} {'equals' if ok else 'differs from'} "
                           + (f"the printed 1/3.495" if comparable(ctx, PHYSICS_AND_MODEL) else
                              f"the design's model coefficient {sp.nsimplify(a)}")
                           + " (exact rational comparison)",
                   evidence={"derived": str(b), "printed_model": str(a), "exact": True})


@claim(id="coef-61c-sin", equations=["60c", "60d", "61c"],
       statement="The sin x2 coefficient 1/3.495 of (61c) follows from (60c)-(60e).",
       printed="1/3.495")
def sin_term(ctx):
    printed, derived = _x3_row(ctx)
    x2 = printed.states[1]
    a = _coefficient(printed.f[2], sp.sin(x2))
    b = _coefficient(derived.f[2], sp.sin(x2))
    same = sp.simplify(a - b) == 0
    return Verdict(
        Status.INCONCLUSIVE, recomputed=float(b),
        finding="(60d) lists 8 regressors for the 7 parameters of (60e) and none of them is "
                "sin(theta); only by reading the restoring regressor as sin(theta) does "
                f"theta7/m_q = {b} {'match' if same else 'differ from'} "
                + ("the printed coefficient" if comparable(ctx, PHYSICS_AND_MODEL) else
                   f"the design's model coefficient {a}"),
        evidence={"regressors_60d": ["q", "u_dot", "u", "u^2", "w q", "r q", "cos(phi)", "sin(Psi)"],
                  "parameters_60e": 7, "reading": "7th regressor taken as sin(theta)",
                  "derived_under_reading": str(b), "agrees_under_reading": same, "exact": True})


@claim(id="coef-61c-input-gain", equations=["60c", "61c"],
       statement="The input gain 15.5126 of (61c) is F_q u0^2 / m_q from (60c) with the printed values.",
       printed=INPUT_GAIN_PRINTED, expect="refuted",
       render=for_design(("physical", "model.input_gain"), lambda ctx: (
           f"The design's input gain {num(ctx.params.model.input_gain, 6)} of (61c) is F_q u0^2 / m_q from "
           f"{whose(ctx, ('physical',))} (60c) values (the paper prints 15.5126 for its own).")))
def input_gain(ctx, printed=INPUT_GAIN_PRINTED):
    p = ctx.params.physical
    mq, fq, u0 = (exact(v) for v in (p.m_q, p.F_q, p.u0))
    derived = fq * u0**2 / mq
    candidates = {"F_q u0^2 / m_q": float(derived), "F_q u0^2": float(fq * u0**2),
                  "F_q u0 / m_q": float(fq * u0 / mq), "F_q u0": float(fq * u0)}
    inputs = ("physical", "model.input_gain")
    if not comparable(ctx, inputs):   # the user's input gain is the design's, not the printed one
        own = ctx.params.model.input_gain
        same = agrees(own, float(derived))
        return not_comparable(
            float(derived), f"{whose(ctx, ('physical',))} (60) values give F_q u0^2/m_q = "
                            f"{num(float(derived), 6, against=own)}, {'equal to' if same else 'not'} "
                            f"{whose(ctx, ('model.input_gain',))} (61c) input gain {num(own, 6, against=float(derived))} "
                            f"(the paper prints {printed} for its own values)",
            printed_comparison(ctx, inputs, None), derived_exact=str(derived), candidates=candidates,
            design_input_gain=own, design_input_gain_agrees=same)
    ok = agrees(printed, float(derived))
    near = {k: v for k, v in candidates.items() if agrees(printed, v)}
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED, recomputed=float(derived),
        finding=(f"F_q u0^2/m_q = {float(derived):.6g}, " + ("equal to" if ok else "not") + f" the printed {printed}"
                 + ("" if ok else f"; no natural combination reproduces it ({', '.join(f'{k} = {v:.6g}' for k, v in candidates.items())})")),
        evidence={"derived_exact": str(derived), "candidates": candidates,
                  "candidates_matching_print": sorted(near),
                  "printed_comparison": printed_comparison(ctx, inputs, ok),
                  "tolerance": "half a unit of the last printed digit (5e-05)",
                  "consequence": "(64b) would read L_g L_f^2 h = "
                                 f"{-float(exact(ctx.params.model.depth_coef) * derived):.5g} cos x2; "
                                 "the suite keeps (61) as printed for the later claims"})


@claim(id="coef-61c-disturbance", equations=["60c", "61c"],
       statement="The disturbance d_q enters (61c) with coefficient 1, as (60c) divided by m_q gives.",
       printed=1.0, expect="refuted")
def disturbance(ctx):
    printed, derived = _x3_row(ctx)
    a, b = printed.q[2], derived.q[2]
    ok = sp.simplify(a - b) == 0
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED, recomputed=float(b),
        finding=f"dividing (60c) by m_q gives d_q/m_q = {float(b):.6g} d_q, not d_q; (61c) is right "
                "only if its d_q denotes the scaled disturbance d_q/m_q",
        evidence={"derived_coefficient": str(b), "printed_coefficient": str(a), "exact": True,
                  "suite_reading": "later claims keep (61c) as printed: sup|d| = disturbance.amplitude"})
