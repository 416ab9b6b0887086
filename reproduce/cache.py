"""Result cache of claims, figures and sweep points: one mechanism for all three.

An entry is keyed by what its result depends on:

- the code: the digest of every source file the claim's (or figure's) module reaches by
  import, found by a static walk of the import statements of each file (at any depth in
  the file, so imports inside functions count), in `analysis/`, `claims/` and
  `reproduce/`, with the `__init__` of every package on the way (importing a submodule
  runs it); plus the data files of `analysis/` (`paper.toml`, the system files), which
  any claim may read. Granularity is the module: editing one function recomputes every
  claim whose module reaches the function's module, and no other.
- the parameters: all of them (`Params.to_dict()`) and whether they are the paper's.
  A claim reads its parameters through `ctx.params` anywhere in its call tree, so
  per-key tracking would be a guess; a changed parameter recomputes every entry.
- the numerical libraries' versions (and Python's), and the CPU with the variables that
  steer the BLAS and SIMD dispatch (`reproduce.provenance.cpu_identity`), so a cache in a
  home folder shared by two machines never hands one CPU's last bits to the other.

Each entry file holds {"key", "value", "sha256"}, the hash taken over the compact JSON of
key and value (the value in its own key order, which a record's report follows); `Store.get` opens the file without following links and without
blocking (a FIFO is never waited on), reads only regular files up to a size cap, and
returns the value only if key and hash verify and the value has the expected shape.
Anything else (an edited value, another key, a string, list, directory or FIFO in its
place, a truncated file) is counted as `invalid` and recomputed, never trusted. Entries
are written to a temporary file and moved into place with `os.replace`.

Where: `$REPRODUCE_CACHE_DIR`, else `$XDG_CACHE_HOME/uuv-diving-verification`, else
`~/.cache/uuv-diving-verification`; never inside the report folder.
"""
from __future__ import annotations

import ast
import functools
import hashlib
import json
import os
import stat
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from reproduce.paths import ROOT

PACKAGES = ("analysis", "claims", "reproduce")
LIBRARIES = ("numpy", "scipy", "sympy", "cvxpy", "clarabel", "matplotlib", "numba", "control",
             "scikit-fuzzy", "pyarrow")
DATA_SUFFIXES = (".toml", ".json", ".csv")
MAX_ENTRY = 64 * 2**20   # bytes: far above any record or figure (~1 MB), below a memory risk
SCHEMA = 3   # bump when the entry layout or a key's ingredients change


def default_dir() -> Path:
    """Where the cache lives unless a caller names a folder (see the module docstring)."""
    if os.environ.get("REPRODUCE_CACHE_DIR"):
        return Path(os.environ["REPRODUCE_CACHE_DIR"])
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "uuv-diving-verification"


def _canonical(value: Any, sort_keys: bool = True) -> bytes:
    return json.dumps(value, sort_keys=sort_keys, separators=(",", ":"), allow_nan=True).encode()


def _digest(value: Any, sort_keys: bool = True) -> str:
    return hashlib.sha256(_canonical(value, sort_keys)).hexdigest()


def _entry_digest(key: str, value: Any) -> str:
    """Over the value in its own key order (a record's evidence keeps the order a claim
    wrote it in, which the report follows); parsing preserves that order."""
    return _digest({"key": key, "value": value}, sort_keys=False)


class CacheNotWritten(UserWarning):
    """The result cache folder cannot be written: results are not remembered."""


@dataclass
class Counts:
    """What a run did with the cache: entries read, computed (absent), invalid (present
    but not verifying: recomputed)."""
    hits: int = 0
    misses: int = 0
    invalid: int = 0
    invalid_paths: list = field(default_factory=list)
    unwritten: int = 0


class Store:
    """Verified entries under `root` (<root>/<namespace>/<key[:2]>/<key>.json).

    check(value) -> bool says whether a verified value has the shape its reader needs."""

    def __init__(self, root: Path, namespace: str = "", check: Callable[[Any], bool] | None = None):
        self.base = Path(root)
        self.root = Path(root) / namespace if namespace else Path(root)
        self.check = check or (lambda value: True)
        self.counts = Counts()

    def path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def _read(self, path: Path) -> bytes | None:
        """The file's bytes if it is a regular file within the cap; None when absent;
        raises ValueError for anything else. Opened O_NONBLOCK | O_NOFOLLOW, so a FIFO or
        a link in its place is refused, never waited on."""
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0))
        except (FileNotFoundError, NotADirectoryError):   # absent, or the folder is not one
            return None
        except OSError as exc:
            raise ValueError(f"cannot open: {exc.strerror}") from None
        try:
            info = os.fstat(fd)
            if not stat.S_ISREG(info.st_mode):
                raise ValueError("not a regular file")
            if info.st_size > MAX_ENTRY:
                raise ValueError("too large")
            chunks, size = [], 0
            while size <= MAX_ENTRY:
                chunk = os.read(fd, 1 << 20)
                if not chunk:
                    break
                chunks.append(chunk)
                size += len(chunk)
            return b"".join(chunks)
        finally:
            os.close(fd)

    def get(self, key: str) -> Any | None:
        """The verified value under `key`, or None (absent, or invalid: counted)."""
        path = self.path(key)
        try:
            data = self._read(path)
            if data is None:
                self.counts.misses += 1
                return None
            entry = json.loads(data.decode("utf-8"))
            if not (isinstance(entry, dict) and set(entry) == {"key", "value", "sha256"}
                    and entry["key"] == key
                    and entry["sha256"] == _entry_digest(key, entry["value"])
                    and self.check(entry["value"])):
                raise ValueError("does not verify")
        except (ValueError, UnicodeDecodeError, RecursionError):
            self.counts.invalid += 1
            self.counts.invalid_paths.append(str(path))
            return None
        self.counts.hits += 1
        return entry["value"]

    def put(self, key: str, value: Any) -> None:
        """Write to a temporary file in the entry's folder, then os.replace it into place:
        a reader sees the old entry, the new one or none, never a partial file. Whatever
        sits at the entry's path (an invalid file, a FIFO, a link) is replaced; a
        directory there is left alone and the entry not written."""
        target = self.path(key)
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            if target.is_dir() and not target.is_symlink():
                return
            fd, tmp = tempfile.mkstemp(prefix=f".{key[:8]}-", suffix=".tmp", dir=target.parent)
        except OSError as exc:
            self._unwritable(exc)
            return
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(_canonical({"key": key, "value": value,
                                    "sha256": _entry_digest(key, value)}, sort_keys=False))
            os.replace(tmp, target)
        except OSError as exc:
            Path(tmp).unlink(missing_ok=True)
            self._unwritable(exc)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def _unwritable(self, exc: OSError) -> None:
        """A cache that cannot be written (read-only, full, not a folder) costs the next run
        its time, never this run its answer: one warning, the result still returned."""
        self.counts.unwritten += 1
        warnings.warn(f"the result cache {self.base} cannot be written "
                      f"({exc.strerror or exc}); results are computed but not remembered "
                      f"(set REPRODUCE_CACHE_DIR to a folder that can be)", CacheNotWritten, stacklevel=3)


# ---- the code a module reaches ---------------------------------------------------------

@functools.lru_cache(maxsize=None)
def _file_of(module: str) -> Path | None:
    """The source file of a module of the suite's packages (package: its __init__)."""
    if module.split(".")[0] not in PACKAGES:
        return None
    base = ROOT.joinpath(*module.split("."))
    for path in (base / "__init__.py", base.with_suffix(".py")):
        if path.is_file():
            return path
    return None


def _resolve(package: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    parts = package.split(".")
    stem = ".".join(parts[:len(parts) - node.level + 1])
    return f"{stem}.{node.module}" if node.module else stem


@functools.lru_cache(maxsize=None)
def _parsed(module: str):
    """(imports, re-exports) of a module's file: imports as [(module, names or None)]
    (None: the whole module is used as a namespace), re-exports {name: defining module}
    of its `from X import name` statements (how a package __init__ re-exports).

    Remembered in the cache folder under the module's name and its file's sha256 (parsing
    every file of the suite costs about a second; reading the entries, milliseconds)."""
    path = _file_of(module)
    data = path.read_bytes()
    key = _digest({"schema": SCHEMA, "imports-of": module, "sha256": hashlib.sha256(data).hexdigest()})
    store = Store(default_dir(), "imports", _imports_shape)
    found = store.get(key)
    if found is not None:
        return [(base, None if names is None else tuple(names)) for base, names in found[0]], found[1]
    tree = ast.parse(data, filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    imports, exports = [], {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imports += [(alias.name, None) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _resolve(package, node)
            names = tuple(alias.name for alias in node.names)
            imports.append((base, names))
            exports.update({alias.asname or alias.name: base for alias in node.names})
    store.put(key, [imports, exports])   # a cache that cannot be written: parsed again next time
    return imports, exports


def _imports_shape(value) -> bool:
    return (isinstance(value, list) and len(value) == 2 and isinstance(value[0], list)
            and isinstance(value[1], dict)
            and all(isinstance(i, list) and len(i) == 2 and isinstance(i[0], str)
                    and (i[1] is None or (isinstance(i[1], list) and all(isinstance(n, str) for n in i[1])))
                    for i in value[0])
            and all(isinstance(k, str) and isinstance(v, str) for k, v in value[1].items()))


def _targets(base: str, names) -> list[str]:
    """The modules whose code `from base import names` (names None: `import base`) uses:
    a submodule by its name, a name a package re-exports by its defining module (followed
    through further re-exports), else base itself."""
    if names is None or "*" in names or _file_of(base) is None:
        return [base]
    out = []
    for name in names:
        target, seen = f"{base}.{name}", set()
        if _file_of(target) is not None:
            out.append(target)
            continue
        module = base
        while module not in seen:
            seen.add(module)
            path = _file_of(module)
            exports = _parsed(module)[1] if path is not None and path.name == "__init__.py" else {}
            if name in exports and exports[name] != module:
                nxt = exports[name]
                if _file_of(f"{nxt}.{name}") is not None:
                    module = f"{nxt}.{name}"
                    break
                module = nxt
            else:
                break
        out.append(module)
    return out


def _with_parents(module: str) -> list[str]:
    parts = module.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts) + 1)]


@functools.lru_cache(maxsize=None)
def reached(module: str) -> frozenset[str]:
    """The suite's modules whose code `module` can use: the transitive closure over its
    import statements (each resolved to the module that defines the imported name), and
    the parent packages' __init__ of each (they run on import; their digests count, their
    own imports are followed only where a name is taken from them)."""
    seen: set[str] = set()
    todo = [module]
    while todo:
        name = todo.pop()
        if name in seen or _file_of(name) is None:
            continue
        seen.add(name)
        seen.update(p for p in _with_parents(name)[:-1] if _file_of(p) is not None)
        for base, names in _parsed(name)[0]:
            todo.extend(t for t in _targets(base, names) if t not in seen)
    return frozenset(seen)


@functools.lru_cache(maxsize=None)
def file_digest(module: str) -> str:
    path = _file_of(module)
    return hashlib.sha256(path.read_bytes()).hexdigest() if path else ""


@functools.lru_cache(maxsize=1)
def data_digest() -> str:
    """The data files of analysis/ (paper.toml, the system files), which claims read."""
    digest = hashlib.sha256()
    root = ROOT / "analysis"
    for path in sorted(p for p in root.rglob("*") if p.suffix in DATA_SUFFIXES and p.is_file()):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def code_digest(modules, digest_of: Callable[[str], str] | None = None) -> dict[str, str]:
    """{module: sha256 of its file} over the modules reached from `modules`."""
    digest_of = digest_of or file_digest
    names = sorted(set().union(*(reached(m) for m in modules)))
    return {name: digest_of(name) for name in names}


@functools.lru_cache(maxsize=1)
def versions() -> dict[str, str]:
    """The libraries' versions and the CPU (`provenance.cpu_identity`): part of every key
    (results, sweep points, the up-to-date check)."""
    from reproduce.provenance import cpu_identity, versions as installed
    return {**installed(LIBRARIES), "cpu": cpu_identity()}


def result_key(what: str, modules, params, is_default: bool,
               digest_of: Callable[[str], str] | None = None) -> str:
    """The key of one claim's record or one figure's image (`what`: "claim:ID" or
    "figure:NAME"): see the module docstring for the ingredients."""
    return _digest({"schema": SCHEMA, "what": what, "code": code_digest(modules, digest_of),
                    "data": data_digest(), "params": params.to_dict(),
                    "is_default": bool(is_default), "versions": versions()})
