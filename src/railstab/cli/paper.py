"""``railstab paper`` (and ``railstab compare alonso_gimenez``): Alonso & Giménez's Tables 1
and 2 on their bogie, the paper's columns beside railstab's, and their figures 2, 3 and 6."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from ..records import write_csv
from ..units import KMH
from .app import app
from .common import JsonOpt, SetOpt, clearance_list, echo_json
from .outputs import CSV, FIGURE, check_outputs
from .progress import bar

#: file names of the figures written by ``--figures DIR``
FIGURE_FILES = {"tables": "alonso_gimenez_tables.png",
                "figure2": "alonso_gimenez_fig2_creep_curves.png",
                "figure3": "alonso_gimenez_fig3_cycle_fx.png",
                "figure6": "alonso_gimenez_fig6_convergence.png"}


def _fmt(v: Any, spec: str = ".1f") -> str:
    return "-" if v is None else format(v, spec)


def print_paper_tables(rows: list[dict[str, Any]], title: str, console: Any = None) -> None:
    """Table 1 and Table 2 as two rich tables (paper beside railstab)."""
    from rich.console import Console
    from rich.table import Table

    console = console or Console(width=max(Console().width, 130))
    t1 = Table(title=f"{title}: Table 1, linear vs time integration [km/h]")
    for col in ("C [mm]", "paper linear", "linear", "vs paper %", "paper TI", "TI",
                "± TI", "vs paper %"):
        t1.add_column(col, justify="right")
    for r in rows:
        t1.add_row(_fmt(r["clearance_mm"], "g"), _fmt(r["paper_linear_kmh"]),
                   _fmt(r["linear_kmh"], ".2f"), _fmt(r["linear_vs_paper_pct"], "+.2f"),
                   _fmt(r["paper_nonlinear_kmh"]), _fmt(r["nonlinear_kmh"], ".2f"),
                   _fmt(r["nonlinear_tolerance_kmh"], ".2f"),
                   _fmt(r["nonlinear_vs_paper_pct"], "+.2f"))
    console.print(t1)
    t2 = Table(title=f"{title}: Table 2, the quasilinear method vs time integration [km/h]")
    for col in ("C [mm]", "paper new", "paper err %", "TI", "QL A=C", "err %", "QL fold",
                "err %", "fold+runs", "err %"):
        t2.add_column(col, justify="right")
    for r in rows:
        t2.add_row(_fmt(r["clearance_mm"], "g"), _fmt(r["paper_new_method_kmh"]),
                   _fmt(r["paper_new_method_error_pct"], ".2f"), _fmt(r["nonlinear_kmh"], ".2f"),
                   _fmt(r["quasilinear_kmh"], ".2f"), _fmt(r["quasilinear_error_pct"], "+.2f"),
                   _fmt(r["fold_kmh"], ".2f"), _fmt(r["fold_error_pct"], "+.2f"),
                   _fmt(r["refined_kmh"], ".2f"), _fmt(r["refined_error_pct"], "+.2f"))
    console.print(t2)
    console.print("paper: Alonso & Giménez, Tables 1 and 2 (their errors: new method vs their "
                  "time integration); railstab's errors: vs railstab's time integration (TI). "
                  "The model's parameters are a FIT to Table 1 (docs/alonso_gimenez.md).")


def write_figures(model: str, rows: list[dict[str, Any]], folder: Path,
                  overrides: list[str]) -> list[Path]:
    """The tables as a figure and the paper's figures 2, 3 and 6 for ``model`` in ``folder``."""
    from ..plots import alonso_gimenez as pa
    from ..plots.figure import save_figure
    from ..validation import paper_tables as pt

    folder.mkdir(parents=True, exist_ok=True)
    point = pt.convergence_point(model, overrides)
    figures = {
        "tables": pa.plot_paper_tables(rows, f"{model}: Alonso & Giménez, Tables 1 and 2"),
        "figure2": pa.plot_creep_force_curves(
            pt.creep_curves(model, overrides),
            f"{model}: creep force vs creepage, spin zero (Alonso & Giménez, fig. 2)"),
        "figure3": pa.plot_cycle_forces(pt.hunting_cycle_forces(model, overrides)),
        "figure6": pa.plot_iteration(
            list(point.history),
            f"{model}: quasilinear iteration at A = {point.amplitude * 1e3:g} mm, "
            f"{point.speed * KMH:.1f} km/h (Alonso & Giménez, fig. 6)"),
    }
    return [save_figure(fig, folder / FIGURE_FILES[k]) for k, fig in figures.items()]


def run_paper(model: str, clearances: str | None, output: Path | None, plot: Path | None,
              figures: Path | None, no_refine: bool, set_: list[str] | None,
              json_: bool) -> None:
    """The body of ``railstab paper`` (shared with ``railstab compare alonso_gimenez``)."""
    from ..analysis.nonlinear.runs import default_executor
    from ..validation.paper_tables import PAPER_CLEARANCES_M, check_paper_model, paper_tables
    from .outputs import check_directory

    check_outputs(("-o/--output", output, CSV), ("--plot", plot, FIGURE))
    if figures is not None:
        check_directory("--figures", figures)
    values = PAPER_CLEARANCES_M if clearances is None else tuple(clearance_list(clearances))
    overrides = set_ or []
    check_paper_model(model, overrides)
    default_executor()  # the workers start before the progress display
    with bar("clearances") as progress:
        task = progress.add_task("clearances", total=len(values))
        rows = paper_tables(model, values, overrides, refine=not no_refine,
                            progress=lambda _msg: progress.advance(task))
    if output:
        write_csv(output, rows, mkdir=False)
    if plot:
        from ..plots.alonso_gimenez import plot_paper_tables
        from ..plots.figure import save_figure

        save_figure(plot_paper_tables(rows, f"{model}: Alonso & Giménez, Tables 1 and 2"), plot)
    if figures is not None:
        write_figures(model, rows, figures, overrides)
    if json_:
        echo_json(rows)
        return
    print_paper_tables(rows, model)


@app.command()
def paper(
    model: Annotated[str, typer.Argument(help="Built-in model or YAML vehicle file with "
                                              "conical wheels and a flange.")]
    = "alonso_gimenez",
    clearances: Annotated[str | None, typer.Option(
        help="Flange clearances with the unit at the end (default: the paper's "
             "0.5,1,2,4,6,8,10,20mm).")] = None,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="CSV of the table.")]
    = None,
    plot: Annotated[Path | None, typer.Option(help="PNG or SVG: critical speed vs "
                                                   "clearance, paper and railstab.")] = None,
    figures: Annotated[Path | None, typer.Option(
        help="Folder: the tables figure and the paper's figures 2, 3 and 6 (PNG).")] = None,
    no_refine: Annotated[bool, typer.Option("--no-refine", help="Skip the refinement by "
                                                                 "short runs.")] = False,
    set_: SetOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Alonso & Giménez's Tables 1 and 2 on their bogie: the paper's columns beside railstab's."""
    run_paper(model, clearances, output, plot, figures, no_refine, set_, json_)
