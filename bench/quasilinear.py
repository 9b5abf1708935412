"""Cost of the quasilinear critical speed (the fold) against the linear and nonlinear ones.

Measured on the quantity the user needs — the critical speed itself — in one run, for the coach
(the built-in Manchester vehicle 1 on S1002 / 60E1, elastic Kik-Piotrowski contact), the coach
on the raw rigid table (``contact.contact_model=rigid``: a subcritical branch with its fold at
0.5 mm) and bogie6 at C = 6 mm (a fold on the flange):

- in-process wall time of the linear critical speed, of the automatic quasilinear critical
  speed (``quasilinear_critical_speed(model)``: the fold of the branch), and of the nonlinear
  bisection (tolerance 0.25 m/s, on the local process pool; its CPU time is its wall time times
  the workers), each after a warm-up call (compiled kernels loaded, contact table built);
- the whole commands ``railstab critical coach --method quasilinear`` and ``--method linear``
  (fresh processes, alternated, best of five).

Targets (issue 12): on the coach the fold <= 0.1 s in-process and <= 15 x the linear critical
speed; >= 30 x cheaper in CPU time than the nonlinear bisection; the whole quasilinear command
<= 1.3 x the linear one. Prints a table and writes ``bench/results/quasilinear.json``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import railstab
from _timing import best_of  # bench/_timing.py
from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear.runs import default_executor
from railstab.analysis.nonlinear.search import bisection
from railstab.analysis.quasilinear import quasilinear_critical_speed

TARGETS = {"fold_s": 0.1, "fold_over_linear": 15.0, "nonlinear_cpu_over_fold": 30.0,
           "command_over_linear": 1.3}
CASES = (("coach", "coach", []), ("coach_raw", "coach", ["contact.contact_model=rigid"]),
         ("bogie6_C6", "bogie6", ["contact.flange_clearance=0.006"]))
REPEAT = 3
#: alternated runs of each whole command
COMMAND_REPEAT = 5


def command_times(*commands: tuple[str, ...]) -> list[float]:
    """Best wall time [s] of fresh ``railstab`` processes, one per command, the commands
    alternated ``COMMAND_REPEAT`` times (so that a change of the machine's load meets all)."""
    best_times = [float("inf")] * len(commands)
    for _ in range(COMMAND_REPEAT):
        for i, args in enumerate(commands):
            cmd = [sys.executable, "-m", "railstab.cli", *args]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True, env=os.environ.copy())
            best_times[i] = min(best_times[i], time.perf_counter() - t0)
    return best_times


def main() -> dict:
    executor = default_executor()
    workers = getattr(executor, "_max_workers", None) or os.cpu_count() or 1
    out: dict = {"cases": {}, "targets": TARGETS, "nonlinear_workers": workers}
    print(f"{'case':<11} {'linear':>16} {'quasilinear':>22} {'nonlinear':>20} "
          f"{'QL/lin':>7} {'NL cpu/QL':>9}")
    for label, name, sets in CASES:
        model = railstab.load(name, sets)
        critical_speed(model)
        quasilinear_critical_speed(model)  # warm: kernels, table, caches
        t_lin, lin = best_of(lambda m=model: critical_speed(m), REPEAT)
        t_ql, ql = best_of(lambda m=model: quasilinear_critical_speed(m), REPEAT)
        bisection(model, executor=executor, tol=5.0)  # the workers compile their kernels
        t0 = time.perf_counter()
        nl = bisection(model, executor=executor, tol=0.25)
        t_nl = time.perf_counter() - t0
        row = {"linear_kmh": lin.critical_speed_kmh, "linear_s": t_lin,
               "quasilinear_kmh": ql.critical_speed_kmh, "quasilinear_s": t_ql,
               "quasilinear_kind": ql.branch_kind, "quasilinear_points": ql.evaluations,
               "fold_amplitude_mm": None if ql.amplitude_m is None else ql.amplitude_m * 1e3,
               "nonlinear_kmh": nl.critical_speed_kmh, "nonlinear_wall_s": t_nl,
               "nonlinear_cpu_s": t_nl * workers, "nonlinear_runs": len(nl.runs),
               "fold_over_linear": t_ql / t_lin,
               "nonlinear_cpu_over_fold": t_nl * workers / t_ql}
        out["cases"][label] = row

        def fmt(v):
            return "-" if v is None else f"{v:.1f}"

        print(f"{label:<11} {fmt(lin.critical_speed_kmh):>7} {t_lin:7.3f}s "
              f"{fmt(ql.critical_speed_kmh):>7} {t_ql:7.3f}s ({ql.evaluations:2d} pts) "
              f"{fmt(nl.critical_speed_kmh):>7} {t_nl:8.2f}s {t_ql / t_lin:7.1f} "
              f"{t_nl * workers / t_ql:9.0f}")
    t_cmd_lin, t_cmd_ql = command_times(("critical", "coach", "--method", "linear"),
                                        ("critical", "coach", "--method", "quasilinear"))
    out["command"] = {"linear_s": t_cmd_lin, "quasilinear_s": t_cmd_ql,
                      "ratio": t_cmd_ql / t_cmd_lin}
    print(f"whole command on the coach: linear {t_cmd_lin:.2f} s, quasilinear {t_cmd_ql:.2f} s, "
          f"ratio {t_cmd_ql / t_cmd_lin:.2f} (target <= {TARGETS['command_over_linear']})")
    coach = out["cases"]["coach"]
    out["met"] = {"fold_s": coach["quasilinear_s"] <= TARGETS["fold_s"],
                  "fold_over_linear": coach["fold_over_linear"] <= TARGETS["fold_over_linear"],
                  "nonlinear_cpu_over_fold":
                      coach["nonlinear_cpu_over_fold"] >= TARGETS["nonlinear_cpu_over_fold"],
                  "command_over_linear": out["command"]["ratio"]
                  <= TARGETS["command_over_linear"]}
    print("targets on the coach: " + ", ".join(f"{k} {'met' if v else 'MISSED'}"
                                               for k, v in out["met"].items()))
    path = Path(__file__).resolve().parent / "results" / "quasilinear.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
