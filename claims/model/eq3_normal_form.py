"""(3), (5)-(8), (34b): relative degree, the normal-form map, the error dynamics."""
import sympy as sp

from analysis.symbolic.diffeo import analyse, verify_inverse
from analysis.symbolic.lie import error_dynamics_residual, relative_degree, xi_map
from analysis.symbolic.model import exact, vehicle
from claims import Status, Verdict, claim
from claims import _format as fmt


def _rd(ctx):
    return ctx.memo("relative_degree", lambda: relative_degree(vehicle(ctx.params)))


def closed_loop(ctx):
    """(residual of (34b), Phi_xi of (22d)) for the vehicle under (21), once per run."""
    c = ctx.params.controller
    return ctx.memo("errdyn", lambda: error_dynamics_residual(
        vehicle(ctx.params), [exact(n) for n in c.gains], exact(c.sigma)))


@claim(id="reldeg-3", equations=["3"],
       statement="The vehicle (61) has relative degree r = 3 for all X in R^3.",
       printed={"r": 3, "domain": "all X"}, expect="refuted")
def reldeg(ctx):
    system = vehicle(ctx.params)
    rd = _rd(ctx)
    zero_set = sp.solveset(rd.decoupling, system.states[1], sp.S.Reals)
    everywhere = zero_set == sp.EmptySet
    status = Status.HOLDS if (rd.r == 3 and everywhere) else Status.REFUTED
    in_one_turn = zero_set.intersect(sp.Interval(-sp.pi, sp.pi))
    witness = [0.0, float(sp.pi / 2), 0.0]
    return Verdict(
        status, recomputed={"r": rd.r, "u_d": str(rd.decoupling), "u_d_zero_set": str(zero_set)},
        finding=(f"L_g h = L_g L_f h = 0 identically but u_d = L_g L_f^2 h = {rd.decoupling} "
                 f"vanishes at x2 in {fmt.math_set(zero_set)}: r = 3 holds only where cos x2 != 0, not for all X"
                 if not everywhere else f"r = {rd.r} everywhere"),
        evidence={"exact": True, "vanishing_lower_order": [str(v) for v in rd.vanishing],
                  "counterexample": {"X": witness, "u_d(X)": 0.0},
                  "valid_domain": "|x2| < pi/2 (mod pi): the pitch must stay off +-90 degrees"})


@claim(id="diffeo-5-8", equations=["5", "6", "7", "8"],
       statement="Phi(X) = (h, L_f h, L_f^2 h) is a global diffeomorphism of R^3.",
       printed="global diffeomorphism", expect="refuted")
def diffeo(ctx):
    system = vehicle(ctx.params)
    phi = xi_map(system, _rd(ctx).r)
    report = analyse(phi, system.states)
    c = exact(ctx.params.model.depth_coef)
    z = sp.symbols("xi1:4", real=True)
    inverse = sp.Matrix([z[0], sp.asin(-z[1] / c), -z[2] / (c * sp.sqrt(1 - (z[1] / c) ** 2))])
    inverse_ok = verify_inverse(phi, inverse, system.states, z)
    x0 = sp.Matrix([0, sp.Rational(3, 10), sp.Rational(1, 5)])
    twin = sp.Matrix([0, sp.pi - sp.Rational(3, 10), -sp.Rational(1, 5)])
    same = (phi.subs(dict(zip(system.states, x0))) - phi.subs(dict(zip(system.states, twin)))).applyfunc(sp.simplify)
    return Verdict(
        Status.HOLDS if report.is_global else Status.REFUTED,
        recomputed={"jacobian_det": str(report.jacobian_det),
                    "singular": {k: str(v) for k, v in report.singular.items()},
                    "periodic_in": {k: str(v) for k, v in report.periods.items()},
                    "bounded_image_coordinates": {str(k): str(v) for k, v in report.bounded.items()}},
        finding=(f"det dPhi/dX = {report.jacobian_det} vanishes at cos x2 = 0, Phi is 2pi-periodic "
                 f"in x2 (not injective) and |xi2| <= {c} (not onto): a diffeomorphism only of "
                 f"R x (-pi/2, pi/2) x R onto R x (-{c}, {c}) x R"),
        evidence={"exact": True,
                  "non_injective_pair": {"X": ["0", "3/10", "1/5"], "X'": ["0", "pi - 3/10", "-1/5"],
                                         "Phi(X) - Phi(X')": [str(v) for v in same]},
                  "restricted_inverse": "x1 = xi1, x2 = asin(-xi2/c), x3 = -xi3/(c cos x2)",
                  "restricted_inverse_verified": inverse_ok,
                  "consequence": "|xi2| = |z'| <= c: the depth rate is bounded by u0, so the "
                                 "linear error dynamics (34b) can only be followed while they "
                                 "demand |xi2| < c"})


@claim(id="errdyn-34b", equations=["34b", "21", "22d"],
       statement="Under the controller (21) the scaled errors obey sigma e_bar' = A_pvc e_bar + Phi_xi theta, "
                 "with Phi_xi as in (22d).",
       printed="sigma*ebar' = A_pvc*ebar + Phi_xi*(theta_d + theta_u)")
def errdyn(ctx):
    residual, phi = closed_loop(ctx)
    ok = residual == sp.zeros(*residual.shape)
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED,
        recomputed={"residual": [str(v) for v in residual], "Phi_xi": [str(v) for v in phi]},
        finding=("(34b) is an exact identity of the closed loop (symbolic residual 0) where u_d != 0"
                 if ok else "the closed loop does not reduce to (34b): nonzero symbolic residual"),
        evidence={"exact": True, "method": "differentiate e_bar_i = sigma^(i-1)(L_f^(i-1)h - y^(i-1)) "
                  "along f + g u + q theta with u from (21); sympy simplify of the residual",
                  "domain": "cos x2 != 0 (u is defined only there)"})
