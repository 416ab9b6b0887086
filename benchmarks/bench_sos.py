"""Time per certificate of (23a)-(23c) against the problem size, clarabel against SCS.

Family: eta in R^d with eta_i' = -eta_i - eta_i^(2k+1) + eta_{i+1}/10 (a stable chain),
so the Gram basis has every monomial of degree 1..k+1 in d variables. For each
problem and solver: the solver's own time (cvxpy solve, both SOS programs of the
certificate) and the whole certificate (building the program, solving, and the
exact rational re-verification). Ratios are against clarabel on the same problem,
in the same run.

    /tmp/venv/bin/python benchmarks/bench_sos.py
"""
from __future__ import annotations

import time

import sympy as sp

from analysis.systems.constants import v0_program
from reproduce._progress import progress

SIZES = [(1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (6, 1), (2, 2), (3, 2), (4, 2)]
SOLVERS = ("CLARABEL", "SCS")


def chain(d: int, k: int):
    eta = sp.symbols(f"eta1:{d + 1}", real=True)
    field = [-e - e ** (2 * k + 1) + (eta[i + 1] / 10 if i + 1 < d else 0) for i, e in enumerate(eta)]
    return sp.Matrix(field), eta


def main() -> int:
    lines = [f"{'d':>2} {'deg':>3} {'monomials':>9} | "
             + " | ".join(f"{s:>8} solve  total ok backoff" for s in SOLVERS)
             + " | SCS/clarabel solve  total"]
    for d, k in progress(SIZES, "bench_sos", force=True):
        field, eta = chain(d, k)
        cells, solve, total = [], {}, {}
        for solver in SOLVERS:
            t0 = time.perf_counter()
            cert = v0_program(field, eta, solver)
            total[solver] = time.perf_counter() - t0
            solve[solver] = cert.seconds
            cells.append(f"{'':>8} {solve[solver]:5.3f} {total[solver]:6.3f} "
                         f"{'y' if cert.verified else 'n':>2} {cert.backoff or 0:7.0e}")
        lines.append(f"{d:>2} {2 * k + 2:>3} {cert.n_monomials:>9} | " + " | ".join(cells)
                     + f" | {'':>12} {solve['SCS'] / solve['CLARABEL']:5.2f} "
                     f"{total['SCS'] / total['CLARABEL']:6.2f}")
    print("\n".join(lines))
    print("solve: the (23b) program's cvxpy solve (the D > 0 program is skipped: D = 1 here); "
          "total: the whole certificate incl. exact re-verification; backoff: the relative "
          "back-off of m3 at which the exact check first passed (more tries, more time)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
