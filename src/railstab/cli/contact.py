"""CLI commands of the contact layer: ``hertz``, ``creep``, ``creep-curve``.

Thin wrappers: units are parsed here (``railstab.io.units``), physics is in ``railstab.contact``,
drawing in ``railstab.plots.contact``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer

from .. import limits
from ..io.units import (
    CREEPAGE_UNITS,
    CURVATURE_UNITS,
    FORCE_UNITS,
    PRESSURE_UNITS,
    parse_length,
    parse_quantity,
    parse_speed,
)
from ..records import to_json, write_csv
from .app import app
from .common import SPEED_HELP, only_with
from .outputs import CSV, FIGURE, check_outputs

_LAWS = ("linear", "fastsim", "she", "polach")

# --- options shared by the commands -----------------------------------------------------------
CurvAOpt = Annotated[str | None, typer.Option(
    "--A", help="Combined curvature in the rolling direction, ½(1/R_wx + 1/R_rx), e.g. 0.8/m.")]
CurvBOpt = Annotated[str | None, typer.Option(
    "--B", help="Combined lateral curvature, ½(1/R_wy + 1/R_ry), e.g. 0.28/m.")]
WheelROpt = Annotated[str | None, typer.Option(
    "--wheel-radius", help="Wheel rolling radius with its unit, e.g. 460mm (instead of "
                           "--A/--B).")]
WheelProfOpt = Annotated[str | None, typer.Option(
    "--wheel-profile-radius",
    help="Transverse radius of the wheel profile at the contact, with its unit; negative if "
         "concave; inf for a conical tread (the default, with the radii).")]
RailROpt = Annotated[str | None, typer.Option(
    "--rail-radius", help="Transverse radius of the rail head at the contact, with its unit, "
                          "e.g. 300mm.")]
LoadOpt = Annotated[str, typer.Option("--load", help="Normal load, e.g. 80kN.")]
EOpt = Annotated[str, typer.Option("--E", help="Young's modulus of wheel and rail.")]
NuOpt = Annotated[float, typer.Option("--nu", help="Poisson's ratio of wheel and rail [-].")]
MuOpt = Annotated[float, typer.Option("--mu", help="Coefficient of friction [-] (Polach: μ0).")]
GOpt = Annotated[str, typer.Option("--G", help="Combined shear modulus.")]
SemiAOpt = Annotated[str | None, typer.Option(
    "--a", help="Semi-axis in the rolling direction, with its unit, e.g. 6mm (else from "
                "Hertz).")]
SemiBOpt = Annotated[str | None, typer.Option(
    "--b", help="Lateral semi-axis, with its unit, e.g. 5mm.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the result as JSON.")]
NxOpt = Annotated[int | None, typer.Option("--nx", help="FASTSIM: elements per strip.")]
NyOpt = Annotated[int | None, typer.Option("--ny", help="FASTSIM: number of strips.")]
BoundOpt = Annotated[str | None, typer.Option(
    "--bound", help="FASTSIM traction bound: parabolic or elliptic.")]
KAOpt = Annotated[float | None, typer.Option("--k-a", help="Polach: k_A, 0 < k_A <= 1.")]
KSOpt = Annotated[float | None, typer.Option("--k-s", help="Polach: k_S, 0 < k_S <= k_A.")]
FAOpt = Annotated[float | None, typer.Option(
    "--friction-a", help="Polach falling friction: A = μ∞/μ0, 0 < A <= 1.")]
FBOpt = Annotated[str | None, typer.Option(
    "--friction-b", help="Polach falling friction: B [s/m], e.g. 0.6.")]
SpeedOpt = Annotated[str | None, typer.Option(
    "--speed", help=f"Polach falling friction: rolling speed. {SPEED_HELP}")]


def _radius_curvature(name: str, text: str) -> float:
    """1/R [1/m] from a radius with unit; ``inf`` gives 0 (flat)."""
    if str(text).strip().lstrip("+-").lower() in ("inf", "infinity"):
        return 0.0
    radius = parse_length(name, text)
    if radius == 0.0:
        raise ValueError(f"{name}: radius must not be 0 (use inf for a flat profile)")
    if radius < 0.0 and name != "--wheel-profile-radius":
        raise ValueError(f"{name}: must be > 0 (a wheel and a rail head are convex), got "
                         f"{text}")
    return 1.0 / radius


def _hertz(A: str | None, B: str | None, wheel_radius: str | None,
           wheel_profile_radius: str | None, rail_radius: str | None, load: str, E: str,
           nu: float, semi_axes: bool = False):
    """Hertz contact from --A/--B or from the radii; exactly one of the two ways
    (``semi_axes``: the command also takes --a/--b, said in the message when nothing is
    given)."""
    from ..contact import hertz_contact, hertz_from_curvatures

    N = parse_quantity("--load", load, FORCE_UNITS, "N")
    young = parse_quantity("--E", E, PRESSURE_UNITS, "Pa")
    material = {"E_wheel": young, "nu_wheel": nu, "E_rail": young, "nu_rail": nu}
    by_curvature = A is not None or B is not None
    by_radii = wheel_radius is not None or rail_radius is not None
    if by_curvature and by_radii:
        raise ValueError("give either --A/--B or --wheel-radius/--rail-radius, not both")
    if by_curvature:
        if A is None or B is None:
            raise ValueError("--A and --B must be given together")
        only_with("--wheel-profile-radius", wheel_profile_radius is not None, False,
                  "with --wheel-radius/--rail-radius only")
        return hertz_contact(parse_quantity("--A", A, CURVATURE_UNITS, "/m"),
                             parse_quantity("--B", B, CURVATURE_UNITS, "/m"), N, **material)
    if wheel_radius is None or rail_radius is None:
        ways = "--a/--b, or --A/--B, or --wheel-radius/--rail-radius" if semi_axes else \
            "the curvatures --A/--B, or the radii --wheel-radius/--rail-radius"
        if by_radii:
            raise ValueError("--wheel-radius and --rail-radius must be given together")
        raise ValueError(f"give the contact: {ways}")
    try:
        return hertz_from_curvatures(
            _radius_curvature("--wheel-radius", wheel_radius),
            _radius_curvature("--wheel-profile-radius", wheel_profile_radius or "inf"),
            0.0, _radius_curvature("--rail-radius", rail_radius), N, **material,
        )
    except ValueError as exc:
        if "wheel_kx + rail_kx" in str(exc) or "wheel_ky + rail_ky" in str(exc):
            raise ValueError(f"--wheel-profile-radius: {wheel_profile_radius} makes the contact "
                             f"concave across the rail ({exc}); a hollow wheel needs a "
                             "rail-head radius smaller than its own") from None
        raise


def _echo_json(data: Any) -> None:
    typer.echo(to_json(data))


def _print_table(title: str, rows: list[tuple[str, str]]) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    table = Table(title=escape(title), show_header=False)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for name, value in rows:
        table.add_row(escape(name), escape(value))
    Console(width=100).print(table)


@app.command()
def hertz(
    A: CurvAOpt = None,
    B: CurvBOpt = None,
    wheel_radius: WheelROpt = None,
    wheel_profile_radius: WheelProfOpt = None,
    rail_radius: RailROpt = None,
    load: LoadOpt = "100kN",
    E: EOpt = "210GPa",
    nu: NuOpt = 0.28,
    as_json: JsonOpt = False,
) -> None:
    """Hertz contact ellipse (semi-axes, approach, peak pressure) and Kalker's coefficients.

    Give the combined curvatures (--A, --B) or the radii of wheel and rail (straight rail).
    """
    from ..contact import kalker_coefficients

    h = _hertz(A, B, wheel_radius, wheel_profile_radius, rail_radius, load, E, nu)
    kalker = kalker_coefficients(h.a, h.b, h.nu) if h.normal_load > 0.0 else None
    if as_json:
        _echo_json({"hertz": h.to_dict(), "kalker": kalker.to_dict() if kalker else None})
        return
    rows = [
        ("curvatures A, B [1/m]", f"{h.A:.5g}, {h.B:.5g}"),
        ("normal load N [kN]", f"{h.normal_load / 1e3:.5g}"),
        ("semi-axis a (rolling) [mm]", f"{h.a * 1e3:.4f}"),
        ("semi-axis b (lateral) [mm]", f"{h.b * 1e3:.4f}"),
        ("a/b [-]", f"{h.a_over_b:.4f}"),
        ("approach δ [µm]", f"{h.delta * 1e6:.3f}"),
        ("peak pressure p0 [MPa]", f"{h.p0 / 1e6:.1f}"),
        ("G [GPa], ν [-]", f"{h.G / 1e9:.4g}, {h.nu:.3g}"),
    ]
    if kalker:
        rows.append(("Kalker C11, C22, C23, C33 [-]",
                     f"{kalker.c11:.3f}, {kalker.c22:.3f}, {kalker.c23:.3f}, {kalker.c33:.3f}"))
    _print_table("Hertz contact (Kalker/CONTACT conventions)", rows)


def _law_options(law: str, nx: int | None, ny: int | None, bound: str | None,
                 k_a: float | None, k_s: float | None, friction_a: float | None,
                 friction_b: str | None, speed: str | None) -> dict[str, object]:
    """The law options given on the command line (only those set)."""
    given: dict[str, object] = {"nx": nx, "ny": ny, "bound": bound, "k_A": k_a, "k_S": k_s,
                                "friction_A": friction_a}
    if friction_b is not None:
        given["friction_B"] = parse_quantity("--friction-b", friction_b, {"s/m": 1.0}, "s/m")
    if speed is not None:
        given["speed"] = parse_speed("--speed", speed)
    opts = {k: v for k, v in given.items() if v is not None}
    from ..contact.laws import law_options

    law_options(law, **opts)  # validate early: unknown option for this law -> one-line error
    return opts


def _contact_size(a: str | None, b: str | None, A: str | None, B: str | None,
                  wheel_radius: str | None, wheel_profile_radius: str | None,
                  rail_radius: str | None, load: str, G: float, nu: float
                  ) -> tuple[float, float]:
    """(a, b) [m] from --a/--b, or from Hertz with the curvature options."""
    if a is not None or b is not None:
        if a is None or b is None:
            raise ValueError("--a and --b must be given together")
        if any(v is not None for v in (A, B, wheel_radius, rail_radius, wheel_profile_radius)):
            raise ValueError("give either --a/--b or the curvature options, not both")
        return parse_length("--a", a), parse_length("--b", b)
    young = f"{2.0 * G * (1.0 + nu)!r}Pa"
    h = _hertz(A, B, wheel_radius, wheel_profile_radius, rail_radius, load, young, nu,
               semi_axes=True)
    return h.a, h.b


@app.command()
def creep(
    law: Annotated[str, typer.Option(help="Tangential law: linear, fastsim, she, polach.")]
    = "she",
    xi: Annotated[str, typer.Option("--xi", help="Longitudinal creepage, e.g. 0.001 or 0.1%.")]
    = "0",
    eta: Annotated[str, typer.Option("--eta", help="Lateral creepage, e.g. -0.000625.")] = "0",
    spin: Annotated[str, typer.Option("--spin", help="Spin creepage, e.g. 0.625/m.")] = "0",
    load: LoadOpt = "80kN",
    a: SemiAOpt = None,
    b: SemiBOpt = None,
    A: CurvAOpt = None,
    B: CurvBOpt = None,
    wheel_radius: WheelROpt = None,
    wheel_profile_radius: WheelProfOpt = None,
    rail_radius: RailROpt = None,
    mu: MuOpt = 0.3,
    G: GOpt = "82.03125GPa",
    nu: NuOpt = 0.28,
    nx: NxOpt = None,
    ny: NyOpt = None,
    bound: BoundOpt = None,
    k_a: KAOpt = None,
    k_s: KSOpt = None,
    friction_a: FAOpt = None,
    friction_b: FBOpt = None,
    speed: SpeedOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Creep forces Fx, Fy and spin moment Mz on the wheel for one contact state.

    Kalker/CONTACT sign convention: positive creepage gives a negative force on the wheel.
    """
    from ..contact import creep_forces, kalker_coefficients

    shear = parse_quantity("--G", G, PRESSURE_UNITS, "Pa")
    N = parse_quantity("--load", load, FORCE_UNITS, "N")
    opts = _law_options(law, nx, ny, bound, k_a, k_s, friction_a, friction_b, speed)
    sa, sb = _contact_size(a, b, A, B, wheel_radius, wheel_profile_radius, rail_radius, load,
                           shear, nu)
    state = {
        "xi": parse_quantity("--xi", xi, CREEPAGE_UNITS, "1"),
        "eta": parse_quantity("--eta", eta, CREEPAGE_UNITS, "1"),
        "phi": parse_quantity("--spin", spin, CURVATURE_UNITS, "/m"),
    }
    for option, key, bound in (("--xi", "xi", limits.MAX_CREEPAGE),
                               ("--eta", "eta", limits.MAX_CREEPAGE),
                               ("--spin", "phi", limits.MAX_SPIN)):
        _within(option, state[key], bound)
    f = creep_forces(law, state["xi"], state["eta"], state["phi"], N, sa, sb, mu,
                     G=shear, nu=nu, **opts)
    if as_json:
        _echo_json({"state": {**state, "normal_load": N, "a": sa, "b": sb, "mu": mu,
                              "G": shear, "nu": nu},
                    "kalker": kalker_coefficients(sa, sb, nu).to_dict(), "forces": f.to_dict()})
        return
    described = ", ".join(f"{k}={v}" for k, v in f.options.items())
    _print_table(
        f"creep forces on the wheel: {law}" + (f" ({described})" if described else ""),
        [
            ("ξ, η [-]; φ [1/m]", f"{state['xi']:.6g}, {state['eta']:.6g}; {state['phi']:.6g}"),
            ("N [kN]; a, b [mm]; μ", f"{N / 1e3:.5g}; {sa * 1e3:.4g}, {sb * 1e3:.4g}; {mu:.3g}"),
            ("Fx [N]", f"{f.fx:.6g}"),
            ("Fy [N]", f"{f.fy:.6g}"),
            ("Mz [N·m]", f"{f.mz:.6g}"),
            ("|F| / (μN) [-]", f"{math.hypot(f.fx, f.fy) / (mu * N):.4f}" if N > 0 else "-"),
        ],
    )


def write_curve_csv(path: Path, curves: list) -> Path:
    """Write creep curves as one CSV: a ``direction`` column, the sweep, each law's forces."""
    names: list[str] = ["direction", "creepage [-] or [1/m]"]
    rows: list[dict[str, object]] = []
    for curve in curves:
        cols = curve.columns()
        keys = list(cols)[1:]
        for k in keys:
            if k not in names:
                names.append(k)
        for i, value in enumerate(curve.creepage):
            row: dict[str, object] = {"direction": curve.direction,
                                      "creepage [-] or [1/m]": repr(float(value))}
            row.update({k: repr(float(cols[k][i])) for k in keys})
            rows.append(row)
    return write_csv(path, rows, names)


def _within(option: str, value: float, bound: float, positive: bool = False) -> float:
    """``value`` of ``option``, refused beyond ±``bound`` (the creep laws' range,
    :data:`railstab.limits.MAX_CREEPAGE`) or, with ``positive``, unless it is > 0."""
    if positive and not value > 0.0:
        raise ValueError(f"{option}: must be > 0 (the sweep runs from -it to +it), got "
                         f"{value:.6g}")
    if not abs(value) <= bound:
        raise ValueError(f"{option}: must lie within ±{bound:g} (beyond it the creep laws "
                         f"overflow; full sliding starts near 1 %), got {value:.6g}")
    return value


def compute_curves(laws: list[str], directions: list[str], max_creepage: float, max_spin: float,
                   points: int, N: float, a: float, b: float, mu: float, G: float, nu: float,
                   spin: float = 0.0, options: dict | None = None) -> list:
    """Creep curves of ``laws`` along each direction (symmetric sweeps about zero)."""
    from ..contact import creep_curve

    curves = []
    for direction in directions:
        top = max_spin if direction == "spin" else max_creepage
        sweep = np.linspace(-top, top, points)
        fixed = {} if direction == "spin" else {"phi": spin}
        curves.append(creep_curve(laws, direction, sweep, N, a, b, mu, G=G, nu=nu,
                                  options=options, **fixed))
    return curves


@app.command("creep-curve")
def creep_curve_cmd(
    law: Annotated[str, typer.Option(help="all, or one of linear, fastsim, she, polach.")]
    = "all",
    direction: Annotated[str, typer.Option(
        help="both (longitudinal and lateral), longitudinal, lateral or spin.")] = "both",
    max_creepage: Annotated[str | None, typer.Option(
        help="Creepage sweeps: ±this creepage, e.g. 1% (the default).")] = None,
    max_spin: Annotated[str | None, typer.Option(
        help="Spin sweep: ±this, e.g. 5/m (the default).")] = None,
    spin: Annotated[str | None, typer.Option(
        "--spin", help="Fixed spin in the creepage sweeps (default 0).")] = None,
    points: Annotated[int, typer.Option(help="Points per sweep.")] = 101,
    load: LoadOpt = "80kN",
    a: SemiAOpt = None,
    b: SemiBOpt = None,
    A: CurvAOpt = None,
    B: CurvBOpt = None,
    wheel_radius: WheelROpt = None,
    wheel_profile_radius: WheelProfOpt = None,
    rail_radius: RailROpt = None,
    mu: MuOpt = 0.3,
    G: GOpt = "82.03125GPa",
    nu: NuOpt = 0.28,
    bound: BoundOpt = None,
    output: Annotated[Path, typer.Option("--output", "-o", help="Figure (PNG or SVG).")]
    = Path("creep_curve.png"),
    csv_path: Annotated[Path | None, typer.Option(
        "--csv", help="CSV of the curves (default: the figure's name with .csv).")] = None,
) -> None:
    """Force–creepage curves of one or all laws: a figure and a CSV.

    Without --a/--b or curvatures the contact is S1002/60E1-like: wheel radius 460 mm on a
    300 mm rail head (conical tread), as in ``railstab demo``.
    """
    from .._checks import one_of
    from ..plots.contact import plot_creep_curves
    from ..plots.figure import save_figure

    one_of("--law", law, ("all", *_LAWS))
    one_of("--direction", direction, ("both", "longitudinal", "lateral", "spin"))
    table_path = csv_path or output.with_suffix(".csv")
    check_outputs(("-o/--output", output, FIGURE), ("--csv", table_path, CSV))
    laws = list(_LAWS) if law == "all" else [law]
    dirs = ["longitudinal", "lateral"] if direction == "both" else [direction]
    only_with("--bound", bound is not None, "fastsim" in laws, "to --law fastsim or all")
    only_with("--max-spin", max_spin is not None, direction == "spin", "to --direction spin")
    only_with("--max-creepage", max_creepage is not None, direction != "spin",
              "to the creepage sweeps (not --direction spin)")
    only_with("--spin", spin is not None, direction != "spin",
              "to the creepage sweeps (not --direction spin)")
    shear = parse_quantity("--G", G, PRESSURE_UNITS, "Pa")
    N = parse_quantity("--load", load, FORCE_UNITS, "N")
    if all(v is None for v in (a, b, A, B, wheel_radius, rail_radius, wheel_profile_radius)):
        wheel_radius, rail_radius = "460mm", "300mm"
    sa, sb = _contact_size(a, b, A, B, wheel_radius, wheel_profile_radius, rail_radius, load,
                           shear, nu)
    if points < 3:
        raise ValueError(f"--points must be >= 3, got {points}")
    limits.check_count("--points", points, limits.MAX_CURVE_POINTS, "points", " per sweep")
    options = {"fastsim": {"bound": bound}} if bound is not None else None
    top = _within("--max-creepage", parse_quantity("--max-creepage", max_creepage or "1%",
                                                   CREEPAGE_UNITS, "1"),
                  limits.MAX_CREEPAGE, positive=True)
    top_spin = _within("--max-spin", parse_quantity("--max-spin", max_spin or "5/m",
                                                    CURVATURE_UNITS, "/m"),
                       limits.MAX_SPIN, positive=True)
    fixed_spin = _within("--spin", parse_quantity("--spin", spin or "0", CURVATURE_UNITS, "/m"),
                         limits.MAX_SPIN)
    curves = compute_curves(laws, dirs, top, top_spin, points, N, sa, sb, mu, shear, nu,
                            spin=fixed_spin, options=options)
    fig = save_figure(plot_creep_curves(curves, title="creep force vs creepage"), output)
    table = write_curve_csv(table_path, curves)
    typer.echo(f"railstab creep-curve: {fig} and {table}")
