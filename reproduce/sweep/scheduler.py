"""`--scheduler ADDRESS`: check that a Dask scheduler answers there, within seconds,
before the sweep hands it anything.

A Dask TCP listener speaks first: on accepting a connection it writes its handshake (one
message: an 8-byte little-endian length, then frames whose msgpack payload is a mapping
with the peer's `python` version and `compression`). `probe` connects with CONNECT_SECONDS,
reads that message with HANDSHAKE_SECONDS and decodes it with distributed's own protocol,
so a closed port, a listener of another protocol (HTTP waits for a request and says
nothing) or a silent one each fail with one line instead of a 30 s wait, a traceback or
a hang.
"""
from __future__ import annotations

import re
import socket
import struct
import time

from analysis.params import ParameterError

CONNECT_SECONDS = 3.0
HANDSHAKE_SECONDS = 3.0
MAX_HANDSHAKE_BYTES = 1 << 16   # a handshake is ~100 bytes
_OTHER_SCHEME = re.compile(r"^(tls|inproc|ws|wss|ucx)://.+")
_ADDRESS = re.compile(r"^(?:tcp://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9.\-]+):(\d{1,5})$")


class SchedulerError(ParameterError):
    """`--scheduler` names no reachable Dask scheduler (the message says what answered)."""


def parse(address: str) -> tuple[str, int]:
    """(host, port) of `tcp://host:port` or `host:port`; SchedulerError otherwise."""
    m = _ADDRESS.match(address.strip()) if isinstance(address, str) else None
    if not m or not 0 < int(m.group(2)) < 65536:
        raise SchedulerError(f"--scheduler {address!r:.80}: expected tcp://HOST:PORT "
                             f"(e.g. tcp://127.0.0.1:8786)")
    return m.group(1).strip("[]"), int(m.group(2))


def _read(sock: socket.socket, n: int, deadline: float) -> bytes:
    data = b""
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            raise socket.timeout
        sock.settimeout(left)
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise ConnectionResetError
        data += chunk
    return data


def _handshake(payload: bytes) -> dict | None:
    from distributed.protocol import loads
    from distributed.protocol.utils import unpack_frames
    try:
        message = loads(unpack_frames(payload))
    except Exception:
        return None
    return message if isinstance(message, dict) and "python" in message else None


def probe(address: str) -> str:
    """`tcp://host:port` once a Dask scheduler's handshake has been read there, else
    SchedulerError (within CONNECT_SECONDS + HANDSHAKE_SECONDS). Addresses of Dask's
    other transports (tls://, inproc://, ...) are returned as given."""
    if isinstance(address, str) and _OTHER_SCHEME.match(address):
        return address   # tls://, inproc://: left to distributed's own connect timeout
    host, port = parse(address)
    shown = f"--scheduler {address}"
    try:
        sock = socket.create_connection((host, port), timeout=CONNECT_SECONDS)
    except socket.timeout:
        raise SchedulerError(f"{shown}: no connection within {CONNECT_SECONDS:g} s") from None
    except OSError as exc:
        raise SchedulerError(f"{shown}: cannot connect ({exc.strerror or exc})") from None
    with sock:
        deadline = time.monotonic() + HANDSHAKE_SECONDS
        try:
            (n,) = struct.unpack("<Q", _read(sock, 8, deadline))
            if not 0 < n <= MAX_HANDSHAKE_BYTES:
                raise SchedulerError(f"{shown}: the listener there does not speak Dask "
                                     f"(no Dask handshake)")
            info = _handshake(_read(sock, n, deadline))
        except socket.timeout:
            raise SchedulerError(f"{shown}: connected, but no Dask handshake within "
                                 f"{HANDSHAKE_SECONDS:g} s (not a Dask scheduler?)") from None
        except OSError:
            raise SchedulerError(f"{shown}: the connection closed before a Dask handshake "
                                 f"(not a Dask scheduler?)") from None
    if info is None:
        raise SchedulerError(f"{shown}: the listener there does not speak Dask (no Dask handshake)")
    return f"tcp://{host}:{port}" if ":" not in host else f"tcp://[{host}]:{port}"
