"""``railstab demo``: the main job on built-in vehicles (what ``make demo`` runs).

First Alonso & Giménez's Tables 1 and 2 on their own bogie (``alonso_gimenez``, the paper's
columns beside railstab's; :func:`paper_demo`) with their figures 2, 3 and 6; then the
stability demo (:mod:`railstab.cli.demo_stability`): the same tables for ``bogie6`` and the
three methods on the ``coach``; then, as an appendix, the contact demo: the
force–creepage curves of every tangential law for a typical wheel–rail contact.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from .app import app

#: the demo contact, S1002/60E1-like at the centred position: wheel rolling radius 460 mm,
#: conical tread (flat transverse profile), 300 mm rail-head crown radius, 80 kN wheel load
DEMO_CONTACT = {"wheel_radius": 0.46, "rail_head_radius": 0.30, "normal_load": 80e3, "mu": 0.3}
_LAWS = ("linear", "fastsim", "she", "polach")
_TABLE_CREEPAGES = (0.0005, 0.001, 0.002, 0.005, 0.01)


def _contact_demo(output_dir: Path) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from ..contact import hertz_from_curvatures, kalker_coefficients
    from ..plots.contact import plot_creep_curves
    from ..plots.figure import save_figure
    from .contact import compute_curves, write_curve_csv

    d = DEMO_CONTACT
    h = hertz_from_curvatures(1.0 / d["wheel_radius"], 0.0, 0.0, 1.0 / d["rail_head_radius"],
                              d["normal_load"])
    k = kalker_coefficients(h.a, h.b, h.nu)
    console = Console(width=110)
    console.print(escape(
        f"Contact: wheel r = {d['wheel_radius'] * 1e3:.0f} mm (conical tread) on a "
        f"{d['rail_head_radius'] * 1e3:.0f} mm rail head, N = {d['normal_load'] / 1e3:.0f} kN, "
        f"μ = {d['mu']}, steel (E = 210 GPa, ν = 0.28)"
    ))
    console.print(escape(
        f"Hertz: a = {h.a * 1e3:.2f} mm, b = {h.b * 1e3:.2f} mm (a/b = {h.a_over_b:.3f}), "
        f"δ = {h.delta * 1e6:.1f} µm, p0 = {h.p0 / 1e6:.0f} MPa; Kalker C11 = {k.c11:.3f}, "
        f"C22 = {k.c22:.3f}, C23 = {k.c23:.3f}, C33 = {k.c33:.3f}"
    ))
    curves = compute_curves(list(_LAWS), ["longitudinal", "lateral"], 0.01, 5.0, 201,
                            d["normal_load"], h.a, h.b, d["mu"], h.G, h.nu)
    mu_n = d["mu"] * d["normal_load"]
    for curve, comp, sym in ((curves[0], "fx", "ξ"), (curves[1], "fy", "η")):
        table = Table(title=escape(f"{curve.direction} creep force −F/(μN) [-] vs {sym}"))
        table.add_column(escape(f"{sym} [%]"), justify="right")
        for law in _LAWS:
            table.add_column(law, justify="right")
        for c in _TABLE_CREEPAGES:
            values = []
            for law in _LAWS:
                y = -np.asarray(getattr(curve.forces[law], comp)) / mu_n
                values.append(f"{np.interp(c, curve.creepage, y):.3f}")
            table.add_row(f"{100 * c:.2f}", *values)
        console.print(table)
    png = save_figure(plot_creep_curves(
        curves, title="creep force vs creepage, S1002/60E1-like contact, 80 kN"),
        output_dir / "creep_curves.png")
    csv_path = write_curve_csv(output_dir / "creep_curves.csv", curves)
    console.print(escape(f"figure: {png}\ntable:  {csv_path}"))


def paper_demo(output_dir: Path, console) -> list[dict]:
    """Alonso & Giménez's Tables 1 and 2 on ``alonso_gimenez``: printed, as CSV, JSON and
    figures (the tables, figures 2, 3 and 6) in ``output_dir``."""
    from ..analysis.nonlinear.runs import default_executor
    from ..records import write_csv, write_json
    from ..validation.paper_tables import paper_tables
    from .paper import print_paper_tables, write_figures

    console.print("alonso_gimenez: the paper's own bogie (parameters fitted to its Table 1)")
    rows = paper_tables("alonso_gimenez", executor=default_executor())
    print_paper_tables(rows, "alonso_gimenez", console)
    write_csv(output_dir / "alonso_gimenez_tables_1_2.csv", rows)
    write_json(output_dir / "alonso_gimenez_tables_1_2.json", {"rows": rows})
    write_figures("alonso_gimenez", rows, output_dir, [])
    return rows


@app.command()
def demo(
    output_dir: Annotated[
        Path, typer.Option(help="Folder for figures and tables.")
    ] = Path("demo_output"),
) -> None:
    """Run the demonstration and write its tables and figures to OUTPUT_DIR."""
    from rich.console import Console

    from .demo_stability import stability_demo
    from .outputs import check_directory

    check_directory("--output-dir", output_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    console = Console(width=120)
    console.print(f"railstab demo: tables below, figures and CSV in {output_dir}/")
    paper_demo(output_dir, console)
    console.print()
    stability_demo(output_dir, console)
    console.print("\nappendix: creep laws")
    _contact_demo(output_dir)
    console.print(f"\nfigures: {', '.join(sorted(p.name for p in output_dir.glob('*.png')))}")
