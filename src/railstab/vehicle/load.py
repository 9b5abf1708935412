"""Built-in names, vehicle files (YAML, SI units) and parameter dicts -> validated parameters
-> models: the one path from a MODEL argument to a :class:`~railstab.vehicle.model.VehicleModel`.

A MODEL argument is a built-in name (``wheelset``, ``wickens``, ``bogie6``, ``alonso_gimenez``,
``coach``, ``coach_yd``, ``dtu_cooperrider``: the registry ``BUILTIN`` of
:mod:`railstab.vehicle.builtin`), the path of a YAML vehicle file (see ``docs/vehicle.md`` for
the schema; ``railstab show MODEL --yaml`` writes any model as an editable file) or a parameter
dict.
``--set KEY=VALUE`` overrides apply to the parameters before validation, so a typo in KEY is an
error; KEY takes the patterns and component names of the studies' keys
(:mod:`railstab.vehicle.keys`: ``springs.primary_*.stiffness.x=20e6`` sets Kx of every primary
spring). It lives in the vehicle layer (with the schema and its YAML reader) so that the methods
and the studies, which take any MODEL argument, load models without reaching up to ``io``.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

import yaml

from .. import limits
from .._checks import excerpt
from .builtin import BUILTIN, builtin_parameters
from .keys import apply_assignments
from .model import VehicleModel, build_model
from .schema import YamlDumper, load_yaml, validate
from .spec import VEHICLE


def override_list(overrides: str | Iterable[str] | None) -> list[str]:
    """``overrides`` as a list of ``KEY=VALUE`` strings: a single string is one override
    (``"contact.friction=0.3"``), None is none; anything else must be an iterable of such
    strings (``ValueError`` naming the item otherwise)."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        overrides = [overrides]
    elif isinstance(overrides, (bytes, dict)) or not isinstance(overrides, Iterable):
        raise ValueError(f"overrides: must be a list of 'KEY=VALUE' strings (or one such "
                         f"string), got {type(overrides).__name__} {excerpt(overrides)}")
    out = []
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            raise ValueError(f"overrides: each must be a 'KEY=VALUE' string, got "
                             f"{type(item).__name__} {excerpt(item)}")
        out.append(item)
    return out


def read_parameters(model: str | Path | dict[str, Any],
                    overrides: str | Iterable[str] = ()) -> dict[str, Any]:
    """Parameters of ``model`` (built-in name, YAML path or dict), overrides applied, validated.

    ``overrides`` is a list of ``KEY=VALUE`` strings or a single one (:func:`override_list`).
    A vehicle file larger than :data:`railstab.limits.MAX_TEXT_FILE_BYTES` is refused unread.
    """
    if isinstance(model, dict):
        raw = model
    elif not isinstance(model, (str, Path)):
        raise ValueError(f"model: must be a built-in name ({', '.join(BUILTIN)}), the path of a "
                         f"vehicle file or a parameter dict, got {type(model).__name__} "
                         f"{excerpt(model)}")
    elif str(model) in BUILTIN:
        raw = builtin_parameters(str(model))
    else:
        path = Path(model)
        if not path.is_file():
            raise ValueError(
                f"model: {excerpt(str(model))} is neither a built-in ({', '.join(BUILTIN)}) "
                f"nor an existing file"
            )
        limits.check_count(str(path), path.stat().st_size, limits.MAX_TEXT_FILE_BYTES,
                           "bytes", " for a vehicle file")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ValueError(f"{path}: not a vehicle file (not UTF-8 text)") from None
        try:
            raw = load_yaml(text, str(path))
        except yaml.YAMLError as exc:
            raise ValueError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
        if not isinstance(raw, dict):
            raise ValueError(f"{path}: a vehicle file must be a mapping at the top level")
    params = apply_assignments(validate(raw, VEHICLE), override_list(overrides))
    return validate(params, VEHICLE)


def load(model: str | Path | dict[str, Any],
         overrides: str | Iterable[str] = ()) -> VehicleModel:
    """Load a vehicle model: a built-in name, a YAML file or a parameter dict.

    Parameters
    ----------
    model : str, Path or dict
        Built-in name, path of a vehicle file, or parameters (SI units).
    overrides : iterable of str, or str
        ``KEY=VALUE`` assignments (dotted key paths; list items by name; patterns and x/y/z
        components as in :mod:`railstab.vehicle.keys`); a single string is one assignment.

    Returns
    -------
    VehicleModel
        The assembled model.
    """
    return build_model(read_parameters(model, overrides))


def as_model(model: Any, name: str = "model") -> VehicleModel:
    """``model`` as a :class:`VehicleModel`: one as it is, a built-in name, a vehicle file or a
    parameter dict loaded (as the studies take them). Anything else is a ``TypeError`` that
    says what to pass."""
    if isinstance(model, VehicleModel):
        return model
    if isinstance(model, (str, Path, dict)):
        return load(model)
    raise TypeError(f"{name}: must be a VehicleModel (railstab.load(...)), a built-in name "
                    f"({', '.join(BUILTIN)}), the path of a vehicle file or a parameter dict; "
                    f"got {type(model).__name__} {excerpt(model)}")


def to_yaml(params: dict[str, Any]) -> str:
    """The parameters as an editable YAML vehicle file (SI units)."""
    header = (
        "# railstab vehicle file (SI units: m, kg, kg m^2, N/m, N s/m, N, rad)\n"
        "# positions: x forward from the vehicle centre, y left, z up from the top of rail\n"
    )
    return header + yaml.dump(params, Dumper=YamlDumper, sort_keys=False,
                              default_flow_style=None, width=100)
