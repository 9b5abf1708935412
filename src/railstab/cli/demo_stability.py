"""The stability part of ``railstab demo``: the seed paper's Tables 1 and 2, and the coach.

1. ``bogie6``: critical speed vs flange clearance 0.5 ... 20 mm by the linear, nonlinear and
   quasilinear methods with the errors (the seed's Tables 1 and 2), as a table, CSV and figure.
2. ``coach`` (Manchester vehicle 1 on S1002 / 60E1): linear vs nonlinear vs quasilinear
   critical speeds, the convergence history of the quasilinear iteration, and the quasilinear
   and nonlinear bifurcation diagrams overlaid.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from ..units import KMH

CLEARANCES_MM = (0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 20.0)
COACH_AMPLITUDES_MM = tuple(np.round(np.concatenate(
    [np.arange(0.1, 1.0, 0.1), np.arange(1.0, 6.01, 0.5)]), 3))
COACH_SPEEDS_KMH = tuple(range(120, 321, 10))


def stability_demo(output_dir: Path, console: Console) -> dict:
    """Run both parts; return a summary dict (also written as ``demo_summary.json``)."""
    from ..analysis.compare import compare_methods
    from ..analysis.linear import critical_speed
    from ..analysis.nonlinear.diagram import bifurcation
    from ..analysis.nonlinear.runs import default_executor
    from ..analysis.nonlinear.search import bisection
    from ..analysis.quasilinear import quasilinear_branch, quasilinear_critical_speed, refine_fold
    from ..plots.figure import save_figure
    from ..plots.quasilinear import plot_branch, plot_comparison, plot_convergence
    from ..records import write_csv, write_json
    from ..vehicle.load import load
    from .quasilinear import print_comparison

    summary: dict = {}
    executor = default_executor()
    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/"
               "{task.total}"), TimeElapsedColumn())
    err = Console(stderr=True)  # progress on stderr, off when it is not a terminal
    with Progress(*columns, console=err, transient=True, disable=not err.is_terminal) as bar:
        steps = len(CLEARANCES_MM) + 5
        task = bar.add_task("railstab demo", total=steps)
        t0 = time.perf_counter()
        rows = []
        for c in CLEARANCES_MM:
            bar.update(task, description=f"bogie6: clearance {c:g} mm")
            rows += compare_methods("bogie6", [c * 1e-3], executor=executor)
            bar.advance(task)
        summary["bogie6"] = {"rows": rows, "wall_s": time.perf_counter() - t0}
        write_csv(output_dir / "bogie6_tables_1_2.csv", rows)
        save_figure(plot_comparison(rows, title="bogie6: critical speed vs flange clearance"),
                    output_dir / "bogie6_tables_1_2.png")

        coach = load("coach")
        bar.update(task, description="coach: linear")
        lin = critical_speed(coach)
        lin3 = critical_speed(load("coach", ["contact.linearisation=harmonic",
                                                      "contact.linearisation_amplitude=0.003"]))
        bar.advance(task)
        bar.update(task, description="coach: quasilinear critical speed (fold)")
        t1 = time.perf_counter()
        ql = quasilinear_critical_speed(coach)
        t_ql = time.perf_counter() - t1
        branch = quasilinear_branch(coach, np.array(COACH_AMPLITUDES_MM) * 1e-3)
        bar.advance(task)
        bar.update(task, description="coach: refinement by short runs")
        refined = refine_fold(coach, ql.branch)
        bar.advance(task)
        bar.update(task, description="coach: nonlinear bisection")
        t1 = time.perf_counter()
        nl = bisection(coach, executor=executor, tol=0.25)
        t_nl = time.perf_counter() - t1
        bar.advance(task)
        bar.update(task, description="coach: nonlinear bifurcation diagram")
        diagram = bifurcation(coach, np.array(COACH_SPEEDS_KMH) / KMH, executor=executor)
        bar.advance(task)

    print_comparison(rows, "bogie6: critical speed [km/h] vs flange clearance "
                           "(seed paper, Tables 1 and 2)")
    if ql.point is not None:
        # the iteration at the critical speed's amplitude from the Taylor hunting mode (the
        # automatic search warm-starts each point from the last: its final point takes a step)
        cold = quasilinear_critical_speed(coach, ql.amplitude_m).point
        save_figure(plot_convergence(list(cold.history),
                                     title=f"coach: quasilinear iteration at the critical speed "
                                           f"({ql.critical_speed_kmh or 0.0:.1f} km/h, "
                                           f"A = {(ql.amplitude_m or 0.0) * 1e3:.2f} mm)"),
                    output_dir / "coach_convergence.png")
    save_figure(plot_branch(branch,
                            title="coach (Manchester vehicle 1, S1002/60E1): bifurcation diagram",
                            linear_speed_ms=lin.critical_speed_ms, nonlinear=diagram),
                output_dir / "coach_bifurcation.png")
    write_csv(output_dir / "coach_quasilinear_branch.csv", branch.rows())
    table = Table(title="coach: critical speed by the three methods")
    for col in ("method", "critical speed [km/h]", "what it is", "wall time [s]"):
        table.add_column(col)

    def kmh(v):
        return "-" if v is None else f"{v * KMH:.1f}"

    how = ("Taylor face at y = 0" if lin.settings["geometry_linearisation"] == "derivative"
           else "geometry by its first harmonic")
    table.add_row("linear", kmh(lin.critical_speed_ms),
                  f"Hopf point, {how}, {lin.frequency_hz:.2f} Hz", "<0.01")
    table.add_row("linear, usual practice", kmh(lin3.critical_speed_ms),
                  f"Hopf point, equivalent conicity at 3 mm, {lin3.frequency_hz:.2f} Hz",
                  "<0.01")
    table.add_row("nonlinear", kmh(nl.critical_speed_ms),
                  f"bisection, {len(nl.runs)} runs from the hunting mode at 5 mm, "
                  f"± {nl.tolerance_ms * KMH:.1f} km/h", f"{t_nl:.1f}")
    what = ("fold of the branch" if ql.branch_kind == "subcritical"
            else "supercritical branch: speed at the hunting threshold")
    table.add_row("quasilinear", kmh(ql.critical_speed_ms),
                  f"{what}, A = {(ql.amplitude_m or 0.0) * 1e3:.2f} mm "
                  f"({ql.evaluations} quasilinear points)", f"{t_ql:.2f}")
    table.add_row("quasilinear + short runs", kmh(refined.critical_speed_ms),
                  f"bisection on runs started on the predicted cycles, "
                  f"{len(refined.runs)} runs", "")
    console.print(table)
    if nl.critical_speed_ms and ql.critical_speed_ms:
        err = 100 * (ql.critical_speed_ms - nl.critical_speed_ms) / nl.critical_speed_ms
        console.print(f"quasilinear vs nonlinear: {err:+.2f} %, at {t_nl / t_ql:.0f} times "
                      f"less wall time")
    summary["coach"] = {
        "linear": lin.to_dict(), "linear_harmonic_3mm": lin3.to_dict(),
        "nonlinear_kmh": nl.critical_speed_kmh,
        "nonlinear_tolerance_kmh": nl.tolerance_ms * KMH,
        "quasilinear": ql.to_dict(),
        "quasilinear_kmh": ql.critical_speed_kmh,
        "quasilinear_amplitude_mm": None if ql.amplitude_m is None else ql.amplitude_m * 1e3,
        "refined": refined.to_dict(), "quasilinear_wall_s": t_ql, "nonlinear_wall_s": t_nl,
    }
    write_json(output_dir / "demo_summary.json", summary)
    return summary
