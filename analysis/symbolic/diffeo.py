"""Is the normal-form map Phi of (5)-(8) a global diffeomorphism?

Three exact tests: where the Jacobian determinant vanishes, whether Phi is
periodic in a state (then not injective), and whether a coordinate of the
image is bounded (then not onto R^n).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class DiffeoReport:
    """Exact findings about Phi : R^n -> R^n.

    jacobian_det : det dPhi/dX
    singular : {state name: solution set of det = 0 over R in that state}, states det depends on
    periods : {state name: T} with Phi(X + T e_k) == Phi(X) identically
    bounded : {i: sup |Phi_i|} for image coordinates bounded on R^n
    """
    jacobian_det: sp.Expr
    singular: dict[str, sp.Set]
    periods: dict[str, sp.Expr]
    bounded: dict[int, sp.Expr]

    @property
    def is_global(self) -> bool:
        return not (self.singular_nonempty or self.periods or self.bounded)

    @property
    def singular_nonempty(self) -> bool:
        return any(s != sp.EmptySet for s in self.singular.values())


def analyse(phi: sp.Matrix, states: tuple[sp.Symbol, ...]) -> DiffeoReport:
    det = sp.simplify(phi.jacobian(states).det())
    singular = {}
    for x in sorted(det.free_symbols & set(states), key=str):
        singular[str(x)] = sp.solveset(det, x, sp.S.Reals)
    periods = {}
    for x in states:
        shifted = phi.subs(x, x + 2 * sp.pi)
        if any(phi[i].has(x) for i in range(len(phi))) and \
                (shifted - phi).applyfunc(sp.simplify) == sp.zeros(*phi.shape):
            periods[str(x)] = 2 * sp.pi
    bounded = {}
    for i, comp in enumerate(phi):
        free = comp.free_symbols & set(states)
        if len(free) == 1:
            (x,) = free
            rng = sp.calculus.util.function_range(comp, x, sp.S.Reals)
            if rng.inf.is_finite and rng.sup.is_finite:
                bounded[i + 1] = sp.Max(sp.Abs(rng.inf), sp.Abs(rng.sup))
    return DiffeoReport(det, singular, periods, bounded)


def verify_inverse(phi: sp.Matrix, inverse: sp.Matrix, states, xi_symbols) -> bool:
    """Phi(inverse(xi)) == xi identically (exact)."""
    composed = phi.subs(dict(zip(states, inverse)), simultaneous=True)
    return all(sp.simplify(composed[i] - xi_symbols[i]) == 0 for i in range(len(xi_symbols)))
