"""Evaluate claims and draw figures: from the result cache where an entry verifies, the
rest in parallel worker processes, grouped so that memoised simulations are computed once.

Groups: the claims of one subject (`claims.<subject>`, e.g. every dynamic claim shares
the Monte Carlo of `dynamic/_sim_common.py` through `Context.memo`) run in one worker with
one Context; modules in SEPARATE, whose memos no other module reads, are groups of their
own so the two cores stay busy. A figure goes to the group of the first claims subject its
module imports itself (it reads the same memos). The workers are spawned (numba's threads and
fork do not mix) and each runs numba on cores // workers threads.

The records do not depend on the grouping: every memo is a pure function of the
parameters and its key, so a group's fresh Context computes what the one shared Context
of a serial run would (`tests/unit/test_evaluate.py` compares claims.json serial vs
parallel).
"""
from __future__ import annotations

import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from multiprocessing import get_context

from claims import Context, Kind, Record, Status, get, run
from reproduce import cache as C
from reproduce.paths import narrow_name

# dynamic/region_certified reads only sim.depth_limits besides its own LMI memo
SEPARATE = ("claims.dynamic.region_certified",)
# an order of the groups, longest first, so the longest is never started last
WEIGHT = {"dynamic": 40, "practice": 30, "systems": 20, "claims.dynamic.region_certified": 15,
          "fuzzy": 12}


def group_of_claim(c) -> str:
    return c.module if c.module in SEPARATE else c.module.split(".")[1]


def group_of_figure(fig) -> str:
    """The first claims subject the figure's module imports itself (see the module docstring)."""
    direct = claims_imported(fig_module(fig))
    for name in direct:
        if name in SEPARATE:
            return name
    subjects = [n.split(".")[1] for n in direct
                if n.count(".") >= 2 and not n.split(".")[1].startswith("_")]
    return subjects[0] if subjects else "figures"


def claims_imported(module: str) -> list[str]:
    """The claims modules whose names `module` imports at its top level, in import order:
    where its figures' memos are computed. Not the transitive closure: a practice claim's
    use of one dynamic memo had put every practice figure in the dynamic group, which then
    recomputed the practice group's baseline table and sweeps."""
    import importlib
    import types
    names = []
    for value in vars(importlib.import_module(module)).values():
        name = value.__name__ if isinstance(value, types.ModuleType) else getattr(value, "__module__", None)
        if isinstance(name, str) and name.startswith("claims.") and name not in names:
            names.append(name)
    return names


def fig_module(fig) -> str:
    return getattr(fig.draw, "__module__", "reproduce.figures")


def record_from_json(value: dict) -> Record:
    return Record(id=value["id"], equations=tuple(value["equations"]), statement=value["statement"],
                  printed=value["printed"], recomputed=value["recomputed"],
                  status=Status(value["status"]), evidence=value["evidence"],
                  kind=Kind(value["kind"]), where=value["where"])


RECORD_FIELDS = {"id", "kind", "where", "equations", "statement", "printed", "recomputed",
                 "status", "evidence"}


def _record_shape(value) -> bool:
    try:
        return (isinstance(value, dict) and set(value) == RECORD_FIELDS
                and isinstance(value["evidence"], dict) and isinstance(value["equations"], list)
                and isinstance(value["evidence"].get("finding"), str)
                and record_from_json(value) is not None)
    except (ValueError, KeyError, TypeError):
        return False


def _image_shape(value) -> bool:
    """A figure's entry: its SVG and its narrow rendering's (None for one panel)."""
    return (isinstance(value, dict) and set(value) == {"wide", "narrow"} and isinstance(value["wide"], str)
            and (value["narrow"] is None or isinstance(value["narrow"], str)))


@dataclass
class Outcome:
    """Records in registry order, images by file stem (a figure's name, then its
    narrow_name where it has a narrow rendering), and what the cache did."""
    records: tuple
    images: dict
    counts: C.Counts = field(default_factory=C.Counts)
    computed: int = 0


def _cacheable(record: Record) -> bool:
    """Whether the record may be cached: not a contained exception (a MemoryError, a
    solver crash may not recur), and its JSON form reads back equal (a tuple or a
    non-string key in its evidence would come back as a list or a string and could
    render differently, so such a record is recomputed instead)."""
    if record.contained:
        return False
    try:
        back = record_from_json(json.loads(json.dumps(record.to_json(), allow_nan=False)))
    except (TypeError, ValueError):
        return False
    return back == record


def _draw(fig, ctx) -> tuple[bytes, bytes | None]:
    from reproduce.images import drawings
    return drawings(fig, ctx)


def _task(params, is_default, contain, claim_ids, figure_names, seeded, threads):
    """One group in a worker: its claims, then its figures, on one fresh Context (records
    already known, from the cache, seeded into its memo so figures reading them agree)."""
    if threads:
        import numba
        numba.set_num_threads(threads)
    from reproduce.figures import all_figures
    ctx = Context(params, is_default=is_default)
    for record in seeded:
        ctx._memo[f"record:{record.id}"] = record
    records = [run(get(cid), ctx, contain=contain) for cid in claim_ids]
    figures = {f.name: f for f in all_figures()}
    images = {name: _draw(figures[name], ctx) for name in figure_names}
    return records, images


def evaluate(claims, figures, ctx: Context, *, contain: bool, store_root=None, fresh=False,
             jobs: int = 1, progress=None, before_compute=None) -> Outcome:
    """Every claim's record and every figure's SVG for ctx.params.

    store_root : the cache folder, or None for no cache (every result computed)
    fresh : compute everything, then refresh the cache entries
    jobs : worker processes (1: in this process, on `ctx` itself)
    before_compute : called with (claims, figures) still to compute, when there are any,
        before computing them (the CLI's budget check and kernel warm-up)
    """
    progress = progress or (lambda items, label, total=None: items)
    params, is_default = ctx.params, ctx.is_default
    records: dict[str, Record] = {}
    images: dict[str, tuple] = {}   # name -> (SVG, narrow SVG or None)
    claim_store = fig_store = None
    keys: dict[str, str] = {}
    counts = C.Counts()
    if store_root is not None:
        claim_store = C.Store(store_root, "claims", _record_shape)
        fig_store = C.Store(store_root, "figures", _image_shape)
        for c in claims:
            keys[f"claim:{c.id}"] = C.result_key(f"claim:{c.id}", [c.module], params, is_default)
        for f in figures:
            keys[f"figure:{f.name}"] = C.result_key(f"figure:{f.name}", [fig_module(f), "reproduce.images"],
                                                    params, is_default)
        if not fresh:
            for c in claims:
                value = claim_store.get(keys[f"claim:{c.id}"])
                if value is not None and value["id"] == c.id:
                    records[c.id] = record_from_json(value)
            for f in figures:
                value = fig_store.get(keys[f"figure:{f.name}"])
                if value is not None:
                    images[f.name] = (value["wide"].encode("latin-1"),
                                      None if value["narrow"] is None else value["narrow"].encode("latin-1"))
            for s in (claim_store, fig_store):
                counts.hits += s.counts.hits
                counts.misses += s.counts.misses
                counts.invalid += s.counts.invalid
                counts.invalid_paths += s.counts.invalid_paths
    todo_claims = [c for c in claims if c.id not in records]
    todo_figs = [f for f in figures if f.name not in images]
    if before_compute is not None and (todo_claims or todo_figs):
        before_compute(todo_claims, todo_figs)
    if jobs <= 1 or len(todo_claims) + len(todo_figs) <= 1:
        for record in records.values():
            ctx._memo.setdefault(f"record:{record.id}", record)
        for c in progress(todo_claims, "claims "):
            records[c.id] = run(c, ctx, contain=contain)
        for f in progress(todo_figs, "figures"):
            images[f.name] = _draw(f, ctx)
    else:
        _parallel(todo_claims, todo_figs, records, images, ctx, contain, jobs, progress)
        for record in records.values():   # later readers of ctx (pytest's claim items) reuse them
            ctx._memo.setdefault(f"record:{record.id}", record)
    if store_root is not None:
        for c in todo_claims:
            if _cacheable(records[c.id]):
                claim_store.put(keys[f"claim:{c.id}"], records[c.id].to_json())
        for f in todo_figs:
            wide, narrow = images[f.name]
            fig_store.put(keys[f"figure:{f.name}"], {"wide": wide.decode("latin-1"),
                                                     "narrow": None if narrow is None else narrow.decode("latin-1")})
    files = {}
    if figures:   # matplotlib comes with the figures package: an audit draws none
        from reproduce.figures import remember
    for f in figures:
        wide, narrow = images[f.name]
        remember(f.name, wide, narrow)
        files[f.name] = wide
        if narrow is not None:
            files[narrow_name(f.name)] = narrow
    return Outcome(tuple(records[c.id] for c in claims), files, counts,
                   len(todo_claims) + len(todo_figs))


def _parallel(todo_claims, todo_figs, records, images, ctx, contain, jobs, progress):
    groups: dict[str, tuple[list, list]] = {}
    for c in todo_claims:
        groups.setdefault(group_of_claim(c), ([], []))[0].append(c.id)
    for f in todo_figs:
        groups.setdefault(group_of_figure(f), ([], []))[1].append(f.name)
    order = sorted(groups, key=lambda g: (-WEIGHT.get(g, 0), -sum(map(len, groups[g])), g))
    jobs = min(jobs, len(order))
    threads = max(1, (os.cpu_count() or 1) // jobs)
    seeded = tuple(records.values())
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=get_context("spawn"),
                               initializer=_quiet_worker)
    try:
        futures = [pool.submit(_task, ctx.params, ctx.is_default, contain, groups[g][0],
                               groups[g][1], seeded, threads) for g in order]
        for fut in progress(as_completed(futures), "claims and figures", total=len(futures)):
            got, drawn = fut.result()
            for record in got:
                records[record.id] = record
            images.update(drawn)
    except BaseException:
        # Ctrl-C, SIGTERM or a failing claim: stop the workers now, not after their groups
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _quiet_worker() -> None:
    """Workers leave Ctrl-C to the parent, which stops them (one line, not one traceback
    per worker)."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_jobs() -> int:
    """One worker per idle core (REPRODUCE_JOBS overrides; 1 runs everything in-process).

    A worker costs its imports (seconds of CPU) and repeats the memos its group shares
    with others; on cores already busy with other work that costs more than it saves
    (docs/benchmarks.md: 0.7x on 2 cores at load 15), so the load average decides."""
    try:
        return max(1, int(os.environ.get("REPRODUCE_JOBS", "")))
    except ValueError:
        cores = os.cpu_count() or 1
        try:
            busy = os.getloadavg()[0]
        except OSError:
            busy = 0.0
        return max(1, min(cores, int(cores - busy + 1.5)))
