"""(64b)-(64f): the printed Lie derivatives and reference derivatives against the derived ones."""
import sympy as sp

from analysis.symbolic.lie import relative_degree, tower
from analysis.symbolic.model import exact, vehicle
from analysis.symbolic.printed import half_unit, parse
from claims import Status, Verdict, claim
from claims._audit import comparable, for_design, not_comparable, printed_comparison, reference_text

K1, K7 = sp.symbols("k1 k7", real=True)


def _compare(printed: str, derived: sp.Expr, tolerance: float = 0.0, **subs):
    """Exact difference printed - derived, and whether every coefficient is within tolerance."""
    named = {"k1": K1, "k7": K7}
    diff = sp.expand(parse(printed, **named).subs({named[k]: v for k, v in subs.items()}) - derived)
    coeffs = [abs(float(v)) for v in sp.Poly(diff).coeffs()] if diff != 0 else [0.0]
    gap = max(coeffs, default=0.0)
    return diff, gap, gap <= tolerance


def _lie_claim(id, eq, statement, printed, derive, inputs, tolerance_digits=None, expect=None, **subs):
    @claim(id=id, equations=[eq], statement=statement, printed=printed, expect=expect)
    def check(ctx, printed=printed):
        derived = sp.expand(derive(ctx))
        if not comparable(ctx, inputs):  # printed for the paper's model (61)
            return not_comparable(str(derived), f"derived {derived}",
                                  printed_comparison(ctx, inputs, None))
        tol = half_unit(tolerance_digits) if tolerance_digits else 0.0
        diff, gap, ok = _compare(printed, derived, tol, **subs)
        holds = Status.CONDITIONAL if subs else Status.HOLDS  # holds only under the reading of k1, k7
        return Verdict(
            holds if ok else Status.REFUTED, recomputed=str(derived),
            finding=(f"printed {printed} agrees with derived {derived}"
                     + (f" to the printed precision (max coefficient gap {gap:.2g} <= {tol:g})" if tol else " exactly")
                     if ok else f"printed {printed} differs from derived {derived} (gap {gap:.3g})"),
            evidence={"difference": str(diff), "max_coefficient_gap": gap,
                      "tolerance": f"{tol:g}: half a unit of the last printed digit" if tol else "exact",
                      "exact": not tol, **({"identification": {str(k): str(v) for k, v in subs.items()}} if subs else {}),
                      "printed_comparison": printed_comparison(ctx, inputs, ok)})
    return check


def _lf(k):
    return lambda ctx: ctx.memo("tower", lambda: tower(vehicle(ctx.params), 3))[k]


lie_64b = _lie_claim("lie-64b", "64b", "L_g L_f^2 h(X) = -23.889 cos x2 for the model (61) as printed.",
           "-23.889*cos(x2)", lambda ctx: relative_degree(vehicle(ctx.params)).decoupling,
           ("model.depth_coef", "model.input_gain"), tolerance_digits=23.889)
lie_64e = _lie_claim("lie-64e", "64e", "L_f h(X) = -1.54 sin x2.", "-1.54*sin(x2)", _lf(1), ("model.depth_coef",))
lie_64f = _lie_claim("lie-64f", "64f", "L_f^2 h(X) = -1.54 x3 cos x2.", "-1.54*x3*cos(x2)", _lf(2), ("model.depth_coef",))
lie_64c = _lie_claim("lie-64c", "64c",
           "L_f^3 h(X) = 1.54 x3^2 sin x2 - 1.54 cos x2 (k1 x3/3.495 + k7 sin x2/3.495), "
           "with the undefined k1, k7 read as theta1, theta7 of (60e).",
           "1.54*x3**2*sin(x2) - 1.54*cos(x2)*(k1/3.495*x3 + k7/3.495*sin(x2))", _lf(3), ("model",),
           k1=sp.Integer(1), k7=sp.Integer(1))


REFERENCE_PRINTED = {"1": "0.1*cos(0.1*t)", "2": "-0.01*sin(0.1*t)", "3": "-0.001*cos(0.1*t)"}


@claim(id="ref-64d-64e", equations=["64d", "64e"],
       statement="For y_t = sin 0.1t: y' = 0.1 cos 0.1t, y'' = -0.01 sin 0.1t, y''' = -0.001 cos 0.1t.",
       printed=REFERENCE_PRINTED,
       render=for_design(("reference",), lambda ctx: f"For the design's reference {reference_text(ctx.params)}: its "
                                                     "derivatives of orders 1 to 3 (the paper prints them for "
                                                     "y_t = sin 0.1t)."))
def reference(ctx, printed=REFERENCE_PRINTED):
    t = sp.Symbol("t", real=True)
    ref = ctx.params.reference
    y = exact(ref.amplitude) * sp.sin(exact(ref.frequency) * t)
    if not comparable(ctx, ("reference",)):
        return not_comparable({k: str(sp.diff(y, t, int(k))) for k in printed},
                              "derivatives of the audited reference recomputed",
                              printed_comparison(ctx, ("reference",), None), exact=True)
    diffs = {k: sp.simplify(parse(v, t=t) - sp.diff(y, t, int(k))) for k, v in printed.items()}
    ok = all(d == 0 for d in diffs.values())
    return Verdict(Status.HOLDS if ok else Status.REFUTED,
                   recomputed={k: str(sp.diff(y, t, int(k))) for k in printed},
                   finding="all three printed derivatives are exact" if ok else
                           "printed derivative(s) differ: " + ", ".join(f"y^({k}): {d}" for k, d in diffs.items() if d != 0),
                   evidence={"exact": True, "differences": {k: str(d) for k, d in diffs.items()},
                             "note": "(64d) labels y_d; the text calls the reference y_t",
                             "printed_comparison": printed_comparison(ctx, ("reference",), ok)})
