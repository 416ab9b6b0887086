"""Claim registry, verdict value objects and the evaluation context."""
from __future__ import annotations

import ast
import functools
import importlib
import json
import pkgutil
from collections import OrderedDict
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any, Callable

from analysis.params import Params
from claims._places import where_in_paper


class Status(str, Enum):
    HOLDS = "holds"
    REFUTED = "refuted"
    CORRECTED = "corrected"
    CONDITIONAL = "conditional"
    INCONCLUSIVE = "inconclusive"

    @property
    def passes(self) -> bool:
        """Whether pytest counts the claim as holding (on its stated domain)."""
        return self in (Status.HOLDS, Status.CONDITIONAL)


class Kind(str, Enum):
    """What a record speaks about: a claim of the paper (on the paper's vehicle), a
    finding of the suite that the paper does not claim, or a claim of the paper checked
    on a system the suite added (analysis/systems/*.toml)."""
    PAPER = "paper"
    FINDING = "finding"
    SYSTEM = "system"


class ClaimError(RuntimeError):
    """A claim's check returned something that cannot be a verdict."""


class Inapplicable(Exception):
    """Raised by a check whose claim is undefined for the parameters (e.g. N2 <= 0, so the
    bounds of Theorem 4 do not exist); `run` records it as `inconclusive`, its finding
    starting "not applicable:", with the failing hypotheses and their margins in
    evidence["not_applicable"].

    hypotheses : [{"name", "margin", "detail"}] of the failing hypotheses (may be empty).
    """

    def __init__(self, reason: str, hypotheses=()):
        super().__init__(reason)
        self.hypotheses = [dict(h) for h in hypotheses]


@dataclass(frozen=True)
class Verdict:
    """What a claim's check computed.

    finding : one line, the headline of the evidence (pytest's xfail reason).
    evidence : JSON-able details: numbers, residuals, counterexamples, corrections.
    figures : names of figures (files under report/figures) that illustrate it.
    """
    status: Status
    recomputed: Any
    finding: str
    evidence: dict[str, Any] = field(default_factory=dict)
    figures: tuple[str, ...] = ()


@dataclass(frozen=True)
class Claim:
    """One assertion of the paper and the check that decides it."""
    id: str
    equations: tuple[str, ...]
    statement: str
    printed: Any
    check: Callable[["Context"], Verdict]
    expect: Status | None = None   # the suite's finding on the paper's defaults, if it fails there
    module: str = ""
    kind: Kind = Kind.PAPER
    where: str = ""   # where the paper states it (derived from the equations unless given)
    render: Callable[["Context"], str | None] | None = None   # the statement for ctx's parameters

    def statement_for(self, ctx: "Context") -> str:
        """The statement rendered from ctx's parameters; the static text (the paper's) when
        there is no render or it returns None (the paper's parameters are in force)."""
        return (self.render(ctx) if self.render is not None else None) or self.statement


@dataclass(frozen=True)
class Record:
    """A claim's verdict in the shape of `report/claims.json`."""
    id: str
    equations: tuple[str, ...]
    statement: str
    printed: Any
    recomputed: Any
    status: Status
    evidence: dict[str, Any]
    kind: Kind = Kind.PAPER
    where: str = ""

    @property
    def finding(self) -> str:
        return self.evidence["finding"]

    @property
    def not_applicable(self) -> bool:
        """A hypothesis the claim depends on fails for these parameters."""
        return "not_applicable" in self.evidence

    @property
    def contained(self) -> bool:
        """The check raised and `run(contain=True)` turned the exception into this record
        (evidence["error"]): an answer that may not recur, so no cache remembers it."""
        return "error" in self.evidence

    @property
    def vacuous(self) -> bool:
        """The claim holds only because it promises nothing (reason in evidence["vacuous"])."""
        return "vacuous" in self.evidence

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "kind": self.kind.value, "where": self.where,
                "equations": list(self.equations),
                "statement": self.statement,
                "printed": self.printed, "recomputed": self.recomputed,
                "status": self.status.value, "evidence": self.evidence}


def count_by_kind(rows) -> dict[str, dict[str, int]]:
    """{kind: {status: count}} from Records or (kind, status, not_applicable, vacuous) rows.

    Kinds stay apart (paper, finding, system); a not-applicable record counts as "not
    applicable" rather than inconclusive; vacuous records are counted again under
    "of which vacuous"."""
    out: dict[str, dict[str, int]] = {}
    for row in rows:
        if isinstance(row, Record):
            row = (row.kind.value, row.status.value, row.not_applicable, row.vacuous)
        kind, status, not_applicable, vacuous = row
        counts = out.setdefault(kind, {})
        key = "not applicable" if not_applicable else status
        counts[key] = counts.get(key, 0) + 1
        if vacuous:
            counts["of which vacuous"] = counts.get("of which vacuous", 0) + 1
    order = [k.value for k in Kind]
    statuses = [s.value for s in Status] + ["not applicable", "of which vacuous"]
    return {k: {s: out[k][s] for s in sorted(out[k], key=statuses.index)}
            for k in sorted(out, key=lambda k: order.index(k) if k in order else len(order))}


def counts_line(counts: dict[str, dict[str, int]]) -> str:
    """'paper: holds 12, conditional 9; finding: ...; system: ...'."""
    return "; ".join(f"{kind}: " + ", ".join(f"{k} {v}" for k, v in c.items())
                     for kind, c in counts.items())


def silent(items, label: str, total: int | None = None):
    """The default progress reporter: yields the items, reports nothing."""
    return items


class Context:
    """Parameters plus a memo of derived objects shared by the claims of one run.

    progress : callable(items, label, total=None) -> iterable, wrapped around each long
        loop of a claim (the CLI passes a terminal bar; pytest and library use are silent).
    """

    def __init__(self, params: Params, *, is_default: bool | None = None, progress=silent):
        from analysis.params import paper
        self.params = params
        self.progress = progress
        self.is_default = (params == paper()) if is_default is None else is_default
        self._memo: dict[str, Any] = {}

    def memo(self, key: str, compute: Callable[[], Any]) -> Any:
        """compute() once per context under `key` (e.g. 'vehicle', 'simulation.fig5')."""
        if key not in self._memo:
            self._memo[key] = compute()
        return self._memo[key]

    def shared(self, key: str, params: Params, compute: Callable[[Params], Any]) -> Any:
        """compute(params) once per process for `key` and `params`, the parameters the
        computation is given (the run's own, or derived from them, e.g. another sigma):
        the value is a function of the two alone, so every Context of the process reuses
        it (the points of a sweep on one worker share the maps at the fixed sigmas of
        ROA_SIGMAS). Also remembered in this context under `key`."""
        if key not in self._memo:
            full = (key, params.digest())
            if full in _VALUES:
                _VALUES.move_to_end(full)
            else:
                _VALUES[full] = compute(params)
                while len(_VALUES) > SHARED_SIZE:
                    _VALUES.popitem(last=False)
            self._memo[key] = _VALUES[full]
        return self._memo[key]


SHARED_SIZE = 256   # values of Context.shared kept per process, least recently used dropped
_VALUES: "OrderedDict[tuple[str, str], Any]" = OrderedDict()


_CLAIMS: dict[str, Claim] = {}


def claim(*, id: str, equations: tuple[str, ...] | list[str], statement: str, printed: Any,
          expect: str | None = None, kind: str = "paper", where: str | None = None,
          render: Callable[[Context], str | None] | None = None):
    """Register the decorated function `check(ctx) -> Verdict` as a claim (kind: see Kind;
    where: the place in the paper, derived from the equations unless given; render(ctx):
    the statement for ctx's parameters, None to keep `statement`, the paper's text)."""
    def register(check: Callable[[Context], Verdict]) -> Callable[[Context], Verdict]:
        if id in _CLAIMS and _CLAIMS[id].module != check.__module__:
            raise ClaimError(f"claim id {id!r} defined twice")
        _CLAIMS[id] = Claim(id=id, equations=tuple(equations), statement=statement,
                            printed=printed, check=check,
                            expect=Status(expect) if expect else None,
                            module=check.__module__, kind=Kind(kind),
                            where=where if where is not None else
                            "" if kind == Kind.FINDING.value else where_in_paper(equations),
                            render=render)
        return check
    return register


def _import_all() -> None:
    """Import every claim module below claims/ (subpackages included; private `_` modules
    and conftest are helpers, not claims)."""
    import claims
    for info in pkgutil.walk_packages(claims.__path__, prefix="claims."):
        leaf = info.name.rsplit(".", 1)[-1]
        if not info.ispkg and not leaf.startswith("_") and leaf != "conftest":
            importlib.import_module(info.name)


def all_claims() -> list[Claim]:
    """Every registered claim, ordered by module file name (leaf names are unique across
    the subpackages) then definition, whatever order the modules were first imported in."""
    _import_all()
    return _in_order(_CLAIMS.values())


def _in_order(chosen) -> list[Claim]:
    """`chosen` ordered by module file name (leaf names are unique across the subpackages),
    then by definition (registration) within a module."""
    chosen = list(chosen)
    modules = sorted({c.module for c in chosen}, key=lambda m: m.rsplit(".", 1)[-1])
    defined = {cid: k for k, cid in enumerate(_CLAIMS)}
    return sorted(chosen, key=lambda c: (modules.index(c.module), defined[c.id]))


def by_equation(equation: str) -> list[Claim]:
    """The claims that check `equation` ("47" matches 47 and its parts 47a, 47b; "(47)" too)."""
    eq = equation.strip().strip("()").lower()
    return [c for c in all_claims()
            if any(e.lower() == eq or (e.lower().startswith(eq) and e[len(eq):].isalpha())
                   for e in c.equations)]


@functools.lru_cache(maxsize=1)
def _index() -> tuple[dict[str, str], tuple[str, ...]]:
    """(claim id -> module, for ids written as string literals in `claim(id=...)`; the
    modules that compute ids at import, e.g. one claim per system file), read from the
    sources without importing them, so one claim costs the imports of its own module."""
    import claims
    literal, computed = {}, []
    for info in pkgutil.walk_packages(claims.__path__, prefix="claims."):
        leaf = info.name.rsplit(".", 1)[-1]
        if info.ispkg or leaf.startswith("_") or leaf == "conftest":
            continue
        path = Path(info.module_finder.path) / f"{leaf}.py"
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not (isinstance(node, ast.Call) and getattr(node.func, "id", None) == "claim"):
                continue
            ids = [k.value for k in node.keywords if k.arg == "id"]
            if ids and isinstance(ids[0], ast.Constant) and isinstance(ids[0].value, str):
                literal[ids[0].value] = info.name
            elif info.name not in computed:
                computed.append(info.name)
    return literal, tuple(computed)


def _import_for(claim_ids) -> None:
    """Import the modules that define `claim_ids` (all modules if one is not indexed)."""
    literal, computed = _index()
    missing = [i for i in claim_ids if i not in _CLAIMS]
    for module in dict.fromkeys(literal[i] for i in missing if i in literal):
        importlib.import_module(module)
    if any(i not in literal for i in missing):
        for module in computed:
            importlib.import_module(module)
    if any(i not in _CLAIMS for i in claim_ids):
        _import_all()


def known_ids() -> list[str]:
    """Every claim's id, importing only the modules that compute their ids at import (the
    others are read from the sources: `_index`)."""
    literal, computed = _index()
    for module in computed:
        importlib.import_module(module)
    return sorted(set(literal) | set(_CLAIMS))


def get(claim_id: str) -> Claim:
    _import_for([claim_id])
    try:
        return _CLAIMS[claim_id]
    except KeyError:
        raise KeyError(f"no claim {claim_id!r}; known: {', '.join(sorted(_CLAIMS))}") from None


def some_claims(claim_ids) -> list[Claim]:
    """The claims `claim_ids`, in all_claims' order, importing only their modules (an
    unknown id: KeyError naming the known ones)."""
    return _in_order(get(i) for i in claim_ids)


def run(c: Claim, ctx: Context, *, contain: bool = False) -> Record:
    """Evaluate a claim (once per context) and validate its verdict into a Record.

    No NaN or inf passes: the record must serialise as strict JSON. With contain=True
    (audits of other parameters) a check that raises becomes an `inconclusive` record
    naming the error, so one claim cannot stop a whole audit; pytest never contains.
    """
    try:
        return ctx.memo(f"record:{c.id}", lambda: _evaluate(c, ctx))
    except Inapplicable as exc:
        return _inconclusive(c, ctx, f"not applicable: {exc}", not_applicable={
            "reason": str(exc), "failing_hypotheses": exc.hypotheses})
    except Exception as exc:
        if not contain:
            raise
        first = str(exc).splitlines()[0] if str(exc) else ""
        return _inconclusive(c, ctx, "the check could not be evaluated for these parameters: "
                                f"{type(exc).__name__}: {first}", error=type(exc).__name__)


def _inconclusive(c: Claim, ctx: Context, finding: str, **evidence) -> Record:
    return Record(id=c.id, equations=c.equations, statement=c.statement_for(ctx), printed=c.printed,
                  recomputed=None, status=Status.INCONCLUSIVE, evidence={"finding": finding, **evidence},
                  kind=c.kind, where=c.where)


_SHARED: dict[str | None, Context] = {}


def shared_context(params_path: str | None) -> Context:
    """One Context per parameter file for a whole process (pytest items and report tests)."""
    from analysis.params import load
    if params_path not in _SHARED:
        _SHARED[params_path] = Context(load(params_path))
    return _SHARED[params_path]


def _evaluate(c: Claim, ctx: Context) -> Record:
    verdict = c.check(ctx)
    if not isinstance(verdict, Verdict):
        raise ClaimError(f"{c.id}: check returned {type(verdict).__name__}, not Verdict")
    status = Status(verdict.status)
    if "\n" in verdict.finding or not verdict.finding:
        raise ClaimError(f"{c.id}: finding must be one non-empty line")
    evidence = {"finding": verdict.finding, **verdict.evidence}
    if verdict.figures:
        evidence["figures"] = list(verdict.figures)
    try:   # in JSON's own types (tuples as lists): a record read back from claims.json or
        # the result cache is then equal to the computed one, so every record is cacheable
        recomputed, evidence = (json.loads(json.dumps(v, allow_nan=False))
                                for v in (verdict.recomputed, evidence))
    except (TypeError, ValueError) as exc:
        raise ClaimError(f"{c.id}: verdict is not finite JSON: {exc}") from None
    return Record(id=c.id, equations=c.equations, statement=c.statement_for(ctx), printed=c.printed,
                  recomputed=recomputed, status=status, evidence=evidence, kind=c.kind,
                  where=c.where)
