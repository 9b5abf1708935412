"""CLI of the nonlinear suspension elements: ``element-loop``.

Thin wrapper: parse (units at the boundary), call
:func:`railstab.validation.element_loop.element_loop`, print or draw.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .. import limits
from ..io.units import FREQUENCY_UNITS, parse_length, parse_quantity
from .app import app
from .common import JsonOpt, ModelArg, SetOpt, echo_json, load_model
from .outputs import FIGURE, check_outputs


@app.command("element-loop")
def element_loop_command(
    model: ModelArg,
    element: Annotated[str, typer.Option(
        "--element", help="Damper or stop name, e.g. yaw_damper_frame1 or bump_stop_frame1 "
                          "(mirrored elements end in _mirror).")],
    amplitude: Annotated[str, typer.Option(
        help="Amplitude of the element's own relative displacement u = A sin(2π f t), with "
             "its unit (e.g. 2mm).")],
    frequency: Annotated[str, typer.Option(
        help="Frequency, Hz unless a unit is given (e.g. 5Hz or 31.4rad/s).")] = "5Hz",
    samples: Annotated[int, typer.Option(
        help=f"Points per period (16 to {limits.MAX_LOOP_SAMPLES:,}).")] = 720,
    plot: Annotated[Path | None, typer.Option(help="Write the loop figure (PNG/SVG).")] = None,
    set_: SetOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Force-displacement loop of one nonlinear element over one cycle: the exact cycle vs
    its first-harmonic equivalent F = k_eq u + c_eq u'."""
    from ..validation.element_loop import element_loop

    check_outputs(("--plot", plot, FIGURE))
    amp = parse_length("--amplitude", amplitude)
    if amp <= 0.0:
        raise ValueError(f"--amplitude: must be > 0, got {amplitude!r}")
    freq = parse_quantity("--frequency", frequency, FREQUENCY_UNITS, "Hz")
    if freq <= 0.0:
        raise ValueError(f"--frequency: must be > 0, got {frequency!r}")
    if freq > limits.MAX_LOOP_FREQUENCY:
        raise ValueError(f"--frequency: {freq:.6g} Hz is more than the limit of "
                         f"{limits.MAX_LOOP_FREQUENCY:g} Hz (vehicle dynamics lies below about "
                         "100 Hz)")
    if samples < 16:
        raise ValueError(f"--samples: must be >= 16, got {samples!r}")
    limits.check_count("--samples", samples, limits.MAX_LOOP_SAMPLES, "samples", " per period")
    vehicle = load_model(model, set_)
    loop = element_loop(vehicle, element, amp, freq, samples)
    if plot is not None:
        from ..plots.figure import save_figure
        from ..plots.suspension import plot_element_loop

        save_figure(plot_element_loop(loop, title=vehicle.name), plot)
    if json_:
        echo_json({"model": vehicle.name, **loop.to_dict()})
        return
    blow = loop.blowoff_active
    status = "" if blow is None else (
        f", blow-off {'ACTIVE' if blow else 'not reached'} (F_b = {loop.blowoff_force * 1e-3:.3g}"
        f" kN)")
    typer.echo(f"{vehicle.name}: {loop.element} ({loop.kind}) at A = {amp * 1e3:.4g} mm, "
               f"f = {freq:.4g} Hz: k_eq = {loop.equivalent_stiffness * 1e-6:.5g} MN/m, "
               f"c_eq = {loop.equivalent_damping * 1e-3:.5g} kN s/m, peak force "
               f"{loop.peak_force * 1e-3:.4g} kN{status}; energy per cycle "
               f"{loop.dissipated_energy:.4g} J (first harmonic "
               f"{loop.equivalent_dissipated_energy:.4g} J)")
