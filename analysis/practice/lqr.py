"""An LQR baseline on the small-angle linearisation of (61), with its certificate re-checked.

python-control's `lqr` solves the Riccati equation; the solver's answer is not trusted
alone: the Riccati residual is measured, the solution S must be symmetric positive
definite, and the closed loop A - B K with the float K actually returned (converted to
exact rationals) must pass the exact Routh-Hurwitz test.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp

from analysis.practice.linear import Coefficients, closed_loop, is_hurwitz, plant

# Riccati residual relative to ||Q|| + ||S B R^-1 B^T S||: LAPACK's Schur method is backward
# stable, so ~1e-12 is expected; 1e-8 leaves room for the ill-conditioning of a loop whose
# open-loop poles differ by a factor ~10.
RICCATI_TOL = 1e-8


@dataclass(frozen=True)
class LqrDesign:
    """u = -K x minimising int x'Qx + R u^2 on the linearisation.

    k_row : sympy (1, 3), the float gains as exact rationals
    residual : relative Riccati residual; s_eigs : eigenvalues of S
    hurwitz_exact : the exact Routh-Hurwitz verdict on A - B K
    """
    k_row: sp.Matrix
    k_float: tuple[float, ...]
    residual: float
    s_eigs: tuple[float, ...]
    hurwitz_exact: bool

    @property
    def certified(self) -> bool:
        return self.residual <= RICCATI_TOL and min(self.s_eigs) > 0 and self.hurwitz_exact


def lqr(model: Coefficients, q_diag, r: float) -> LqrDesign:
    """The LQR gain for the model's linearisation with Q = diag(q_diag), R = r."""
    import control
    a_s, b_s = plant(model)
    a = np.array(a_s.evalf(), dtype=float)
    b = np.array(b_s.evalf(), dtype=float)
    q = np.diag(np.asarray(q_diag, dtype=float))
    rr = np.array([[float(r)]])
    k, s, _ = control.lqr(a, b, q, rr)
    k = np.asarray(k, dtype=float).reshape(1, 3)
    s = np.asarray(s, dtype=float)
    res = a.T @ s + s @ a - s @ b @ np.linalg.solve(rr, b.T) @ s + q
    scale = np.linalg.norm(q) + np.linalg.norm(s @ b @ np.linalg.solve(rr, b.T) @ s)
    k_exact = sp.Matrix([[sp.Rational(Fraction(float(v))) for v in k[0]]])
    return LqrDesign(k_exact, tuple(float(v) for v in k[0]), float(np.linalg.norm(res) / scale),
                     tuple(float(v) for v in np.linalg.eigvalsh(0.5 * (s + s.T))),
                     is_hurwitz(closed_loop(model, k_exact)))
