"""User-given systems (1a)-(1b) read from TOML files.

A system file states f, g, h, the disturbance directions q*_i, bounds on
theta_d and theta_u, the controller gains and sigma of (14), (11), and a box of
states on which suprema are taken. Expressions are strings parsed by sympy's
`parse_expr` only after every name in them has been checked against a
whitelist (the states, the file's named constants, a few functions); nothing is
`eval`-ed on unchecked text. Decimal numbers become exact rationals by their
decimal expansion (3.495 -> 699/200). Every error names the key and quotes at most
MAX_QUOTE characters of the input.

Limits, checked before sympy sees the text (each is an error naming the key):
an expression has at most MAX_EXPR_CHARS characters; an exponent is a constant of
magnitude at most MAX_EXPONENT (no towers like 9**9**9**9, which sympy would try to
evaluate); every number is finite (1e999999 is not). Unknown tables and keys are errors, with the
nearest known name.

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

import ast
import difflib
import io
import keyword
import math
import operator
import tokenize
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import sympy as sp
from sympy.parsing.sympy_parser import auto_number, parse_expr, rationalize

from analysis._reader import MAX_QUOTE, parse_toml, quote, read_text
from analysis.symbolic.model import System, exact

FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "atan": sp.atan, "exp": sp.exp,
             "sqrt": sp.sqrt, "tanh": sp.tanh, "pi": sp.pi}
_OPERATORS = {"+", "-", "*", "/", "**", "(", ")"}
_PARSER_GLOBALS = {"Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational,
                   "__builtins__": {}}


MAX_EXPR_CHARS = 2000   # longer than any system of this class needs; bounds parse time
MAX_EXPONENT = 64       # x**64 is far beyond the polynomial degrees SOS handles here
SIGMA_RANGE = (1e-3, 1e3)   # e_bar_i = sigma^(i-1) e_i, (21) scales by sigma^-r: beyond
                            # this the checks' horizons (seconds) miss the loop's time scale
SCHEMA = {
    "system": {"name", "source", "states", "output"},
    "constants": None,           # any names
    "dynamics": {"f", "g", "q"},
    "disturbance": {"theta_d_bound", "theta_u_bound"},
    "controller": {"gains", "sigma"},
    "domain": None,              # state names, checked below
    "zero_dynamics": {"eta", "manifold"},
}


class SystemFileError(ValueError):
    """A system file is malformed; the message names the key."""


def _quote(value: Any) -> str:
    """repr(value), shortened to MAX_QUOTE characters (analysis._reader.quote)."""
    return quote(value, MAX_QUOTE)


def _nearest(name: str, known) -> str:
    match = difflib.get_close_matches(name, sorted(known), n=1)
    return f"; did you mean {match[0]!r}?" if match else f"; known: {', '.join(sorted(known))}"


def _check_schema(data: dict) -> None:
    for table, value in data.items():
        if table not in SCHEMA:
            raise SystemFileError(f"unknown table [{table}]{_nearest(table, SCHEMA)}")
        keys = SCHEMA[table]
        if not isinstance(value, dict):
            raise SystemFileError(f"[{table}] must be a table, got {_quote(value)}")
        for key in value:
            if keys is not None and key not in keys:
                raise SystemFileError(f"unknown key {table}.{key}{_nearest(key, keys)}")


_ARITHMETIC = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
               ast.Div: operator.truediv}


def _constant_exponent(node: ast.AST, key: str, text: str) -> None:
    """An exponent must be a small constant: numbers and + - * / only, |value| <= MAX_EXPONENT."""
    def value(n):
        if isinstance(n, ast.Constant) and isinstance(n.value, (int, float)):
            return float(n.value)
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, (ast.USub, ast.UAdd)):
            v = value(n.operand)
            return -v if isinstance(n.op, ast.USub) else v
        if isinstance(n, ast.BinOp) and type(n.op) in _ARITHMETIC:
            a, b = value(n.left), value(n.right)
            if isinstance(n.op, ast.Div) and b == 0:
                raise SystemFileError(f"{key}: division by zero in an exponent of {_quote(text)}")
            return _ARITHMETIC[type(n.op)](a, b)
        raise SystemFileError(f"{key}: an exponent must be a constant number in {_quote(text)}")
    if not abs(value(node)) <= MAX_EXPONENT:
        raise SystemFileError(f"{key}: exponent beyond +-{MAX_EXPONENT} in {_quote(text)}")


def _check_shape(text: str, key: str) -> None:
    """Exponents and literals of `text` (already size-checked and tokenised by `parse`), on
    Python's own parse tree (no evaluation)."""
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise SystemFileError(f"{key}: cannot parse {_quote(text)}: {exc.msg}") from None
    for node in ast.walk(tree):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            _constant_exponent(node.right, key, text)
        if isinstance(node, ast.Constant) and isinstance(node.value, float) and not math.isfinite(node.value):
            raise SystemFileError(f"{key}: number out of range in {_quote(text)}")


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
        raise SystemFileError(f"{key} must be a string expression, got {_quote(text)}")
    if len(text) > MAX_EXPR_CHARS:
        raise SystemFileError(f"{key}: expression longer than {MAX_EXPR_CHARS} characters")
    allowed = {**FUNCTIONS, **names}
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, IndentationError, SyntaxError) as exc:
        raise SystemFileError(f"{key}: cannot read {_quote(text)}: {exc}") from None
    for tok in tokens:
        if tok.type == tokenize.NAME:
            if tok.string not in allowed or keyword.iskeyword(tok.string):
                raise SystemFileError(
                    f"{key}: unknown name {_quote(tok.string)} in {_quote(text)}"
                    f"{_nearest(tok.string, allowed)}")
        elif tok.type == tokenize.OP:
            if tok.string not in _OPERATORS:
                raise SystemFileError(f"{key}: operator {tok.string!r} not allowed in {_quote(text)}")
        elif tok.type not in (tokenize.NUMBER, tokenize.NEWLINE, tokenize.ENDMARKER,
                              tokenize.NL):
            raise SystemFileError(f"{key}: unexpected {_quote(tok.string)} in {_quote(text)}")
    _check_shape(text, key)
    try:
        expr = parse_expr(text, local_dict=dict(allowed), global_dict=dict(_PARSER_GLOBALS),
                          transformations=(auto_number, rationalize))
    except Exception as exc:  # sympy raises many types for malformed input
        raise SystemFileError(f"{key}: cannot parse {_quote(text)}: {str(exc)[:MAX_QUOTE]}") from None
    if not isinstance(expr, sp.Expr):
        raise SystemFileError(f"{key}: {_quote(text)} is not an expression")
    if expr.has(sp.oo, -sp.oo, sp.zoo, sp.nan):
        raise SystemFileError(f"{key}: {_quote(text)} is not finite")
    return expr


def _table(data: dict, key: str) -> dict:
    value = data.get(key)
    if not isinstance(value, dict):
        raise SystemFileError(f"missing table [{key}]")
    return value


def _number(value: Any, key: str, *, positive: bool = False) -> sp.Rational:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SystemFileError(f"{key} must be a finite number, got {_quote(value)}")
    try:
        value = float(value)
    except OverflowError:
        raise SystemFileError(f"{key} is too large for a float") from None
    if not math.isfinite(value):
        raise SystemFileError(f"{key} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise SystemFileError(f"{key} must be > 0, got {value!r}")
    return exact(value)


def _list(value: Any, key: str, length: int | None = None) -> list:
    if not isinstance(value, list):
        raise SystemFileError(f"{key} must be a list, got {_quote(value)}")
    if length is not None and len(value) != length:
        raise SystemFileError(f"{key} must have {length} entries, got {len(value)}")
    return value


def _states(head: dict) -> tuple[list, tuple]:
    """system.states: the names, and their real symbols."""
    state_names = _list(head.get("states"), "system.states")
    if not state_names or not all(isinstance(s, str) and s.isidentifier() for s in state_names):
        raise SystemFileError(f"system.states must be a list of names, got {_quote(state_names)}")
    if len(set(state_names)) != len(state_names):
        raise SystemFileError(f"system.states has a repeated name: {_quote(state_names)}")
    return state_names, tuple(sp.Symbol(s, real=True) for s in state_names)


def _constants(data: dict, state_names: list) -> dict:
    """[constants]: name -> exact number; a name may not clash with a state or function."""
    consts = {}
    for name, value in data.get("constants", {}).items():
        if name in state_names or name in FUNCTIONS or not name.isidentifier():
            raise SystemFileError(f"constants.{name}: name clashes with a state or function")
        consts[name] = _number(value, f"constants.{name}")
    return consts


def _dynamics(data: dict, head: dict, names: dict, n: int):
    """[dynamics] f, g, the disturbance directions q (one column each) and system.output h."""
    dyn = _table(data, "dynamics")
    f = [parse(e, f"dynamics.f[{i}]", names) for i, e in enumerate(_list(dyn.get("f"), "dynamics.f", n))]
    g = [parse(e, f"dynamics.g[{i}]", names) for i, e in enumerate(_list(dyn.get("g"), "dynamics.g", n))]
    if "q" not in dyn:
        raise SystemFileError("dynamics.q is missing: list the disturbance directions q*_i of "
                              "(1a), one list of n expressions each")
    qcols = _list(dyn["q"], "dynamics.q")
    if not qcols:
        raise SystemFileError("dynamics.q must list at least one disturbance direction")
    q = [[parse(e, f"dynamics.q[{j}][{i}]", names)
          for i, e in enumerate(_list(col, f"dynamics.q[{j}]", n))] for j, col in enumerate(qcols)]
    h = parse(head.get("output"), "system.output", names)
    return f, g, q, h


def _theta_bound(data: dict, p: int) -> tuple:
    """[disturbance]: per direction, the bound theta_d + theta_u (each >= 0, default 0)."""
    dist = data.get("disturbance", {})
    td = _list(dist.get("theta_d_bound", [0] * p), "disturbance.theta_d_bound", p)
    tu = _list(dist.get("theta_u_bound", [0] * p), "disturbance.theta_u_bound", p)
    theta_bound = tuple(_number(a, f"disturbance.theta_d_bound[{i}]")
                        + _number(b, f"disturbance.theta_u_bound[{i}]")
                        for i, (a, b) in enumerate(zip(td, tu)))
    if any(b < 0 for b in theta_bound):
        raise SystemFileError("disturbance bounds must be >= 0")
    return theta_bound


def _controller(data: dict) -> tuple[tuple, sp.Rational]:
    """[controller]: the gains and sigma (inside SIGMA_RANGE)."""
    ctl = _table(data, "controller")
    gains = tuple(_number(v, f"controller.gains[{i}]")
                  for i, v in enumerate(_list(ctl.get("gains"), "controller.gains")))
    sigma = _number(ctl.get("sigma"), "controller.sigma", positive=True)
    if not SIGMA_RANGE[0] <= sigma <= SIGMA_RANGE[1]:
        raise SystemFileError(f"controller.sigma must be in [{SIGMA_RANGE[0]:g}, {SIGMA_RANGE[1]:g}] "
                              f"(the checks' time scale), got {float(sigma):g}")
    return gains, sigma


def _domain(data: dict, state_names: list, names: dict) -> tuple:
    """[domain]: (state symbol, lo, hi) per bounded state."""
    domain = []
    for name, bounds in data.get("domain", {}).items():
        if name not in state_names:
            raise SystemFileError(f"domain.{name}: not a state; states are {state_names}")
        lo, hi = (_number(v, f"domain.{name}") for v in _list(bounds, f"domain.{name}", 2))
        if not lo < hi:
            raise SystemFileError(f"domain.{name} must be [lo, hi] with lo < hi, got {_quote(bounds)}")
        domain.append((names[name], lo, hi))
    return tuple(domain)


def _zero_dynamics(data: dict, state_names: list, names: dict, consts: dict):
    """[zero_dynamics]: the coordinates eta and the manifold (each state in eta), or None."""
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
            raise SystemFileError(f"zero_dynamics.manifold must give every state {_quote(state_names)}")
        enames = {str(s): s for s in eta_symbols(len(eta))}
        manifold = tuple(parse(table[s], f"zero_dynamics.manifold.{s}", {**consts, **enames})
                         for s in state_names)
    return eta, manifold


def from_toml(text: str, origin: str = "<string>") -> SystemSpec:
    """Build a SystemSpec from TOML text (see the module docstring for the layout)."""
    data = parse_toml(text, origin, SystemFileError, expected="a system file (TOML)")
    _check_schema(data)
    head = _table(data, "system")
    state_names, states = _states(head)
    n = len(states)
    consts = _constants(data, state_names)
    names = {**dict(zip(state_names, states)), **consts}
    f, g, q, h = _dynamics(data, head, names, n)
    p = len(q)
    theta_bound = _theta_bound(data, p)
    gains, sigma = _controller(data)
    domain = _domain(data, state_names, names)
    eta, manifold = _zero_dynamics(data, state_names, names, consts)
    system = System(name=str(head.get("name", origin)), states=states,
                    f=sp.ImmutableMatrix(f), g=sp.ImmutableMatrix(g), h=h,
                    q=sp.ImmutableMatrix(n, p, lambda i, j: q[j][i]))
    return SystemSpec(name=system.name, source=str(head.get("source", "")), system=system,
                      constants=tuple(consts.items()), theta_bound=theta_bound, gains=gains,
                      sigma=sigma, domain=domain, eta=eta, manifold=manifold,
                      origin=origin)


def load(path: str | Path) -> SystemSpec:
    """Read a system file."""
    text = read_text(path, "system file", SystemFileError)
    return from_toml(text, str(path))


def shipped() -> tuple[str, ...]:
    """Names of the systems shipped in analysis/systems/."""
    folder = resources.files("analysis.systems")
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


SHIPPED_ORIGIN = "analysis/systems/{}.toml"   # a shipped system's SystemSpec.origin


def shipped_system(name: str) -> SystemSpec:
    """A shipped system by name (file stem), e.g. 'textbook'."""
    if name not in shipped():
        raise SystemFileError(f"no shipped system {name!r}; known: {', '.join(shipped())}")
    text = resources.files("analysis.systems").joinpath(f"{name}.toml").read_text()
    return from_toml(text, SHIPPED_ORIGIN.format(name))


def shipped_name(origin: str) -> str | None:
    """The name of the shipped system whose SystemSpec.origin this is, else None (a user's
    file, a System built in code)."""
    return next((n for n in shipped() if origin == SHIPPED_ORIGIN.format(n)), None)


def from_system(system: System, gains, sigma, theta_bound, domain=()) -> SystemSpec:
    """Wrap a System (e.g. model.vehicle) with the data Theorem 4 needs; numbers made exact."""
    return SystemSpec(name=system.name, source="analysis.symbolic.model", system=system, constants=(),
                      theta_bound=tuple(exact(b) for b in theta_bound),
                      gains=tuple(exact(g) for g in gains), sigma=exact(sigma),
                      domain=tuple((s, exact(lo), exact(hi)) for s, lo, hi in domain),
                      eta=None, manifold=None, origin=system.name)
