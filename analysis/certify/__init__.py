"""Where Theorem 4's guarantee is certified: the largest invariant ellipsoid
{e_bar' P e_bar <= c} of the error dynamics (34b) inside the controller's domain
|x2| <= pitch_max (optionally also within an actuator limit on |u| of (21)), for every
disturbance |theta| <= its bound, with the reference's derivatives bounded as in (4).
The problem data in exact rationals (`problem`); the S-procedure LMI in Q = P^-1, one
SDP (cvxpy + clarabel) per value of the multiplier in a 1-D search (`lmi`; one program
per region, canonicalised once and re-solved by `_resolve` with cvxpy's own data); the exact
re-verification of the rounded certificate, positive definiteness and the LMI by exact
LDL^T and the containment in rational arithmetic (`verify`); and the region read off in
the quantities compared with simulation, the level-start interval of depth errors and
the pitch extent (`region`). Eqs. (4), (11), (14), (16), (21), (22d), (34b).

With the stern-plane limit binding (the generalized sector condition for the dead-zone,
robust over a range of input-gain ratios, re-verified exactly): for (21) on (34b)
(`saturated`, `saturated_verify`), and for a linear law u = u_ref(t) - K (x - x_ref(t)),
the LQR baseline, on the nonlinear plant (61) (`saturated_linear`,
`saturated_linear_verify`). Eqs. (21), (34b), (61), (64b), (64c).
"""
from analysis.certify.lmi import SdpPoint, search, solve_sdp
from analysis.certify.problem import RegionProblem, region_problem, sin_lower, sqrt_lower, sqrt_upper
from analysis.certify.region import (CertifiedRegion, certified_region, level_start_interval,
                                     level_start_section, start_state)
from analysis.certify.verify import Verification, actuator_bound, inverse, invariance_matrix, verify
from analysis.certify.saturated import SaturatedRegion, saturated_region
from analysis.certify.saturated_linear import (LinearSaturatedRegion, linear_saturated_region,
                                               reverify_linear)

__all__ = ["CertifiedRegion", "LinearSaturatedRegion", "SaturatedRegion", "linear_saturated_region",
           "reverify_linear", "saturated_region", "RegionProblem", "SdpPoint", "Verification", "actuator_bound",
           "certified_region", "invariance_matrix", "inverse", "level_start_interval",
           "level_start_section", "region_problem", "search", "sin_lower", "solve_sdp",
           "sqrt_lower", "sqrt_upper", "start_state", "verify"]
