"""`reproduce`: a thin command line over reproduce.build."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from analysis.params import ParameterError
from analysis.systems.files import SystemFileError
from reproduce.paths import DEFAULT_OUT


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="reproduce", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    everything = sub.add_parser("all", help="rebuild claims.json, the report and every figure")
    everything.add_argument("--params", metavar="FILE", help="TOML overriding the paper's parameters")
    everything.add_argument("--out", metavar="DIR", type=Path, default=None,
                            help=f"output folder (default {DEFAULT_OUT})")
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
    listing = sub.add_parser("list", help="list the claims (id, equations, module)")
    listing.add_argument("--equation", metavar="EQ",
                         help="only the claims that check this equation, e.g. 47 or 64b "
                              "(47 also matches 47a)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "all":
            from reproduce.build import build_all, update_readme
            out = args.out or DEFAULT_OUT
            result = build_all(args.params, out)
            if args.params is None and args.out is None:
                update_readme(result.records)
            from claims._registry import count_by_kind, counts_line
            print(f"wrote {result.layout.out}: {len(result.records)} records "
                  f"({counts_line(count_by_kind(result.records))}), {len(result.figures)} figures")
        elif args.command == "claim":
            from reproduce.build import one_claim
            record = one_claim(args.id, args.params)
            print(f"{record.id} ({', '.join(record.equations)}): {record.status.value}")
            print(record.finding)
            print(json.dumps({"printed": record.printed, "recomputed": record.recomputed,
                              "evidence": record.evidence}, indent=2))
        elif args.command == "audit":
            from reproduce._progress import progress
            from reproduce.summary import audit
            path = None if args.file in ("-", "paper") else args.file
            text, code = audit(path, args.simulate, args.json, progress=progress)
            print(text)
            return code
        elif args.command == "compare":
            from reproduce._progress import progress
            from reproduce.compare import compare
            print(compare(args.a, args.b, args.full, progress=progress))
        elif args.command == "system":
            from reproduce.build import system_report
            print(system_report(args.file, args.params))
        else:
            from claims import all_claims, by_equation
            claims = all_claims() if args.equation is None else by_equation(args.equation)
            if not claims:
                print(f"reproduce: error: no claim checks equation {args.equation!r}", file=sys.stderr)
                return 2
            for c in claims:
                print(f"{c.id:28s} {', '.join(c.equations):24s} {c.module}")
    except (ParameterError, SystemFileError) as exc:
        print(f"reproduce: error: {exc}", file=sys.stderr)
        return 2
    except KeyError as exc:
        print(f"reproduce: error: {exc.args[0]}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
