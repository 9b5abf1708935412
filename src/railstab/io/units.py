"""Quantities with units at the I/O boundary (CLI options, files).

Inside railstab every quantity is SI. Only here are strings such as ``"5mm"``,
``"120km/h"`` or ``"10:120:1"`` turned into SI floats and arrays, with the unit tables of
:mod:`railstab.units` (re-exported here for the CLI).
"""

from __future__ import annotations

import re

import numpy as np

from .. import limits
from .._checks import excerpt
from ..units import (
    ANGLE_UNITS,
    CREEPAGE_UNITS,
    CURVATURE_UNITS,
    FORCE_UNITS,
    FREQUENCY_UNITS,
    KMH,
    LENGTH_UNITS,
    PRESSURE_UNITS,
    SPEED_UNITS,
    TIME_UNITS,
    UNIT_TABLES,
)

__all__ = ["ANGLE_UNITS", "CREEPAGE_UNITS", "CURVATURE_UNITS", "FORCE_UNITS", "FREQUENCY_UNITS",
           "KMH", "LENGTH_RULE", "LENGTH_UNITS", "PRESSURE_UNITS", "SPEED_RULE", "SPEED_UNITS",
           "TIME_UNITS", "UNIT_TABLES", "check_speed", "parse_length", "parse_lengths",
           "parse_list", "parse_quantity", "parse_speed", "parse_speeds"]

#: the rule for lengths on the command line: the unit is required (``5mm``, ``0.46m``); a bare
#: number is refused, except 0, which is 0 in any unit
LENGTH_RULE = "lengths need a unit (mm, m, ...); a bare number is refused, except 0"
#: the rule for speeds on the command line, the same for every speed option of every command
#: (the words of their ``--help``): a bare number is km/h, the unit of railway practice, and
#: a unit of :data:`SPEED_UNITS` may always be given
SPEED_RULE = "a bare number is km/h; a unit may be given, e.g. 180km/h or 50m/s"
#: the unit of a bare speed
SPEED_DEFAULT_UNIT = "km/h"

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY = re.compile(rf"^\s*({_NUMBER})\s*([^\d\s:,][^\s:,]*)?\s*$")


def parse_quantity(name: str, text: str, units: dict[str, float],
                   default_unit: str | None) -> float:
    """Parse ``"5mm"`` or ``"5"`` (in ``default_unit``) into an SI float.

    Parameters
    ----------
    name : str
        Option name, used in error messages (e.g. ``"--clearance"``).
    text : str
        The text to parse: a number optionally followed by a unit of ``units``.
    units : dict
        Accepted units and their factor to SI.
    default_unit : str or None
        Unit assumed when ``text`` has none; None: the unit is required (a bare 0 is 0).

    Returns
    -------
    float
        The value in SI units.
    """
    match = _QUANTITY.match(str(text))
    if not match:
        raise ValueError(f"{name}: cannot read {excerpt(text)} as a number with a unit")
    value = float(match.group(1))
    unit = match.group(2) or default_unit
    if unit is None:
        if value == 0.0:
            return 0.0
        raise ValueError(f"{name}: give a unit, e.g. {match.group(1)}mm or {match.group(1)}m "
                         f"({LENGTH_RULE})")
    if unit not in units:
        raise ValueError(
            f"{name}: unknown unit {unit!r} in {excerpt(text)} (use one of {', '.join(units)})"
        )
    return value * units[unit]


def parse_length(name: str, text: str) -> float:
    """A length [m] from text with its unit (``"5mm"``, ``"0.46m"``): :data:`LENGTH_RULE`."""
    return parse_quantity(name, text, LENGTH_UNITS, None)


def parse_lengths(name: str, text: str, max_values: int = limits.MAX_LIST_VALUES) -> np.ndarray:
    """Lengths [m] from a list or range with its unit (``"0.5,1,2mm"``, ``"1:8:0.5mm"``), at
    most ``max_values`` of them."""
    return parse_list(name, text, LENGTH_UNITS, None, max_values)


def parse_speed(name: str, text: str) -> float:
    """A speed [m/s] from text, km/h when bare (``"180"``, ``"180km/h"``, ``"50m/s"``):
    :data:`SPEED_RULE`."""
    return parse_quantity(name, text, SPEED_UNITS, SPEED_DEFAULT_UNIT)


def parse_speeds(name: str, text: str, max_values: int = limits.MAX_LIST_VALUES) -> np.ndarray:
    """Speeds [m/s] from a list or range, km/h when bare (``"100,200"``, ``"100:300:10"``,
    ``"30:80:5m/s"``): :data:`SPEED_RULE`; at most ``max_values`` of them."""
    return parse_list(name, text, SPEED_UNITS, SPEED_DEFAULT_UNIT, max_values)


def check_speed(name: str, speed: float) -> float:
    """Return ``speed`` [m/s]; raise ``ValueError`` naming ``name`` above
    :data:`railstab.limits.MAX_SPEED` (the highest speed a search may reach)."""
    if not speed <= limits.MAX_SPEED:
        raise ValueError(f"{name}: {speed * KMH:.6g} km/h is more than the limit of "
                         f"{limits.MAX_SPEED * KMH:,.0f} km/h ({limits.MAX_SPEED:,.0f} m/s)")
    return speed


def parse_list(name: str, text: str, units: dict[str, float], default_unit: str | None,
               max_values: int = limits.MAX_LIST_VALUES) -> np.ndarray:
    """Parse a list or a range of quantities into an SI array.

    Accepts ``"0.5,1,2,4mm"`` (one unit at the end applies to all values: units are not mixed
    within a list) and ``"START:STOP:STEP[unit]"`` (inclusive of STOP when it falls on the
    grid). ``default_unit`` None: the unit is required (a list of zeros excepted). A range of
    more than ``max_values`` values is refused before it is made.
    """
    text = str(text).strip()
    shown = excerpt(text)
    match = re.match(r"^(.*?)([A-Za-zµ/%]+)$", text)
    unit = default_unit
    body = text
    if match and not re.fullmatch(r"[eE]", match.group(2)):
        body, unit = match.group(1), match.group(2)
    if unit is not None and unit not in units:
        raise ValueError(
            f"{name}: unknown unit {unit!r} in {shown} (use one of {', '.join(units)})"
        )
    factor = 1.0 if unit is None else units[unit]

    def number(item: str) -> float:
        try:
            return float(item)
        except ValueError:
            other = re.fullmatch(rf"\s*{_NUMBER}\s*(\S+)\s*", item)
            if other:
                raise ValueError(f"{name}: one unit at the end applies to every value (units "
                                 f"are not mixed in a list); cannot read {excerpt(item)} in "
                                 f"{shown}") from None
            raise ValueError(f"{name}: cannot read {excerpt(item)} in {shown} as a number"
                             ) from None

    if ":" in body:
        parts = body.split(":")
        if len(parts) != 3:
            raise ValueError(f"{name}: cannot read {shown} as a list or START:STOP:STEP")
        start, stop, step = (number(p) for p in parts)
        if not all(np.isfinite((start, stop, step))):
            raise ValueError(f"{name}: {shown} contains a non-finite value")
        if step <= 0.0 or stop < start:
            raise ValueError(f"{name}: range {shown} must have START <= STOP and STEP > 0")
        count = np.floor((stop - start) / step + 1e-9) + 1
        limits.check_count(name, count, max_values, "values", f" ({shown}); use a coarser "
                           "step")
        values = start + step * np.arange(int(count))
    else:
        items = [p for p in body.split(",") if p.strip() != ""]
        limits.check_count(name, len(items), max_values, "values")
        values = np.array([number(p) for p in items])
    if values.size == 0:
        raise ValueError(f"{name}: {shown} gives no values")
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{name}: {shown} contains a non-finite value")
    if unit is None and np.any(values != 0.0):
        raise ValueError(f"{name}: give a unit at the end, e.g. {excerpt(text)[1:-1]}mm "
                         f"({LENGTH_RULE})")
    return values * factor
