"""Values of exact algebraic numbers: expressions in sympy's CRootOf (a root of an integer
polynomial, told apart from the others by an isolating interval).

sympy's evalf bisects the isolating interval down to the digits asked for, which costs
seconds for a cubic with large coefficients (an LQR gain's closed loop). Here each CRootOf
is found by CRootOf.eval_approx instead: the secant method started inside the interval,
its answer kept only if it lies in the interval (which holds that root alone; otherwise
the interval is refined and the method restarted). A CRootOf is a simple root of an
irreducible factor, so the iteration converges on a repeated root of the original
polynomial too.
"""
from __future__ import annotations

import sympy as sp


def value(z, digits: int) -> complex:
    """z at `digits` digits, as a complex number: each CRootOf in it at twice the digits,
    then z evaluated. The answer can be closer to the root than sp.N(z, digits), whose
    value is the midpoint of the last interval."""
    roots = {r: r.eval_approx(2 * digits) for r in z.atoms(sp.CRootOf)}
    return complex(sp.N(z.xreplace(roots), digits))
