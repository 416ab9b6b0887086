"""Sum-of-squares programs for (23a)-(23c), and their exact re-verification.

A polynomial p(eta) with coefficients affine in decision variables is SOS if
p = z(eta)^T Q z(eta) with Q PSD (Gram matrix). The programs are built in cvxpy
and solved by clarabel (or SCS, for the benchmark). A solver's status is never
the verdict: after the solve,

1. numeric check: the Gram matrix's least eigenvalue and the identity residual;
2. exact check: the decision variables are rounded to rationals, the target
   polynomial is recomputed exactly, the rounded Gram matrix is projected onto
   the affine set {Q : z^T Q z = p} exactly (the constraints touch disjoint
   entry sets, so the orthogonal projection spreads each monomial's residual
   evenly over its entries), and Q is shown PSD by an exact LDL^T in fractions.

Only step 2 makes a certificate `verified`.
"""
from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field
from fractions import Fraction

import cvxpy as cp
import numpy as np
import sympy as sp

# Rounding: decision values are rationalised with this denominator bound; large
# enough that rounding moves them by <= 1e-9, far below the solvers' 1e-8 accuracy.
DENOMINATOR = 10**9


def frac(x: float, denominator: int = DENOMINATOR) -> Fraction:
    return Fraction(float(x)).limit_denominator(denominator)


def monomials(nvars: int, lo: int, hi: int) -> list[tuple[int, ...]]:
    """Exponent tuples of total degree lo..hi, graded order."""
    out = []
    for d in range(lo, hi + 1):
        out += sorted((e for e in itertools.product(range(d + 1), repeat=nvars) if sum(e) == d),
                      reverse=True)
    return out


def _add(a, b):
    return tuple(x + y for x, y in zip(a, b))


@dataclass(frozen=True)
class GramStructure:
    """basis : exponent tuples z_i; pairs : monomial -> ordered index pairs (i, j) with z_i z_j = it."""
    basis: tuple[tuple[int, ...], ...]
    pairs: dict

    @property
    def size(self) -> int:
        return len(self.basis)


def gram_structure(support: set[tuple[int, ...]], nvars: int) -> GramStructure:
    """The Gram basis for a polynomial with this support: degrees from half the least to half the largest.

    Sound choice: in a sum of squares the lowest (highest) homogeneous parts of the
    squared polynomials square to the lowest (highest) part of the sum, never cancel.
    """
    degs = [sum(e) for e in support] or [0]
    basis = monomials(nvars, min(degs) // 2, (max(degs) + 1) // 2)
    pairs: dict = {}
    for i, a in enumerate(basis):
        for j, b in enumerate(basis):
            pairs.setdefault(_add(a, b), []).append((i, j))
    return GramStructure(tuple(basis), pairs)


def coefficients(expr: sp.Expr, syms) -> dict[tuple[int, ...], sp.Expr]:
    """{exponent: coefficient} of a polynomial in syms (coefficients may hold decision symbols)."""
    poly = sp.Poly(sp.expand(expr), *syms)
    return {m: c for m, c in poly.terms() if c != 0}


def _affine(c: sp.Expr, decision: dict[sp.Symbol, cp.Expression]):
    """A sympy expression affine in the decision symbols, as a cvxpy expression."""
    c = sp.expand(c)
    out = float(c.subs({s: 0 for s in decision}))
    for s, var in decision.items():
        k = c.coeff(s)
        if k != 0:
            out = out + float(k) * var
    return out


def sos_constraints(expr: sp.Expr, syms, decision: dict[sp.Symbol, cp.Expression]):
    """cvxpy constraints for `expr` SOS in syms; returns (constraints, Q variable, structure)."""
    coeffs = coefficients(expr, syms)
    gs = gram_structure(set(coeffs), len(syms))
    q = cp.Variable((gs.size, gs.size), PSD=True)
    cons = []
    for mono, idx in gs.pairs.items():
        lhs = sum(q[i, j] for i, j in idx)
        cons.append(lhs == _affine(coeffs.get(mono, sp.Integer(0)), decision))
    missing = set(coeffs) - set(gs.pairs)
    if missing:
        raise ValueError(f"monomials {sorted(missing)} cannot appear in an SOS with basis {gs.basis}")
    return cons, q, gs


def project_exact(q: list[list[Fraction]], target: dict, gs: GramStructure) -> list[list[Fraction]]:
    """Orthogonal projection of q onto {Q : sum_{(i,j) in pairs[m]} Q_ij = target[m] for all m}, exactly."""
    out = [row[:] for row in q]
    for mono, idx in gs.pairs.items():
        want = Fraction(target.get(mono, 0))
        have = sum((out[i][j] for i, j in idx), Fraction(0))
        step = (want - have) / len(idx)
        if step:
            for i, j in idx:
                out[i][j] += step
    return out


def ldl_psd(q: list[list[Fraction]]) -> tuple[bool, Fraction | None]:
    """Exact PSD test by symmetric Gaussian elimination; returns (psd, least pivot)."""
    a = [row[:] for row in q]
    m = len(a)
    if any(a[i][j] != a[j][i] for i in range(m) for j in range(m)):
        return False, None
    least = None
    for k in range(m):
        piv = a[k][k]
        least = piv if least is None else min(least, piv)
        if piv < 0:
            return False, piv
        if piv == 0:
            if any(a[k][j] != 0 for j in range(k + 1, m)):
                return False, piv
            continue
        for i in range(k + 1, m):
            f = a[i][k] / piv
            if f:
                for j in range(k, m):
                    a[i][j] -= f * a[k][j]
    return True, least


@dataclass(frozen=True)
class GramCheck:
    """Re-verification of one SOS constraint after the solve."""
    n_monomials: int
    min_eig: float            # least eigenvalue of the solver's Q
    residual: float           # max |coefficient mismatch| of the solver's Q
    exact_psd: bool           # the exactly projected rational Q is PSD
    least_pivot: float        # its least LDL pivot (0.0 if none)


def recheck(q_value: np.ndarray, expr_exact: sp.Expr, syms, gs: GramStructure,
            expr_solver: sp.Expr | None = None) -> GramCheck:
    """Numeric and exact re-verification of `expr_exact` = z^T Q z, Q PSD.

    The residual is taken against `expr_solver` (the target at the solver's own
    decision values) when given, else against `expr_exact`.
    """
    target = {m: Fraction(int(c.p), int(c.q)) for m, c in coefficients(expr_exact, syms).items()}
    numeric = {m: float(c) for m, c in coefficients(
        expr_exact if expr_solver is None else expr_solver, syms).items()}
    qs = 0.5 * (q_value + q_value.T)
    resid = max((abs(sum(qs[i, j] for i, j in idx) - numeric.get(mono, 0.0))
                 for mono, idx in gs.pairs.items()), default=0.0)
    min_eig = float(np.linalg.eigvalsh(qs).min()) if qs.size else 0.0
    rounded = [[frac(qs[i, j]) for j in range(gs.size)] for i in range(gs.size)]
    rounded = [[(rounded[i][j] + rounded[j][i]) / 2 for j in range(gs.size)] for i in range(gs.size)]
    projected = project_exact(rounded, target, gs)
    psd, piv = ldl_psd(projected)
    return GramCheck(gs.size, min_eig, float(resid), psd, float(piv) if piv is not None else 0.0)


@dataclass(frozen=True)
class Solve:
    """What one cvxpy solve returned."""
    status: str
    solver: str
    seconds: float
    values: dict = field(default_factory=dict)


def solve(problem: cp.Problem, solver: str = "CLARABEL") -> Solve:
    t0 = time.perf_counter()
    try:
        problem.solve(solver=solver)
        status = problem.status
    except cp.error.SolverError as exc:
        status = f"solver error: {exc}"
    return Solve(status=str(status), solver=solver, seconds=time.perf_counter() - t0)
