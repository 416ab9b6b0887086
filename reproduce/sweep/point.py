"""One sweep point: the selected claims run through the registry on one parameter set,
read off as one tidy row.

Columns of a row: every parameter (`controller.sigma`, `controller.gains[0]`, ...), for
each claim `<id>.status` and the scalar entries of its `recomputed` (nested keys joined
by dots: `sim-global-solvable.depth_error_limits_m[1]`; a scalar `recomputed` is
`<id>.value`), and `error` (None, or why the point could not be evaluated at all).
and the design summary of those records (`summary.applies`, `summary.constants.N2`, ...:
reproduce.summary, whatever claims ran; its parts whose claims did not run are empty).
"""
from __future__ import annotations

from typing import Any, Iterator, Mapping

from analysis.params import Params
from reproduce.summary import AUDIT_CLAIMS, SIMULATED_CLAIMS, design_summary

# The design summary's claims (reproduce.summary: Theorem 4's hypotheses with their
# margins, the constants, the certified region) and its simulated ones (Fig. 5's tail
# against (47), the depth-error region, the stern-plane command), plus the ISS gain and
# the attenuation term. The simulated ones run params.simulation.mc_size Monte-Carlo
# trajectories: set it small in the spec (the examples use 100; the paper's 10^4 costs
# tens of seconds a point); region-certified solves a few SDPs per sigma (seconds).
DEFAULT_CLAIMS = tuple(dict.fromkeys(AUDIT_CLAIMS + SIMULATED_CLAIMS
                                     + ("attenuation-47-algebra", "iss-41")))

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
    row.update(headline(design_summary(records, params).to_json(), "summary"))
    row["error"] = None
    return row
