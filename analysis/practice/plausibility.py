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

import sympy as sp

from analysis.practice.linear import S, Coefficients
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


def remus_values() -> dict[str, float]:
    text = resources.files("analysis.practice").joinpath("remus_pitch.toml").read_text()
    return tomllib.loads(text)["remus"]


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
