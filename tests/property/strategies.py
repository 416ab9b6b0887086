"""Hypothesis strategies shared by the property tests (one module, one section per topic).

Simulation section (owned by the simulation tests): each example is a *batch*, so
one example covers many trajectories. Disturbances are built so that
sup_t |theta(t)| <= the declared bound; jump times are multiples of the step dt.
Other topics append their own clearly marked section below; never edit another's.
"""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from analysis.simulation import disturbances as D

# --- simulation ---------------------------------------------------------------------
SIM_DT = 0.01          # the simulation module's default step
SIM_T_FINAL = 20.0     # long enough for the transient (slowest pole ~1/s at sigma = 0.1) to decay
BATCH = 12             # trajectories per example

sigmas = st.sampled_from([0.2, 0.1, 0.05])
bounds = st.sampled_from([0.0, 0.1, 0.5, 1.0])
_unit = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
_freq = st.floats(0.05, 5.0, allow_nan=False)


@st.composite
def sinusoid_sum(draw, bound):
    """A sum of 1-3 sinusoids whose amplitudes sum to at most bound: (amp, freq, phase)."""
    k = draw(st.integers(1, 3))
    w = np.array(draw(st.lists(st.floats(0.0, 1.0), min_size=k, max_size=k)))
    w = w / max(w.sum(), 1.0)
    amp = np.zeros(3)
    amp[:k] = bound * w * np.array(draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=k,
                                                 max_size=k)))
    freq = np.array(draw(st.lists(_freq, min_size=3, max_size=3)))
    phase = np.array(draw(st.lists(st.floats(0.0, 2 * np.pi), min_size=3, max_size=3)))
    return D.sinusoids(amp[None], freq[None], phase[None])


@st.composite
def step(draw, bound):
    level = bound * draw(_unit)
    t_step = SIM_DT * draw(st.integers(1, int(SIM_T_FINAL / SIM_DT) - 1))
    return D.step([level], [t_step])


@st.composite
def piecewise_constant(draw, bound):
    m = draw(st.integers(1, 16))
    values = bound * np.array(draw(st.lists(_unit, min_size=m, max_size=m)))
    width = SIM_DT * draw(st.integers(1, 1000))
    return D.piecewise_constant(values[None], [width])


def one_disturbance(bound):
    return st.one_of(sinusoid_sum(bound), step(bound), piecewise_constant(bound))


@st.composite
def disturbance_batch(draw, size, bound):
    """`size` disturbances of mixed shapes, each with declared_bound <= bound."""
    return D.concatenate([draw(one_disturbance(bound)) for _ in range(size)])


@st.composite
def states(draw, size, box):
    """`size` initial states uniform-ish in box = ((lo, hi),) * 3 via hypothesis floats."""
    rows = [[draw(st.floats(lo, hi, allow_nan=False)) for lo, hi in box] for _ in range(size)]
    return np.array(rows)


# level-ish starts well inside the region of attraction at sigma (depth limits scale ~ sigma)
def near_box(sigma):
    s = sigma / 0.1
    return ((-0.1 * s, 0.1 * s), (-0.2, 0.2), (-0.3, 0.3))


@st.composite
def sim_examples(draw, size=BATCH):
    """(sigma, declared bound, x0 (size, 3), Disturbances) for one batch inside the domain."""
    sigma = draw(sigmas)
    bound = draw(bounds)
    return sigma, bound, draw(states(size, near_box(sigma))), draw(disturbance_batch(size, bound))


# starts outside B_r that can stay in the domain: a depth offset with a pitch and a pitch
# rate that cancel its demand (the family the Monte Carlo's wide box finds), for (55)
outside_ball_states = st.tuples(st.floats(0.15, 0.3), st.floats(0.6, 1.2), st.floats(-14.0, -7.0))
# level-depth starts at any pitch inside the domain (degrees), for "no pitch restriction"
pitches_deg = st.floats(-85.0, 85.0, allow_nan=False)
sigma_pairs = st.tuples(st.floats(0.03, 0.2), st.floats(0.03, 0.2)).filter(
    lambda p: abs(p[0] - p[1]) >= 0.01)

# level starts x0 = (e1, 0, 0) with any depth error up to 2 m: Theorem 4 claims all are
# tracked. Drawn in whole millimetres so hypothesis shrinks toward the smallest failing |e1|.
level_depths = st.integers(-2000, 2000).map(lambda mm: mm / 1000.0)
# ------------------------------------------------------------------------------------


# --- fuzzy (section owned by tests/property/test_fuzzy_props.py) --------------------
from analysis.fuzzy.inference import N_TERMS, FuzzyParams  # noqa: E402  (section-local import)

fuzzy_inputs = st.floats(-1.5, 1.5, allow_nan=False)     # normalised inputs, past both edges
fuzzy_levels = st.lists(st.floats(0.0, 1.0, allow_nan=False), min_size=N_TERMS,
                        max_size=N_TERMS).filter(lambda v: max(v) > 0.05)
# states near the paper's scenario, inside the controller's domain
fuzzy_near_states = st.tuples(st.floats(-0.25, 0.25), st.floats(-0.3, 0.3),
                              st.floats(-25.0, 25.0))
# pitch-rate offsets that start outside B_r (||e_bar(0)|| > r ~ 0.27) and touch it later
fuzzy_outside_states = st.tuples(st.floats(-0.05, 0.05), st.just(0.0),
                                 st.one_of(st.floats(18.0, 22.0), st.floats(-22.0, -18.0)))
# scalings of the composite controller (56), around FuzzyParams' defaults, both signs
fuzzy_choices = st.builds(FuzzyParams, e_range=st.sampled_from([0.125, 0.25, 0.5]),
                          edot_range=st.sampled_from([0.625, 2.5, 10.0]),
                          u_range=st.sampled_from([0.3, 1.0, 3.0]), sign=st.sampled_from([1, -1]))
# ------------------------------------------------------------------------------------


# --- zero dynamics (section owned by tests/property/test_zd_bounds.py) ---------------
# States, disturbances and phases for the shipped systems with zero dynamics.
from analysis.systems.files import shipped_system  # noqa: E402  (section-local import)

# A box for the textbook system, whose certified constants hold on all of R^3.
GLOBAL_BOX = 3.0


def box_point(name):
    spec = shipped_system(name)
    box = spec.box
    coords = [st.floats(float(box[s][0]), float(box[s][1])) if s in box
              else st.floats(-GLOBAL_BOX, GLOBAL_BOX) for s in spec.system.states]
    return st.tuples(*coords)


def thetas(name):
    p = shipped_system(name).system.q.shape[1]
    return st.tuples(*[st.floats(-2.0, 2.0)] * p)


def initial_states(name):
    n = shipped_system(name).system.n
    return st.tuples(*[st.floats(-0.01, 0.01)] * n)


phases = st.floats(0.0, 2 * np.pi)
# ------------------------------------------------------------------------------------


# --- parameter files (section owned by tests/property/test_params_fuzz.py) -----------
# TOML texts overriding a random subset of the paper's keys with the fuzz campaign's
# values: special floats, huge integers, wrong types, and scalings of the default.
from analysis.params import paper  # noqa: E402  (section-local import)

_DEFAULTS = paper().to_dict()
SPECIAL_VALUES = ("nan", "inf", "-inf", "0", "0.0", "-1", "1e308", "-1e308", "1e-308",
                  "'text'", "true", "[]")
_scalings = st.sampled_from([0.0, -1.0, 1e-3, 0.5, 2.0, 10.0, 1e3])


def _scaled(default):
    if isinstance(default, str) or isinstance(default, bool):
        return st.just(repr(default))
    return _scalings.map(lambda f: repr(type(default)(default * f)) if isinstance(default, float)
                         else str(int(default * f)))


def _value(default):
    if isinstance(default, list):
        return st.lists(_value(default[0]), min_size=3, max_size=3).map(
            lambda v: "[" + ", ".join(v) + "]") | st.sampled_from(SPECIAL_VALUES)
    return st.one_of(       # scalings three times, so about half the files are valid
        _scaled(default), _scaled(default), _scaled(default),
        st.sampled_from(SPECIAL_VALUES),
        st.floats(allow_nan=False, allow_infinity=False).map(repr),
        st.integers(-10**400, 10**400).map(str),
    )


@st.composite
def parameter_files(draw, max_keys=4):
    """The text of a parameter file overriding 1..max_keys keys of the paper's set."""
    keys = [(s, k) for s, table in _DEFAULTS.items() for k in table]
    chosen = draw(st.lists(st.sampled_from(keys), min_size=1, max_size=max_keys, unique=True))
    sections: dict[str, list[str]] = {}
    for section, key in chosen:
        sections.setdefault(section, []).append(f"{key} = {draw(_value(_DEFAULTS[section][key]))}")
    return "\n".join(f"[{s}]\n" + "\n".join(lines) for s, lines in sections.items()) + "\n"


# --- certified region (section owned by tests/property/test_certified_region.py) ------
# Points z of the closed unit ball in R^3 (rows), half of them on the sphere: mapped
# through e = R^-1 z (P = R'R) they cover {e' P e <= 1}, its boundary (the stress case)
# included. Directions are normalised Gaussian-like triples; near-zero ones are dropped.
_direction = st.tuples(*[st.floats(-1.0, 1.0, allow_nan=False)] * 3).filter(
    lambda v: sum(c * c for c in v) > 1e-4)
_radius = st.one_of(st.just(1.0), st.floats(0.0, 1.0, allow_nan=False))


@st.composite
def unit_ball_points(draw, size):
    rows = []
    for _ in range(size):
        v = np.array(draw(_direction))
        rows.append(draw(_radius) * v / np.linalg.norm(v))
    return np.array(rows)


region_seeds = st.integers(0, 2**32 - 1)   # seeds of analysis.simulation.disturbances.random_mix


# --- practice (section owned by tests/property/test_practice_props.py) ---------------
# LQR weights over six decades, log-uniform; input-gain ratios away from the threshold.
lqr_weights = st.tuples(*[st.floats(-2.0, 3.0).map(lambda v: 10.0 ** v)] * 4)
ratio_fractions = st.floats(0.0, 1.0, allow_nan=False)
# ------------------------------------------------------------------------------------


# --- saturated certificate (tests/property/test_saturated_region.py) ------------------
# one example = one seed: a batch of starts drawn inside the certified set, each with its
# own admissible disturbance (a sinusoid sum and a random piecewise-constant part whose
# sizes add up to at most the bound) and its own true input-gain ratio in the range
saturated_seeds = st.integers(0, 2**32 - 1)
# --- designs against the oracle (section owned by tests/property/test_oracle_designs.py) ---
# Whole designs as parameter overrides {table: {key: value}}: gains Hurwitz and not
# (distinct, repeated (s + a)^3 and near the Routh-Hurwitz boundary n3 n2 = n1), sigma,
# disturbance, reference (A w below |depth_coef|, fast ones included), input gain, delta.
def _repeated(a):
    return [a ** 3, 3 * a * a, 3 * a]


_gains = st.one_of(
    st.floats(0.6, 2.0).map(_repeated),                                         # (s + a)^3
    st.tuples(st.floats(0.5, 3.0), st.floats(0.5, 3.0), st.floats(0.5, 3.0)).map(list),
    st.tuples(st.floats(0.5, 3.0), st.floats(0.5, 3.0), st.floats(0.97, 1.03)).map(
        lambda t: [t[0] * t[1] * t[2], t[0], t[1]]),                            # n1 ~ n2 n3
)


@st.composite
def oracle_designs(draw):
    """A design override for both the suite (Params.replace) and the oracle (TOML merge)."""
    amp = draw(st.sampled_from([0.0, 0.5, 1.0, 2.0]))
    freq = draw(st.sampled_from([0.1, 0.3, 0.5, 1.0]))
    if amp * freq >= 1.4:
        freq = 1.4 / amp * draw(st.sampled_from([0.5, 0.9]))
    return {"controller": {"gains": [round(v, 6) for v in draw(_gains)],
                           "sigma": draw(st.sampled_from([0.08, 0.1, 0.15, 0.2]))},
            "disturbance": {"amplitude": draw(st.sampled_from([0.0, 0.2, 0.5, 1.0])),
                            "frequency": draw(st.sampled_from([0.5, 1.0, 2.0]))},
            "reference": {"amplitude": amp, "frequency": round(freq, 6)},
            "model": {"input_gain": draw(st.sampled_from([5.0, 15.5126, 40.0]))},
            "proof": {"delta": draw(st.sampled_from([2.0, 1.0, "maximise_N2"]))},
            "simulation": {"t_final": 20.0}}


# --- designs (section owned by tests/property/test_design_fuzz.py) -------------------
# Parameter overrides ({section: {key: value}}) a user might audit: gains from their roots
# (distinct, repeated, near the Routh-Hurwitz boundary n1 = n2 n3, and not Hurwitz), sigma,
# disturbance, reference, the model's input gain and delta. Every value is inside the
# validated ranges of analysis/params.py, so each draw builds a Params.
_root = st.sampled_from([0.5, 1.0, 1.5, 2.0, 3.0])


@st.composite
def design_gains(draw):
    """(n1, n2, n3) of s^3 + n3 s^2 + n2 s + n1, and whether it is Hurwitz."""
    kind = draw(st.sampled_from(["distinct", "repeated", "near_boundary", "not_hurwitz"]))
    if kind == "repeated":                       # (s + a)^3: n = (a^3, 3 a^2, 3 a)
        a = draw(_root)
        return [a**3, 3 * a**2, 3 * a], True
    if kind == "distinct":                       # (s + a)(s + b)(s + c)
        a, b, c = draw(st.lists(_root, min_size=3, max_size=3, unique=True))
        return [a * b * c, a * b + b * c + a * c, a + b + c], True
    n2, n3 = draw(st.sampled_from([1.0, 1.5, 2.0])), draw(st.sampled_from([1.0, 1.5, 2.0]))
    if kind == "near_boundary":                  # n1 just below n2 n3: a slow oscillatory pair
        return [round(n2 * n3 * draw(st.sampled_from([0.9, 0.97, 0.99])), 6), n2, n3], True
    return draw(st.sampled_from([[n2 * n3 * 1.5, n2, n3], [n2, n2, -1.0], [n2, -n2, n3]])), False


@st.composite
def designs(draw):
    """({section: {key: value}}, hurwitz) overrides of the paper's parameters."""
    gains, hurwitz = draw(design_gains())
    out = {"controller": {"gains": gains, "sigma": draw(st.sampled_from([0.05, 0.1, 0.2, 0.4]))},
           "simulation": {"mc_size": 100}}
    if draw(st.booleans()):
        out["disturbance"] = {"amplitude": draw(st.sampled_from([0.0, 0.2, 1.0])),
                              "frequency": draw(st.sampled_from([0.0, 0.5, 3.0]))}
    if draw(st.booleans()):                      # |amplitude * frequency| < depth_coef = 1.54
        out["reference"] = {"amplitude": draw(st.sampled_from([0.5, 2.0])),
                            "frequency": draw(st.sampled_from([0.05, 0.3]))}
    if draw(st.booleans()):
        out["model"] = {"input_gain": draw(st.sampled_from([4.41749, 30.0]))}
    if draw(st.booleans()):
        out["proof"] = {"delta": draw(st.sampled_from([0.5, 2.0, "maximise_N2"]))}
    return out, hurwitz
# ------------------------------------------------------------------------------------


# --- report folders (tests/property/test_outdir_keeps_files.py) ----------------------
# What a user may put into a report folder: files (new, or over one the suite wrote),
# symbolic links, empty folders, nested folders. Names mix the report's own names with
# arbitrary ones, so collisions with what the suite wrote are drawn often.
REPORT_NAMES = ["claims.json", "report.md", "index.html", "figures", ".reproduce-report",
                "notes.txt", "mine.toml", ".hidden"]
_name = st.one_of(st.sampled_from(REPORT_NAMES),
                  st.text(st.characters(whitelist_categories=("Ll", "Lu", "Nd"),
                                        whitelist_characters="._- "), min_size=1, max_size=12)
                  .filter(lambda s: s not in (".", "..")))
intrusion = st.tuples(st.sampled_from(["file", "link", "dir", "append"]),
                      st.lists(_name, min_size=1, max_size=3), st.binary(max_size=64))
intrusions = st.lists(intrusion, min_size=1, max_size=4)
# ------------------------------------------------------------------------------------
