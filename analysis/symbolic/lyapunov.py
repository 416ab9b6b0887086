"""The companion matrix (14), its Hurwitz test and the Lyapunov equation (16),
in exact rational arithmetic."""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import sympy as sp


def companion(gains) -> sp.Matrix:
    """A_pvc of Eq. (14): ones on the superdiagonal, last row -n_1 .. -n_r."""
    r = len(gains)
    a = sp.zeros(r, r)
    for i in range(r - 1):
        a[i, i + 1] = 1
    for j, n in enumerate(gains):
        a[r - 1, j] = -sp.sympify(n)
    return a


def hurwitz_minors(gains) -> list[sp.Rational]:
    """Leading principal minors of the Hurwitz matrix of s^r + n_r s^{r-1} + ... + n_1.

    The polynomial is Hurwitz iff all are > 0 (Routh-Hurwitz); exact for rational gains.
    """
    coeffs = [sp.Integer(1)] + [sp.sympify(n) for n in reversed(gains)]  # a0=1, a1=n_r, ...
    r = len(gains)

    def a(k):
        return coeffs[k] if 0 <= k <= r else sp.Integer(0)

    h = sp.Matrix(r, r, lambda i, j: a(2 * j - i + 1))
    return [sp.nsimplify(h[:k, :k].det()) for k in range(1, r + 1)]


def companion_roots(gains) -> tuple[sp.Expr, ...]:
    """The exact roots of s^r + n_r s^{r-1} + ... + n_1 (the eigenvalues of A_pvc, Eq.
    (14)), each as often as its multiplicity.

    sympy factors the rational polynomial and isolates the roots of each square-free
    factor (CRootOf or radicals), so a repeated root, e.g. the critically damped
    (s + a)^3, is an ordinary answer here, where Newton-type root finders (nroots) fail
    to converge on it.
    """
    poly = characteristic(gains)
    return tuple(poly.all_roots(multiple=True, radicals=False)) if poly.degree() > 0 else ()


def characteristic(gains) -> sp.Poly:
    """s^r + n_r s^{r-1} + ... + n_1 over the rationals (A_pvc's characteristic polynomial)."""
    coeffs = [sp.Integer(1)] + [sp.nsimplify(sp.sympify(n), rational=True) for n in reversed(gains)]
    return sp.Poly(coeffs, sp.Symbol("s"), domain=sp.QQ)


def _axis_roots(factor: sp.Poly) -> int:
    """How many roots of the square-free rational `factor` lie exactly on the imaginary
    axis: the real roots w of gcd(Re p(iw), Im p(iw)), counted exactly."""
    w = sp.Symbol("w", real=True)
    value = sp.expand(factor.as_expr().subs(factor.gen, sp.I * w))
    re, im = (sp.Poly(part, w, domain=sp.QQ) for part in value.as_real_imag())
    g = sp.gcd(re, im) if not im.is_zero else re
    return g.count_roots() if g.degree() > 0 else 0


def _factor_values(factor: sp.Poly, digits: int) -> list[complex]:
    """The roots of a square-free rational factor as complex numbers. mpmath's polyroots
    (nroots) converges on simple roots; its answer is kept only where the roots it puts
    exactly on the imaginary axis are as many as the exact count says, else the exact
    isolated roots (CRootOf, slow) are evaluated instead."""
    values = [complex(z) for z in factor.nroots(n=digits, maxsteps=200)]
    if sum(z.real == 0.0 for z in values) == _axis_roots(factor):
        return values
    return [complex(sp.N(z, digits)) for z in factor.all_roots(radicals=False)]


def companion_eigenvalues(gains, digits: int = 30) -> tuple[complex, ...]:
    """The eigenvalues of A_pvc as complex numbers, sorted by (real, imaginary) part.

    The polynomial is split exactly into square-free factors (so a repeated root, e.g. the
    critically damped (s + a)^3, is found once per factor and repeated by its
    multiplicity), each factor's simple roots found to `digits` digits, and the roots on
    the imaginary axis decided exactly (a root there has real part exactly 0). Should
    sympy fail on some input, numpy's eigenvalues of the companion matrix (LAPACK, which
    cannot fail to converge on a repeated root; such a root then carries a perturbation
    of about eps^(1/m)).
    """
    try:
        values = [z for f, m in characteristic(gains).sqf_list()[1] for z in _factor_values(f, digits) * m]
    except Exception:   # any sympy failure falls back to the always-defined numeric answer
        import numpy as np
        values = list(np.linalg.eigvals(np.array(companion([float(n) for n in gains]), dtype=float)))
    return tuple(sorted(values, key=lambda z: (z.real, z.imag)))


def spectral_abscissa(gains) -> float:
    """max Re of the eigenvalues of A_pvc (exactly 0 for a root on the imaginary axis)."""
    return max(z.real for z in companion_eigenvalues(gains))


def lyapunov_exact(a: sp.Matrix, q: sp.Matrix | None = None) -> sp.Matrix:
    """The symmetric P with A^T P + P A = -Q (Q = I by default), solved exactly."""
    r = a.shape[0]
    q = sp.eye(r) if q is None else q
    unknowns = sp.symbols(f"p0:{r * (r + 1) // 2}")
    p = sp.zeros(r, r)
    k = 0
    for i in range(r):
        for j in range(i, r):
            p[i, j] = p[j, i] = unknowns[k]
            k += 1
    equations = a.T * p + p * a + q
    sol = sp.solve([equations[i, j] for i in range(r) for j in range(i, r)], unknowns, dict=True)
    if len(sol) != 1:
        raise ValueError("Lyapunov equation has no unique solution (A has eigenvalues summing to 0)")
    return p.subs(sol[0])


@dataclass(frozen=True)
class EigenBounds:
    """Rigorous rational enclosures [lo, hi] of each eigenvalue of a symmetric rational matrix."""
    intervals: tuple[tuple[Fraction, Fraction], ...]

    @property
    def min(self) -> tuple[Fraction, Fraction]:
        return self.intervals[0]

    @property
    def max(self) -> tuple[Fraction, Fraction]:
        return self.intervals[-1]

    def mid(self, k: int) -> float:
        """Midpoint of the k-th enclosure (negative k counts from the largest)."""
        lo, hi = self.intervals[k]
        return float((lo + hi) / 2)


def eigen_bounds(m: sp.Matrix, eps: Fraction = Fraction(1, 10**15)) -> EigenBounds:
    """Isolate the real roots of the characteristic polynomial to width `eps`.

    Exact: sympy's real-root isolation on the rational polynomial; a repeated
    eigenvalue appears once per multiplicity.
    """
    lam = sp.Symbol("lam")
    poly = sp.Poly(m.charpoly(lam).as_expr(), lam)
    out = []
    for (lo, hi), mult in poly.intervals(eps=sp.Rational(eps.numerator, eps.denominator)):
        out += [(Fraction(int(lo.p), int(lo.q)), Fraction(int(hi.p), int(hi.q)))] * mult
    return EigenBounds(tuple(sorted(out)))


def is_positive_definite(m: sp.Matrix) -> bool:
    """Sylvester's criterion, exact."""
    return all(m[:k, :k].det() > 0 for k in range(1, m.shape[0] + 1))
