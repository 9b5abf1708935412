"""First call: a command's cost with no compiled kernels, after ``railstab warmup``, and warm.

numba compiles railstab's kernels at their first call and caches them on disk. Three figures
per command, each in fresh processes sharing one ``NUMBA_CACHE_DIR``:

- cold: the cache empty (a fresh install that skipped the warm-up);
- after warm-up: a new process once ``railstab warmup --models MODEL`` has filled the cache
  (what ``make install`` leaves);
- warm: the same call again inside one process (kernels in memory).

Commands: ``critical coach --method quasilinear`` (the issue's figure: 14 s cold, 1.7 s warm
before the disk cache of the integrators and the warm-up) and ``simulate coach`` for 1 s (the
integrator's kernel: compiled in every process before, about 9 s). Wall and CPU (user + sys) times;
CPU time is the figure that a loaded machine changes least. Prints a table and writes
``bench/results/cold_start.json``.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMANDS = {
    "critical coach --method quasilinear": ["critical", "coach", "--method", "quasilinear"],
    "simulate coach 200 km/h, 1 s": ["simulate", "coach", "--speed", "200km/h", "--time", "1"],
}
IN_PROCESS = """
import sys, time
from railstab.cli import run
argv = sys.argv[1:]
for _ in range(2):
    t = time.perf_counter()
    try:
        run(argv)
    except SystemExit:
        pass
    print("WALL", time.perf_counter() - t, file=sys.stderr)
"""


def _child_times(args: list[str], env: dict) -> tuple[float, float]:
    """(wall, cpu) [s] of one fresh ``python -m railstab`` process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "railstab", *args], env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _warm_in_process(args: list[str], env: dict) -> float:
    """Wall time [s] of the second of two calls in one process."""
    done = subprocess.run([sys.executable, "-c", IN_PROCESS, *args], env=env, check=True,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    walls = [float(line.split()[1]) for line in done.stderr.splitlines()
             if line.startswith("WALL")]
    return walls[-1]


def main() -> dict:
    rows = {}
    for label, args in COMMANDS.items():
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            cold = _child_times(args, env)
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "railstab", "warmup", "--models", "coach"],
                           env=env, check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            warmup = time.perf_counter() - t0
            cached = _child_times(args, env)
            warm = _warm_in_process(args, env)
        rows[label] = {"cold_wall_s": cold[0], "cold_cpu_s": cold[1], "warmup_wall_s": warmup,
                       "after_warmup_wall_s": cached[0], "after_warmup_cpu_s": cached[1],
                       "warm_in_process_s": warm}
    print(f"{'command':38s} {'cold':>14s} {'warm-up':>8s} {'after warm-up':>14s} {'warm':>7s}")
    for label, r in rows.items():
        print(f"{label:38s} {r['cold_wall_s']:6.1f} ({r['cold_cpu_s']:4.1f}) "
              f"{r['warmup_wall_s']:7.1f}  {r['after_warmup_wall_s']:6.1f} "
              f"({r['after_warmup_cpu_s']:4.1f}) {r['warm_in_process_s']:7.2f}")
    print("seconds: wall (CPU) of a fresh process; warm = the second call in one process")
    out = {"rows": rows, "load_average": os.getloadavg()}
    path = Path(__file__).resolve().parent / "results" / "cold_start.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
