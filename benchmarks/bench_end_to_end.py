"""What a user waits for, each against the previous serial, uncached path, in one run.

Rows (each a command run as a user runs it, in a subprocess, wall and CPU seconds):

  reproduce all, cold      serial uncached (REPRODUCE_JOBS=1, --fresh) vs parallel, empty cache
  reproduce all, cached    serial uncached vs parallel, every entry cached, into a new folder
                           (what an edit that reaches no claim costs)
  reproduce all, unchanged serial uncached vs the same command again (the folder up to date)
  resource estimate        reproduce.budget's estimate of the default build vs the serial
                           uncached build's wall time (how far the 1-hour refusal can be off)
  reproduce audit          empty cache vs the same file again
  audit, next design       a new design in a fresh process vs in `audit --watch` (one process
                           that audited another design before)
  audit --simulate         empty cache vs cached
  one sweep point          default claims, mc_size 100 (reproduce.sweep.point, in one process)
  certified region, 20°    the paper's certified region with the 20° stern-plane limit
                           (about 160 SDPs): the previous path (a cvxpy program per search,
                           each solve through problem.solve; benchmarks/bench_sdp.py) vs
                           the re-solve path (analysis.certify._resolve)
  example sweep (--sweep)  examples/sigma_gain_small.toml, cold and cached
  pytest (--pytest)        the README's test command: in one process (-n 0) vs on every
                           core (pytest-xdist, the default)
  first compile (--compile) numba with an empty cache (NUMBA_CACHE_DIR in a temporary
                           folder): every specialisation and the baselines' loop one at a
                           time (core.warmup) vs `reproduce warmup` (side by side,
                           reproduce.compile); that vs the plain specialisation only

CPU seconds are the children's user + system time: on shared cores the wall-time
ratio moves with other users' load, the CPU ratio much less. The load average is printed
before and after each row. Usage: python benchmarks/bench_end_to_end.py [--sweep]
[--pytest] [--compile]
"""
from __future__ import annotations

import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def load() -> str:
    return "%.1f" % os.getloadavg()[0]


_last_stdout: list[str] = []   # the stdout lines of the last timed command


def timed(cmd, env=None, cwd=None) -> tuple[float, float]:
    """(wall, CPU) seconds of one subprocess; a failure stops the benchmark."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(cmd, env={**os.environ, **(env or {})}, cwd=cwd or ROOT,
                         capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode not in (0, 1):
        sys.exit(f"failed ({out.returncode}): {' '.join(map(str, cmd))}\n{out.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    _last_stdout[:] = out.stdout.split()
    return wall, cpu


def row(name: str, old, new, old_label: str, new_label: str, note: str = "") -> None:
    (ow, oc), (nw, nc) = old, new
    print(f"{name:24s} {old_label:>22s} {ow:7.1f} s wall {oc:7.1f} s CPU | {new_label:>18s} "
          f"{nw:7.1f} s wall {nc:7.1f} s CPU | {ow / nw:5.1f}x wall {oc / max(nc, 1e-9):5.1f}x CPU"
          f"  (load {load()}){note}", flush=True)


def reproduce(*args):
    return [sys.executable, "-m", "reproduce.cli", *args]


def python(code: str):
    return [sys.executable, "-c", code]


POINT = """
import time
from dataclasses import replace
from analysis.params import paper
from reproduce.sweep.point import DEFAULT_CLAIMS, evaluate_point
p = paper()
p = replace(p, simulation=replace(p.simulation, mc_size=100))
evaluate_point(p, DEFAULT_CLAIMS)
"""

ESTIMATE = """
from analysis.params import paper
from reproduce.budget import estimate
print(estimate(paper()).seconds)
"""

WATCH = """
import sys, time
from reproduce.summary import audit
audit(sys.argv[1])                    # what --watch has done before the edit
start = time.perf_counter()
audit(sys.argv[2])
print(time.perf_counter() - start)
"""

SEARCH = """
import sys
sys.path.insert(0, "benchmarks")
from bench_sdp import region
from analysis.params import paper
region(paper(), 20.0, old=sys.argv[1] == "old")
"""


def main(argv) -> None:
    env = {"PYTHONPATH": str(ROOT), "PYTHONWARNINGS": "ignore"}
    from reproduce.provenance import floating_point_platform, platform_text
    print(f"machine: nproc {os.cpu_count()}, {cpu_model()}, Python {platform.python_version()}, "
          f"load {load()}\nfloating-point platform: {platform_text(floating_point_platform())}")
    subprocess.run(reproduce("warmup"), env={**os.environ, **env}, cwd=ROOT, capture_output=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "out").mkdir()
        out = str(tmp / "out" / "report")
        serial = {**env, "REPRODUCE_JOBS": "1", "REPRODUCE_CACHE_DIR": str(tmp / "serial-cache")}
        new = {**env, "REPRODUCE_CACHE_DIR": str(tmp / "cache")}
        old_all = timed(reproduce("all", "--out", out, "--fresh"), serial)
        cold = timed(reproduce("all", "--out", out), new)
        row("reproduce all, cold", old_all, cold, "serial, uncached", "parallel, cold")
        timed(python(ESTIMATE), env)
        est = float(_last_stdout[-1])
        print(f"{'resource estimate':24s} {'reproduce.budget':>22s} {est:7.1f} s      "
              f"           | {'serial, uncached':>18s} {old_all[0]:7.1f} s wall             "
              f"| {old_all[0] / est:5.2f}x (above 1: the estimate is short)", flush=True)
        warm = timed(reproduce("all", "--out", str(tmp / "out" / "other")), new)
        row("reproduce all, cached", old_all, warm, "serial, uncached", "cached, new folder")
        same = timed(reproduce("all", "--out", out), new)
        row("reproduce all, unchanged", old_all, same, "serial, uncached", "up to date")
        audit_env = {**env, "REPRODUCE_CACHE_DIR": str(tmp / "audit-cache")}
        first = timed(reproduce("audit", "paper"), audit_env)
        again = timed(reproduce("audit", "paper"), audit_env)
        row("reproduce audit", first, again, "uncached", "same file again")
        designs = []
        for k, sigma in enumerate((0.137, 0.138, 0.139)):
            designs.append(tmp / f"design{k}.toml")
            designs[-1].write_text(f"[controller]\nsigma = {sigma}\n")
        fresh = timed(reproduce("audit", str(designs[0])), audit_env)
        timed(python(WATCH) + [str(designs[1]), str(designs[2])], audit_env)
        second = float(_last_stdout[-1])
        print(f"{'audit, next design':24s} {'fresh process':>22s} {fresh[0]:7.1f} s wall "
              f"{fresh[1]:7.1f} s CPU | {'--watch':>18s} {second:7.1f} s wall (the second "
              f"design in one process) | {fresh[0] / second:5.1f}x wall  (load {load()})", flush=True)
        first = timed(reproduce("audit", "paper", "--simulate"), audit_env)
        again = timed(reproduce("audit", "paper", "--simulate"), audit_env)
        row("audit --simulate", first, again, "uncached (claims)", "cached")
        point = timed(python(POINT), env)
        print(f"{'one sweep point':24s} default claims, mc_size 100: {point[0]:.1f} s wall "
              f"{point[1]:.1f} s CPU, imports included  (load {load()})", flush=True)
        old = timed(python(SEARCH) + ["old"], env)
        new_search = timed(python(SEARCH) + ["new"], env)
        row("certified region, 20°", old, new_search, "previous SDP path", "re-solve path",
            "  (imports included on both sides)")
        if "--sweep" in argv:
            spec = str(ROOT / "examples" / "sigma_gain_small.toml")
            (tmp / "sweep").mkdir()
            first = timed(reproduce("sweep", spec, "--out", str(tmp / "sweep" / "s")), env)
            again = timed(reproduce("sweep", spec, "--out", str(tmp / "sweep" / "s")), env)
            row("example sweep (30)", first, again, "cold", "cached")
        if "--pytest" in argv:
            # as .ci/run runs it (CI=true), on the installed package: PYTHONPATH would shadow
            # it and fail the install tests
            test_env = {"CI": "true", "PYTHONWARNINGS": "ignore"}
            test = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
            serial = timed([*test, "-n", "0"], test_env)
            row("pytest", serial, timed(test, test_env), "one process (-n 0)", "on every core")
        if "--compile" in argv:
            serial = timed(python("from analysis.simulation.core import warmup; warmup()\n"
                                  "from analysis.practice.baseline_sim import warmup; warmup()"),
                           {**env, "NUMBA_CACHE_DIR": str(tmp / "nb0")})
            every = timed(reproduce("warmup"), {**env, "NUMBA_CACHE_DIR": str(tmp / "nb1")})
            plain = timed(python("from analysis.simulation.core import warmup; warmup(every=False)"),
                          {**env, "NUMBA_CACHE_DIR": str(tmp / "nb2")})
            row("first compile, every", serial, every, "one at a time", "reproduce warmup")
            row("first compile", every, plain, "reproduce warmup", "plain only")


if __name__ == "__main__":
    main(sys.argv[1:])
