"""The linearised loops the practice claims share, memoised per context."""
import numpy as np
import sympy as sp

from analysis.practice import gain_21, lqr, model_coefficients, plant
from analysis.practice.linear import X1, X2, X3, vehicle_like
from analysis.symbolic.lie import controller
from analysis.symbolic.model import System, exact
from claims._audit import require

NAMES = ("(21)", "linear", "LQR")


def model(ctx):
    return ctx.memo("practice.model", lambda: model_coefficients(ctx.params))


def k21(ctx, sigma=None):
    sigma = ctx.params.controller.sigma if sigma is None else sigma
    return ctx.memo(f"practice.k21.{sigma!r}",
                    lambda: gain_21(model(ctx), ctx.params.controller.gains, sigma))


def k_linear(ctx):
    """The same gains on the small-angle model (sin x2 -> x2, cos x2 -> 1): a linear law."""
    def build():
        co = model(ctx)
        full = vehicle_like(co)
        small = System("small-angle (61)", full.states,
                       sp.ImmutableMatrix([-co.c * X2, X3, X3 / co.a + X2 / co.b]), full.g,
                       full.h, full.q)
        y = sp.symbols("y0:4", real=True)
        u = sp.expand(controller(small, [exact(g) for g in ctx.params.controller.gains],
                                 exact(ctx.params.controller.sigma), y).subs({v: 0 for v in y}))
        return sp.Matrix([[-u.coeff(x) for x in (X1, X2, X3)]]), u
    return ctx.memo("practice.klinear", build)


def lqr_design(ctx):
    p = ctx.params.practice
    return ctx.memo("practice.lqr", lambda: lqr(model(ctx), p.lqr_q, p.lqr_r))


def gains(ctx):
    """{controller name: K (sympy 1x3)} with u = -K x on the linearisation."""
    return {"(21)": k21(ctx), "linear": k_linear(ctx)[0], "LQR": lqr_design(ctx).k_row}


def floats(co, k_row):
    a, b = plant(co)
    return (np.array(a.evalf(), dtype=float), np.array(b.evalf(), dtype=float),
            np.array(k_row.evalf(), dtype=float))


def stable_loop(ctx, consequence: str):
    """The design, or Inapplicable naming (14) when A_pvc is not Hurwitz.

    For the vehicle (21) makes the error dynamics exactly (34b) while cos x2 != 0, so the
    poles of the closed loop are eig(A_pvc)/sigma: without (14) the nominal loop itself
    diverges (or oscillates undamped), and a finding that compares a practical variant
    with the nominal loop has nothing to compare with. `consequence` says what that means
    for the claim at hand."""
    return require(ctx, "hurwitz", also=f"the nominal loop (21) + (61) is itself not asymptotically "
                                        f"stable, so {consequence}")
