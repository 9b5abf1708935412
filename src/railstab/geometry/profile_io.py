"""Profile files and built-in profile names -> :class:`~railstab.geometry.profiles.Profile`.

Readers, each with its conventions handled explicitly and recorded in ``Profile.source``:

- SIMPACK ``.prw`` (wheel) / ``.prr`` (rail): the ``spline`` block's ``shift.y/z``, ``rotate``,
  ``mirror.y/z`` and ``units.len.f`` are applied in SIMPACK's order (shift, rotate, mirror,
  units); ``inversion`` (order of the points) is superseded by ordering the points by
  increasing lateral coordinate. After that, a wheel has y = S (positive away from the
  flange) and z = F (positive towards the flange tip, i.e. downwards in track position); a rail
  has y positive to the field side and z downwards (so h = -z). ``approx.smooth`` is not applied.
- two-column ASCII (default mm; ``#``, ``!`` or ``%`` comments; whitespace, comma or
  semicolon separated): the signs and the origin are given, or detected (see
  :func:`read_ascii`). A line with a third column is refused (it would have no meaning).

A profile file larger than :data:`railstab.limits.MAX_TEXT_FILE_BYTES` is refused unread.

Wheel origin: ``"taping-line"`` (S = y) or ``"flange-back"`` (S = y - 70 mm, for data measured
from the flange back); ``None`` detects it: a profile whose flange lies at y > 0 and whose
points all have y >= -1 mm is taken as measured from the flange back.

Rail cant: a file may already contain the rail inclination (the Manchester benchmark rail is
canted 1:40, the EN 15302 rail A 1:20); pass it as ``inclination`` [rad] so that the track
setup rotates the rail only by the remainder.

References
----------
SIMPACK Rail, *Profile file format (.prw/.prr)*, Dassault Systèmes; Iwnicki, S. (1998), The
Manchester benchmarks for rail vehicle simulation, Veh. Syst. Dyn. 30 (profile files as
distributed with Vollebregt's CONTACT); EN 15302:2021 and UIC 519 (wheel A / rail A data).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from .. import _checks, limits
from ..units import LENGTH_UNITS
from .profiles import Profile, rail_60e1, s1002
from .simple_profiles import conical_wheel, simple_rail

#: distance of the taping line from the flange back [m] (EN 13715, UIC 510-2)
TAPING_LINE_FROM_FLANGE_BACK = 0.070
_SIMPACK_KEYS = ("shift.y", "shift.z", "rotate", "mirror.y", "mirror.z", "inversion",
                 "units.len.f", "units.ang.f", "approx.smooth", "type")


def _read_simpack(path: Path) -> tuple[dict[str, float], np.ndarray]:
    """Header values and the raw (y, z) points of a SIMPACK profile file."""
    text = path.read_text(encoding="utf-8", errors="replace").splitlines()
    keys: dict[str, float] = {}
    rows: list[list[float]] = []
    inside = False
    block = ""
    for lineno, raw in enumerate(text, start=1):
        line = raw.split("!", 1)[0].strip()
        if not line:
            continue
        low = line.lower()
        if low.endswith(".begin") and not low.startswith("point."):
            block = low[: -len(".begin")]
            continue
        if low.startswith("point.begin"):
            inside = True
            continue
        if low.startswith("point.end"):
            inside = False
            continue
        if inside:
            rows.append(_simpack_point(path, lineno, raw, line))
            continue
        m = re.match(r"^([A-Za-z.]+)\s*=\s*(.*)$", line)
        if m and m.group(1).lower() in _SIMPACK_KEYS:
            key = m.group(1).lower()
            if key == "type" and block != "header":
                continue  # the spline block's "type" is the original data file type
            keys[key] = _simpack_value(path, lineno, key, m.group(2).strip())
    if not rows:
        raise ValueError(f"{path}: no points between point.begin and point.end")
    weights = [r[2] for r in rows if len(r) == 3]
    if weights and keys.get("approx.smooth", 0.0) != 0.0 and len(set(weights)) > 1:
        raise ValueError(f"{path}: point weights (a third column) with approx.smooth = "
                         f"{keys['approx.smooth']:g}: railstab does not apply SIMPACK's "
                         "smoothing approximation, so the weights would be ignored; give "
                         "approx.smooth = 0 (the points as they are) or the smoothed points")
    return keys, np.array([r[:2] for r in rows], dtype=np.float64)


def _simpack_value(path: Path, lineno: int, key: str, text: str) -> float:
    """The number of a header line ``key = value``: all of it (``0,5`` is not 0), finite."""
    text = text.split("!", 1)[0].strip().strip("'\"")
    try:
        value = float(text)
    except ValueError:
        hint = " (a decimal comma? write 0.5)" if re.fullmatch(r"[-+]?\d+,\d+", text) else ""
        raise ValueError(f"{path}: line {lineno}: {key} must be a number, got "
                         f"{_checks.excerpt(text)}{hint}") from None
    if not math.isfinite(value):
        raise ValueError(f"{path}: line {lineno}: {key} must be finite, got {text}")
    return value


def _simpack_point(path: Path, lineno: int, raw: str, line: str) -> list[float]:
    """One point line ``y z [weight]`` (whitespace separated; SIMPACK's third column is the
    point's weight in its smoothing approximation): a decimal comma or a fourth column is
    refused, never read as other numbers."""
    parts = line.split()
    if any("," in p for p in parts):
        raise ValueError(f"{path}: line {lineno}: a comma in a point line "
                         f"{_checks.excerpt(raw.strip())}: SIMPACK separates the values by "
                         "spaces and writes decimal points (0.5, not 0,5)")
    if len(parts) not in (2, 3):
        raise ValueError(f"{path}: line {lineno}: expected y z (and an optional weight), got "
                         f"{len(parts)} values: {_checks.excerpt(raw.strip())}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"{path}: line {lineno}: cannot read a point from "
                         f"{_checks.excerpt(raw.strip())}") from None
    if len(values) == 3 and not values[2] > 0.0:
        raise ValueError(f"{path}: line {lineno}: a point weight must be > 0, got {parts[2]}")
    return values


def _simpack_points(path: Path, keys: dict[str, float], pts: np.ndarray) -> np.ndarray:
    """Apply shift, rotate, mirror, inversion and units (SIMPACK order); returns SI (y, z)."""
    y, z = pts[:, 0] + keys.get("shift.y", 0.0), pts[:, 1] + keys.get("shift.z", 0.0)
    ang = keys.get("rotate", 0.0) / keys.get("units.ang.f", 1.0)
    if ang:
        c, s = math.cos(ang), math.sin(ang)
        y, z = c * y - s * z, s * y + c * z
    if keys.get("mirror.y", 0.0):
        y = -y
    if keys.get("mirror.z", 0.0):
        z = -z
    factor = keys.get("units.len.f", 1.0)  # without it the points are in metres
    if factor <= 0.0:
        raise ValueError(f"{path}: units.len.f must be > 0, got {factor:g}")
    out = np.column_stack([y, z]) / factor
    # "inversion" only reverses the order of the points; railstab orders them by increasing
    # lateral coordinate whatever the flag says
    if out[-1, 0] < out[0, 0]:
        out = out[::-1]
    return out


def _wheel_origin(path: Path | str, s: np.ndarray, f: np.ndarray, origin: str | None
                  ) -> tuple[np.ndarray, str]:
    if origin is None:
        tip = s[int(np.argmax(f))]
        origin = "flange-back" if (tip > 0.0 and s.min() >= -1e-3) else "taping-line"
    _checks.one_of("origin", origin, ("taping-line", "flange-back"))
    if origin == "flange-back":
        return s - TAPING_LINE_FROM_FLANGE_BACK, origin
    return s, origin


def read_prw(path: str | Path, *, origin: str | None = None, name: str | None = None
             ) -> Profile:
    """Read a SIMPACK wheel profile (``.prw``).

    Parameters
    ----------
    path : str or Path
        The file.
    origin : {"taping-line", "flange-back"} or None
        Where the file's y = 0 is; ``None`` detects it (module docstring).
    name : str, optional
        Profile name (default: the file stem).

    Returns
    -------
    Profile
        kind ``"wheel"``, S and F in metres.
    """
    path = Path(path)
    keys, pts = _read_simpack(path)
    if keys.get("type", 1.0) != 1.0:
        raise ValueError(f"{path}: header type = {keys['type']:g} is not a wheel profile (1)")
    yz = _simpack_points(path, keys, pts)
    s, used = _wheel_origin(path, yz[:, 0], yz[:, 1], origin)
    src = (f"{path} (SIMPACK .prw: mirror.y={keys.get('mirror.y', 0):g}, "
           f"units.len.f={keys.get('units.len.f', 1):g}, origin={used})")
    return _make(path, "wheel", s, yz[:, 1], name=name or path.stem, source=src)


def read_prr(path: str | Path, *, inclination: float = 0.0, name: str | None = None,
             gauge_point: tuple[float, float] | None = None) -> Profile:
    """Read a SIMPACK rail profile (``.prr``): y to the field side, z downwards.

    Parameters
    ----------
    path : str or Path
        The file.
    inclination : float
        Cant already contained in the data [rad] (e.g. atan(1/40) for the Manchester rail).
    name : str, optional
        Profile name (default: the file stem).
    gauge_point : (float, float), optional
        Explicit gauge point (u, h) [m] in the profile's coordinates (u = y, h = -z).
    """
    path = Path(path)
    keys, pts = _read_simpack(path)
    if keys.get("type", 0.0) != 0.0:
        raise ValueError(f"{path}: header type = {keys['type']:g} is not a rail profile (0)")
    yz = _simpack_points(path, keys, pts)
    src = (f"{path} (SIMPACK .prr: mirror.y={keys.get('mirror.y', 0):g}, z down, "
           f"cant in data {inclination:.6g} rad)")
    return _make(path, "rail", yz[:, 0], -yz[:, 1], name=name or path.stem, source=src,
                 inclination=inclination, gauge_point=gauge_point)


def read_ascii(path: str | Path, kind: str, *, units: str = "mm", mirror: bool | None = None,
               height_sign: int | None = None, origin: str | None = None,
               inclination: float = 0.0, gauge_point_mm: tuple[float, float] | None = None,
               name: str | None = None) -> Profile:
    """Read a two-column (lateral, vertical) ASCII profile.

    Parameters
    ----------
    path : str or Path
        The file.
    kind : {"wheel", "rail"}
        What the file holds.
    units : str
        Length unit of the numbers (default ``"mm"``).
    mirror : bool or None
        Negate the lateral coordinate. ``None``: a wheel is mirrored when its flange lies at
        y > 0 and the data is not measured from the flange back; a rail is never mirrored (its
        gauge side must be at y < 0).
    height_sign : {+1, -1} or None
        Multiplier of the second column giving the internal height (wheel: F, positive
        towards the flange tip; rail: h, upwards). ``None`` detects it: for a wheel, the
        flange tip is the largest excursion and must be positive (e.g. EN 15302 wheel files
        with z = -F get -1); for a rail the head is below its top (z-down data get -1).
    origin : {"taping-line", "flange-back"} or None
        Wheels only, see the module docstring.
    inclination : float
        Rails only: cant already contained in the data [rad].
    gauge_point_mm : (float, float), optional
        Rails only: explicit gauge point in the file's coordinates (before sign changes) [units].
    name : str, optional
        Profile name (default: the file stem).
    """
    _checks.one_of("kind", kind, ("wheel", "rail"))
    path = Path(path)
    if units not in LENGTH_UNITS:
        raise ValueError(f"units must be one of {', '.join(LENGTH_UNITS)}; got {units!r}")
    factor = LENGTH_UNITS[units]
    rows = []
    for lineno, raw in enumerate(path.read_text(encoding="utf-8", errors="replace")
                                 .splitlines(), start=1):
        line = re.split(r"[#!%]", raw, maxsplit=1)[0].strip()
        if not line:
            continue
        parts = re.split(r"[\s,;]+", line)
        if len(parts) > 2:  # a third column has no meaning here: refuse, never drop it
            raise ValueError(f"{path}: line {lineno}: expected two columns (lateral, vertical), "
                             f"got {len(parts)}: {_checks.excerpt(raw.strip())}")
        try:
            rows.append([float(parts[0]), float(parts[1])])
        except (ValueError, IndexError):
            raise ValueError(f"{path}: line {lineno}: expected two numbers, got "
                             f"{_checks.excerpt(raw.strip())}") from None
    if not rows:
        raise ValueError(f"{path}: no points")
    pts = np.array(rows) * factor
    lat, vert = pts[:, 0], pts[:, 1]
    notes = [f"ASCII {units}"]
    if height_sign is None:
        if kind == "wheel":
            height_sign = 1 if vert.max() >= -vert.min() else -1
        else:
            height_sign = 1 if -vert.min() >= vert.max() else -1
    if height_sign not in (1, -1):
        raise ValueError(f"height_sign must be +1 or -1, got {height_sign!r}")
    hgt = height_sign * vert
    notes.append(f"height = {'+' if height_sign > 0 else '-'}column 2")
    gp = None
    if kind == "wheel":
        tip = lat[int(np.argmax(hgt))]
        from_back = origin == "flange-back" or (origin is None and tip > 0 and lat.min() >= -1e-3)
        if mirror is None:
            mirror = bool(tip > 0 and not from_back)
        if mirror:
            lat = -lat
        lat, used = _wheel_origin(path, lat, hgt, "flange-back" if from_back else "taping-line")
        notes.append(f"lateral = {'-' if mirror else '+'}column 1, origin {used}")
    else:
        if mirror:
            lat = -lat
        notes.append(f"lateral = {'-' if mirror else '+'}column 1, cant in data "
                     f"{inclination:.6g} rad")
        if gauge_point_mm is not None:
            gy, gz = (float(v) * factor for v in gauge_point_mm)
            gp = (-gy if mirror else gy, height_sign * gz)
    order = np.argsort(lat, kind="stable") if lat[-1] < lat[0] else slice(None)
    return _make(path, kind, lat[order], hgt[order], name=name or path.stem,
                 source=f"{path} ({'; '.join(notes)})", inclination=inclination,
                 gauge_point=gp)


def _make(path: Path, kind: str, lat: np.ndarray, hgt: np.ndarray, **kw) -> Profile:
    """Build a Profile; its ValueErrors are prefixed with the file name."""
    try:
        return Profile(kind, lat, hgt, **kw)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


#: built-in profile names (case-insensitive) and what they give
BUILTIN = {
    "s1002": "S1002 wheel (EN 13715, analytic)",
    "60e1": "60E1 rail head (EN 13674-1, analytic arcs), upright",
    "uic60": "alias of 60E1",
    "conical:<slope>": "conical wheel of the given slope with a 28 mm / 32.5 mm / 70° flange",
    "simple:<crown radius mm>": "simple rail head with that crown radius, R13 corners",
}


def load_profile(spec: str | Path | Profile, kind: str, *, rail_cant: float = 0.0,
                 origin: str | None = None) -> Profile:
    """A profile from a built-in name or a file.

    Parameters
    ----------
    spec : str, Path or Profile
        ``S1002``, ``60E1`` (alias ``UIC60``), ``conical:0.15``, ``simple:300``, or a file:
        ``.prw`` / ``.prr`` (SIMPACK) or anything else as two-column ASCII in mm.
    kind : {"wheel", "rail"}
        The expected kind.
    rail_cant : float
        For rail files: the cant already in the data [rad]; refused (``ValueError``) for a
        built-in rail or a wheel, where it would do nothing.
    origin : str or None
        For wheel files: see :func:`read_ascii`.
    """
    _checks.one_of("kind", kind, ("wheel", "rail"))
    rail_cant = _checks.finite("rail_cant", rail_cant)
    if rail_cant != 0.0 and not _is_rail_file(spec, kind):
        what = spec.name if isinstance(spec, Profile) else _checks.excerpt(str(spec))
        raise ValueError(f"rail_cant: {rail_cant:.6g} rad would do nothing on {kind} {what}: it "
                         "is the cant already contained in the data of a rail file; a built-in "
                         "rail is upright (the track's inclination cants it)")
    if isinstance(spec, Profile):
        prof = spec
    else:
        text = str(spec).strip()
        low = text.lower()
        if low == "s1002":
            prof = s1002()
        elif low in ("60e1", "uic60"):
            prof = rail_60e1()
        elif low.startswith("conical:"):
            slope = _checks.finite(f"{kind} {text!r}: slope", _number(text, kind))
            prof = conical_wheel(slope)
        elif low.startswith("simple:"):
            radius = _checks.positive(f"{kind} {text!r}: crown radius", _number(text, kind))
            prof = simple_rail(crown_radius=radius * 1e-3)
        else:
            path = Path(text)
            if not path.is_file():
                raise ValueError(f"{kind} {_checks.excerpt(text)}: neither a built-in profile "
                                 f"({', '.join(BUILTIN)}) nor an existing file")
            limits.check_count(str(path), path.stat().st_size, limits.MAX_TEXT_FILE_BYTES,
                               "bytes", " for a profile file")
            suffix = path.suffix.lower()
            if suffix == ".prw":
                prof = read_prw(path, origin=origin)
            elif suffix == ".prr":
                prof = read_prr(path, inclination=rail_cant)
            else:
                prof = read_ascii(path, kind, origin=origin, inclination=rail_cant)
    if prof.kind != kind:
        raise ValueError(f"{kind} {prof.name!r}: is a {prof.kind} profile")
    return prof


def _is_rail_file(spec: str | Path | Profile, kind: str) -> bool:
    """``spec`` names a rail file (not a built-in name nor a Profile): where a cant in the data
    means something."""
    if kind != "rail" or isinstance(spec, Profile):
        return False
    low = str(spec).strip().lower()
    return not (low in ("s1002", "60e1", "uic60") or low.startswith(("conical:", "simple:")))


def _number(text: str, kind: str) -> float:
    try:
        return float(text.split(":", 1)[1])
    except ValueError:
        raise ValueError(f"{kind} {text!r}: expected a number after ':'") from None
