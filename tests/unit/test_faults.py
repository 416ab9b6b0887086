"""Errors at any instant: a full disk or a file-size limit while the report is written,
a signal while the numerical libraries import, a scheduler address where no Dask
scheduler answers. Each ends in one line and the right exit code, and the previous
report is left as it was."""
import os
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from reproduce import outdir
from reproduce.paths import ROOT
from tests.children import default_sigint

BIG_WRITE = textwrap.dedent("""
    import sys
    from pathlib import Path
    from reproduce import cli, outdir
    from reproduce.paths import ROOT
    def build(args):
        out = outdir.check(Path(sys.argv[1]), ROOT)
        def write(folder):
            (folder / "claims.json").write_text("new")
            (folder / "figures").mkdir()
            (folder / "figures" / "big.svg").write_bytes(b"x" * (8 << 20))
        outdir.replace(out, write)
    cli.COMMANDS["list"] = build   # a report too large for where it goes
    sys.exit(cli.main(["list"]))
""")


def _old_report(out: Path) -> None:
    def write(folder):
        (folder / "claims.json").write_text("old")
    outdir.replace(out, write)


def _run_child(out: Path, preexec=None):
    return subprocess.run([sys.executable, "-c", BIG_WRITE, str(out)], cwd=ROOT, capture_output=True,
                          text=True, timeout=60, preexec_fn=preexec)


def _limit_file_size():
    import resource
    resource.setrlimit(resource.RLIMIT_FSIZE, (1 << 20, 1 << 20))


def test_a_file_size_limit_mid_write_is_one_line_and_leaves_the_old_report(tmp_path):
    """EFBIG under RLIMIT_FSIZE (1 MiB) in a child: SIGXFSZ is ignored, the write fails."""
    out = tmp_path / "out"
    _old_report(out)
    run = _run_child(out, _limit_file_size)
    err = run.stderr.strip().splitlines()
    assert (run.returncode, len(err), f"cannot write {out}" in err[0], "File too large" in err[0],
            (out / "claims.json").read_text(), sorted(p.name for p in tmp_path.iterdir())) == \
        (1, 1, True, True, "old", ["out"]), err


@pytest.fixture
def small_filesystem(tmp_path):
    """A 4 MiB tmpfs at tmp/small (root and a working `mount` only; skipped otherwise)."""
    where = tmp_path / "small"
    where.mkdir()
    if os.geteuid() != 0 or not shutil.which("mount"):
        pytest.skip("mounting a small tmpfs needs root")
    made = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(where)],
                          capture_output=True, timeout=10)
    if made.returncode != 0:
        pytest.skip(f"mount failed: {made.stderr.decode().strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True, timeout=10)


def test_a_full_disk_mid_write_is_one_line_and_leaves_the_old_report(small_filesystem):
    """ENOSPC: an 8 MiB figure written to a 4 MiB filesystem."""
    out = small_filesystem / "out"
    _old_report(out)
    run = _run_child(out)
    err = run.stderr.strip().splitlines()
    assert (run.returncode, len(err), f"cannot write {out}" in err[0], "No space left" in err[0],
            (out / "claims.json").read_text(), sorted(p.name for p in small_filesystem.iterdir())) == \
        (1, 1, True, True, "old", ["out"]), err


def _mapped(pid: int, name: str) -> bool:
    try:
        return name in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="needs /proc")
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["SIGINT", "SIGTERM"])
def test_a_signal_while_the_libraries_import_is_one_line(sig, code, tmp_path):
    """The signal arrives once numpy's extension is mapped, i.e. during the imports main
    does after installing its handlers (an empty result cache of its own: an audit already
    answered in the session's cache would not import numpy at all)."""
    env = {**os.environ, "REPRODUCE_CACHE_DIR": str(tmp_path)}
    child = subprocess.Popen([sys.executable, "-c", "import sys; from reproduce.cli import main; "
                              "sys.exit(main(['audit', 'paper']))"], cwd=ROOT, env=env,
                             preexec_fn=default_sigint,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not _mapped(child.pid, "numpy") and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.005)
    child.send_signal(sig)
    _, err = child.communicate(timeout=60)
    assert (child.returncode, err.strip()) == (code, "reproduce: interrupted")


def _listener(reply: bytes | None):
    """A listener on 127.0.0.1 that accepts and sends `reply` (None: says nothing), for a
    few seconds at most."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    server.settimeout(10)

    def serve():
        try:
            conn, _ = server.accept()
            with conn:
                if reply:
                    conn.sendall(reply)
                time.sleep(3)
        except OSError:
            pass
        finally:
            server.close()
    threading.Thread(target=serve, daemon=True).start()
    return f"tcp://127.0.0.1:{server.getsockname()[1]}"


def _closed_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return f"tcp://127.0.0.1:{port}"


SCHEDULERS = [
    ("closed-port", _closed_port, "cannot connect"),
    ("silent", lambda: _listener(None), "no Dask handshake within"),
    ("http", lambda: _listener(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n"),
     "does not speak Dask"),
    ("malformed", lambda: "tcp://127.0.0.1:notaport", "expected tcp://HOST:PORT"),
]


@pytest.mark.parametrize("make, fragment", [r[1:] for r in SCHEDULERS], ids=[r[0] for r in SCHEDULERS])
def test_a_scheduler_address_without_a_dask_scheduler_fails_in_seconds(make, fragment, monkeypatch):
    from reproduce.sweep import scheduler
    monkeypatch.setattr(scheduler, "HANDSHAKE_SECONDS", 1.0)
    address = make()
    start = time.monotonic()
    with pytest.raises(scheduler.SchedulerError, match=fragment) as err:
        scheduler.probe(address)
    assert (time.monotonic() - start < 5, "\n" in str(err.value)) == (True, False)


def test_a_dask_scheduler_passes_the_probe():
    from distributed import Scheduler

    from reproduce.sweep import scheduler
    import asyncio

    async def check():
        async with Scheduler(host="127.0.0.1", port=0, dashboard_address=":0") as s:
            return await asyncio.to_thread(scheduler.probe, s.address)
    assert asyncio.run(check()).startswith("tcp://127.0.0.1:")


class _Client:
    """Stands in for a dask Client whose third submission is interrupted (Ctrl-C)."""

    def __init__(self):
        self.submitted, self.cancelled = [], None

    def submit(self, *args, key):
        if len(self.submitted) == 2:
            raise KeyboardInterrupt
        self.submitted.append(key)
        return key

    def cancel(self, futures, force=False):
        self.cancelled = list(futures)


def test_a_sweep_interrupted_mid_submission_cancels_what_it_submitted(tmp_path, monkeypatch):
    from contextlib import contextmanager

    from reproduce.sweep import load_spec, run
    from reproduce.sweep.cache import Cache
    (tmp_path / "s.toml").write_text("[vary.controller]\nsigma = [0.1, 0.15, 0.2, 0.25]\n")
    client = _Client()

    @contextmanager
    def fake(scheduler, workers):
        yield client
    monkeypatch.setattr(run, "client_for", fake)
    with pytest.raises(KeyboardInterrupt):
        run.compute(load_spec(tmp_path / "s.toml"), Cache(tmp_path / "cache"))
    assert (len(client.submitted), client.cancelled) == (2, client.submitted)
