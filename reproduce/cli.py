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
    sub.add_parser("warmup", help="compile the simulation kernel now (otherwise the first "
                                  "simulating command does, once)")
    listing = sub.add_parser("list", help="list the claims (id, equations, module)")
    listing.add_argument("--equation", metavar="EQ",
                         help="only the claims that check this equation, e.g. 47 or 64b "
                              "(47 also matches 47a)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command in ("all", "claim", "warmup"):
            from analysis.simulation.core import warmup
            due = warmup(notify=lambda message: print(message, file=sys.stderr, flush=True))
            if args.command == "warmup":
                print("simulation kernel " + ("compiled" if due else "loaded from numba's cache"))
        if args.command == "warmup":
            pass
        elif args.command == "all":
            from reproduce.build import build_all, update_readme
            out = args.out or DEFAULT_OUT
            result = build_all(args.params, out)
            if args.params is None and args.out is None:
                update_readme(result.records)
            from reproduce.writers import summary
            counts = {k: v for k, v in summary(result.records).items() if v}
            print(f"wrote {result.layout.out}: {len(result.records)} claims "
                  f"({', '.join(f'{k} {v}' for k, v in sorted(counts.items()))}), "
                  f"{len(result.figures)} figures")
        elif args.command == "claim":
            from reproduce.build import one_claim
            record = one_claim(args.id, args.params)
            print(f"{record.id} ({', '.join(record.equations)}): {record.status.value}")
            print(record.finding)
            print(json.dumps({"printed": record.printed, "recomputed": record.recomputed,
                              "evidence": record.evidence}, indent=2))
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
