"""Mamdani fuzzy controller of Section 2.2 with an exact centroid, vectorised.

Inputs e(t), de/dt(t); output u_fuzzy. Seven triangular terms NB..PB per
variable on the normalised universe [-1, 1], peaks c_k = k/3 (k = -3..3) and
half-width 1/3, so neighbouring terms cross at 1/2 and the memberships of any
point sum to 1 (the end terms NB, PB are the halves of their triangles that
lie in the universe). Rules: Table 1 (`analysis.fuzzy.rules`); AND = min,
implication = clipping (min), aggregation = max, defuzzification = centroid.

The aggregated output set is piecewise linear, so its centroid has a closed
form: on each interval [c_m, c_{m+1}] only the terms m and m+1 are non-zero and
the set is max(min(a_m, 1 - s), min(a_{m+1}, s)) in s = (y - c_m) / (1/3),
whose kinks are among {1 - a_m, a_{m+1}, a_m, 1 - a_{m+1}, 1/2}; between
kinks it is linear and integrates exactly.

Figure 2 (the membership functions and universes) is lost and the text states
no universes or scaling gains: `FuzzyParams` holds them, with stated defaults.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, Mapping

import numpy as np

from analysis.fuzzy.rules import HALF, Table, complete, pattern_reading
from analysis.params import ParameterError

N_TERMS = 2 * HALF + 1
WIDTH = 1.0 / HALF                      # half-width of a triangle = spacing of the peaks
CHUNK = 4096
_CODES = np.arange(-HALF, HALF + 1, dtype=float)
PEAKS = _CODES / HALF                    # c_k = k/3, k = -3..3
_CODES.flags.writeable = PEAKS.flags.writeable = False


@dataclass(frozen=True)
class FuzzyParams:
    """Universes and gains of the fuzzy controller (chosen; the paper states none).

    e_range : e is mapped to the universe by e / e_range and saturated to [-1, 1] [m].
        Default 0.25 m: about the radius r = sqrt(N1/N2) ~ 0.27 of B_r, inside
        which the fuzzy term acts, so |e1| <= r spans the universe.
    edot_range : the same for de/dt [m/s]. Default 2.5 = 0.25 / sigma: on B_r,
        |sigma e2| <= r, so |de/dt| = |e2| <= r / sigma.
    u_range : u_fuzzy = u_range * (centroid on [-1, 1]), in the units of u in
        (61c). Default 1.
    sign : how u_fuzzy enters (56): u = u_feedback + sign * u_fuzzy. Default +1,
        (56) as printed. Table 1 has the servo sign (e > 0 -> u < 0) while the
        vehicle's input gain L_g L_f^2 h = -23.889 cos x2 is negative.
    """
    e_range: float = 0.25
    edot_range: float = 2.5
    u_range: float = 1.0
    sign: int = 1

    def __post_init__(self):
        for name in ("e_range", "edot_range", "u_range"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value <= 0:
                raise ParameterError(f"fuzzy.{name} must be a finite number > 0, got {value!r}")
            object.__setattr__(self, name, float(value))
        if isinstance(self.sign, bool) or self.sign not in (1, -1):
            raise ParameterError(f"fuzzy.sign must be +1 or -1, got {self.sign!r}")
        object.__setattr__(self, "sign", int(self.sign))

    @classmethod
    def from_mapping(cls, table: Mapping[str, Any]) -> "FuzzyParams":
        """Build from a `[fuzzy]` TOML table; unknown keys are rejected by name."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(table) - known)
        if unknown:
            raise ParameterError(f"unknown key fuzzy.{unknown[0]}; expected one of {sorted(known)}")
        return cls(**dict(table))


def fuzzy_params(params: Any) -> FuzzyParams:
    """The fuzzy section of a parameter set if it has one (`params.fuzzy`), else defaults."""
    section = getattr(params, "fuzzy", None)
    if section is None:
        return FuzzyParams()
    if isinstance(section, FuzzyParams):
        return section
    return FuzzyParams.from_mapping({f.name: getattr(section, f.name) for f in fields(section)})


@dataclass(frozen=True)
class RuleBase:
    """A rule table compiled for vectorised inference.

    table : 7x7 codes (rows de/dt, columns e), None = no rule
    consequents : int ndarray, shape (7, 7): column index 0..6 of the output term
        of cell (i, j), or -1 where there is no rule
    """
    table: Table
    consequents: np.ndarray = field(compare=False, repr=False)

    @classmethod
    def from_table(cls, table: Table) -> "RuleBase":
        cons = np.array([[-1 if k is None else k + HALF for k in row] for row in table],
                        dtype=np.intp)
        if cons.shape != (N_TERMS, N_TERMS):
            raise ValueError(f"table must be {N_TERMS}x{N_TERMS}, got shape {cons.shape}")
        cons.flags.writeable = False
        return cls(table=table, consequents=cons)


def default_rules() -> RuleBase:
    """Table 1 with its lost cell read by the Macvicar-Whelan pattern."""
    return RuleBase.from_table(complete(pattern_reading()))


def memberships(x: np.ndarray) -> np.ndarray:
    """Grades of the seven terms, x saturated to [-1, 1].

    x : ndarray, shape (...); returns shape (..., 7).
    """
    x = np.clip(np.asarray(x, dtype=float), -1.0, 1.0)
    # in units of the peak spacing, so a grade that is 0 or 1 on paper is exactly 0 or 1
    return np.maximum(0.0, 1.0 - np.abs(HALF * x[..., None] - _CODES))


def _cell(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index m (0..5) of the interval [c_m, c_{m+1}] holding x (saturated) and the
    grade of term m+1 there (that of term m is 1 minus it; all others are 0)."""
    z = HALF * (np.clip(x, -1.0, 1.0) + 1.0)
    m = np.minimum(np.floor(z), N_TERMS - 2).astype(np.intp)
    return m, z - m


def clip_levels(e_n: np.ndarray, edot_n: np.ndarray, rules: RuleBase) -> np.ndarray:
    """Clipping level of each output term: max over its rules of min(grade_de, grade_e).

    Only the four rules of the cell holding (e_n, edot_n) have non-zero strength.
    e_n, edot_n : ndarray, shape (B,), normalised inputs; returns shape (B, 7).
    """
    i, q = _cell(np.asarray(edot_n, float))
    j, p = _cell(np.asarray(e_n, float))
    rows = np.arange(len(i))
    levels = np.zeros((len(i), N_TERMS + 1))  # last column collects cells without a rule
    for di, gi in ((0, 1.0 - q), (1, q)):
        for dj, gj in ((0, 1.0 - p), (1, p)):
            k = rules.consequents[i + di, j + dj]
            levels[rows, k] = np.maximum(levels[rows, k], np.minimum(gi, gj))
    return levels[:, :N_TERMS]


def _aggregate_on_segments(levels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints s (ordered, shape (B, 6, 5)) of the aggregated set and g(s) there.

    On a segment g = max(f1, f2), f1 = min(a, 1 - s) non-increasing, f2 = min(b, s)
    non-decreasing; they meet at s* = min(a, 1/2) if a <= b, else 1 - min(b, 1/2),
    so g = f1 on [0, s*] (kink at 1 - a) and f2 on [s*, 1] (kink at b).
    """
    a, b = levels[:, :-1], levels[:, 1:]
    star = np.where(a <= b, np.minimum(a, 0.5), 1.0 - np.minimum(b, 0.5))
    k1, k2 = np.minimum(1.0 - a, star), np.maximum(b, star)
    s = np.stack([np.zeros_like(a), k1, star, k2, np.ones_like(a)], axis=-1)
    g = np.stack([a, np.minimum(a, 1.0 - k1), np.minimum(a, 1.0 - star), np.minimum(b, k2), b],
                 axis=-1)
    return s, g


def area_and_moment(levels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact area and first moment of the aggregated set on [-1, 1].

    levels : ndarray, shape (B, 7); returns two ndarrays, shape (B,).
    """
    s, g = _aggregate_on_segments(np.asarray(levels, dtype=float))
    s0, s1, g0, g1 = s[..., :-1], s[..., 1:], g[..., :-1], g[..., 1:]
    ds = s1 - s0
    int_g = np.sum(0.5 * (g0 + g1) * ds, axis=-1)                               # (B, 6)
    int_sg = np.sum(ds / 6.0 * (g0 * (2 * s0 + s1) + g1 * (s0 + 2 * s1)), axis=-1)
    area = WIDTH * int_g.sum(axis=-1)
    moment = WIDTH * np.sum(PEAKS[:-1] * int_g + WIDTH * int_sg, axis=-1)
    return area, moment


def centroid(levels: np.ndarray) -> np.ndarray:
    """Exact centroid of the aggregated set; 0 (the universe's midpoint, MATLAB
    evalfis's convention) where no rule fires. Shape (B, 7) -> (B,)."""
    area, moment = area_and_moment(levels)
    safe = np.where(area > 0, area, 1.0)
    return np.where(area > 0, moment / safe, 0.0)


def infer_normalised(e_n, edot_n, rules: RuleBase | None = None) -> np.ndarray:
    """Mamdani inference on normalised inputs (saturated to [-1, 1]); output in [-1, 1].

    e_n, edot_n : array_like, broadcastable to a common shape S; returns shape S.
    """
    rules = default_rules() if rules is None else rules
    e_n, edot_n = np.broadcast_arrays(np.asarray(e_n, float), np.asarray(edot_n, float))
    e, d = e_n.ravel(), edot_n.ravel()
    y = np.empty(e.shape)
    for lo in range(0, len(e), CHUNK):  # chunks keep the (chunk, 6, 5) temporaries in cache
        hi = lo + CHUNK
        y[lo:hi] = centroid(clip_levels(e[lo:hi], d[lo:hi], rules))
    return y.reshape(e_n.shape)


def u_fuzzy(e, edot, fp: FuzzyParams | None = None, rules: RuleBase | None = None) -> np.ndarray:
    """u_fuzzy(e, de/dt) of Section 2.2 in plant units (before the sign of (56)).

    e : tracking error e1 = x1 - y_t [m]; edot : its rate e2 [m/s]; broadcastable.
    """
    fp = FuzzyParams() if fp is None else fp
    e, edot = np.asarray(e, float), np.asarray(edot, float)
    return fp.u_range * infer_normalised(e / fp.e_range, edot / fp.edot_range, rules)


def slope_at_origin(rules: RuleBase | None = None, step: float = 1e-6) -> tuple[float, float]:
    """Slopes of the normalised map at (0, 0) along the e_n and the edot_n axis.

    The map is not differentiable at the origin: it is conewise linear there
    (y(t, t) / t -> -4 while each axis slope is -1.5 for Table 1), so these are
    directional derivatives along the axes, by central differences (the map is odd,
    so the one-sided slopes agree and the O(step^2) error is ~0 on a linear piece).
    """
    h = np.array([step, -step])
    ye = infer_normalised(h, 0.0, rules)
    yd = infer_normalised(0.0, h, rules)
    return float((ye[0] - ye[1]) / (2 * step)), float((yd[0] - yd[1]) / (2 * step))


@dataclass(frozen=True)
class Rise:
    """Largest increase of the normalised map along one input, on a grid (a Macvicar-Whelan
    controller is meant to be non-increasing in e and in de/dt).

    amount : max over grid lines and over grid points a < b along the input of
        y(b) - y(a) (<= 0: non-increasing on the grid)
    start, end : (e_n, edot_n) of a and b
    """
    amount: float
    start: tuple[float, float]
    end: tuple[float, float]


def largest_rise(rules: RuleBase | None = None, points: int = 301) -> tuple[Rise, Rise]:
    """Largest rise of y along e_n and along edot_n on a points x points grid of [-1, 1]^2."""
    g = np.linspace(-1.0, 1.0, points)
    ee, dd = np.meshgrid(g, g, indexing="ij")
    y = infer_normalised(ee, dd, rules)
    out = []
    for axis in (0, 1):
        line = np.moveaxis(y, axis, 0)                      # line[:, m] varies the input
        rise = line - np.minimum.accumulate(line, axis=0)
        b, m = np.unravel_index(int(np.argmax(rise)), rise.shape)
        a = int(np.argmin(line[: b + 1, m]))
        pt = (lambda k: (float(g[k]), float(g[m]))) if axis == 0 else \
            (lambda k: (float(g[m]), float(g[k])))
        out.append(Rise(float(rise[b, m]), pt(a), pt(b)))
    return out[0], out[1]


def sampled_centroid_bound(dx: float) -> float:
    """Bound on |centroid of a sampled Mamdani output - exact centroid| (normalised units).

    For a sampler (scikit-fuzzy) with universe spacing dx whose grid contains the
    term peaks: input grades are exact (the triangles' kinks are samples) and the
    aggregated set is exact at the samples; the sampled centroid is that of the
    piecewise-linear interpolant. On each of the 6 intervals between peaks the set
    is max(min(a, 1 - s), min(b, s)) with slopes in {0, -3, +3} taken in the order
    0, -3, +3, 0 at most, so the slope varies by <= 12 there, <= 72 in all. A kink
    of slope jump D inside a sample interval changes the area by <= D dx^2 / 8, so
    the area error is eps <= 9 dx^2 and the moment error <= eps (|y| <= 1). Some rule
    fires with strength >= 1/2 (two neighbouring grades sum to 1; the table must be
    complete), so the area is
    A >= 1/8 (an end term clipped at 1/2). Then |M/A - M'/A'| <= 2 eps / (A - eps).
    """
    eps = 9.0 * dx * dx
    if eps >= 0.125:
        raise ValueError(f"dx must be < {np.sqrt(0.125 / 9):.3f} for the bound, got {dx!r}")
    return 2.0 * eps / (0.125 - eps)
