"""Benchmark of runs on irregular track (issue 21).

1. Wall time of 1 km of the coach at 200 km/h on an ERRI B176 high-level realisation (seed 1),
   from rest, DOPRI5 rtol 1e-6, samples every 2 ms: the first call in this process (compiling
   the integrator for the vehicle's right-hand side) and then the best of 3.
2. The EN 14363 / UIC 518 assessment of that run (Y, Q, ΣY, Y/Q, exact accelerations, every
   criterion), best of 3.
3. Ten seeds of 1 km at 200 km/h assessed on the shared process pool
   (``railstab.analysis.nonlinear.irregular.assess_on_irregular_track``), wall time, against
   ten times the single run.

Target (issue 21): one run of 1 km at 200 km/h <= 2 s on this machine.
Prints a table and writes ``bench/results/irregular.json``.

Run: ``.venv/bin/python bench/irregular.py``
"""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import numba
import numpy as np

from _timing import best_of  # bench/_timing.py
from railstab.analysis.nonlinear.irregular import (
    assess_on_irregular_track,
    assess_run,
    run_on_track,
)
from railstab.analysis.nonlinear.runs import default_executor
from railstab.track import TrackIrregularity
from railstab.units import KMH
from railstab.vehicle.load import load

SPEED = 200.0 / KMH
LENGTH = 1000.0
SPECTRUM = "erri-high"
SEEDS = list(range(1, 11))
TARGET_RUN_S = 2.0


def main() -> None:
    model = load("coach")
    track = TrackIrregularity.from_spectrum(SPECTRUM, LENGTH + 100.0, 1)
    t0 = time.perf_counter()
    sim = run_on_track(model, SPEED, track, LENGTH)
    first = time.perf_counter() - t0
    wall, sim = best_of(lambda: run_on_track(model, SPEED, track, LENGTH), 3)
    wall_assess, assessment = best_of(lambda: assess_run(sim), 3)
    executor = default_executor()
    assess_on_irregular_track(model, SPEED, SPECTRUM, [99], 200.0, executor=executor)  # warm
    t0 = time.perf_counter()
    records = assess_on_irregular_track(model, SPEED, SPECTRUM, SEEDS, LENGTH - 100.0,
                                        executor=executor)
    wall_seeds = time.perf_counter() - t0
    workers = getattr(executor, "_max_workers", None) or os.cpu_count()
    print(f"coach, {LENGTH:g} m at {SPEED * KMH:.0f} km/h on {SPECTRUM} (seed 1), from rest")
    print(f"{'what':<44}{'wall [s]':>10}{'rhs calls':>11}")
    print(f"{'first run in this process (compile incl.)':<44}{first:>10.2f}{sim.n_rhs:>11}")
    print(f"{'one run (best of 3)':<44}{wall:>10.3f}{sim.n_rhs:>11}")
    print(f"{'its EN 14363 assessment (best of 3)':<44}{wall_assess:>10.3f}")
    print(f"{f'{len(SEEDS)} seeds assessed on {workers} workers':<44}{wall_seeds:>10.2f}")
    verdicts = [r.get("assessment", {}).get("verdict") for r in records]
    met = wall <= TARGET_RUN_S
    print(f"verdict seed 1: {assessment.to_dict()['verdict']}; seeds: {verdicts}")
    print(f"target one run <= {TARGET_RUN_S:g} s: {'met' if met else 'MISSED'}")
    out = {
        "settings": {"model": "coach", "speed_ms": SPEED, "length_m": LENGTH,
                     "spectrum": SPECTRUM, "seeds": SEEDS, "rtol": 1e-6, "dt_out_s": 0.002},
        "first_run_s": first, "run_s": wall, "n_rhs": int(sim.n_rhs),
        "assessment_s": wall_assess, "seeds_wall_s": wall_seeds, "workers": workers,
        "seeds_over_serial": wall_seeds / (len(SEEDS) * (wall + wall_assess)),
        "verdicts": verdicts, "target_run_s": TARGET_RUN_S, "target_met": met,
        "machine": {"python": platform.python_version(), "numba": numba.__version__,
                    "numpy": np.__version__, "cpus": os.cpu_count()},
    }
    path = Path(__file__).resolve().parent / "results" / "irregular.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")
    print(f"written {path}")


if __name__ == "__main__":
    main()
