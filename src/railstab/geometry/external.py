"""External contact tables: DYTSI's RSGEO format and a generic CSV with named columns.

Users of other codes (GENSYS, VAMPIRE, SIMPACK, DYTSI) often have a wheel-rail contact table,
not the profiles. This module reads such a table and turns it into a railstab
:class:`~railstab.geometry.tables.ContactTable`, with the table's own normal loads, contact
ellipse and Kalker coefficients kept beside it (:attr:`ContactTable.extra`), so that the
contact element uses them in all three methods in place of railstab's own geometry.

Interpolation. The file's rows are fitted with a cubic spline per column (as DYTSI does) and
resampled onto a fine uniform grid symmetric about y = 0 (by default the file's own step), on
which the compiled kernels interpolate linearly. Between the file's rows the spline is smooth,
so the Taylor face's central difference does not depend on the grid once the resampling step
is well below its half-width (``tests/test_geometry_external.py`` checks it).

Generic CSV (:func:`read_table_csv`). Comment lines start with ``#``; a line ``# key = value``
sets ``rolling_radius`` [m] (needed with ``delta_r``) or ``wheel_load`` [N] (the static
wheel load the normal loads belong to). Then a header of column names (a unit in brackets
after a name, ``y [mm]``, ``gamma_left [deg]``, is converted to SI; a unit the quantity does
not take is refused; without a unit a value is SI), then one row per y (every row must have
one number per column). A file written by railstab itself (``railstab contact-table``, its
first line ``# railstab contact table, format 1``) is read as written. Each column is
either given per wheel (``NAME_left`` and ``NAME_right``, both functions of the wheelset's y)
or once (``NAME``): then it describes the LEFT wheel with y towards its flange, and the right
wheel reads it at -y (a symmetric wheelset, as in DYTSI), with the sign of ``yc`` turned.

=============  =====  ==========================================================
column         unit   meaning
=============  =====  ==========================================================
y              m      wheelset lateral displacement (increasing; required)
r              m      rolling radius (or ``delta_r`` = r_left - r_right with
                      ``# rolling_radius = r0``)
gamma          rad    contact angle relative to the wheelset axle (required)
yc             m      lateral contact position from the wheelset centre
                      (left ≈ +0.75, right ≈ -0.75; required)
roll           rad    wheelset roll (optional; else from the radii and zc:
                      ((r_l + zc_l) - (r_r + zc_r)) / (yc_l - yc_r))
zc             m      height of the contact point on the rail (optional, 0)
normal         N      normal load (optional)
a, b           m      semi-axes of the contact ellipse at that normal load
                      (optional, need ``normal``)
A, B           1/m    Hertz curvature sums (needed when a, b are not given)
c11, c22, c23  -      Kalker coefficients (optional; else from a/b)
=============  =====  ==========================================================

References
----------
DYTSI (D. Bigoni, Technical University of Denmark), ``src/GeneralModel/RSGEOTable.cpp`` and
``WheelSetComponent.cpp`` (the RSGEO columns and their use; LGPL-3.0), repository
``daniele-bigoni/dytsi`` at commit 8c3d6003bc24cbd91ce59ebab10af013dea99d8e.
Kalker, J. J. (1990), *Three-dimensional elastic bodies in rolling contact*, Kluwer
(Hertz curvature sums, creepage coefficients).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np

from .. import _checks, limits
from ..records import atomic_open
from .tables import (
    COL_A_LEFT,
    COL_A_RIGHT,
    COL_B_LEFT,
    COL_B_RIGHT,
    COL_DELTA_R,
    COL_GAMMA_LEFT,
    COL_GAMMA_RIGHT,
    COL_NPOINTS_LEFT,
    COL_NPOINTS_RIGHT,
    COL_R_LEFT,
    COL_R_RIGHT,
    COL_ROLL,
    COL_S_LEFT,
    COL_S_RIGHT,
    COL_U_LEFT,
    COL_U_RIGHT,
    COL_Y,
    COL_YC_LEFT,
    COL_YC_RIGHT,
    COL_Z,
    COL_ZC_LEFT,
    COL_ZC_RIGHT,
    FORMAT_LINE,
    N_COLUMNS,
    ContactTable,
    copy_primary_to_secondary,
)

#: the 13 columns of DYTSI's RSGEO.dat, in order (README of the DYTSI model data)
RSGEO_COLUMNS: tuple[str, ...] = (
    "y", "normal", "gamma", "a", "b", "yc", "r", "c11", "c22", "c23", "zc", "penetration",
    "yc_track",
)
#: quantities of the generic CSV (each as NAME, or NAME_left and NAME_right)
CSV_QUANTITIES: tuple[str, ...] = ("r", "delta_r", "gamma", "yc", "roll", "zc", "normal", "a",
                                   "b", "A", "B", "c11", "c22", "c23")
_FORMATS = ("rsgeo", "csv")


def read_rsgeo(path: str | Path, *, dy: float | None = None) -> ContactTable:
    """Read DYTSI's RSGEO contact table (13 whitespace-separated columns) as a ContactTable.

    The file describes the left wheel as a function of the wheelset's lateral displacement y
    (towards its flange for y > 0); the right wheel reads it at -y. Columns: y [m], normal
    force [N], contact angle to the axle [rad], ellipse semi-axes a, b [m], lateral contact
    position from the wheelset centre [m], rolling radius [m], c11, c22, c23 [-], vertical
    contact position on the rail [m], penetration [m], lateral position in track axes [m].
    The contact angle is taken as the angle in track axes and the wheelset roll of the table
    as 0, as DYTSI uses them: its wheelset roll and vertical position are degrees of freedom
    measured from the table's position (``WheelSetComponent::dynamic_aux``: the penetration
    changes with z and roll from zero), the normal forces act at the table's angle plus that
    roll, the spin creepage is from the table's angle, and its gyroscopic and roll-rate terms
    act on that roll's rate only — which stays near zero where the contact is stiff. Lines
    that do not start with a number (DYTSI's header lines) are skipped; a line that starts
    with a number must be 13 numbers (a cut row is an error, never skipped).

    Parameters
    ----------
    path : path
        The RSGEO.dat file.
    dy : float, optional
        Step of the resampled table [m]; default the file's own step.

    Raises
    ------
    ValueError
        Naming the file: a malformed row (its line), fewer than 4 rows of 13 numbers, y not
        increasing.
    """
    path = Path(path)
    rows = []
    for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace")
                                  .splitlines(), 1):
        parts = line.split()
        if not parts or not _is_number(parts[0]):
            continue  # a header line (DYTSI's quoted column names) or a blank line
        if len(parts) != len(RSGEO_COLUMNS):
            raise ValueError(f"{path}: line {number}: expected {len(RSGEO_COLUMNS)} numbers, "
                             f"got {len(parts)} values (a cut or malformed row; every row "
                             "counts)")
        rows.append(_row_numbers(path, number, parts))
    raw = np.array(rows)
    columns = {name: raw[:, k] for k, name in enumerate(RSGEO_COLUMNS)}
    meta = {"kind": "external", "format": "rsgeo", "file": str(path),
            "note": "DYTSI RSGEO table; contact angle in track axes, roll 0 (as DYTSI uses "
                    "them)"}
    one = {k: columns[k] for k in ("r", "gamma", "yc", "zc", "normal", "a", "b", "c11", "c22",
                                   "c23")}
    one["roll"] = np.zeros(columns["y"].size)
    return build_external_table(columns["y"], one, {}, dy=dy, meta=meta, where=str(path))


def read_table_csv(path: str | Path, *, dy: float | None = None,
                   rolling_radius: float | None = None) -> ContactTable:
    """Read a generic CSV contact table (the columns in the module docstring) as a ContactTable.

    Parameters
    ----------
    path : path
        The CSV file.
    dy : float, optional
        Step of the resampled table [m]; default the file's own step.
    rolling_radius : float, optional
        r0 [m] for a file that gives ``delta_r`` (overrides ``# rolling_radius =``).

    Raises
    ------
    ValueError
        Naming the file and the column: unknown or missing columns, a non-numeric value.
    """
    path = Path(path)
    lines = path.read_text(encoding="utf-8").splitlines()
    if lines and lines[0].strip() == FORMAT_LINE:
        return _own_table(path, dy)
    settings: dict[str, float] = {}
    k = 0
    while k < len(lines) and (not lines[k].strip() or lines[k].lstrip().startswith("#")):
        text = lines[k].lstrip()[1:].strip()
        if "=" in text:
            key, value = (t.strip() for t in text.split("=", 1))
            if key in ("rolling_radius", "wheel_load"):
                try:
                    settings[key] = float(value)
                except ValueError:
                    raise ValueError(f"{path}: line {k + 1}: {key} must be a number, got "
                                     f"{value!r}") from None
        k += 1
    if k >= len(lines):
        raise ValueError(f"{path}: no header line with the column names")
    header = lines[k].split(",")
    names = [c.split("[")[0].strip() for c in header]
    scales = [_unit_scale(path, k + 1, name, cell)
              for name, cell in zip(names, header, strict=True)]
    allowed = {"y"} | set(CSV_QUANTITIES) | {f"{q}_{s}" for q in CSV_QUANTITIES
                                             for s in ("left", "right")}
    for name in names:
        if name not in allowed:
            raise ValueError(f"{path}: unknown column {name!r} (allowed: y, "
                             f"{', '.join(CSV_QUANTITIES)}, each alone or as NAME_left, "
                             "NAME_right)")
    if len(set(names)) != len(names):
        raise ValueError(f"{path}: a column is named twice")
    if "y" not in names:
        raise ValueError(f"{path}: missing column 'y'")
    raw = _read_rows(path, lines, k + 1, len(names))
    cols = {name: raw[:, i] * scales[i] for i, name in enumerate(names)}
    one = {n: c for n, c in cols.items() if n in CSV_QUANTITIES}
    two = {n: c for n, c in cols.items() if n.endswith(("_left", "_right"))}
    r0 = rolling_radius if rolling_radius is not None else settings.get("rolling_radius")
    meta: dict[str, Any] = {"kind": "external", "format": "csv", "file": str(path)}
    if "wheel_load" in settings:
        meta["wheel_load"] = settings["wheel_load"]
    return build_external_table(cols["y"], one, two, dy=dy, meta=meta, where=str(path),
                                rolling_radius=r0)


#: the units a CSV header may declare in brackets, per quantity: factor to SI
_LENGTH = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "µm": 1e-6}
_UNITS: dict[str, dict[str, float]] = {
    **{q: _LENGTH for q in ("y", "r", "delta_r", "yc", "zc", "a", "b")},
    **{q: {"rad": 1.0, "deg": math.pi / 180.0, "°": math.pi / 180.0, "mrad": 1e-3}
       for q in ("gamma", "roll")},
    "normal": {"N": 1.0, "kN": 1e3, "MN": 1e6},
    **{q: {"1/m": 1.0, "1/mm": 1e3, "m^-1": 1.0, "m-1": 1.0} for q in ("A", "B")},
    **{q: {"-": 1.0, "": 1.0, "1": 1.0} for q in ("c11", "c22", "c23")},
}


def _unit_scale(path: Path, line: int, name: str, cell: str) -> float:
    """The factor to SI of the unit a header cell declares (``y [mm]``: 1e-3); 1 without a
    unit. A unit the quantity does not take is refused (it would be read as SI)."""
    if "[" not in cell:
        return 1.0
    unit = cell.split("[", 1)[1].split("]", 1)[0].strip()
    base = name.rsplit("_", 1)[0] if name.endswith(("_left", "_right")) else name
    known = _UNITS.get(base)
    if known is None:
        return 1.0  # an unknown column: refused by name below
    if unit not in known:
        shown = ", ".join(u for u in known if u) or "-"
        raise ValueError(f"{path}: line {line}: column {name!r}: unit {unit!r} is not one of "
                         f"{shown}")
    return known[unit]


def _read_rows(path: Path, lines: list[str], start: int, width: int) -> np.ndarray:
    """The data rows of a CSV table (after its header), each ``width`` numbers: a row that is
    not is refused with its line number; a table without rows too."""
    rows = []
    for number, line in enumerate(lines[start:], start + 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        cells = line.split(",")
        if len(cells) != width:
            raise ValueError(f"{path}: line {number}: expected {width} values (one per column "
                             f"of the header), got {len(cells)}")
        rows.append(_row_numbers(path, number, cells))
    if not rows:
        raise ValueError(f"{path}: a header and no data rows")
    return np.array(rows, dtype=np.float64)


def _row_numbers(path: Any, number: int, cells: list[str]) -> list[float]:
    """The numbers of one table row; a cell that is not one is refused with its file and line."""
    try:
        return [float(c) for c in cells]
    except ValueError:
        bad = next(c for c in cells if not _is_number(c))
        raise ValueError(f"{path}: line {number}: not a number: "
                         f"{_checks.excerpt(bad.strip())}") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _own_table(path: Path, dy: float | None) -> ContactTable:
    """A table written by railstab (``railstab contact-table``, :meth:`ContactTable.to_csv`):
    read as written; what railstab writes it reads back."""
    table = ContactTable.from_csv(path)
    if dy is not None and abs(dy - table.dy) > 1e-9 * table.dy:
        raise ValueError(f"{path}: a railstab contact table (step {table.dy:.6g} m) is used at "
                         f"its own step; a resampling step of {dy:.6g} m does not apply "
                         "(make the table at that step: railstab contact-table --step)")
    meta = dict(table.meta)
    meta.update({"kind": "external", "format": "railstab", "file": str(path),
                 "profiles_kind": table.meta.get("kind")})
    return dataclasses.replace(table, meta=meta)


def read_external_table(path: str | Path, table_format: str, *, dy: float | None = None
                        ) -> ContactTable:
    """Read an external table in ``table_format`` (``rsgeo`` or ``csv``)."""
    _checks.one_of("table_format", table_format, _FORMATS)
    if table_format == "rsgeo":
        return read_rsgeo(path, dy=dy)
    return read_table_csv(path, dy=dy)


def _spline(y: np.ndarray, values: np.ndarray):
    from scipy.interpolate import CubicSpline

    return CubicSpline(y, values, bc_type="not-a-knot", extrapolate=False)


def build_external_table(y: np.ndarray, one: dict[str, np.ndarray],
                         two: dict[str, np.ndarray], *, dy: float | None = None,
                         meta: dict[str, Any] | None = None, where: str = "table",
                         rolling_radius: float | None = None) -> ContactTable:
    """A ContactTable from columns of an external table (see the module docstring).

    ``one``: quantities given once (the left wheel at y, the right one at -y); ``two``:
    quantities given per wheel (``NAME_left``, ``NAME_right``). Every column is fitted with a
    cubic spline and resampled on a grid of step ``dy`` [m] (default the file's own mean step)
    over ±Y, Y the largest half-width both y and -y cover.
    """
    y = np.asarray(y, dtype=float)
    steps = np.diff(y)
    if y.size < 4 or not np.all(steps > 0.0):
        raise ValueError(f"{where}: column y must increase, with at least 4 rows")
    half = min(-float(y[0]), float(y[-1]))
    if half <= 0.0:
        raise ValueError(f"{where}: column y must cover both sides of y = 0, got "
                         f"[{y[0]:.6g}, {y[-1]:.6g}] m")
    step = float(np.mean(steps)) if dy is None else _checks.positive("dy", dy)
    limits.check_count("table_resample_step", 2.0 * half / step + 1.0, limits.MAX_TABLE_ROWS,
                       f"rows (a step of {step:.3g} m over ±{half:.3g} m)",
                       " of a contact table; use a larger step")
    k = int(math.floor(half / step * (1.0 + 1e-9)))
    if k < 2:
        raise ValueError(f"{where}: the step {step:.6g} m is too large for ±{half:.6g} m")
    grid = step * np.arange(-k, k + 1, dtype=np.float64)
    # the grid's ends may overshoot the file's rows by rounding (k step > half by 1e-16 m):
    # the spline is read at the row itself there (it does not extrapolate)
    at = np.clip(grid, -half, half)

    def side(name: str, s: str, required: bool = True) -> np.ndarray | None:
        """Quantity ``name`` of wheel ``s`` on the grid (mirrored from the one-wheel form)."""
        if f"{name}_{s}" in two:
            return _spline(y, two[f"{name}_{s}"])(at)
        if name in one:
            values = _spline(y, one[name])(at if s == "left" else -at)
            return -values if (s == "right" and name == "yc") else values
        if required:
            raise ValueError(f"{where}: missing column {name!r} (or {name}_left, "
                             f"{name}_right)")
        return None

    for name, col in list(one.items()) + list(two.items()):
        if not np.all(np.isfinite(col)):
            raise ValueError(f"{where}: column {name!r} is not finite")
    out = np.zeros((grid.size, N_COLUMNS))
    out[:, COL_Y] = grid
    extra: dict[str, np.ndarray] = {}
    values: dict[str, dict[str, np.ndarray | None]] = {}
    for s in ("left", "right"):
        v: dict[str, np.ndarray | None] = {}
        r = side("r", s, required=False)
        if r is None:
            delta = side("delta_r", "left", required=False)
            if delta is None:
                raise ValueError(f"{where}: missing column 'r' (or delta_r)")
            if rolling_radius is None:
                raise ValueError(f"{where}: delta_r needs the rolling radius "
                                 "(# rolling_radius = r0)")
            r0 = _checks.positive("rolling_radius", rolling_radius)
            r = r0 + 0.5 * delta if s == "left" else r0 - 0.5 * delta
        v["r"] = r
        for name in ("gamma", "yc"):
            v[name] = side(name, s)
        for name in ("zc", "roll", "normal", "a", "b", "A", "B", "c11", "c22", "c23"):
            v[name] = side(name, s, required=False)
        values[s] = v
    left, right = values["left"], values["right"]
    zl = left["zc"] if left["zc"] is not None else np.zeros(grid.size)
    zr = right["zc"] if right["zc"] is not None else np.zeros(grid.size)
    if left["roll"] is not None:
        roll = left["roll"]
    else:
        # rigid geometry: the wheel's contact point lies r below the axle at yc; both on the
        # rails at heights zc -> z + yc_l φ - r_l = zc_l, z + yc_r φ - r_r = zc_r
        roll = ((left["r"] + zl) - (right["r"] + zr)) / (left["yc"] - right["yc"])
    out[:, COL_R_LEFT], out[:, COL_R_RIGHT] = left["r"], right["r"]
    out[:, COL_DELTA_R] = left["r"] - right["r"]
    out[:, COL_ROLL] = roll
    out[:, COL_GAMMA_LEFT] = left["gamma"] + roll
    out[:, COL_GAMMA_RIGHT] = right["gamma"] - roll
    out[:, COL_YC_LEFT], out[:, COL_YC_RIGHT] = left["yc"], right["yc"]
    out[:, COL_ZC_LEFT], out[:, COL_ZC_RIGHT] = zl, zr
    z = zl + left["r"] - left["yc"] * roll
    centre = k  # the row of y = 0
    out[:, COL_Z] = z - z[centre]
    out[:, COL_NPOINTS_LEFT] = out[:, COL_NPOINTS_RIGHT] = 1.0
    # positions relative to the centred contact point (the files carry no profile coordinate)
    out[:, COL_S_LEFT] = left["yc"] - left["yc"][centre]
    out[:, COL_S_RIGHT] = -(right["yc"] - right["yc"][centre])
    out[:, COL_U_LEFT] = (left["yc"] + grid) - left["yc"][centre]
    out[:, COL_U_RIGHT] = -((right["yc"] + grid) - right["yc"][centre])
    have_axes = left["a"] is not None or right["a"] is not None
    for s, (ca, cb) in (("left", (COL_A_LEFT, COL_B_LEFT)), ("right", (COL_A_RIGHT, COL_B_RIGHT))):
        v = values[s]
        if v["normal"] is not None:
            extra[f"normal_{s}"] = v["normal"]
        if v["a"] is not None or v["b"] is not None:
            if v["a"] is None or v["b"] is None or v["normal"] is None:
                raise ValueError(f"{where}: columns a, b go together and need 'normal' (the "
                                 "load they were computed at)")
            extra[f"semi_a_{s}"], extra[f"semi_b_{s}"] = v["a"], v["b"]
        elif v["A"] is not None and v["B"] is not None:
            out[:, ca], out[:, cb] = v["A"], v["B"]
        else:
            raise ValueError(f"{where}: give the ellipse semi-axes a, b (with normal) or the "
                             "curvature sums A, B")
        if have_axes and v["A"] is not None and v["B"] is not None:
            out[:, ca], out[:, cb] = v["A"], v["B"]
        if any(v[c] is not None for c in ("c11", "c22", "c23")):
            if any(v[c] is None for c in ("c11", "c22", "c23")):
                raise ValueError(f"{where}: columns c11, c22, c23 go together")
            for c in ("c11", "c22", "c23"):
                extra[f"{c}_{s}"] = v[c]
    _check_signs(where, grid, values, step, dy is not None)
    copy_primary_to_secondary(out)
    info = dict(meta or {})
    info.update({"dy_file": float(np.mean(steps)), "resampled": "cubic spline",
                 "y_file": [float(y[0]), float(y[-1])]})
    if have_axes:
        info["curvatures"] = ("the table's own ellipse semi-axes are used; the curvature "
                              "columns a_*, b_* are 0 where not given")
    return ContactTable(y_min=float(grid[0]), dy=step, data=out, meta=info, extra=extra)


def _check_signs(where: str, grid: np.ndarray, values: dict[str, dict[str, Any]], step: float,
                 resampled: bool) -> None:
    """Refuse a resampled quantity that must be positive and is not (a radius, a semi-axis, a
    curvature sum, a normal load): the cubic spline rings near a jump of the file's rows and
    would hand a negative curvature to the contact (``B must be > 0``, with no column)."""
    for s, v in values.items():
        for name in ("r", "a", "b", "A", "B", "normal"):
            col = v.get(name)
            if col is None:
                continue
            bad = np.flatnonzero(~(col > 0.0)) if name != "normal" else \
                np.flatnonzero(~(col >= 0.0))
            if bad.size:
                i = int(bad[0])
                hint = (f"; the cubic spline resampled at {step:.3g} m rings near a jump of the "
                        "file's rows: use a coarser resampling step, or the file's own"
                        if resampled else "")
                raise ValueError(f"{where}: column {name!r} ({s} wheel) is {col[i]:.6g} at "
                                 f"y = {grid[i] * 1e3:.4g} mm; it must be "
                                 f"{'>= 0' if name == 'normal' else '> 0'}{hint}")


def write_table_csv(table: ContactTable, path: str | Path) -> Path:
    """Write a ContactTable as a generic CSV, every quantity per wheel (``NAME_left``,
    ``NAME_right``): y, r, gamma (to the axle), yc, zc, roll, A, B, and the extra columns
    (normal, a, b, c11, c22, c23) where the table has them. Returns the path written."""
    path = Path(path)
    d = table.data
    roll = d[:, COL_ROLL]
    cols: dict[str, np.ndarray] = {"y": d[:, COL_Y]}
    for s, (ir, ig, iyc, izc, ia, ib) in (
            ("left", (COL_R_LEFT, COL_GAMMA_LEFT, COL_YC_LEFT, COL_ZC_LEFT, COL_A_LEFT,
                      COL_B_LEFT)),
            ("right", (COL_R_RIGHT, COL_GAMMA_RIGHT, COL_YC_RIGHT, COL_ZC_RIGHT, COL_A_RIGHT,
                       COL_B_RIGHT))):
        cols[f"r_{s}"] = d[:, ir]
        cols[f"gamma_{s}"] = d[:, ig] - roll if s == "left" else d[:, ig] + roll
        cols[f"yc_{s}"] = d[:, iyc]
        cols[f"zc_{s}"] = d[:, izc]
        if np.any(d[:, ia] > 0.0):
            cols[f"A_{s}"] = d[:, ia]
            cols[f"B_{s}"] = d[:, ib]
    cols["roll_left"] = roll
    names = {"normal": "normal", "semi_a": "a", "semi_b": "b", "c11": "c11", "c22": "c22",
             "c23": "c23"}
    for key, values in table.extra.items():
        base, s = key.rsplit("_", 1)
        cols[f"{names[base]}_{s}"] = values
    header = ",".join(cols)
    lines = ["# railstab generic contact table (railstab.geometry.external)"]
    if table.meta.get("wheel_load"):
        lines.append(f"# wheel_load = {float(table.meta['wheel_load']):.17g}")
    with atomic_open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n" + header + "\n")
        np.savetxt(fh, np.column_stack(list(cols.values())), delimiter=",", fmt="%.17g")
    return path
