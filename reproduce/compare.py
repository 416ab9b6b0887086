"""`reproduce compare A B`: the records whose status or headline numbers differ between
two parameter sets, side by side.

A record's headline numbers are the numeric scalars of its `recomputed` (nested tables
flattened to dotted keys; lists, strings and booleans left out): the values the claim
recomputed, as opposed to its evidence. Two numbers differ when their relative gap
exceeds REL_TOL. By default only the claims that need no simulation are evaluated (the
model and proof claims, a few seconds per side); `full=True` adds the Monte Carlo, the
fuzzy sweep and the systems (minutes per side).
"""
from __future__ import annotations

import math

from analysis.params import load

REL_TOL = 1e-9   # far above float rounding of the same computation, far below any real change
CHEAP_PACKAGES = ("claims.model.", "claims.proof.", "claims.systems.zd_vehicle")
PAPER = ("-", "paper")


def headline(recomputed, prefix: str = "") -> dict[str, float]:
    """The numeric scalars of a record's `recomputed`, by dotted key."""
    if isinstance(recomputed, bool):
        return {}
    if isinstance(recomputed, (int, float)):
        return {prefix or "value": float(recomputed)}
    if isinstance(recomputed, dict):
        out: dict[str, float] = {}
        for k, v in recomputed.items():
            out.update(headline(v, f"{prefix}.{k}" if prefix else str(k)))
        return out
    return {}


def _differs(a: float | None, b: float | None) -> bool:
    if a is None or b is None:
        return (a is None) != (b is None)
    return abs(a - b) > REL_TOL * max(abs(a), abs(b), 1e-300) and not (math.isnan(a) and math.isnan(b))


def _path(arg: str) -> str | None:
    return None if arg in PAPER else arg


def records_for(arg: str, full: bool, progress=None):
    """{claim id: record} on `arg`'s parameters, from the result cache where `reproduce all`,
    an audit or an earlier compare left an entry for the same code and parameters."""
    from claims import Context, all_claims
    from claims._registry import silent
    from reproduce.cache import default_dir
    from reproduce.evaluate import evaluate
    ctx = Context(load(_path(arg)), progress=progress or silent)
    chosen = [c for c in all_claims() if full or c.module.startswith(CHEAP_PACKAGES)]
    done = evaluate(chosen, (), ctx, contain=True, store_root=default_dir(), progress=progress)
    return {r.id: r for r in done.records}


def compare(a: str, b: str, full: bool = False, progress=None) -> str:
    """The side-by-side listing of every record that differs (validates both files first)."""
    load(_path(a)), load(_path(b))
    ra, rb = records_for(a, full, progress), records_for(b, full, progress)
    lines = [f"{'claim':28s} {_label(a):>24s}  {_label(b):<24s}"]
    changed = 0
    for cid in ra:
        x, y = ra[cid], rb[cid]
        hx, hy = headline(x.recomputed), headline(y.recomputed)
        nums = [k for k in sorted(set(hx) | set(hy)) if _differs(hx.get(k), hy.get(k))]
        if x.status == y.status and not nums:
            continue
        changed += 1
        sx, sy = _status(x), _status(y)
        lines.append(f"{cid:28s} {sx:>24s}  {sy:<24s}" + ("" if x.status != y.status else "  (same status)"))
        for k in nums[:4]:
            lines.append(f"  {k:26s} {_fmt(hx.get(k)):>24s}  {_fmt(hy.get(k)):<24s}")
        if len(nums) > 4:
            lines.append(f"  ... {len(nums) - 4} more numbers differ")
    scope = "every claim" if full else "claims without simulation (--full for all)"
    lines.append(f"{changed} of {len(ra)} records differ ({scope}; headline numbers: the "
                 f"numeric scalars of `recomputed`, relative tolerance {REL_TOL:g})")
    tags = [f"{tag} {meaning}" for tag, meaning in TAGS.items() if any(tag in line for line in lines[1:])]
    if tags:
        lines.append("; ".join(tags))
    return "\n".join(lines)


TAGS = {"(n/a)": "the claim is not applicable to these parameters",
        "(n/c)": "the paper's printed value is for its own parameters, not comparable with these"}


def _status(record) -> str:
    """The status, with "(n/a)" for not applicable and "(n/c)" for a printed value not comparable."""
    comparison = record.evidence.get("printed_comparison") or {}
    tag = (" (n/a)" if record.not_applicable else
           " (n/c)" if record.status.value == "inconclusive" and comparison.get("applies") is False else "")
    return record.status.value + tag


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.6g}"


def _label(arg: str) -> str:
    from pathlib import Path
    return "paper" if arg in PAPER else Path(arg).name
