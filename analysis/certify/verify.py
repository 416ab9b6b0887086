"""Exact re-verification of an invariant-ellipsoid certificate {e_bar' P e_bar <= c}.

Nothing here trusts the solver: P, the multiplier lambda and the level c are rationals
and every check is exact (Fractions; PSD by the exact LDL^T of analysis.systems.sos):

1. P is positive definite (every LDL^T pivot > 0);
2. the S-procedure LMI  [A'P + PA + lambda P, P B; B'P, -lambda / w_bar^2] <= 0 holds
   (B = (0, 0, 1)); then along (34b), for every |w| <= w_bar,
   sigma V' <= -lambda (V - w^2 / w_bar^2) <= -lambda (V - 1), so every level c >= 1 is
   invariant (with w_bar = 0 the LMI is A'P + PA + lambda P <= 0 and any c > 0 is);
3. the level is one the LMI makes invariant (c >= 1 when w_bar > 0);
4. the set lies in the pitch slab: max over the set of |e_bar2| = sqrt(c (P^-1)_22) <= slab;
5. optionally, |u| of (21) stays within the actuator limit on the set (`actuator_bound`).
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from analysis.certify.problem import RegionProblem, sqrt_lower, sqrt_upper
from analysis.systems.sos import ldl_psd

Matrix = tuple[tuple[Fraction, ...], ...]


def _mul(a, b):
    return tuple(tuple(sum((a[i][k] * b[k][j] for k in range(len(b))), Fraction(0))
                       for j in range(len(b[0]))) for i in range(len(a)))


def _t(a):
    return tuple(zip(*a))


def inverse(m: Matrix) -> Matrix:
    """The exact inverse of a nonsingular rational matrix (Gauss-Jordan in Fractions)."""
    size = len(m)
    aug = [list(row) + [Fraction(int(i == j)) for j in range(size)] for i, row in enumerate(m)]
    for col in range(size):
        piv = next((r for r in range(col, size) if aug[r][col] != 0), None)
        if piv is None:
            raise ZeroDivisionError("singular matrix")
        aug[col], aug[piv] = aug[piv], aug[col]
        lead = aug[col][col]
        aug[col] = [v / lead for v in aug[col]]
        for r in range(size):
            if r != col and aug[r][col] != 0:
                f = aug[r][col]
                aug[r] = [v - f * w for v, w in zip(aug[r], aug[col])]
    return tuple(tuple(row[size:]) for row in aug)


def invariance_matrix(P: Matrix, multiplier: Fraction, problem: RegionProblem) -> Matrix:
    """The S-procedure matrix of item 2 (shape 4 x 4, or 3 x 3 when w_bar = 0); <= 0 certifies."""
    A = problem.A
    ap = _mul(_t(A), P)
    top = tuple(tuple(ap[i][j] + ap[j][i] + multiplier * P[i][j] for j in range(3))
                for i in range(3))
    if problem.w_bar == 0:
        return top
    pb = tuple(P[i][2] for i in range(3))
    return tuple(top[i] + (pb[i],) for i in range(3)) + \
        (pb + (-multiplier / problem.w_bar**2,),)


def actuator_bound(Q: Matrix, level: Fraction, problem: RegionProblem) -> Fraction | None:
    """A rational upper bound of |u| of (21) over the states whose e_bar lies in
    {e' P e <= level} (Q = P^-1), for every t, or None if the set reaches |x2| = pi/2.

    (21) for (61) reads u = x3^2 tan x2 / k - x3 / (a k) - sin x2 / (b k)
    - (y_t''' - sigma^-3 (n . e_bar)) / (c k cos x2); on the set |sin x2| <= S =
    (|y_t'| + max|e_bar2| / sigma) / |c|, cos x2 >= sqrt(1 - S^2), |x3| <= (|y_t''| +
    max|e_bar3| / sigma^2) / (|c| cos x2), |n . e_bar| <= sqrt(level n' Q n); each term
    is bounded separately (conservative: the maxima need not occur together).
    """
    s = problem.sigma
    c, a, b, k = (abs(v) for v in problem.model)
    r1, r2, r3 = problem.ref_rate
    n = problem.gains
    e2 = sqrt_upper(level * Q[1][1])
    e3 = sqrt_upper(level * Q[2][2])
    nqn = sum((n[i] * Q[i][j] * n[j] for i in range(3) for j in range(3)), Fraction(0))
    lin = sqrt_upper(level * nqn)
    sin_hi = (r1 + e2 / s) / c
    if sin_hi >= 1:
        return None
    cos_lo = sqrt_lower(1 - sin_hi**2)
    if cos_lo <= 0:
        return None
    tan_hi = sin_hi / cos_lo
    x3 = (r2 + e3 / s**2) / (c * cos_lo)
    return x3**2 * tan_hi / k + x3 / (a * k) + sin_hi / (b * k) + (r3 + lin / s**3) / (c * k * cos_lo)


@dataclass(frozen=True)
class Verification:
    """The exact checks 1-5 of the module docstring, each with its margin."""
    p_positive_definite: bool
    p_least_pivot: Fraction | None
    invariance: bool
    invariance_least_pivot: Fraction | None
    level_invariant: bool
    pitch_contained: bool
    pitch_margin: Fraction            # slab^2 - level (P^-1)_22 (>= 0 when contained)
    actuator_within: bool | None      # None when no actuator limit was asked for
    actuator_bound: Fraction | None   # the bound of |u| on the set [rad]

    @property
    def ok(self) -> bool:
        return (self.p_positive_definite and self.invariance and self.level_invariant
                and self.pitch_contained and self.actuator_within is not False)

    def failures(self) -> list[str]:
        """What did not survive, in words (empty when ok)."""
        out = []
        if not self.p_positive_definite:
            out.append("P is not positive definite (exact LDL)")
        if not self.invariance:
            out.append("the S-procedure LMI is not negative semidefinite in exact arithmetic")
        if not self.level_invariant:
            out.append("the level is below the one the S-procedure makes invariant (c < 1)")
        if not self.pitch_contained:
            out.append(f"the set leaves the pitch domain (margin {float(self.pitch_margin):.3g})")
        if self.actuator_within is False:
            out.append("|u| can exceed the actuator limit on the set"
                       + ("" if self.actuator_bound is None else
                          f" (bound {float(self.actuator_bound):.4g} rad)"))
        return out


def verify(P: Matrix, level: Fraction, multiplier: Fraction, problem: RegionProblem) -> Verification:
    """Re-verify the certificate (P, level, multiplier) exactly for `problem`."""
    psd, piv = ldl_psd([list(r) for r in P])
    pd = bool(psd and piv is not None and piv > 0)
    if pd and multiplier >= 0 and (multiplier > 0 or problem.w_bar == 0):
        m = invariance_matrix(P, multiplier, problem)
        inv_ok, inv_piv = ldl_psd([[-v for v in r] for r in m])
    else:
        inv_ok, inv_piv = False, None
    level_ok = level > 0 and (problem.w_bar == 0 or level >= 1)
    if pd:
        Q = inverse(P)
        margin = problem.slab**2 - level * Q[1][1] if problem.slab > 0 else Fraction(-1)
    else:
        Q, margin = None, Fraction(-1)
    contained = bool(problem.slab > 0 and margin >= 0)
    if problem.actuator_limit is None:
        within, bound = None, None
    else:
        bound = actuator_bound(Q, level, problem) if (pd and contained) else None
        within = bool(bound is not None and bound <= problem.actuator_limit)
    return Verification(pd, piv, bool(inv_ok), inv_piv, level_ok, contained, margin, within, bound)
