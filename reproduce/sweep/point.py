"""One sweep point: the selected claims run through the registry on one parameter set,
read off as one tidy row.

Columns of a row: every parameter (`controller.sigma`, `controller.gains[0]`, ...), for
each claim `<id>.status` and the scalar entries of its `recomputed` (nested keys joined
by dots: `sim-global-solvable.depth_error_limits_m[1]`; a scalar `recomputed` is
`<id>.value`), and `error` (None, or why the point could not be evaluated at all).
A new measure is one more entry in the row: a function of `records` and `params` (an
audit's design summary, say) whose JSON goes through `headline` under its own prefix.
"""
from __future__ import annotations

from typing import Any, Iterator, Mapping

from analysis.params import Params

# Cheap, design-relevant claims: Theorem 4's hypotheses and constants (exact algebra,
# under a second a point together) and three simulated ones: Fig. 5's tail against
# (47)'s bound, the depth-error region and the stern-plane command. The simulated ones
# run params.simulation.mc_size Monte-Carlo trajectories: set it small in the spec
# (the examples use 100; the paper's 10^4 costs tens of seconds a point).
DEFAULT_CLAIMS = (
    "hurwitz-62",              # A_pvc Hurwitz (14), exact Routh-Hurwitz minors
    "lambda-16",               # P of (16) positive definite, lambda_min/max
    "n2-22a",                  # N2 > 0: Theorem 4 applies
    "sigma-example",           # the sigma bound for N2 > 0
    "attenuation-47-algebra",  # the disturbance term of (47)
    "iss-41",                  # the ISS gain of (41)
    "rate-23d",                # r = sqrt(N1/N2) and alpha*
    "no-small-pitch",          # the exact linear loop's depth threshold (theta = 0)
    "sim-fig5-tracking",       # Fig. 5's tail |e1| against (47)'s ultimate bound
    "sim-global-solvable",     # the simulated depth-error limits (level starts)
    "finding-actuator-limit",  # the peak stern-plane command
)

MAX_LIST = 4  # longer lists in `recomputed` (grids, matrices) are evidence, not headline numbers


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def headline(value: Any, prefix: str) -> Iterator[tuple[str, Any]]:
    """The scalar entries of `value` as (column, value): mappings recurse with `.key`,
    short lists of scalars give `[i]`, everything else is left out."""
    if isinstance(value, Mapping):
        for k, v in value.items():
            yield from headline(v, f"{prefix}.{k}")
    elif isinstance(value, (list, tuple)):
        if len(value) <= MAX_LIST and all(_scalar(v) for v in value):
            for i, v in enumerate(value):
                yield f"{prefix}[{i}]", v
    elif _scalar(value):
        yield prefix, value


def parameter_columns(params: Params) -> dict[str, Any]:
    """Every parameter as a column: `section.key`, vectors as `section.key[i]`."""
    row = {}
    for section, table in params.to_dict().items():
        for key, value in table.items():
            row.update(headline(value, f"{section}.{key}"))
    return row


def evaluate_point(params: Params, claim_ids: tuple[str, ...] | list[str]) -> dict[str, Any]:
    """The row of one point: the claims run (contained, as in an audit) on `params`."""
    from claims import Context, get, run
    row = parameter_columns(params)
    ctx = Context(params)
    records = [run(get(cid), ctx, contain=True) for cid in claim_ids]
    for cid, record in zip(claim_ids, records):
        row[f"{cid}.status"] = record.status.value
        rec = record.recomputed
        if rec is not None:   # None: inconclusive, nothing recomputed
            row.update(headline(rec, cid if isinstance(rec, (Mapping, list, tuple)) else f"{cid}.value"))
    row["error"] = None
    return row
