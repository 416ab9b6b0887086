"""`reproduce`: a thin command line over reproduce.build.

Exit codes: 0 done (`audit`: the guarantee applies), 1 `audit`: the guarantee does not
apply; any other command: the run failed writing its output (disk full, file too large,
busy, permission: one line naming the path, the previous output left as it was), 2 bad
input (one line on stderr: parameters, files, --out, --scheduler, a run too large without
--force), 130 interrupted (SIGINT), 143 terminated (SIGTERM). docs/safety.md has the
limits and thresholds.

This module imports only the standard library at load time: the signal handlers are in
place before numpy, scipy, numba or dask are imported, so Ctrl-C or SIGTERM during
start-up ends with the same one line.
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import warnings
from pathlib import Path

FORCE_HELP = "run even if the estimate exceeds an hour or the available memory (docs/safety.md)"


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so every cleanup on the way out runs."""


def _on_sigterm(signum, frame):
    raise Terminated()


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="reproduce", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    everything = sub.add_parser("all", help="rebuild claims.json, the report and every figure")
    everything.add_argument("--params", metavar="FILE", help="TOML overriding the paper's parameters")
    everything.add_argument("--out", metavar="DIR", type=Path, default=None,
                            help="output folder (default report/, or audit/<params-stem>/ with "
                                 "--params; in the checkout, else the current directory)")
    everything.add_argument("--force", action="store_true", help=FORCE_HELP)
    everything.add_argument("--fresh", action="store_true",
                            help="recompute every claim and figure, ignoring the result cache "
                                 "(docs/benchmarks.md: where it lives)")
    one = sub.add_parser("claim", help="run one claim and print its evidence")
    one.add_argument("id")
    one.add_argument("--params", metavar="FILE")
    one.add_argument("--force", action="store_true", help=FORCE_HELP)
    one.add_argument("--fresh", action="store_true", help="recompute, ignoring the result cache")
    system = sub.add_parser("system", help="check Theorem 4's zero-dynamics hypotheses on your system file")
    system.add_argument("file", help="TOML system file (layout: analysis/systems/files.py, examples: analysis/systems/*.toml)")
    system.add_argument("--params", metavar="FILE", help="for the reference of the tracking check")
    system.add_argument("--fresh", action="store_true", help="recompute, ignoring the result cache")
    audit = sub.add_parser("audit", help="what Theorem 4 guarantees for a parameter file, on one "
                                         "screen (exit 0: applies, 1: does not, 2: bad input)")
    audit.add_argument("file", help="TOML parameter file, or - / paper for the paper's")
    audit.add_argument("--simulate", action="store_true",
                       help="also run the simulations (Monte Carlo: simulated region, actuator demand)")
    audit.add_argument("--json", action="store_true", help="print the summary as JSON")
    audit.add_argument("--force", action="store_true", help=FORCE_HELP)
    audit.add_argument("--watch", action="store_true",
                       help="audit again each time the file changes, in this process (Ctrl-C ends)")
    comp = sub.add_parser("compare", help="records whose status or headline numbers differ "
                                          "between two parameter files (- or paper: the paper's)")
    comp.add_argument("a")
    comp.add_argument("b")
    comp.add_argument("--full", action="store_true",
                      help="every claim, including the Monte Carlo, the fuzzy sweep and the systems")
    comp.add_argument("--force", action="store_true", help=FORCE_HELP)
    sw = sub.add_parser("sweep", help="design charts: the claims over a grid of parameters (dask)")
    sw.add_argument("spec", help="sweep spec TOML (layout: reproduce/sweep/spec.py, examples/)")
    sw.add_argument("--out", metavar="DIR",
                    help="output folder (default sweep-out/<spec stem>-<hash of its path>/)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="an existing dask scheduler (tcp://HOST:PORT)")
    sw.add_argument("--workers", metavar="N", type=int, help="local workers (default: one per core)")
    sw.add_argument("--force", action="store_true",
                    help="run more than the point limit or beyond the estimate (docs/safety.md)")
    dg = sub.add_parser("design", help="search certified designs of (21) and the LQR under the "
                                       "vehicle's limits (docs/design.md)")
    dg.add_argument("spec", help="design spec TOML (layout: analysis/design/spec.py, examples/design.toml)")
    dg.add_argument("--out", metavar="DIR", help="output folder (default design-out/<spec stem>/)")
    dg.add_argument("--scheduler", metavar="ADDRESS", help="an existing dask scheduler")
    dg.add_argument("--workers", metavar="N", type=int, help="local workers (default: one per core)")
    dg.add_argument("--local", action="store_true", help="evaluate in this process, no dask")
    sub.add_parser("warmup", help="compile the simulation kernel now (otherwise the first "
                                  "simulating command does, once)")
    listing = sub.add_parser("list", help="list the claims (id, equations, module)")
    listing.add_argument("--equation", metavar="EQ",
                         help="only the claims that check this equation, e.g. 47 or 64b "
                              "(47 also matches 47a)")
    return parser


def _budget(estimate, what: str, lower: str, force: bool) -> None:
    """Refuse (one line, exit 2) beyond the thresholds unless --force; otherwise say the
    estimate on stderr when the run is long."""
    from analysis.params import ParameterError
    from reproduce import budget
    why = None if force else budget.refuse(estimate, what, lower)
    if why:
        raise ParameterError(why)
    if estimate.seconds > budget.NOTICE_SECONDS:
        print(f"reproduce: {what} will take {estimate.line()} (estimate)", file=sys.stderr, flush=True)


def _keys(params) -> str:
    sim = params.simulation
    return f"simulation.mc_size = {sim.mc_size} or t_final = {sim.t_final:g}"


def _all(args) -> None:
    from analysis.params import load, paper
    from reproduce import outdir, uptodate
    from reproduce.cache import default_dir
    from reproduce.paths import README, ROOT, SOURCE_TREE, default_out
    out = outdir.check(args.out or default_out(args.params), ROOT)
    params = load(args.params)
    readme = args.params is None and args.out is None and SOURCE_TREE
    key = uptodate.build_key(params, params == paper())   # before any computing
    outdir.recover(out)   # a killed run's leftovers
    entry = None if args.fresh else uptodate.built(out, key, default_dir())
    if entry is not None:
        if readme and entry["readme"] is not None:
            uptodate.put_table(entry["readme"], README)
        print(f"{out} is up to date: {entry['line']}; nothing recomputed or rewritten (same "
              f"sources, parameters, libraries and commit as its build; --fresh rebuilds)")
        return

    def before_compute(claims, figures):
        """Only when something is not in the result cache: the estimate of what is (refused
        beyond the budget unless --force), then the kernel (after every input check, so a
        bad input is refused before any compiling)."""
        from reproduce import budget
        _budget(budget.for_build(params, claims), "this run", _keys(params), args.force)
        _warm()

    from claims._registry import count_by_kind, counts_line
    from reproduce.build import build_all, update_readme
    from reproduce.evaluate import default_jobs
    result = build_all(args.params, out, cache_dir=default_dir(), fresh=args.fresh,
                       jobs=default_jobs(), before_compute=before_compute)
    table = update_readme(result.records) if readme else None
    line = (f"{len(result.records)} records ({counts_line(count_by_kind(result.records))}), "
            f"{len(result.figures)} figures")
    if not result.contained:
        uptodate.remember_build(result.layout.out, key, default_dir(), line, table)
    invalid = f", {result.invalid} cache entries did not verify and were recomputed" if result.invalid else ""
    print(f"wrote {result.layout.out}: {line}; "
          f"{'--fresh: nothing' if args.fresh else result.cached} from the cache{invalid}")


def _claim(args) -> None:
    """One claim's verdict line and record: from the result cache where `reproduce all` (or
    an earlier `reproduce claim`) left an entry for the same code and parameters, else
    computed (estimated and announced first) and remembered."""
    from analysis.params import load
    from claims import Context, get
    from claims._registry import known_ids
    from reproduce._progress import progress
    from reproduce.cache import default_dir
    from reproduce.evaluate import evaluate
    params, claim = load(args.params), get(args.id)
    ctx = Context(params, progress=progress)

    def before_compute(claims, figures):
        from reproduce import budget
        _budget(budget.for_claims(params, claims), f"claim {args.id}", _keys(params), args.force)

    done = evaluate([claim], (), ctx, contain=False, store_root=default_dir(), fresh=args.fresh,
                    before_compute=before_compute)   # a simulating claim announces a compile
    record = done.records[0]
    from reproduce.writers import claim_terminal
    print(claim_terminal(record, known_ids()))
    print(json.dumps({"printed": record.printed, "recomputed": record.recomputed,
                      "evidence": record.evidence}, indent=2))


def _system(args) -> None:
    from reproduce.build import system_report
    print(system_report(args.file, args.params, fresh=args.fresh))


def _audit(args) -> int:
    """Exit 0 when Theorem 4's guarantee applies to the file's parameters, 1 when not;
    with --watch, answer again on every change of the file until Ctrl-C."""
    path = None if args.file in ("-", "paper") else args.file
    if not args.watch:
        text, code = _audit_once(path, args)
        print(text)
        return code
    if path is None:
        from analysis.params import ParameterError
        raise ParameterError("--watch needs a parameter file to watch, not the paper's parameters")
    from reproduce.watch import watch

    def error(exc):
        answer = _error(exc)
        return None if answer is None else _one_line(answer[1])

    watch(Path(path), lambda: _audit_once(path, args)[0], error)
    return 0


def _audit_once(path: str | None, args) -> tuple[str, int]:
    """The audit's screen and exit code: from the result cache when the same file was
    audited with the same code (reproduce.uptodate), else computed and remembered."""
    from analysis.params import load, paper
    from reproduce import uptodate
    from reproduce._progress import progress
    from reproduce.cache import default_dir
    params = load(path)
    key = uptodate.audit_key(params, params == paper(), args.simulate, args.json)
    answer = uptodate.audited(key, default_dir())
    if answer is not None:
        return answer["text"], answer["code"]
    if args.simulate:
        from claims import get
        from reproduce import budget
        from reproduce.summary import AUDIT_CLAIMS, SIMULATED_CLAIMS
        claims = [get(c) for c in dict.fromkeys(AUDIT_CLAIMS + SIMULATED_CLAIMS)]
        _budget(budget.for_claims(params, claims), "audit --simulate", _keys(params), args.force)
        _warm()
    from reproduce.summary import audit
    text, code, complete = audit(path, args.simulate, args.json, progress=progress)
    if complete:
        uptodate.remember_audit(key, default_dir(), text, code)
    return text, code


def _compare(args) -> None:
    from reproduce._progress import progress
    from reproduce.compare import PAPER, compare
    if args.full:   # every claim on both sides: twice the cost of `reproduce all` but the figures
        from analysis.params import load
        from reproduce import budget
        sides = [load(None if x in PAPER else x) for x in (args.a, args.b)]
        each = [budget.estimate(p) for p in sides]
        total = budget.Estimate(sum(e.seconds for e in each), max(e.peak_bytes for e in each))
        _budget(total, "compare --full", " or ".join(_keys(p) for p in sides), args.force)
    print(compare(args.a, args.b, args.full, progress=progress))


def _sweep(args) -> None:
    from reproduce.sweep import sweep
    r = sweep(args.spec, args.out, scheduler=args.scheduler, workers=args.workers,
              force=args.force, notify=lambda m: print(f"reproduce: {m}", file=sys.stderr, flush=True))
    from claims._format import count
    print(f"wrote {r.layout.out}: {count(len(r.rows), 'point')} ({r.computed} computed, "
          f"{r.cached} cached, {r.errors} with errors), {count(len(r.figures), 'figure')}")


def _design(args) -> None:
    from reproduce.design import design
    r = design(args.spec, args.out, scheduler=args.scheduler, workers=args.workers, local=args.local)
    feasible = sum(bool(row.get("feasible")) for row in r.rows)
    from claims._format import count
    print(f"wrote {r.out}: {count(len(r.rows), 'design')} evaluated, {feasible} feasible, "
          f"{len(r.front)} in the Pareto set ({count(len(r.files), 'parameter file')})")


def _warmup(args) -> None:
    due = _warm(every=True)
    from analysis.practice.baseline_sim import warmup
    warmup()   # the linear baselines' compiled loop (a few seconds when due)
    print("simulation kernel " + ("compiled" if due else "loaded from numba's cache"))


_ANNOUNCED: list[str] = []   # the compile notice, once per process however many ask


def _announce(message: str) -> None:
    if not _ANNOUNCED:
        _ANNOUNCED.append(message)
        print(f"reproduce: {message}", file=sys.stderr, flush=True)


def _warm(every: bool = False) -> bool:
    """Compile (or load) the simulation kernel up front, saying so on stderr when due: its
    plain specialisation (the others compile on first use, announced), or every one."""
    from reproduce.compile import warmup
    return warmup(notify=_announce, every=every)


def _list(args) -> None:
    from claims import all_claims, by_equation
    claims = all_claims() if args.equation is None else by_equation(args.equation)
    if not claims:
        raise KeyError(f"no claim checks equation {args.equation!r}")
    for c in claims:
        print(f"{c.id:28s} {', '.join(c.equations):24s} {c.module}")


COMMANDS = {"all": _all, "claim": _claim, "system": _system, "audit": _audit,
            "compare": _compare, "sweep": _sweep, "design": _design, "warmup": _warmup, "list": _list}

_WARNED: set[str] = set()


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Every warning as one line on stderr, once per message, without the source line
    Python appends (a user's parameters must not make the suite print its own code); the
    kernel's compile notice once per process."""
    compiling = sys.modules.get("analysis.simulation.core")
    if compiling is not None and issubclass(category, compiling.KernelCompiling):
        _announce(str(message))
        return
    text = f"reproduce: warning: {category.__name__}: {str(message).splitlines()[0] if str(message) else ''}"
    if text not in _WARNED:
        _WARNED.add(text)
        print(text[:300], file=file or sys.stderr, flush=True)


# exceptions that are bad input (exit 2) or a failed write (exit 1), by module and name:
# looked up in sys.modules, so this module imports none of them up front
_BAD_INPUT = (("analysis._checks", "ParameterError"), ("analysis.systems.files", "SystemFileError"),
              ("reproduce.outdir", "OutDirError"))
MAX_MESSAGE = 400   # characters of one error line (every quote in it is capped at 80)


def _one_line(message: str) -> str:
    """An error message as the one line the CLI prints: whitespace folded, at most MAX_MESSAGE."""
    line = " ".join(message.split())
    if len(line) > MAX_MESSAGE:
        line = line[:MAX_MESSAGE - 25] + f"... ({len(line)} chars)"
    return line


def _is(exc: BaseException, names) -> bool:
    return any(isinstance(exc, getattr(sys.modules[m], n)) for m, n in names if m in sys.modules)


def _error(exc: BaseException) -> tuple[int, str] | None:
    """(exit code, message) for an exception the CLI answers with one line, else None."""
    if _is(exc, _BAD_INPUT):
        return 2, str(exc)
    if isinstance(exc, KeyError) and exc.args and isinstance(exc.args[0], str):
        return 2, exc.args[0]
    if isinstance(exc, OSError) and exc.errno is not None:
        where = exc.filename if exc.filename is not None else "the output"
        return 1, (f"cannot write {where}: {exc.strerror or exc} (the previous output, if any, "
                   f"is left as it was)")
    if isinstance(exc, TimeoutError):
        return 2, f"timed out: {exc}"
    return None


def main(argv: list[str] | None = None) -> int:
    try:
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:   # not the main thread: leave SIGTERM to the caller
        previous = None
    if hasattr(signal, "SIGXFSZ"):
        try:   # past RLIMIT_FSIZE a write fails with EFBIG (one line) instead of killing us
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        except ValueError:
            pass
    shown = warnings.showwarning
    try:
        args = _parser().parse_args(argv)
        warnings.showwarning = _show_warning   # the documented hook for how warnings print
        code = COMMANDS[args.command](args)
    except KeyboardInterrupt as exc:
        print("reproduce: interrupted", file=sys.stderr)
        return 143 if isinstance(exc, Terminated) else 130
    except Exception as exc:
        answer = _error(exc)
        if answer is None:
            raise
        code, message = answer
        line = _one_line(message)
        print(f"reproduce: error: {line}", file=sys.stderr)
        return code
    finally:
        warnings.showwarning = shown
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    return code or 0


if __name__ == "__main__":
    sys.exit(main())
