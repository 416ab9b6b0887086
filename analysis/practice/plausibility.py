"""Is (61c) the pitch plane of a real vehicle? Signs and sizes against REMUS 100, and the
terms (61c) keeps against the assumptions (57)-(59) it is derived under.

Pitch plane, linearised at theta = 0, per unit pitch inertia: q' = D q + R theta + G delta.
For (61c): D = 1/a, R = 1/b, G = k. For REMUS (w = 0): D = M_uq u0 / I, R = -z_g W / I,
G = M_uuds u0^2 / I with I = I_yy - M_qdot (`remus_pitch.toml`, Prestero 2001).
D < 0 is dissipative pitch damping, R < 0 a restoring moment (a stable pendulum).
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources

import numpy as np
import sympy as sp

from analysis.practice.linear import S, Coefficients, hurwitz
from analysis.symbolic.model import exact


@dataclass(frozen=True)
class PitchPlane:
    """q' = D q + R theta + G delta (exact); poles: roots of s^2 - D s - R."""
    name: str
    damping: sp.Expr
    restoring: sp.Expr
    input_gain: sp.Expr

    @property
    def poles(self) -> tuple[sp.Expr, ...]:
        return tuple(sp.Poly(S**2 - self.damping * S - self.restoring, S).all_roots())

    @property
    def poles_float(self) -> tuple[complex, ...]:
        return tuple(complex(sp.N(p, 20)) for p in self.poles)

    @property
    def open_loop_stable(self) -> bool:
        return all(sp.re(p) < 0 for p in self.poles)


def of_model(co: Coefficients, name: str = "(61c)") -> PitchPlane:
    return PitchPlane(name, 1 / co.a, 1 / co.b, co.k)


def remus_values(table: str = "remus") -> dict[str, float]:
    text = resources.files("analysis.practice").joinpath("remus_pitch.toml").read_text()
    return tomllib.loads(text)[table]


def remus() -> PitchPlane:
    v = {k: exact(x) for k, x in remus_values().items()}
    inertia = v["Iyy"] - v["Mqdot"]
    return PitchPlane("REMUS 100 (Prestero 2001)", v["Muq"] * v["u0"] / inertia,
                      -v["zg"] * v["W"] / inertia, v["Muuds"] * v["u0"] ** 2 / inertia)


def compare(model: PitchPlane, reference: PitchPlane) -> dict[str, dict]:
    """Per coefficient: both values, whether the signs agree, |model| / |reference|.
    The input gain's sign depends on the fin's sign convention, so only its size counts."""
    out = {}
    for name in ("damping", "restoring", "input_gain"):
        a, b = getattr(model, name), getattr(reference, name)
        out[name] = {"model": float(a), "reference": float(b),
                     "same_sign": bool(sp.sign(a) == sp.sign(b)) if name != "input_gain" else None,
                     "size_ratio": float(abs(a) / abs(b))}
    return out


@dataclass(frozen=True)
class GravityTerms:
    """The terms of the pitch equation that lie in the span of g(eta)'s pitch component.

    Fossen's (1994) restoring vector has pitch entry (z_g W - z_b B) sin(theta) +
    (x_g W - x_b B) cos(theta) cos(phi); at phi = 0 it spans {sin theta, cos theta}. Under
    (57)'s assumption g(eta) = 0 the pitch equation can contain neither.
    sin_coefficient, cos_coefficient : of f3 in sin x2, cos x2 (exact)
    w_free : whether (61) is free of the heave velocity w (w ~ 0 of (58))
    """
    sin_coefficient: sp.Expr
    cos_coefficient: sp.Expr
    w_free: bool

    @property
    def consistent(self) -> bool:
        return self.sin_coefficient == 0 and self.cos_coefficient == 0 and self.w_free


def gravity_terms(f3: sp.Expr, pitch: sp.Symbol, heave: sp.Symbol | None = None) -> GravityTerms:
    """Split the pitch-rate equation f3 into g(eta)'s span and the rest."""
    e = sp.expand(f3)
    return GravityTerms(e.coeff(sp.sin(pitch)), e.coeff(sp.cos(pitch)),
                        heave is None or heave not in e.free_symbols)


@dataclass(frozen=True)
class HeavePitch:
    """The coupled (w, q, theta) linearisation of REMUS 100 at u = u0 (heave kept, unlike
    (58)): x' = A x with x = (w, q, theta), A exact (`remus_pitch.toml`, [remus_heave]).

    minors : exact Hurwitz minors of det(sI - A) (all > 0 iff stable)
    poles : eigenvalues (numpy on the exact A, sorted by real part); mode : |eigenvector|
        of the fastest-growing pole, normalised to max 1, over (w, q, theta)
    residual : max ||A v - lambda v|| / ||v|| of the eigenpairs (the numeric re-check)
    without_munk_poles : the same with M_uw = 0 (the Munk moment removed)
    """
    a: sp.Matrix
    minors: tuple[sp.Expr, ...]
    poles: tuple[complex, ...]
    mode: tuple[float, float, float]
    residual: float
    without_munk_poles: tuple[complex, ...]

    @property
    def stable(self) -> bool:
        return all(m > 0 for m in self.minors)

    @property
    def growth_rate(self) -> float:
        """max Re of the poles [1/s]."""
        return max(z.real for z in self.poles)


def _heave_pitch_matrix(v: dict, munk: bool = True) -> sp.Matrix:
    inertia = sp.Matrix([[v["mass"] - v["Zwdot"], -v["Zqdot"], 0],
                         [-v["Mwdot"], v["Iyy"] - v["Mqdot"], 0], [0, 0, 1]])
    forces = sp.Matrix([[v["Zuw"] * v["u0"], (v["mass"] + v["Zuq"]) * v["u0"], 0],
                        [v["Muw"] * v["u0"] if munk else 0, v["Muq"] * v["u0"], -v["zg"] * v["W"]],
                        [0, 1, 0]])
    return inertia.inv() * forces


def _eig(a: sp.Matrix):
    an = np.array(a.evalf(30), dtype=float)
    lam, vec = np.linalg.eig(an)
    order = np.argsort(lam.real)
    lam, vec = lam[order], vec[:, order]
    residual = max(float(np.linalg.norm(an @ vec[:, i] - lam[i] * vec[:, i]) / np.linalg.norm(vec[:, i]))
                   for i in range(len(lam)))
    return lam, vec, residual


def remus_heave_pitch() -> HeavePitch:
    """REMUS 100's coupled heave-pitch linearisation, and the same without the Munk moment."""
    v = {k: exact(x) for k, x in {**remus_values(), **remus_values("remus_heave")}.items()}
    a = _heave_pitch_matrix(v)
    coeffs = [sp.expand(c) for c in sp.Poly(a.charpoly(S).as_expr(), S).all_coeffs()]
    lam, vec, residual = _eig(a)
    shape = np.abs(vec[:, -1])
    return HeavePitch(a, tuple(hurwitz(coeffs)), tuple(complex(z) for z in lam),
                      tuple(float(x) for x in shape / shape.max()), residual,
                      tuple(complex(z) for z in _eig(_heave_pitch_matrix(v, munk=False))[0]))
