"""The symbolic model and the proof algebra, in exact arithmetic.

The vehicle (61) and general control-affine systems (1a)-(1b) as sympy objects
(`model`); Lie derivatives, the relative degree (3), the normal form (5)-(8), the
controller (21), Phi_xi (22d) and the error dynamics (34b) (`lie`); the companion
matrix (14), its Hurwitz test and the Lyapunov equation (16) (`lyapunov`); Theorem 4's
constants (22a)-(23e), (43)-(44) as formulas (`bounds`) and evaluated for the vehicle
(`constants`); what Theorem 4 guarantees for one parameter set, its hypotheses with
their margins and the bounds as numbers (`design`); the inequality chain (38)-(55) step by step (`proof`); whether Phi is a
global diffeomorphism (`diffeo`); rigorous suprema by interval arithmetic (`interval`);
the closed-form linear response of (34b) (`linear_response`); and how a recomputed
value compares with a number as the paper prints it (`printed`).
"""
from analysis.symbolic.constants import VehicleConstants, resolve_delta, vehicle_constants
from analysis.symbolic.design import Design, Hypothesis, theorem4_design
from analysis.symbolic.diffeo import DiffeoReport, analyse, verify_inverse
from analysis.symbolic.interval import DomainError, enclose, excludes_zero, sup_abs, sup_frobenius
from analysis.symbolic.lie import (RelativeDegree, controller, error_dynamics_residual, phi_xi,
                                   relative_degree, tower, xi_map)
from analysis.symbolic.linear_response import LinearExit, depth_threshold, first_exit
from analysis.symbolic.lyapunov import (EigenBounds, companion, eigen_bounds, hurwitz_minors,
                                        is_positive_definite, lyapunov_exact)
from analysis.symbolic.model import System, exact, vehicle, vehicle_from_physical
from analysis.symbolic.printed import agrees, half_unit

__all__ = ["Design", "DiffeoReport", "Hypothesis", "DomainError", "EigenBounds", "LinearExit", "RelativeDegree", "System",
           "VehicleConstants", "agrees", "analyse", "companion", "controller", "depth_threshold",
           "eigen_bounds", "enclose", "error_dynamics_residual", "exact", "excludes_zero",
           "first_exit", "half_unit", "hurwitz_minors", "is_positive_definite", "lyapunov_exact",
           "phi_xi", "relative_degree", "resolve_delta", "sup_abs", "sup_frobenius", "theorem4_design", "tower",
           "vehicle", "vehicle_constants", "vehicle_from_physical", "verify_inverse", "xi_map"]
