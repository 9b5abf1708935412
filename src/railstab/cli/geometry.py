"""CLI commands of the geometry layer: ``conicity``, ``contact-table``.

Thin wrappers: units are parsed here (``railstab.io.units``), physics is in
``railstab.geometry``, drawing in ``railstab.plots.geometry``.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from .. import limits
from ..io.units import ANGLE_UNITS, FORCE_UNITS, parse_length, parse_lengths, parse_quantity
from ..records import to_json
from .app import app
from .outputs import CSV, FIGURE, check_outputs
from .progress import bar

WheelArg = Annotated[str, typer.Argument(
    help="Wheel profile: S1002, conical:<slope> or a file (.prw, or two columns in mm).")]
RailArg = Annotated[str, typer.Argument(
    help="Rail profile: 60E1 (alias UIC60), simple:<crown radius mm> or a file (.prr, or two "
         "columns in mm).")]
WheelRightOpt = Annotated[str | None, typer.Option(
    "--wheel-right", help="Different wheel profile on the right side (e.g. a worn wheel).")]
RailRightOpt = Annotated[str | None, typer.Option(
    "--rail-right", help="Different rail profile on the right side.")]
GaugeOpt = Annotated[str, typer.Option(
    "--gauge", help="Track gauge with its unit, 14 mm below the top of rail after canting.")]
FlangeBackOpt = Annotated[str, typer.Option(
    "--flange-back", help="Flange-back spacing of the wheelset, with its unit.")]
InclinationOpt = Annotated[str, typer.Option(
    "--inclination", help="Rail inclination: 1:40, 1:20, 0, or an angle (0.025rad, 1.4deg).")]
RailCantOpt = Annotated[str, typer.Option(
    "--rail-cant", help="Inclination already contained in a rail file (e.g. 1:40 for the "
                        "Manchester benchmark rail).")]
RadiusOpt = Annotated[str, typer.Option(
    "--radius", help="Nominal rolling radius at the taping line, with its unit (460mm or "
                     "0.46m; a bare number is refused).")]
RadiusRightOpt = Annotated[str | None, typer.Option(
    "--radius-right", help="Rolling radius of the right wheel if it differs, with its unit.")]
StepOpt = Annotated[str, typer.Option(
    "--step", help="Step of the contact table in y, with its unit (> 0; at most "
                   f"{limits.MAX_TABLE_ROWS:,} rows, {limits.MAX_ELASTIC_TABLE_ROWS:,} with "
                   "--elastic).")]
YMaxOpt = Annotated[str | None, typer.Option(
    "--y-max", help="Half-width of the contact table, with its unit (default: conicity "
                    "max(10 mm, 1.25 × largest amplitude); contact-table 12 mm).")]
NoRollOpt = Annotated[bool, typer.Option(
    "--no-roll", help="Lower each wheel onto its rail on its own (wheelset roll neglected).")]
ElasticOpt = Annotated[str | None, typer.Option(
    "--elastic", help="Elastic (Kik–Piotrowski) contact patch at this static wheel load, "
                      "e.g. 55kN, instead of rigid contact points.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the result as JSON.")]
PlotOpt = Annotated[Path | None, typer.Option(
    "--plot", help="Write the contact-geometry report figure (PNG or SVG).")]


def parse_inclination(name: str, text: str) -> float:
    """Rail inclination [rad] from ``"1:40"`` (atan(1/40)), ``"0"`` or an angle with a unit."""
    t = str(text).strip()
    m = re.fullmatch(r"1\s*:\s*([0-9.eE+]+)", t)
    if m:
        try:
            n = float(m.group(1))
        except ValueError:
            n = 0.0
        if not n > 0.0:
            raise ValueError(f"{name}: cannot read {text!r} as 1:N with N > 0")
        return math.atan(1.0 / n)
    return parse_quantity(name, t, ANGLE_UNITS, "rad")


#: the TrackSetup field behind each option (its errors are reworded to name the option)
_SETUP_OPTIONS = {"gauge": "--gauge", "flange_back": "--flange-back", "r0_right": "--radius-right",
                  "r0": "--radius", "inclination": "--inclination"}


def _setup(wheel: str, rail: str, wheel_right: str | None, rail_right: str | None, gauge: str,
           flange_back: str, inclination: str, rail_cant: str, radius: str,
           radius_right: str | None):
    from ..geometry import TrackSetup, load_profile

    cant = parse_inclination("--rail-cant", rail_cant)
    values = {"gauge": parse_length("--gauge", gauge),
              "inclination": parse_inclination("--inclination", inclination),
              "flange_back": parse_length("--flange-back", flange_back),
              "r0": parse_length("--radius", radius),
              "r0_right": None if radius_right is None else parse_length("--radius-right",
                                                                           radius_right)}
    if values["gauge"] > 0.0 and not values["flange_back"] < values["gauge"]:
        raise ValueError(f"--gauge: {gauge} must exceed --flange-back {flange_back} (the "
                         "flanges must fit between the rails)")
    w = load_profile(wheel, "wheel")
    try:
        r = load_profile(rail, "rail", rail_cant=cant)
        rr = load_profile(rail_right, "rail", rail_cant=cant) if rail_right else None
    except ValueError as exc:
        text = str(exc)
        if text.startswith("rail_cant:"):
            raise ValueError("--rail-cant:" + text[len("rail_cant:"):]) from None
        raise
    wr = load_profile(wheel_right, "wheel") if wheel_right else None
    try:
        return TrackSetup(w, r, wheel_right=wr, rail_right=rr, **values)
    except ValueError as exc:
        text = str(exc)
        for name, option in _SETUP_OPTIONS.items():
            if text.startswith(name + " ") or text.startswith(name + ":"):
                raise ValueError(option + text[len(name):]) from None
        raise


def _table_grid(step: str, y_max: float, elastic: bool) -> tuple[float, float]:
    """(half width, step) [m] of the table: step > 0, and not more rows than the limit (checked
    before any profile is read)."""
    dy = parse_length("--step", step)
    if not dy > 0.0:
        raise ValueError(f"--step: must be > 0, got {step!r}")
    if not y_max > 0.0:
        raise ValueError(f"--y-max: must be > 0, got {y_max!r} m")
    cap = limits.MAX_ELASTIC_TABLE_ROWS if elastic else limits.MAX_TABLE_ROWS
    limits.check_count("--step", 2.0 * y_max / dy + 1.0, cap,
                       f"rows (a step of {step} over ±{y_max * 1e3:g} mm)",
                       " of a contact table" + (" with --elastic" if elastic else "")
                       + "; use a larger step")
    return _grid_half_width(y_max, dy), dy


def _model(elastic: str | None) -> dict:
    """``make_contact_table`` keywords of the ``--elastic LOAD`` option."""
    if elastic is None:
        return {}
    load = parse_quantity("--elastic", elastic, FORCE_UNITS, "kN")
    if not load > 0.0:
        raise ValueError(f"--elastic: the wheel load must be > 0, got {elastic!r}")
    return {"contact_model": "elastic", "wheel_load": load}


def _grid_half_width(y_max: float, dy: float) -> float:
    return dy * math.ceil(y_max / dy - 1e-9)


def _plot(path: Path, setup, table, results, title: str) -> None:
    from ..geometry.figures import figure_data
    from ..plots.figure import save_figure
    from ..plots.geometry import plot_geometry_report

    save_figure(plot_geometry_report(figure_data(setup, table, results), title=title), path)
    typer.echo(f"figure written to {path}", err=True)


@app.command()
def conicity(
    wheel: WheelArg,
    rail: RailArg,
    wheel_right: WheelRightOpt = None,
    rail_right: RailRightOpt = None,
    gauge: GaugeOpt = "1435mm",
    flange_back: FlangeBackOpt = "1360mm",
    inclination: InclinationOpt = "1:40",
    rail_cant: RailCantOpt = "0",
    radius: RadiusOpt = "460mm",
    radius_right: RadiusRightOpt = None,
    amplitude: Annotated[str, typer.Option(
        "--amplitude", help="Amplitudes: START:STOP:STEP or a list, with the unit at the end, "
                            f"e.g. 1:8:0.5mm (at most {limits.MAX_CONICITY_AMPLITUDES:,}).")] =
        "1:8:0.5mm",
    method: Annotated[str, typer.Option(
        "--method", help="en15302 (integration method) or harmonic (first harmonic of Δr).")] =
        "en15302",
    step: StepOpt = "0.05mm",
    y_max: YMaxOpt = None,
    no_roll: NoRollOpt = False,
    elastic: ElasticOpt = None,
    json_out: JsonOpt = False,
    plot: PlotOpt = None,
) -> None:
    """Equivalent conicity tanγe vs amplitude of WHEEL on RAIL (EN 15302)."""
    from .._checks import one_of
    from ..geometry import equivalent_conicity, make_contact_table

    one_of("--method", method, ("en15302", "harmonic"))
    check_outputs(("--plot", plot, FIGURE))
    amps = parse_lengths("--amplitude", amplitude, limits.MAX_CONICITY_AMPLITUDES)
    if np.any(amps <= 0.0):
        raise ValueError(f"--amplitude: every amplitude must be > 0, got {amplitude!r}")
    half = (parse_length("--y-max", y_max) if y_max is not None
            else max(0.010, 1.25 * float(amps.max())))
    half, dy = _table_grid(step, half, elastic is not None)
    model = _model(elastic)
    setup = _setup(wheel, rail, wheel_right, rail_right, gauge, flange_back, inclination,
                   rail_cant, radius, radius_right)
    with bar("contact table and conicity") as progress:
        progress.add_task("conicity", total=None)
        table = make_contact_table(setup, y_max=half, dy=dy, roll=not no_roll, **model)
        res = equivalent_conicity(table, amps, method=method)
    if json_out:
        out = res.to_dict()
        out["setup"] = setup.meta()
        out["contact_model"] = table.meta["contact_model"]
        out["wheel_load_N"] = table.meta.get("wheel_load")
        out["jumps_m"] = {"left": table.jumps("left").tolist(),
                          "right": table.jumps("right").tolist()}
        typer.echo(to_json(out))
    else:
        m = setup.meta()
        typer.echo(f"{m['wheel_left']} on {m['rail_left']}: gauge {setup.gauge * 1e3:.2f} mm, "
                   f"flange back {setup.flange_back * 1e3:.1f} mm, inclination "
                   f"{inclination} (cant already in the rail data: {rail_cant}), "
                   f"r0 {setup.r0 * 1e3:.1f} mm, method {method}, contact "
                   + ("rigid" if elastic is None else
                      f"elastic at {table.meta['wheel_load'] / 1e3:.4g} kN"))
        typer.echo(f"{'amplitude [mm]':>15} {'tanγe [-]':>10} {'bias [mm]':>10}")
        for a, t, b in zip(res.amplitude, res.tan_gamma_e, res.bias, strict=True):
            typer.echo(f"{a * 1e3:15.2f} {t:10.4f} {b * 1e3:10.3f}")
        for side, v in res.flange_contact.items():
            text = "not reached in the table" if v is None else f"at y = {v * 1e3:+.2f} mm"
            typer.echo(f"flange contact (contact angle >= 45°), {side} wheel: {text}")
    if plot is not None:
        from ..geometry import equivalent_conicity as ec

        other = "harmonic" if method == "en15302" else "en15302"
        results = [res, ec(table, amps, method=other)]
        _plot(plot, setup, table, results, f"equivalent conicity — {wheel} on {rail}")


@app.command("contact-table")
def contact_table(
    wheel: WheelArg,
    rail: RailArg,
    output: Annotated[Path, typer.Option("-o", "--output", help="CSV file to write.")],
    wheel_right: WheelRightOpt = None,
    rail_right: RailRightOpt = None,
    gauge: GaugeOpt = "1435mm",
    flange_back: FlangeBackOpt = "1360mm",
    inclination: InclinationOpt = "1:40",
    rail_cant: RailCantOpt = "0",
    radius: RadiusOpt = "460mm",
    radius_right: RadiusRightOpt = None,
    step: StepOpt = "0.05mm",
    y_max: YMaxOpt = None,
    smoothing: Annotated[str, typer.Option(
        "--smoothing", help="Width of the running mean applied to the columns, with its unit "
                            "(0: none).")] = "0mm",
    no_roll: NoRollOpt = False,
    elastic: ElasticOpt = None,
    plot: PlotOpt = None,
) -> None:
    """Contact table of WHEEL on RAIL vs wheelset lateral displacement, written as CSV."""
    from ..geometry import make_contact_table

    check_outputs(("-o/--output", output, CSV), ("--plot", plot, FIGURE))
    half = parse_length("--y-max", y_max) if y_max is not None else 0.012
    half, dy = _table_grid(step, half, elastic is not None)
    width = parse_length("--smoothing", smoothing)
    if width < 0.0:
        raise ValueError(f"--smoothing: must be >= 0, got {smoothing!r}")
    model = _model(elastic)
    setup = _setup(wheel, rail, wheel_right, rail_right, gauge, flange_back, inclination,
                   rail_cant, radius, radius_right)
    with bar("contact table") as progress:
        progress.add_task("table", total=None)
        try:
            table = make_contact_table(setup, y_max=half, dy=dy, smoothing=width,
                                       roll=not no_roll, **model)
        except ValueError as exc:
            text = str(exc)
            if text.startswith("smoothing width:"):
                raise ValueError("--smoothing:" + text[len("smoothing width:"):]) from None
            raise
    table.to_csv(output)
    typer.echo(f"contact table ({table.meta['contact_model']}): {table.n} rows, y = "
               f"{table.y_min * 1e3:+.2f} … {table.y_max * 1e3:+.2f} mm, step "
               f"{table.dy * 1e3:.3g} mm -> {output}")
    if plot is not None:
        _plot(plot, setup, table, [], f"contact geometry — {wheel} on {rail}")
