"""User-given systems (1a)-(1b) read from TOML files.

A system file states f, g, h, the disturbance directions q*_i, bounds on
theta_d and theta_u, the controller gains and sigma of (14), (11), and a box of
states on which suprema are taken. Expressions are strings parsed by sympy's
`parse_expr` only after every name in them has been checked against a
whitelist (the states, the file's named constants, a few functions); nothing is
`eval`-ed on unchecked text. Decimal numbers become exact rationals by their
decimal expansion (3.495 -> 699/200). Every error names the key.

Layout (see analysis/systems/*.toml)::

    [system]     name, source, states = [...], output = "x1"
    [constants]  name = number, usable in expressions
    [dynamics]   f = [...], g = [...], q = [[...], ...]  (one list per q*_i)
    [disturbance] theta_d_bound = [...], theta_u_bound = [...]  (per direction)
    [controller] gains = [n_1..n_r], sigma
    [domain]     state = [lo, hi]  (box for suprema; absent states are unbounded)
    [zero_dynamics] eta = [...] (optional), manifold = {state = "expr in eta1.."}
"""
from __future__ import annotations

import io
import keyword
import math
import tokenize
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import sympy as sp
from sympy.parsing.sympy_parser import auto_number, parse_expr, rationalize

from analysis.symbolic.model import System, exact

FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "atan": sp.atan, "exp": sp.exp,
             "sqrt": sp.sqrt, "tanh": sp.tanh, "pi": sp.pi}
_OPERATORS = {"+", "-", "*", "/", "**", "(", ")"}
_PARSER_GLOBALS = {"Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational,
                   "__builtins__": {}}


class SystemFileError(ValueError):
    """A system file is malformed; the message names the key."""


@dataclass(frozen=True)
class SystemSpec:
    """A system (1a)-(1b) with the data Theorem 4 needs.

    theta_bound : tuple of Rational, length p; sup|theta_id| + sup|theta_iu| per direction
    gains : tuple of Rational, length r; n_1..n_r of (14)
    domain : tuple of (Symbol, lo, hi); the box of states for suprema (x-coordinates)
    eta : tuple of expressions in the states, or None (found by zero_dynamics)
    manifold : tuple of expressions in eta1.. (one per state) for {xi = 0}, or None
    """
    name: str
    source: str
    system: System
    constants: tuple[tuple[str, sp.Rational], ...]
    theta_bound: tuple[sp.Rational, ...]
    gains: tuple[sp.Rational, ...]
    sigma: sp.Rational
    domain: tuple[tuple[sp.Symbol, sp.Rational, sp.Rational], ...]
    eta: tuple[sp.Expr, ...] | None
    manifold: tuple[sp.Expr, ...] | None
    origin: str

    def constant(self, name: str) -> sp.Rational:
        return dict(self.constants)[name]

    @property
    def disturbance_bound(self) -> sp.Expr:
        """sup ||theta_d + theta_u|| (Euclidean over the p directions), used by (23e)."""
        return sp.sqrt(sum(b**2 for b in self.theta_bound))

    @property
    def box(self) -> dict[sp.Symbol, tuple[sp.Rational, sp.Rational]]:
        return {s: (lo, hi) for s, lo, hi in self.domain}


def eta_symbols(k: int) -> tuple[sp.Symbol, ...]:
    """eta1..etak, the zero-dynamics coordinates (13b) as symbols."""
    return tuple(sp.symbols(f"eta1:{k + 1}", real=True)) if k else ()


def parse(text: str, key: str, names: dict[str, Any]) -> sp.Expr:
    """Parse `text` as an expression over the whitelisted `names` (and FUNCTIONS)."""
    if not isinstance(text, str):
        raise SystemFileError(f"{key} must be a string expression, got {text!r}")
    allowed = {**FUNCTIONS, **names}
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, IndentationError, SyntaxError) as exc:
        raise SystemFileError(f"{key}: cannot read {text!r}: {exc}") from None
    for tok in tokens:
        if tok.type == tokenize.NAME:
            if tok.string not in allowed or keyword.iskeyword(tok.string):
                raise SystemFileError(
                    f"{key}: unknown name {tok.string!r} in {text!r}; allowed: "
                    f"{', '.join(sorted(allowed))}")
        elif tok.type == tokenize.OP:
            if tok.string not in _OPERATORS:
                raise SystemFileError(f"{key}: operator {tok.string!r} not allowed in {text!r}")
        elif tok.type not in (tokenize.NUMBER, tokenize.NEWLINE, tokenize.ENDMARKER,
                              tokenize.NL):
            raise SystemFileError(f"{key}: unexpected {tok.string!r} in {text!r}")
    try:
        expr = parse_expr(text, local_dict=dict(allowed), global_dict=dict(_PARSER_GLOBALS),
                          transformations=(auto_number, rationalize))
    except Exception as exc:  # sympy raises many types for malformed input
        raise SystemFileError(f"{key}: cannot parse {text!r}: {exc}") from None
    if not isinstance(expr, sp.Expr):
        raise SystemFileError(f"{key}: {text!r} is not an expression")
    return expr


def _table(data: dict, key: str) -> dict:
    value = data.get(key)
    if not isinstance(value, dict):
        raise SystemFileError(f"missing table [{key}]")
    return value


def _number(value: Any, key: str, *, positive: bool = False) -> sp.Rational:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SystemFileError(f"{key} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise SystemFileError(f"{key} must be > 0, got {value!r}")
    return exact(value)


def _list(value: Any, key: str, length: int | None = None) -> list:
    if not isinstance(value, list):
        raise SystemFileError(f"{key} must be a list, got {value!r}")
    if length is not None and len(value) != length:
        raise SystemFileError(f"{key} must have {length} entries, got {len(value)}")
    return value


def from_toml(text: str, origin: str = "<string>") -> SystemSpec:
    """Build a SystemSpec from TOML text (see the module docstring for the layout)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SystemFileError(f"{origin} is not valid TOML: {exc}") from None
    head = _table(data, "system")
    state_names = _list(head.get("states"), "system.states")
    if not state_names or not all(isinstance(s, str) and s.isidentifier() for s in state_names):
        raise SystemFileError(f"system.states must be a list of names, got {state_names!r}")
    if len(set(state_names)) != len(state_names):
        raise SystemFileError(f"system.states has a repeated name: {state_names!r}")
    states = tuple(sp.Symbol(s, real=True) for s in state_names)
    n = len(states)
    consts = {}
    for name, value in data.get("constants", {}).items():
        if name in state_names or name in FUNCTIONS or not name.isidentifier():
            raise SystemFileError(f"constants.{name}: name clashes with a state or function")
        consts[name] = _number(value, f"constants.{name}")
    names = {**dict(zip(state_names, states)), **consts}

    dyn = _table(data, "dynamics")
    f = [parse(e, f"dynamics.f[{i}]", names) for i, e in enumerate(_list(dyn.get("f"), "dynamics.f", n))]
    g = [parse(e, f"dynamics.g[{i}]", names) for i, e in enumerate(_list(dyn.get("g"), "dynamics.g", n))]
    qcols = _list(dyn.get("q", []), "dynamics.q")
    q = [[parse(e, f"dynamics.q[{j}][{i}]", names)
          for i, e in enumerate(_list(col, f"dynamics.q[{j}]", n))] for j, col in enumerate(qcols)]
    h = parse(head.get("output"), "system.output", names)

    dist = data.get("disturbance", {})
    p = len(q)
    td = _list(dist.get("theta_d_bound", [0] * p), "disturbance.theta_d_bound", p)
    tu = _list(dist.get("theta_u_bound", [0] * p), "disturbance.theta_u_bound", p)
    theta_bound = tuple(_number(a, f"disturbance.theta_d_bound[{i}]")
                        + _number(b, f"disturbance.theta_u_bound[{i}]")
                        for i, (a, b) in enumerate(zip(td, tu)))
    if any(b < 0 for b in theta_bound):
        raise SystemFileError("disturbance bounds must be >= 0")

    ctl = _table(data, "controller")
    gains = tuple(_number(v, f"controller.gains[{i}]")
                  for i, v in enumerate(_list(ctl.get("gains"), "controller.gains")))
    sigma = _number(ctl.get("sigma"), "controller.sigma", positive=True)

    domain = []
    for name, bounds in data.get("domain", {}).items():
        if name not in state_names:
            raise SystemFileError(f"domain.{name}: not a state; states are {state_names}")
        lo, hi = (_number(v, f"domain.{name}") for v in _list(bounds, f"domain.{name}", 2))
        if not lo < hi:
            raise SystemFileError(f"domain.{name} must be [lo, hi] with lo < hi, got {bounds!r}")
        domain.append((names[name], lo, hi))

    zd = data.get("zero_dynamics", {})
    eta = manifold = None
    if "eta" in zd:
        eta = tuple(parse(e, f"zero_dynamics.eta[{i}]", names)
                    for i, e in enumerate(_list(zd["eta"], "zero_dynamics.eta")))
    if "manifold" in zd:
        if eta is None:
            raise SystemFileError("zero_dynamics.manifold needs zero_dynamics.eta")
        table = zd["manifold"]
        if not isinstance(table, dict) or set(table) != set(state_names):
            raise SystemFileError(f"zero_dynamics.manifold must give every state {state_names}")
        enames = {str(s): s for s in eta_symbols(len(eta))}
        manifold = tuple(parse(table[s], f"zero_dynamics.manifold.{s}", {**consts, **enames})
                         for s in state_names)

    system = System(name=str(head.get("name", origin)), states=states,
                    f=sp.ImmutableMatrix(f), g=sp.ImmutableMatrix(g), h=h,
                    q=sp.ImmutableMatrix(n, p, lambda i, j: q[j][i]))
    return SystemSpec(name=system.name, source=str(head.get("source", "")), system=system,
                      constants=tuple(consts.items()), theta_bound=theta_bound, gains=gains,
                      sigma=sigma, domain=tuple(domain), eta=eta, manifold=manifold,
                      origin=origin)


def load(path: str | Path) -> SystemSpec:
    """Read a system file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SystemFileError(f"cannot read system file {path}: {exc.strerror}") from None
    return from_toml(text, str(path))


def shipped() -> tuple[str, ...]:
    """Names of the systems shipped in analysis/systems/."""
    folder = resources.files("analysis.systems")
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


def shipped_system(name: str) -> SystemSpec:
    """A shipped system by name (file stem), e.g. 'textbook'."""
    if name not in shipped():
        raise SystemFileError(f"no shipped system {name!r}; known: {', '.join(shipped())}")
    text = resources.files("analysis.systems").joinpath(f"{name}.toml").read_text()
    return from_toml(text, f"analysis/systems/{name}.toml")


def from_system(system: System, gains, sigma, theta_bound, domain=()) -> SystemSpec:
    """Wrap a System (e.g. model.vehicle) with the data Theorem 4 needs; numbers made exact."""
    return SystemSpec(name=system.name, source="analysis.symbolic.model", system=system, constants=(),
                      theta_bound=tuple(exact(b) for b in theta_bound),
                      gains=tuple(exact(g) for g in gains), sigma=exact(sigma),
                      domain=tuple((s, exact(lo), exact(hi)) for s, lo, hi in domain),
                      eta=None, manifold=None, origin=system.name)
