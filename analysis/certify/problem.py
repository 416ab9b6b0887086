"""The data of the region problem for the vehicle (61) under (21), in exact rationals.

Inside |x2| < pi/2 the closed loop is exactly (34b), sigma e_bar' = A_pvc e_bar +
Phi_xi theta with Phi_xi = (0, 0, -sigma^3 c cos x2) (22d), c = depth coefficient of
(61a). Its disturbance enters one channel, w = -sigma^3 c cos(x2) theta, and since
|cos x2| <= 1, every admissible theta (|theta| <= disturbance.bound) gives
|w| <= w_bar = sigma^3 |c| bound: the certificate covers all such w, a superset.

The pitch enters only through xi2 = -c sin x2 = y_t' + e_bar2 / sigma. With the
reference's derivatives bounded as in (4), |y_t^(k)| <= |A| w^k for y_t = A sin(w t),
"|x2| <= pitch_max" holds wherever |e_bar2| <= sigma (|c| sin(pitch_max) - |A| w)
(and x2 cannot jump across +-pi/2: it moves continuously with |sin x2| < 1).
sin(pitch_max) is irrational; the slab uses an exact rational lower bound of it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from analysis.params import Params
from analysis.symbolic.model import exact as _exact

# pi > PI_LOWER (pi = 3.14159265358979323...): degrees -> radians rounded down, so an
# actuator limit in radians is never overstated.
PI_LOWER = Fraction(314159265358979, 10**14)


def exact(value: float) -> Fraction:
    """analysis.symbolic.model.exact (the printed decimal expansion) as a Fraction."""
    r = _exact(value)
    return Fraction(int(r.p), int(r.q))


def sin_lower(x: Fraction, terms: int = 16) -> Fraction:
    """A rational lower bound of sin x for 0 <= x <= 2, exact.

    The Taylor series alternates with terms decreasing in size for x < 2 (the ratio of
    consecutive terms is x^2 / ((k+1)(k+2)) < 1), so a partial sum that ends on a
    subtracted term lies below sin x; with `terms` = 16 it is short by < x^33/33! ~ 1e-30.
    """
    if not 0 <= x <= 2:
        raise ValueError(f"sin_lower needs 0 <= x <= 2, got {float(x)!r}")
    terms += terms % 2  # an even number of terms ends on a subtracted one
    total, term = Fraction(0), x
    for j in range(terms):
        total += term if j % 2 == 0 else -term
        term = term * x * x / ((2 * j + 2) * (2 * j + 3))
    # rounded down to 40 decimals (far below the 1e-30 truncation) to keep numbers short
    return max(Fraction(math.floor(total * 10**40), 10**40), Fraction(0))


def sqrt_upper(q: Fraction, bits: int = 64) -> Fraction:
    """A rational upper bound of sqrt(q), q >= 0, within 2^-bits of it (integer sqrt)."""
    if q < 0:
        raise ValueError(f"sqrt of a negative number {float(q)!r}")
    scale = 4**bits
    num = q.numerator * q.denominator * scale
    root = math.isqrt(num)
    return Fraction(root + (root * root != num), q.denominator * 2**bits)


def sqrt_lower(q: Fraction, bits: int = 64) -> Fraction:
    """A rational lower bound of sqrt(q), q >= 0, within 2^-bits of it."""
    if q < 0:
        raise ValueError(f"sqrt of a negative number {float(q)!r}")
    root = math.isqrt(q.numerator * q.denominator * 4**bits)
    return Fraction(root, q.denominator * 2**bits)


@dataclass(frozen=True)
class RegionProblem:
    """Everything the LMI and its exact re-verification need, as Fractions.

    A : A_pvc of (14), 3 x 3 rows; gains : (n1, n2, n3)
    w_bar : sup |w| of the disturbance channel of (34b) (sigma^3 |c| bound)
    slab : |e_bar2| <= slab keeps |x2| <= pitch_max (sigma (|c| sin_lo(pitch_max) - |A| w))
    ref_rate : (|A| w, |A| w^2, |A| w^3), bounds of |y_t'|, |y_t''|, |y_t'''| (4)
    start_offset : (e_bar2(0), e_bar3(0)) of a level start x2 = x3 = 0 at t = 0
    actuator_limit : |u| limit in rad (rounded down from degrees), or None
    model : (c, a, b, k) of (61)
    """
    sigma: Fraction
    gains: tuple[Fraction, Fraction, Fraction]
    A: tuple[tuple[Fraction, ...], ...]
    w_bar: Fraction
    pitch_max: Fraction
    sin_pitch_max: Fraction
    slab: Fraction
    ref_rate: tuple[Fraction, Fraction, Fraction]
    start_offset: tuple[Fraction, Fraction]
    model: tuple[Fraction, Fraction, Fraction, Fraction]
    actuator_limit: Fraction | None
    actuator_limit_deg: float | None


def region_problem(params: Params, *, sigma: float | None = None,
                   actuator_limit: float | None = None) -> RegionProblem:
    """The problem for `params` (sigma overrides params.controller.sigma; actuator_limit
    in degrees, None for the domain alone)."""
    s = exact(params.controller.sigma if sigma is None else sigma)
    n1, n2, n3 = (exact(v) for v in params.controller.gains)
    m = params.model
    c, a, b, k = (exact(v) for v in (m.depth_coef, m.x3_divisor, m.sin_divisor, m.input_gain))
    amp, w = abs(exact(params.reference.amplitude)), exact(params.reference.frequency)
    pitch = exact(params.domain.pitch_max)
    sin_p = sin_lower(pitch)
    one, zero = Fraction(1), Fraction(0)
    A = ((zero, one, zero), (zero, zero, one), (-n1, -n2, -n3))
    rate = (amp * w, amp * w**2, amp * w**3)
    # level start at t = 0: xi2 = xi3 = 0, y_t'(0) = A w, y_t''(0) = 0 for y_t = A sin(w t)
    y1, y2 = exact(params.reference.amplitude) * w, Fraction(0)
    limit = None if actuator_limit is None else exact(actuator_limit) * PI_LOWER / 180
    return RegionProblem(
        sigma=s, gains=(n1, n2, n3), A=A, w_bar=s**3 * abs(c) * exact(params.disturbance.bound),
        pitch_max=pitch, sin_pitch_max=sin_p, slab=s * (abs(c) * sin_p - rate[0]),
        ref_rate=rate, start_offset=(-s * y1, -s**2 * y2), model=(c, a, b, k),
        actuator_limit=limit, actuator_limit_deg=None if actuator_limit is None else float(actuator_limit))
