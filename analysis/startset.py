"""Sets of starts on a line: which initial values of one coordinate have a property.

"The level starts that track", "... that stay in the controller's domain", "... whose
command stays within the actuator limit", "... inside the certified ellipsoid" are each a
subset of a line of starts. None of them is assumed to be an interval around 0: the set is
found as it is, by a scan fine enough to see every change of the property and a bisection
of each change, and returned as a union of closed intervals (possibly empty, possibly not
containing 0, possibly touching the ends of the scanned range).

`start_set(ok, lo, hi, n, tol)` takes a batch predicate `ok(x: ndarray (m,)) -> bool
ndarray (m,)` so one call of `ok` evaluates many starts at once (the kernel's batches).
The scan resolution (hi - lo) / (n - 1) is recorded: a band of the property narrower than
one scan step can be missed, which the evidence says. Each edge is bisected to `tol`; the
accuracy check re-evaluates the predicate just inside and just outside each refined edge
and records whether both agree with the set (`edges_verified`), and that every edge's final
bracket is at most `tol` wide (`tolerance_met`). Where the predicate comes from an
integrator, `fine` (the same predicate at a finer step) is evaluated at the same probes:
`step_verified` says whether the finer step classifies them the same way (None: not asked).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

Predicate = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class StartSet:
    """A union of disjoint closed intervals [(a1, b1), (a2, b2), ...], a1 <= b1 < a2 ...,
    found by scanning [lo, hi] at `n` points and bisecting each edge to `tol`.

    `open_lo` / `open_hi`: the set reaches the end of the scanned range, so its true extent
    may go beyond it (one-sided within the scan)."""
    intervals: tuple[tuple[float, float], ...]
    lo: float
    hi: float
    n: int
    tol: float
    edges_verified: bool = True
    evaluations: int = 0
    unit: str = ""
    notes: tuple[str, ...] = field(default_factory=tuple)
    tolerance_met: bool = True
    step_verified: bool | None = None
    widest_bracket: float = 0.0
    step_shift: float = 0.0
    step_tol: float = 0.0

    @property
    def edge_error(self) -> float:
        """Stated accuracy of every edge [unit]: the bisection bracket or, if larger, how far
        the finer integrator step moved an edge."""
        return max(self.widest_bracket, self.tol if self.intervals else 0.0, self.step_shift)

    @property
    def accurate(self) -> bool:
        """Edges re-checked, bisected to tol, and (if asked) stable under a finer step."""
        return self.edges_verified and self.tolerance_met and self.step_verified is not False

    @property
    def resolution(self) -> float:
        """Scan step: a band narrower than this may be missed."""
        return (self.hi - self.lo) / max(self.n - 1, 1)

    @property
    def empty(self) -> bool:
        return not self.intervals

    @property
    def open_lo(self) -> bool:
        return bool(self.intervals) and self.intervals[0][0] <= self.lo

    @property
    def open_hi(self) -> bool:
        return bool(self.intervals) and self.intervals[-1][1] >= self.hi

    def contains(self, x: float) -> bool:
        return any(a <= x <= b for a, b in self.intervals)

    @property
    def measure(self) -> float:
        return float(sum(b - a for a, b in self.intervals))

    def interval_around(self, x: float = 0.0) -> tuple[float, float] | None:
        """The component containing x, or None: never an invented [0, 0]."""
        for a, b in self.intervals:
            if a <= x <= b:
                return (a, b)
        return None

    def intersect(self, other: "StartSet") -> tuple[tuple[float, float], ...]:
        out = []
        for a, b in self.intervals:
            for c, d in other.intervals:
                lo, hi = max(a, c), min(b, d)
                if lo <= hi:
                    out.append((lo, hi))
        return tuple(out)

    def to_json(self) -> dict:
        return {"intervals": [list(iv) for iv in self.intervals], "empty": self.empty,
                "scan": {"lo": self.lo, "hi": self.hi, "points": self.n,
                         "resolution": self.resolution},
                "edge_tolerance": self.tol, "edges_verified": self.edges_verified,
                "tolerance_met": self.tolerance_met, "widest_edge_bracket": self.widest_bracket,
                "step_verified": self.step_verified, "step_shift": _finite_or_none(self.step_shift),
                "step_tolerance": self.step_tol, "edge_error": _finite_or_none(self.edge_error),
                "evaluations": self.evaluations,
                "reaches_scan_lo": self.open_lo, "reaches_scan_hi": self.open_hi,
                "unit": self.unit, "notes": list(self.notes)}


def _finite_or_none(x: float) -> float | None:
    """JSON has no inf: an edge the finer step could not re-find is None ("not found")."""
    return float(x) if np.isfinite(x) else None


def intervals_of(xs: np.ndarray, ok: np.ndarray) -> list[tuple[int, int]]:
    """Index runs [i, j] of consecutive True in ok (xs ascending)."""
    runs, start = [], None
    for i, v in enumerate(np.asarray(ok, bool)):
        if v and start is None:
            start = i
        if not v and start is not None:
            runs.append((start, i - 1))
            start = None
    if start is not None:
        runs.append((start, len(ok) - 1))
    return runs


LANES = 64   # starts per predicate call shared by the open brackets: one call of up to 64
             # starts is one chunk of the kernel (analysis.simulation._kernel.LANES) and costs
             # the same as one of 8, so the bisection fills it


def _bisect_all(ok: Predicate, brackets, tol: float,
                lanes: int = LANES) -> tuple[list[tuple[float, float]], int]:
    """Shrink every bracket [inside, outside] (ok(inside) True, ok(outside) False) to width
    <= tol, all in the same predicate calls: each call probes every open bracket at
    lanes // (open brackets) interior points (at least 2). Returns the brackets in the
    given order and the number of starts evaluated."""
    br = [(float(a), float(b)) for a, b in brackets]
    evals = 0
    while True:
        open_ = [k for k, (a, b) in enumerate(br) if abs(b - a) > tol]
        if not open_:
            return br, evals
        per = max(lanes // len(open_), 2)
        pts = [np.linspace(br[k][0], br[k][1], per + 2)[1:-1] for k in open_]
        vals = np.asarray(ok(np.concatenate(pts)), bool).reshape(len(open_), per)
        evals += per * len(open_)
        for k, p, v in zip(open_, pts, vals):
            inside, outside = br[k]
            # first False walking from inside; values after it do not matter for this edge
            first_false = int(np.argmin(v)) if not v.all() else len(v)
            br[k] = (float(p[first_false - 1]) if first_false > 0 else inside,
                     float(p[first_false]) if first_false < len(v) else outside)


def start_set(ok: Predicate, lo: float, hi: float, n: int = 201, tol: float = 1e-5,
              unit: str = "", fine: Predicate | None = None,
              notes: tuple[str, ...] = (), step_tol: float | None = None,
              include=()) -> StartSet:
    """The set of x in [lo, hi] with ok(x), as a union of closed intervals.

    Scan n points (and the points of `include` inside [lo, hi]: starts another method
    says belong to the set, e.g. a certified band narrower than one scan step, which the
    grid alone could step over), then bisect every change of ok between neighbours to `tol` (edges
    reported at the last point found inside). The accuracy check re-evaluates each
    edge's final bracket (inside point True, outside point False, bracket <= tol wide);
    `fine`, if given (the predicate at a finer integrator step), re-finds each edge: the
    largest move is `step_shift`, and `step_verified` says it is at most `step_tol`
    (default a tenth of the scan resolution: the integrator step does not move an edge by
    a visible part of the scan)."""
    if step_tol is None:
        step_tol = 0.1 * (hi - lo) / max(n - 1, 1)
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi and n >= 2 and tol > 0):
        raise ValueError(f"start_set needs finite lo < hi, n >= 2, tol > 0; got {lo}, {hi}, {n}, {tol}")
    xs = np.linspace(lo, hi, n)
    extra = [float(x) for x in include if lo < x < hi]
    if extra:
        xs = np.unique(np.concatenate([xs, extra]))
        notes = (*notes, "the scan also probed " + ", ".join(f"{x:.6g}" for x in extra)
                 + (f" {unit}" if unit else "") + " (given by another method)")
    m = len(xs)
    vals = np.asarray(ok(xs), bool)
    evals = m
    intervals, verified, step_ok = [], True, None
    runs = intervals_of(xs, vals)
    brackets = [br for i, j in runs for br in
                ([(xs[i], xs[i - 1])] if i > 0 else []) + ([(xs[j], xs[j + 1])] if j < m - 1 else [])]
    refined, k = _bisect_all(ok, brackets, tol)
    evals += k
    edges = iter(refined)
    probes, expect = [], []
    for i, j in runs:
        a, b = float(xs[i]), float(xs[j])
        if i > 0:
            a, out = next(edges)
            probes += [a, out]
            expect += [True, False]
        if j < m - 1:
            b, out = next(edges)
            probes += [b, out]
            expect += [True, False]
        intervals.append((a, b))
    widest = max((abs(probes[k + 1] - probes[k]) for k in range(0, len(probes), 2)), default=0.0)
    shift = 0.0
    if probes:
        got = np.asarray(ok(np.asarray(probes)), bool)
        evals += len(probes)
        verified = bool(np.array_equal(got, np.asarray(expect)))
        if fine is not None:
            pairs = [(probes[k], probes[k + 1]) for k in range(0, len(probes), 2)]
            shift = max(_edge_shifts(fine, pairs, tol, n_max=(hi - lo) / (n - 1)))
            step_ok = bool(shift <= step_tol)
    elif fine is not None:   # no edge: the finer step must agree on the scan's verdict
        step_ok = bool(np.array_equal(np.asarray(fine(xs[[0, m // 2, -1]]), bool), vals[[0, m // 2, -1]]))
    return StartSet(tuple(intervals), float(lo), float(hi), int(n), float(tol), verified, evals, unit,
                    tuple(notes), bool(widest <= tol * (1 + 1e-9)), step_ok, float(widest),
                    float(shift), float(step_tol))


def _edge_shifts(fine: Predicate, pairs, tol: float, n_max: float) -> list[float]:
    """How far each edge [inside, outside] of `pairs` moves under the finer predicate: its
    bracket is widened geometrically (up to one scan step) until fine changes across it,
    then bisected to tol (all edges in the same predicate calls). inf for an edge where no
    change is found within one scan step."""
    widths = [max(abs(o - i), tol) for i, o in pairs]
    brackets: dict[int, tuple[float, float]] = {}
    shifts = [float("inf")] * len(pairs)
    active = list(range(len(pairs)))
    while active:
        ends = []
        for k in active:
            inside, outside = pairs[k]
            sign = 1.0 if outside > inside else -1.0
            ends.append((inside - sign * widths[k], outside + sign * widths[k]))
        got = np.asarray(fine(np.array(ends).ravel()), bool).reshape(len(active), 2)
        still = []
        for k, (a, b), (va, vb) in zip(active, ends, got):
            if va and not vb:
                brackets[k] = (a, b)
            elif widths[k] <= n_max:
                widths[k] *= 4
                still.append(k)
        active = still
    order = sorted(brackets)
    refined, _ = _bisect_all(fine, [brackets[k] for k in order], tol)
    for k, (a2, b2) in zip(order, refined):
        inside, outside = pairs[k]
        shifts[k] = float(max(abs(a2 - inside), abs(b2 - outside)))
    return shifts
