"""Options and helpers shared by the model commands (``show``, ``eigen``, ``critical`` ...)."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
import typer

from ..io.units import SPEED_RULE, parse_length, parse_lengths
from ..records import to_json
from ..vehicle.builtin import builtin_names

#: the MODEL argument's help, which names every built-in of the registry
MODEL_HELP = f"Built-in model ({', '.join(builtin_names())}) or a YAML vehicle file."
ModelArg = Annotated[str, typer.Argument(help=MODEL_HELP)]
SetOpt = Annotated[list[str] | None, typer.Option(
    "--set", help="Override a parameter: KEY=VALUE (dotted path, SI units). Repeatable. A "
                  "whole section (contact, springs ...) cannot be replaced: set its keys.")]
ComponentsOpt = Annotated[str | None, typer.Option(
    "--components", help="The irregular track's components applied, comma-separated "
                         "(default alignment,gauge,cross_level).")]


def track_components(text: str | None) -> tuple[str, ...] | None:
    """The components of ``--components`` (None: all the track's applied ones);
    ``ValueError`` naming the option and a bad name."""
    if text is None:
        return None
    from ..track.realisation import check_components

    try:
        names = check_components(text)
    except ValueError as exc:
        raise ValueError(f"--{exc}") from None
    if not names:
        raise ValueError(f"--components: give at least one component, got {text!r}")
    return names


ClearanceOpt = Annotated[str | None, typer.Option(
    help="Flange clearance of conical wheels, with its unit, e.g. 5mm (sets "
         "contact.flange_clearance; refused on real profiles, where it does nothing).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the result as JSON.")]
#: the words that end the help of every speed option of every command (one rule, parsed by
#: :func:`railstab.io.units.parse_speed` / :func:`~railstab.io.units.parse_speeds`)
SPEED_HELP = f"{SPEED_RULE[0].upper()}{SPEED_RULE[1:]}."


def overrides(sets: list[str] | None, clearance: str | None) -> list[str]:
    """The ``--set`` list, with ``--clearance`` turned into its override (see
    :func:`model_overrides`, which also checks that the clearance means something)."""
    out = list(sets or [])
    if clearance is not None:
        value = parse_length("--clearance", clearance)
        if value <= 0.0:
            raise ValueError(f"--clearance: must be > 0, got {clearance!r}")
        out.append(f"contact.flange_clearance={value!r}")
    return out


def check_clearance(params: dict[str, Any], clearance: str | None) -> None:
    """``--clearance`` does something only for conical wheels: refuse it on real profiles."""
    if clearance is not None and params["contact"]["profile"] != "conical":
        raise ValueError(f"--clearance: {params['name']} has real profiles (contact.profile = "
                         f"{params['contact']['profile']}), where the flange clearance comes "
                         "from the profiles; --clearance applies to conical wheels only")


def model_overrides(model: str, sets: list[str] | None, clearance: str | None) -> list[str]:
    """The overrides of a command on ``model``, checked: the model loads with them and
    ``--clearance`` is refused where it would do nothing."""
    from ..vehicle.load import read_parameters

    out = overrides(sets, clearance)
    if clearance is not None:
        check_clearance(read_parameters(model, out), clearance)
    return out


def clearance_list(text: str) -> np.ndarray:
    """``--clearances``: flange clearances [m] from a list or START:STOP:STEP with a unit,
    each > 0."""
    from .. import limits

    values = parse_lengths("--clearances", text)
    limits.check_count("--clearances", values.size, limits.MAX_CLEARANCES, "clearances",
                       " (one bisection each)")
    if values.min() <= 0.0:
        raise ValueError(f"--clearances: must be > 0, got {text!r}")
    return values


def load_model(model: str, sets: list[str] | None, clearance: str | None = None, *,
               curves: bool = False):
    """Load a model with the command-line overrides applied (``--clearance`` refused on real
    profiles). A vehicle file (or ``--set``) with a ``track.radius`` is refused unless the
    command runs in curves (``curves``)."""
    from ..vehicle.load import load

    vehicle = load(model, overrides(sets, clearance))
    check_clearance(vehicle.params, clearance)
    if not curves:
        straight_only(vehicle.params)
    return vehicle


def straight_only(params: dict[str, Any], command: str | None = None) -> None:
    """Refuse a model whose ``track`` section puts it in a curve, for a command that runs on
    straight track only (it would otherwise ignore the curve silently); ``command`` defaults
    to the name of the command running."""
    radius = ((params or {}).get("track") or {}).get("radius")
    if radius is None:
        return
    if command is None:
        try:  # typer's own click (cli/__init__.py: duck-typed)
            from typer._click.globals import get_current_context
        except ImportError:
            from click import get_current_context
        context = get_current_context(silent=True)
        command = context.info_name if context is not None else "this command"
    raise ValueError(f"track.radius: {radius!r} m, but {command} runs on straight track only "
                     "(curves: curving, critical --method linear|nonlinear, simulate, assess, "
                     "bifurcation --method nonlinear, sweep, sensitivity, optimise)")


def only_with(option: str, given: bool, allowed: bool, where: str) -> None:
    """Refuse an option that would do nothing here (one line naming it): ``given`` and not
    ``allowed``; ``where`` says when it applies."""
    if given and not allowed:
        raise ValueError(f"{option}: does nothing here; it applies {where}")


def echo_json(data: Any) -> None:
    """Print ``data`` as indented JSON (:func:`railstab.records.to_json`: strictly valid, no
    NaN)."""
    typer.echo(to_json(data))


RadiusOpt = Annotated[str | None, typer.Option(
    help="Run in a curve of this radius, with its unit, e.g. 1600m (> 0 turns left, < 0 "
         "right; 'inf' for straight track). Also the key track.radius of a run file.")]
CantOpt = Annotated[str | None, typer.Option(
    help="With --radius: the cant (outer rail raised), a height over the rail-centre distance "
         "(e.g. 110mm, at most 180mm) or an angle (e.g. 0.0734rad).")]
TransitionOpt = Annotated[str | None, typer.Option(
    help="With --radius, in time integration: the length of the transition into the curve "
         "(linear curvature and cant), e.g. 100m (default 100m), after --lead-in of straight "
         "track (default 20m).")]


def curve_option(radius: str | None, cant: str | None, params: dict[str, Any] | None = None,
                 transition: str | None = None, lead_in: str | None = None,
                 default_transition: float = 0.0, default_lead_in: float = 0.0):
    """The :class:`railstab.track.curve.Curve` of ``--radius`` / ``--cant`` (None without
    ``--radius``); the gauge for a cant height from the vehicle's contact ``params``."""
    import math

    from ..io.units import ANGLE_UNITS, parse_quantity
    from ..track.curve import Curve, cant_angle

    only_with("--cant", cant is not None, radius is not None, "with --radius")
    only_with("--transition", transition is not None, radius is not None, "with --radius")
    if radius is None:
        track = (params or {}).get("track") or {}
        if track.get("radius") is None:
            return None
        radius = f"{float(track['radius'])!r}m"  # the vehicle file's track section
        cant = f"{float(track.get('cant') or 0.0)!r}rad"
    if radius.strip().lower() in ("inf", "+inf", "infinity"):
        r = math.inf
    else:
        r = parse_length("--radius", radius)
        if r == 0.0:
            raise ValueError(f"--radius: must be non-zero (inf for straight track), got "
                             f"{radius!r}")
    gauge = float((params or {}).get("contact", {}).get("gauge") or 1.435)
    phi = 0.0
    if cant is not None:
        text = cant.strip()
        if text.endswith("rad") or text.endswith("deg"):
            phi = parse_quantity("--cant", text, ANGLE_UNITS, None)
            if phi < 0.0:
                raise ValueError(f"--cant: must be >= 0 (the outer rail raised), got {cant!r}")
        else:
            height = parse_length("--cant", text)
            try:
                phi = cant_angle(height, gauge)
            except ValueError as exc:
                raise ValueError(f"--{exc}") from None
    trans = default_transition if transition is None else parse_length("--transition",
                                                                       transition)
    lead = default_lead_in if lead_in is None else parse_length("--lead-in", lead_in)
    try:
        return Curve(r, phi, transition=trans, lead_in=lead, gauge=gauge)
    except ValueError as exc:
        raise ValueError(f"--{exc}") from None
