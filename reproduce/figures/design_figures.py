"""The Pareto chart of the design search on the default spec (claims design-default-spec)."""
from __future__ import annotations

from matplotlib.figure import Figure

from claims.design.design_findings import comparison
from reproduce.design.chart import pareto_figure
from reproduce.figures import figure


@figure("design_pareto", caption="Design search on the default spec (the paper's vehicle, +-20 deg "
        "stern plane at 40 deg/s, 50 Hz sampling, sensor noise, true input gain from the ratio (60) "
        "implies to the model's): every candidate of (21) (circles) and of the LQR baseline (squares) "
        "the search evaluated, the Pareto set filled, infeasible designs small and grey; (a) worst "
        "tail tracking error against RMS stern-plane use in the Monte Carlo, (b) the certified "
        "level-start width with the limit binding (both controllers certified by the generalized "
        "sector condition, re-verified exactly) against the robustness margin. Rows as the "
        "stored search reported them (claims/design/default_search.json); claim "
        "design-default-spec re-verifies the best of each.",
        alt="Two scatter plots of the candidates the default search evaluated: (a) worst "
            "tail tracking error in metres against RMS stern-plane angle in degrees, (b) "
            "certified level-start width in metres against the robustness margin. (21) "
            "designs are circles, LQR designs squares, the Pareto set filled, feasible "
            "designs hollow, infeasible ones small grey outlines of their controller's "
            "marker; a design with no finite value for an axis (a run that did not track) "
            "is not drawn there.",
        claims=("design-default-spec",))
def design_pareto(ctx, panels) -> Figure:
    rows = comparison(ctx)["data"]["rows"]
    front = [i for i, r in enumerate(rows) if r.get("pareto")]
    return pareto_figure(rows, front, "Design search on the default spec: (21) and the LQR under "
                                      "the vehicle's limits", panels=panels)
