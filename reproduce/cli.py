"""`reproduce`: a thin command line over reproduce.build.

Exit codes: 0 done (`audit`: the guarantee applies), 1 (`audit` only) the guarantee does not
apply, 2 bad input (one line on stderr: parameters, files, --out, a run
too large without --force), 130 interrupted (SIGINT), 143 terminated (SIGTERM).
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import warnings
from pathlib import Path

from analysis.params import ParameterError
from analysis.systems import SystemFileError
from reproduce.outdir import OutDirError
from reproduce.paths import SOURCE_TREE, default_out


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
    everything.add_argument("--force", action="store_true",
                            help="run even if the estimate exceeds an hour or the memory")
    one = sub.add_parser("claim", help="run one claim and print its evidence")
    one.add_argument("id")
    one.add_argument("--params", metavar="FILE")
    system = sub.add_parser("system", help="check Theorem 4's zero-dynamics hypotheses on your system file")
    system.add_argument("file", help="TOML system file (layout: analysis/systems/files.py, examples: analysis/systems/*.toml)")
    system.add_argument("--params", metavar="FILE", help="for the reference of the tracking check")
    audit = sub.add_parser("audit", help="what Theorem 4 guarantees for a parameter file, on one "
                                         "screen (exit 0: applies, 1: does not, 2: bad input)")
    audit.add_argument("file", help="TOML parameter file, or - / paper for the paper's")
    audit.add_argument("--simulate", action="store_true",
                       help="also run the simulations (Monte Carlo: simulated region, actuator demand)")
    audit.add_argument("--json", action="store_true", help="print the summary as JSON")
    comp = sub.add_parser("compare", help="records whose status or headline numbers differ "
                                          "between two parameter files (- or paper: the paper's)")
    comp.add_argument("a")
    comp.add_argument("b")
    comp.add_argument("--full", action="store_true",
                      help="every claim, including the Monte Carlo, the fuzzy sweep and the systems")
    sw = sub.add_parser("sweep", help="design charts: the claims over a grid of parameters (dask)")
    sw.add_argument("spec", help="sweep spec TOML (layout: reproduce/sweep/spec.py, examples/)")
    sw.add_argument("--out", metavar="DIR", help="output folder (default sweep-out/<spec stem>/)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="an existing dask scheduler")
    sw.add_argument("--workers", metavar="N", type=int, help="local workers (default: one per core)")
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


def _all(args) -> None:
    from analysis.params import load
    from reproduce import budget, outdir
    from reproduce.build import build_all, update_readme
    from reproduce.paths import ROOT
    from claims._registry import count_by_kind, counts_line
    out = outdir.check(args.out or default_out(args.params), ROOT)
    params = load(args.params)
    why = None if args.force else budget.refusal(params)
    if why:
        raise ParameterError(why)
    _warm()   # after every input check: a bad input is refused before any compiling
    result = build_all(args.params, out)
    if args.params is None and args.out is None and SOURCE_TREE:
        update_readme(result.records)
    print(f"wrote {result.layout.out}: {len(result.records)} records "
          f"({counts_line(count_by_kind(result.records))}), {len(result.figures)} figures")


def _claim(args) -> None:
    from reproduce.build import one_claim
    record = one_claim(args.id, args.params)   # a simulating claim announces a compile
    print(f"{record.id} ({', '.join(record.equations)}): {record.status.value}")
    print(record.finding)
    print(json.dumps({"printed": record.printed, "recomputed": record.recomputed,
                      "evidence": record.evidence}, indent=2))


def _system(args) -> None:
    from reproduce.build import system_report
    print(system_report(args.file, args.params))


def _audit(args) -> int:
    """Exit 0 when Theorem 4's guarantee applies to the file's parameters, 1 when not."""
    from reproduce._progress import progress
    from reproduce.summary import audit
    path = None if args.file in ("-", "paper") else args.file
    if args.simulate:
        from analysis.params import load
        load(path)
        _warm()
    text, code = audit(path, args.simulate, args.json, progress=progress)
    print(text)
    return code


def _compare(args) -> None:
    from reproduce._progress import progress
    from reproduce.compare import compare
    print(compare(args.a, args.b, args.full, progress=progress))


def _sweep(args) -> None:
    from reproduce.sweep import sweep
    r = sweep(args.spec, args.out, scheduler=args.scheduler, workers=args.workers)
    print(f"wrote {r.layout.out}: {len(r.rows)} points ({r.computed} computed, "
          f"{r.cached} cached, {r.errors} with errors), {len(r.figures)} figures")


def _design(args) -> None:
    from reproduce.design import design
    r = design(args.spec, args.out, scheduler=args.scheduler, workers=args.workers, local=args.local)
    feasible = sum(bool(row.get("feasible")) for row in r.rows)
    print(f"wrote {r.out}: {len(r.rows)} designs evaluated, {feasible} feasible, "
          f"{len(r.front)} in the Pareto set ({len(r.files)} parameter files)")


def _warmup(args) -> None:
    due = _warm()
    print("simulation kernel " + ("compiled" if due else "loaded from numba's cache"))


def _warm() -> bool:
    """Compile (or load) the simulation kernel up front, saying so on stderr when due."""
    from analysis.simulation.core import warmup
    return warmup(notify=lambda message: print(message, file=sys.stderr, flush=True))


def _list(args) -> None:
    from claims import all_claims, by_equation
    claims = all_claims() if args.equation is None else by_equation(args.equation)
    if not claims:
        raise KeyError(f"no claim checks equation {args.equation!r}")
    for c in claims:
        print(f"{c.id:28s} {', '.join(c.equations):24s} {c.module}")


COMMANDS = {"all": _all, "claim": _claim, "system": _system, "audit": _audit,
            "compare": _compare, "sweep": _sweep, "design": _design, "warmup": _warmup, "list": _list}


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """The kernel's compile notice as one line on stderr; other warnings as Python shows them."""
    from analysis.simulation.core import KernelCompiling
    if issubclass(category, KernelCompiling):
        print(f"reproduce: {message}", file=sys.stderr, flush=True)
    else:
        _PYTHON_SHOWWARNING(message, category, filename, lineno, file, line)


_PYTHON_SHOWWARNING = warnings.showwarning


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    warnings.showwarning = _show_warning   # the documented hook for how warnings print
    try:
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:   # not the main thread: leave SIGTERM to the caller
        previous = None
    try:
        code = COMMANDS[args.command](args)
    except (ParameterError, SystemFileError, OutDirError) as exc:
        print(f"reproduce: error: {exc}", file=sys.stderr)
        return 2
    except KeyError as exc:
        print(f"reproduce: error: {exc.args[0]}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print("reproduce: interrupted", file=sys.stderr)
        return 143 if isinstance(exc, Terminated) else 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    return code or 0


if __name__ == "__main__":
    sys.exit(main())
