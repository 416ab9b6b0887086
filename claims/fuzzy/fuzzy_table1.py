"""Table 1: the printed rule base against the Macvicar-Whelan pattern, cell by cell."""
from analysis.fuzzy import rules as R
from analysis.fuzzy.inference import RuleBase, largest_rise
from claims import Status, Verdict, claim

PRINTED = [list(row) for row in R.printed()]


def _coded(rows):
    return tuple(tuple(R.code(t) for t in row) for row in rows)


def _flags(s: R.Structure) -> dict:
    return {"complete": s.complete, "antisymmetric": s.antisymmetric,
            "rows_monotone": s.rows_monotone, "columns_monotone": s.columns_monotone,
            "zero_diagonal": s.zero_diagonal}


def _surface(table) -> dict:
    """The table is monotone; whether the Mamdani surface it induces is (side finding)."""
    along_e, along_de = largest_rise(RuleBase.from_table(table))
    return {"note": "largest rise of the normalised Mamdani map (min, clip, max, centroid) along "
                    "e and along de/dt on a 301 x 301 grid; > 0 means the surface is not "
                    "monotone although the table is",
            "along_e": {"amount": along_e.amount, "from": along_e.start, "to": along_e.end},
            "along_de": {"amount": along_de.amount, "from": along_de.start, "to": along_de.end}}


@claim(id="fuzzy-table1-macvicar-whelan", equations=["Table 1"],
       statement="Table 1 is the Macvicar-Whelan rule base [33]: u(-e, -de) = -u(e, de), "
                 "u non-increasing along every row (e) and column (de/dt), and ZE exactly on "
                 "the diagonal e + de/dt = 0.",
       printed=PRINTED, expect="corrected")
def macvicar_whelan(ctx, printed=PRINTED):
    rows = _coded(printed)
    short = R.short_rows(rows)
    mismatches = R.printed_mismatches(rows)
    wrong = [m for m in mismatches if m[2] != "missing"]
    cells = {"printed_cells": sum(len(r) for r in rows), "mismatched_cells": [list(m) for m in wrong],
             "missing_cells": [list(m) for m in mismatches if m[2] == "missing"]}
    if not short:
        s = R.structure(rows)
        ok = s.macvicar_whelan and not mismatches
        return Verdict(
            Status.HOLDS if ok else Status.REFUTED, recomputed=_flags(s),
            finding=("every cell equals sat(-(e + de)) and the structure holds" if ok else
                     f"{len(wrong)} cells differ from Macvicar-Whelan; structure {_flags(s)}"),
            evidence={**cells, "violations": [list(v) for v in s.violations[:20]]})
    if len(short) != 1 or len(rows[short[0]]) != len(R.TERMS) - 1:
        return Verdict(Status.REFUTED, recomputed={"short_rows": list(short)},
                       finding=f"rows {[R.TERMS[i] for i in short]} lack cells; the table cannot be "
                               "completed by one lost cell", evidence=cells)
    results = []
    for reading in R.readings():
        s = R.structure(R.complete(reading, rows))
        results.append({"reading": reading.name, **_flags(s), "macvicar_whelan": s.macvicar_whelan,
                        "violations": len(s.violations)})
    fitting = [r["reading"] for r in results if r["macvicar_whelan"]]
    repair = R.pattern_reading(rows)
    repaired = R.structure(R.complete(repair, rows))
    row_name = R.TERMS[short[0]]
    ok = repaired.macvicar_whelan and not wrong
    status = Status.CORRECTED if ok else Status.REFUTED
    finding = (f"row de={row_name} is printed with 6 entries for 7 columns; the {cells['printed_cells']} printed cells "
               f"all equal the Macvicar-Whelan value when left-aligned, and only {len(fitting)} of "
               f"{len(results)} readings of the lost cell ({'; '.join(fitting)}) gives the "
               f"Macvicar-Whelan structure" if ok else
               f"{len(wrong)} printed cells differ from Macvicar-Whelan; the structure fails "
               f"under every reading but {fitting}")
    return Verdict(
        status, recomputed={"repair": repair.name, **_flags(repaired),
                            "readings_with_structure": fitting},
        finding=finding,
        evidence={**cells, "short_row": row_name,
                  "correction": f"row {row_name}, column e={R.TERMS[repair.gap]}: "
                                f"{R.term(repair.fill)} (the Macvicar-Whelan value); the suite's "
                                "simulations use this table",
                  "repaired_table": [[R.term(v) for v in row] for row in R.complete(repair, rows)],
                  "readings": results,
                  "inferred_surface": _surface(R.complete(repair, rows)),
                  "rerun": "reproduce claim fuzzy-table1-macvicar-whelan"})
