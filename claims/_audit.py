"""What a verdict may rest on under `--params`: the paper's printed values only where
their inputs are the paper's, Theorem 4's hypotheses for the active parameters, and
which constants are still the suite's own choices.

- `printed_comparison(ctx, inputs, agrees)`: the record's evidence["printed_comparison"]:
  whether the printed value's inputs (parameter keys) are the paper's, and only then
  whether it agrees; otherwise "not comparable", and it does not decide the verdict.
- `require(ctx, *hypotheses)`: raise Inapplicable naming each failing hypothesis of
  Theorem 4 with its margin (analysis.symbolic.design).
- `suite_choices(ctx, *keys)`: the keys whose value is still the suite's choice (the
  paper is silent on them) rather than the user's; a verdict resting on them is
  `conditional` and says so.
"""
from __future__ import annotations

from typing import Any

from analysis.params import Params, paper
from analysis.symbolic.design import Design, theorem4_design
from claims._registry import Context, Inapplicable, Status, Verdict

NOT_COMPARABLE = "parameters differ from the paper's; printed value not comparable"

# The paper's printed numbers and the parameters they were computed from.
GAINS = ("controller.gains",)                                   # (62), (63)
THEOREM_CONSTANTS = ("controller", "proof.delta", "model.depth_coef")   # m11, N2 (after (63))
DISTURBANCE = ("disturbance",)                                  # N1 (after (63))


def _value(params: Params, key: str) -> Any:
    section, _, name = key.partition(".")
    table = params.to_dict()[section]
    return table if not name else table[name]


# Values that are readings of a constant the paper leaves unstated, as good as the
# shipped one for comparing with what it printed: "reproduce_m11" picks the delta that
# gives the printed m11 (the printed N2 and m11 are the only trace of the paper's delta).
PAPER_READINGS = {"proof.delta": ("reproduce_m11",)}


def paper_inputs(params: Params, inputs) -> bool:
    """Whether every parameter key (or section) in `inputs` has the paper's value (or one
    of its PAPER_READINGS)."""
    base = paper()
    return all(_value(params, k) == _value(base, k) or _value(params, k) in PAPER_READINGS.get(k, ())
               for k in inputs)


def printed_comparison(ctx: Context, inputs, agrees: bool | None, note: str = "") -> dict:
    """evidence["printed_comparison"]: applies (inputs are the paper's), agrees (None
    when not comparable), the inputs and a note."""
    applies = ctx.is_default or paper_inputs(ctx.params, inputs)
    return {"applies": applies, "agrees": bool(agrees) if applies and agrees is not None else None,
            "inputs": list(inputs), "note": note if applies else NOT_COMPARABLE}


def comparable(ctx: Context, inputs) -> bool:
    return ctx.is_default or paper_inputs(ctx.params, inputs)


def not_comparable(recomputed, what: str, comparison: dict, **evidence) -> Verdict:
    """The verdict of a claim whose only content is a printed value that is not comparable
    under these parameters: inconclusive, with what was recomputed."""
    return Verdict(Status.INCONCLUSIVE, recomputed=recomputed,
                   finding=f"{what} ({NOT_COMPARABLE})",
                   evidence={"printed_comparison": comparison, **evidence})


def design(ctx: Context) -> Design:
    """Theorem 4's hypotheses, constants and bounds for ctx.params (memoised)."""
    return ctx.memo("design", lambda: theorem4_design(ctx.params))


def require(ctx: Context, *names: str, also: str = "") -> Design:
    """The design, or Inapplicable naming each failing hypothesis among `names` (all of
    Theorem 4's when none given) with its margin."""
    d = design(ctx)
    failing = d.failing(*names)
    if failing:
        raise Inapplicable(
            "Theorem 4 does not apply: " + "; ".join(f"{h.label} fails ({h.detail})" for h in failing)
            + (f"; {also}" if also else ""),
            hypotheses=[{"name": h.name, "hypothesis": h.label, "margin": h.margin,
                         "detail": h.detail} for h in failing])
    return d


def suite_choices(ctx: Context, *keys: str) -> list[str]:
    """The keys among `keys` whose active value is the shipped choice (the paper states
    none), i.e. the user has not chosen them."""
    return [k for k in keys if paper_inputs(ctx.params, (k,))]


def resting_on(choices: list[str]) -> str:
    return (f"rests on the suite's choice of {', '.join(choices)} (the paper states none; "
            "override with --params)") if choices else ""


# -- texts from the active parameters ------------------------------------------------
# A sentence that names a parameter renders the value in force; where it is the paper's
# printed value it says so, and a value the user changed is called the design's.

def gains_text(params: Params) -> str:
    """'n1 = n2 = n3 = 1.5' or 'n = (1, 3, 3)' (n1, n2, n3 of (14))."""
    from claims._format import num
    g = params.controller.gains
    if len(set(g)) == 1:
        return " = ".join(f"n{i + 1}" for i in range(len(g))) + f" = {num(g[0])}"
    return "n = (" + ", ".join(num(v) for v in g) + ")"


def sinusoid_text(name: str, amplitude: float, frequency: float, var: str = "t") -> str:
    """'d_q = 0.5 sin t', 'y_t = sin 0.1t', 'd_q = 0' (no disturbance), 'd_q = 0.3' (constant)."""
    from claims._format import num
    if amplitude == 0:
        return f"{name} = 0"
    amp = "" if amplitude == 1 else "−" if amplitude == -1 else f"{num(amplitude)} "
    if frequency == 0:
        return f"{name} = {num(amplitude)} (constant)"
    arg = var if frequency == 1 else f"{num(frequency)}{var}"
    return f"{name} = {amp}sin {arg}"


def disturbance_text(params: Params) -> str:
    d = params.disturbance
    text = sinusoid_text("d_q", d.amplitude, d.frequency)
    return text + (f", sup|theta_u| = {d.uncertainty_bound:g}" if d.uncertainty_bound else "")


def reference_text(params: Params) -> str:
    r = params.reference
    return sinusoid_text("y_t", r.amplitude, r.frequency)


def whose(ctx: Context, inputs) -> str:
    """'the paper's' when every key in `inputs` has the paper's value, else 'the design's'."""
    return "the paper's" if comparable(ctx, inputs) else "the design's"


def for_design(inputs, text):
    """A claim's `render`: None (the paper's statement) while every key in `inputs` has the
    paper's value, else text(ctx), the statement for the design in force."""
    return lambda ctx: None if comparable(ctx, inputs) else text(ctx)
