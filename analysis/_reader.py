"""The one reader of every input file (parameter files, sweep specs, system files, the
inputs of `reproduce compare`): nothing a user names can block, fill memory or overflow
the parser's stack.

- regular files only: the file is opened with O_NONBLOCK and checked with fstat before a
  byte is read, so a FIFO, /dev/zero, /dev/urandom or a directory is refused at once;
- at most MAX_FILE_BYTES (a parameter file is a few hundred bytes, a sweep spec or a
  system file a few KiB);
- strict UTF-8 (a UTF-16 file, with or without its byte-order mark, is refused);
- at most MAX_DEPTH nested arrays or inline tables, counted on the text before tomllib
  sees it (tomllib recurses per level: a few thousand levels end in RecursionError), and
  again on the parsed tables (dotted keys and headers nest without brackets);
- every quote of the input in a message is at most MAX_QUOTE characters (`quote`).

Each function takes the exception type to raise, so every caller keeps its own error
class (ParameterError, SystemFileError, SpecError) and its one-line message.
"""
from __future__ import annotations

import json
import os
import re
import stat
import tomllib
from pathlib import Path
from typing import Any

MAX_FILE_BYTES = 1 << 20   # 1 MiB: far above any input of this suite, refuses /dev/zero early
MAX_DEPTH = 16             # the deepest input of the suite (a system file's q) nests 3 levels
MAX_QUOTE = 80             # characters of user input echoed in a message

# strings and comments (whose brackets do not nest) and the brackets that do
_TOKENS = re.compile(r'"""(?:\\.|[^\\])*?"""|\'\'\'.*?\'\'\'|"(?:\\.|[^"\\\n])*"|\'[^\'\n]*\''
                     r'|#[^\n]*|[\[\]{}]', re.S)


def quote(value: Any, limit: int = MAX_QUOTE) -> str:
    """repr(value), shortened to `limit` characters (saying how long it was)."""
    return shorten(repr(value), limit)


def shorten(text: str, limit: int = MAX_QUOTE) -> str:
    """`text` itself, or its first characters and its length when longer than `limit`."""
    return text if len(text) <= limit else f"{text[:max(limit - 25, 10)]}... ({len(text)} chars)"


def read_text(path: str | Path, what: str, error: type[Exception]) -> str:
    """The UTF-8 text of the regular file at `path` (see the module docstring)."""
    shown = shorten(str(path), 200)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise error(f"cannot read {what} {shown}: {exc.strerror}") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise error(f"{what} {shown} is not a regular file (FIFOs, devices and "
                        f"directories are refused)")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise error(f"cannot read {what} {shown}: {exc.strerror}") from None
    finally:
        os.close(fd)
    if len(data) > MAX_FILE_BYTES:
        raise error(f"{what} {shown} is larger than {MAX_FILE_BYTES} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        if _utf16(data):
            raise error(f"{what} {shown} is UTF-16 text, not UTF-8; save it as UTF-8") from None
        raise error(f"{what} {shown} is not UTF-8 text (invalid byte at offset {exc.start})") from None


def _utf16(data: bytes) -> bool:
    """Whether `data` is UTF-16 text with a byte-order mark (what some editors save)."""
    if data[:2] not in (b"\xff\xfe", b"\xfe\xff"):
        return False
    try:
        data.decode("utf-16")
    except UnicodeDecodeError:
        return False
    return True


def text_depth(text: str) -> int:
    """The deepest nesting of [ and { outside strings and comments."""
    depth = deepest = 0
    for m in _TOKENS.finditer(text):
        token = m.group()
        if token in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif token in "]}":
            depth = max(depth - 1, 0)
    return deepest


def value_depth(value: Any) -> int:
    """The nesting depth of parsed tables and arrays, without recursion."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, dict):
            stack.extend((x, d + 1) for x in v.values())
        elif isinstance(v, list):
            stack.extend((x, d + 1) for x in v)
        else:
            continue
        deepest = max(deepest, d + 1)
        if deepest > MAX_DEPTH + 1:
            break
    return deepest


def _json_instead(text: str) -> str | None:
    """What a JSON file given where TOML is expected looks like, for the message."""
    if not text.lstrip().startswith(("{", "[")):
        return None
    try:
        data = json.loads(text)
    except (ValueError, RecursionError):
        return None
    if isinstance(data, dict) and "claims" in data:
        return "a claims.json report (what `reproduce all` writes)"
    return "JSON"


def parse_toml(text: str, origin: str, error: type[Exception], expected: str = "TOML") -> dict:
    """tomllib.loads with the depth limit first; a decode error is one line, saying what
    was given when it is recognisably something else (JSON, a claims.json)."""
    shown = shorten(origin, 200)
    if text_depth(text) > MAX_DEPTH:
        raise error(f"{shown} nests arrays or tables more than {MAX_DEPTH} levels deep")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        got = _json_instead(text)
        if got:
            raise error(f"{shown} is {got}; expected {expected}") from None
        raise error(f"{shown} is not valid TOML: {quote(str(exc).splitlines()[0], 120)}") from None
    except RecursionError:   # the text check above should make this unreachable
        raise error(f"{shown} nests too deeply to parse") from None
    if value_depth(data) > MAX_DEPTH + 1:
        raise error(f"{shown} nests tables more than {MAX_DEPTH} levels deep")
    return data


def read_toml(path: str | Path, what: str, error: type[Exception],
              expected: str = "TOML") -> dict:
    """read_text, then parse_toml."""
    return parse_toml(read_text(path, what, error), str(path), error,
                      expected=f"a {what} (TOML)" if expected == "TOML" else expected)
