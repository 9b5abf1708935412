"""Contact tables: the wheel-rail contact geometry of a wheelset as a function of its lateral
displacement y, on a fine uniform grid, for fast interpolation inside compiled kernels.

A :class:`ContactTable` is one plain 2-D float64 array ``data`` of shape ``(n, N_COLUMNS)``
(rows: y = y_min + i dy; columns: the ``COL_*`` indices of this module), all SI. The two
numba kernels :func:`table_interp` (one column) and :func:`table_row` (all columns) interpolate
linearly and clamp at the ends; :meth:`ContactTable.at` is the Python-side equivalent, which
raises instead of clamping.

Conventions (track axes: x forward, y to the left, z up; the left wheel at +y)
    - ``y``: lateral displacement of the wheelset centre [m]; yaw is neglected.
    - ``r_*``: rolling radius of each wheel at its contact point [m]; ``delta_r = r_left -
      r_right`` [m] (positive for y > 0 on symmetric profiles).
    - ``gamma_*``: contact angle in track axes [rad]: the angle between the contact normal and
      the track's z axis, positive on each side when the normal force on the wheel has a lateral
      component towards the track centre (≈ +inclination on the tread at y = 0, increasing
      towards the flange). It includes the wheelset roll: the angle relative to the axle is
      ``gamma_left - roll`` on the left and ``gamma_right + roll`` on the right.
    - ``roll``: wheelset roll angle [rad], right-hand rotation about x (positive lifts the left
      wheel). ``z``: vertical displacement of the wheelset centre from its position at y = 0 [m].
    - ``yc_*``, ``zc_*``: the contact point in track axes; yc relative to the wheelset centre
      (left ≈ +0.75 m, right ≈ -0.75 m) and zc relative to the top of rail [m].
    - ``a_*``, ``b_*``: Hertz curvature sums A = ½(1/R_wx + 1/R_rx) (rolling direction) and
      B = ½(1/R_wy + 1/R_ry) (lateral) [1/m]; convex curvature positive. Where the computed
      value is below ``meta["min_curvature"]`` (conformal contact: no Hertz ellipse) it is
      clamped to that floor and the number of clamped rows is recorded in ``meta``.
    - ``npoints_*``: number of contact points (1, or 2 for two-point contact within the
      separation tolerance ``meta["separation_tol"]``).
    - ``s_*``: contact position on the wheel profile, S from the taping line, negative towards
      the flange [m]; ``u_*``: contact position on the rail from its gauge point, positive
      towards the field side [m].
    - ``*2_*``: the second contact point where ``npoints = 2``; a copy of the first elsewhere,
      so that the columns interpolate without jumps to NaN.

References
----------
EN 15302:2021, *Railway applications - Method for determining the equivalent conicity*.
UIC 519 (2004), *Method for determining the equivalent conicity*.
Kalker, J. J. (1990), *Three-dimensional elastic bodies in rolling contact*, Kluwer, App. E
(Hertz curvature sums A, B).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

from .. import _checks, limits
from ..records import atomic_open

#: column names of :attr:`ContactTable.data`, in order
COLUMNS: tuple[str, ...] = (
    "y",
    "r_left", "r_right",
    "gamma_left", "gamma_right",
    "roll", "z",
    "yc_left", "yc_right",
    "zc_left", "zc_right",
    "a_left", "b_left", "a_right", "b_right",
    "npoints_left", "npoints_right",
    "s_left", "s_right",
    "u_left", "u_right",
    "delta_r",
    "r2_left", "r2_right",
    "gamma2_left", "gamma2_right",
    "yc2_left", "yc2_right",
    "a2_left", "b2_left", "a2_right", "b2_right",
)
#: unit of each column (for CSV headers and plots)
UNITS: dict[str, str] = {
    name: ("rad" if name.startswith(("gamma", "roll")) else
           "1/m" if name[0] in "ab" else
           "-" if name.startswith("npoints") else "m")
    for name in COLUMNS
}
N_COLUMNS = len(COLUMNS)

COL_Y = 0
COL_R_LEFT, COL_R_RIGHT = 1, 2
COL_GAMMA_LEFT, COL_GAMMA_RIGHT = 3, 4
COL_ROLL, COL_Z = 5, 6
COL_YC_LEFT, COL_YC_RIGHT = 7, 8
COL_ZC_LEFT, COL_ZC_RIGHT = 9, 10
COL_A_LEFT, COL_B_LEFT, COL_A_RIGHT, COL_B_RIGHT = 11, 12, 13, 14
COL_NPOINTS_LEFT, COL_NPOINTS_RIGHT = 15, 16
COL_S_LEFT, COL_S_RIGHT = 17, 18
COL_U_LEFT, COL_U_RIGHT = 19, 20
COL_DELTA_R = 21
COL_R2_LEFT, COL_R2_RIGHT = 22, 23
COL_GAMMA2_LEFT, COL_GAMMA2_RIGHT = 24, 25
COL_YC2_LEFT, COL_YC2_RIGHT = 26, 27
COL_A2_LEFT, COL_B2_LEFT, COL_A2_RIGHT, COL_B2_RIGHT = 28, 29, 30, 31
assert COLUMNS.index("b2_right") == COL_B2_RIGHT == N_COLUMNS - 1

FORMAT_LINE = "# railstab contact table, format 1"

#: optional per-row data an external contact table may carry beside the geometry
#: (:attr:`ContactTable.extra`): the table's own normal load of each wheel [N], the semi-axes
#: of its contact ellipse [m] (at that normal load) and its Kalker coefficients [-]
EXTRA_COLUMNS: tuple[str, ...] = (
    "normal_left", "normal_right",
    "semi_a_left", "semi_b_left", "semi_a_right", "semi_b_right",
    "c11_left", "c22_left", "c23_left", "c11_right", "c22_right", "c23_right",
)
#: unit of each extra column
EXTRA_UNITS: dict[str, str] = {
    name: ("N" if name.startswith("normal") else "m" if name.startswith("semi") else "-")
    for name in EXTRA_COLUMNS
}


@njit(cache=True)
def table_interp(data, y_min, dy, y, col):
    """Linear interpolation of column ``col`` of a contact table at ``y`` [m]; clamps at the ends.

    Parameters
    ----------
    data : ndarray, shape (n, N_COLUMNS)
        :attr:`ContactTable.data` (SI).
    y_min, dy : float
        First abscissa and step of the table [m].
    y : float
        Wheelset lateral displacement [m]; outside the table the end row is returned.
    col : int
        Column index (``COL_*``).

    Returns
    -------
    float
        The interpolated value, in the unit of the column.
    """
    n = data.shape[0]
    t = (y - y_min) / dy
    if not t > 0.0:  # also catches NaN
        return data[0, col]
    if t >= n - 1:
        return data[n - 1, col]
    i = int(t)
    w = t - i
    return data[i, col] + w * (data[i + 1, col] - data[i, col])


@njit(cache=True)
def table_row(data, y_min, dy, y, out):
    """All columns of a contact table at ``y`` [m] into ``out`` (length N_COLUMNS); clamps."""
    n = data.shape[0]
    t = (y - y_min) / dy
    if not t > 0.0:
        i, w = 0, 0.0
    elif t >= n - 1:
        i, w = n - 2, 1.0
    else:
        i = int(t)
        w = t - i
    for k in range(data.shape[1]):
        out[k] = data[i, k] + w * (data[i + 1, k] - data[i, k])


def lateral_grid(y_max: float, dy: float) -> np.ndarray:
    """Uniform grid -y_max ... y_max of step dy (y_max/dy must be an integer to 1e-6)."""
    y_max = _checks.positive("y_max", y_max)
    dy = _checks.positive("dy", dy)
    half = y_max / dy
    limits.check_count("dy", 2.0 * half + 1.0, limits.MAX_TABLE_ROWS,
                       f"rows (a step of {dy:.3g} m over +-{y_max:.3g} m)",
                       " of a contact table; use a larger step")
    k = round(half)
    if k < 1 or abs(half - k) > 1e-6 * max(1.0, half):
        raise ValueError(f"y_max / dy must be a whole number >= 1, got y_max={y_max:.6g} m, "
                         f"dy={dy:.6g} m")
    return dy * np.arange(-k, k + 1, dtype=np.float64)


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Contact geometry of a wheelset on a uniform grid of its lateral displacement y.

    Attributes
    ----------
    y_min : float
        First abscissa [m] (normally ``-y_max``).
    dy : float
        Step [m].
    data : ndarray, shape (n, N_COLUMNS)
        One row per y, columns ``COL_*`` (see the module docstring), SI units.
    columns : tuple of str
        Column names (:data:`COLUMNS`).
    meta : dict
        How the table was made: profiles, gauge, inclination, flange_back, r0, smoothing, ...
        (JSON-serialisable).
    extra : dict of str to ndarray
        Optional per-row data of an external table (:data:`EXTRA_COLUMNS`, one value per row,
        SI): its own normal loads, ellipse semi-axes and Kalker coefficients, which the contact
        element then uses instead of computing them (:mod:`railstab.geometry.external`).
        Normal loads and semi-axes come in pairs of both wheels; the semi-axes need the normal
        loads they were computed at. :meth:`to_csv` does not write them
        (:func:`railstab.geometry.external.write_table_csv` does).

    Notes
    -----
    Do not modify ``data`` in place; copy it. The compiled interpolators are
    :func:`table_interp` and :func:`table_row`.
    """

    y_min: float
    dy: float
    data: np.ndarray
    columns: tuple[str, ...] = COLUMNS
    meta: dict[str, Any] = field(default_factory=dict)
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "y_min", _checks.finite("y_min", self.y_min))
        object.__setattr__(self, "dy", _checks.positive("dy", self.dy))
        data = np.ascontiguousarray(self.data, dtype=np.float64)
        if data.ndim != 2 or data.shape[1] != N_COLUMNS or data.shape[0] < 2:
            raise ValueError(f"data must have shape (n >= 2, {N_COLUMNS}), got {data.shape}")
        if tuple(self.columns) != COLUMNS:
            raise ValueError(f"columns must be {COLUMNS}, got {tuple(self.columns)}")
        bad = ~np.isfinite(data)
        if bad.any():
            i, k = (int(v[0]) for v in np.nonzero(bad))
            raise ValueError(f"data column {COLUMNS[k]!r} is not finite at row {i} "
                             f"(y = {self.y_min + i * self.dy:.6g} m)")
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "columns", COLUMNS)
        object.__setattr__(self, "meta", dict(self.meta))
        extra: dict[str, np.ndarray] = {}
        for name, values in dict(self.extra).items():
            _checks.one_of("extra column", name, EXTRA_COLUMNS)
            col = np.ascontiguousarray(values, dtype=np.float64)
            if col.shape != (data.shape[0],):
                raise ValueError(f"extra column {name!r} must have {data.shape[0]} values, got "
                                 f"shape {col.shape}")
            if not np.all(np.isfinite(col)):
                raise ValueError(f"extra column {name!r} is not finite")
            extra[name] = col
        for group in (("normal_left", "normal_right"),
                      ("semi_a_left", "semi_b_left", "semi_a_right", "semi_b_right")):
            given = [g in extra for g in group]
            if any(given) and not all(given):
                raise ValueError(f"extra columns {', '.join(group)} must be given together")
        if "semi_a_left" in extra and "normal_left" not in extra:
            raise ValueError("extra columns semi_a_*, semi_b_* need normal_left, normal_right "
                             "(the normal loads they were computed at)")
        for side in ("left", "right"):
            given = [f"{c}_{side}" in extra for c in ("c11", "c22", "c23")]
            if any(given) and not all(given):
                raise ValueError(f"extra columns c11_{side}, c22_{side}, c23_{side} must be "
                                 "given together")
        for name in ("normal_left", "normal_right", "semi_a_left", "semi_b_left",
                     "semi_a_right", "semi_b_right"):
            if name in extra and np.any(extra[name] <= 0.0):
                raise ValueError(f"extra column {name!r} must be > 0")
        object.__setattr__(self, "extra", extra)

    # ------------------------------------------------------------------ access
    @property
    def n(self) -> int:
        """Number of rows."""
        return int(self.data.shape[0])

    @property
    def y(self) -> np.ndarray:
        """Abscissae [m]."""
        return self.y_min + self.dy * np.arange(self.n)

    @property
    def y_max(self) -> float:
        """Last abscissa [m]."""
        return self.y_min + (self.n - 1) * self.dy

    def column(self, name: str) -> np.ndarray:
        """One column by name (a view) in its unit (:data:`UNITS`)."""
        _checks.one_of("column", name, COLUMNS)
        return self.data[:, COLUMNS.index(name)]

    def at(self, y: float | np.ndarray) -> dict[str, float | np.ndarray]:
        """All columns at ``y`` [m] by linear interpolation (Python side).

        Raises
        ------
        ValueError
            If any ``y`` lies outside [y_min, y_max].
        """
        ya = _checks.finite_array("y", y)
        tol = 1e-9 * self.dy
        outside = (ya < self.y_min - tol) | (ya > self.y_max + tol)
        if outside.any():
            bad = float(ya.ravel()[np.flatnonzero(outside.ravel())[0]])
            raise ValueError(f"y = {bad:.6g} m is outside the contact table "
                             f"[{self.y_min:.6g}, {self.y_max:.6g}] m")
        t = np.clip((ya - self.y_min) / self.dy, 0.0, self.n - 1)
        i = np.minimum(np.floor(t).astype(np.int64), self.n - 2)
        w = (t - i)[..., None]
        rows = self.data[i] * (1.0 - w) + self.data[i + 1] * w
        if np.ndim(y) == 0:
            return {name: float(rows[k]) for k, name in enumerate(COLUMNS)}
        return {name: rows[..., k] for k, name in enumerate(COLUMNS)}

    def jumps(self, side: str, threshold: float = 1.0e-3) -> np.ndarray:
        """Lateral displacements [m] where the contact point jumps on the wheel of ``side``.

        A jump is a pair of neighbouring rows whose contact positions on the wheel differ by
        more than ``threshold`` [m]; its y is the midpoint of the pair.
        """
        _checks.one_of("side", side, ("left", "right"))
        threshold = _checks.positive("threshold", threshold)
        s = self.column(f"s_{side}")
        k = np.flatnonzero(np.abs(np.diff(s)) > threshold)
        return self.y[k] + 0.5 * self.dy

    # -------------------------------------------------------------- smoothing
    def smoothed(self, width: float) -> ContactTable:
        """A copy whose columns are running means over a window of ``width`` [m].

        Every column except ``y`` and ``npoints_*`` is replaced by its centred moving average
        over ``width`` (rounded to an odd number of rows; the window shrinks at the ends). This
        spreads the jumps of the rigid contact over ``width``, as an elastic contact patch does
        across a two-point contact, and keeps the table's values within the range of the raw
        ones. ``width = 0`` returns the table unchanged; a width that would do nothing (less
        than the step) or flatten the table (wider than its half-width, where the window at
        y = 0 averages both flanges away: Δr → 0) is refused.
        """
        width = _checks.non_negative("smoothing width", width)
        if width == 0.0:
            return self
        if width < self.dy:
            raise ValueError(f"smoothing width: {width * 1e3:.6g} mm is less than the table's "
                             f"step {self.dy * 1e3:.6g} mm: it would change nothing")
        if width > self.y_max:
            raise ValueError(f"smoothing width: {width * 1e3:.6g} mm is wider than the table's "
                             f"half-width {self.y_max * 1e3:.6g} mm: the running mean would "
                             "flatten the table (Δr → 0); an elastic patch spreads a jump over a "
                             "few mm")
        half = int(round(0.5 * width / self.dy))
        data = self.data.copy()
        cs = np.vstack([np.zeros(N_COLUMNS), np.cumsum(self.data, axis=0)])
        idx = np.arange(self.n)
        lo = np.maximum(idx - half, 0)
        hi = np.minimum(idx + half + 1, self.n)
        mean = (cs[hi] - cs[lo]) / (hi - lo)[:, None]
        keep = {COL_Y, COL_NPOINTS_LEFT, COL_NPOINTS_RIGHT}
        for k in range(N_COLUMNS):
            if k not in keep:
                data[:, k] = mean[:, k]
        meta = dict(self.meta)
        meta["smoothing"] = float((2 * half + 1) * self.dy)
        extra = {}
        for name, col in self.extra.items():
            ce = np.concatenate([[0.0], np.cumsum(col)])
            extra[name] = (ce[hi] - ce[lo]) / (hi - lo)
        return ContactTable(y_min=self.y_min, dy=self.dy, data=data, meta=meta, extra=extra)

    # --------------------------------------------------------------------- I/O
    def to_csv(self, path: str | Path) -> Path:
        """Write the table as CSV: two comment lines (format, JSON meta), a header with units.

        Returns the path written.
        """
        path = Path(path)
        header = ",".join(f"{name} [{UNITS[name]}]" for name in COLUMNS)
        meta = json.dumps(self.meta, sort_keys=True, default=_json_default)
        with atomic_open(path, "w") as fh:  # a failed write leaves an old file as it was
            fh.write(f"{FORMAT_LINE}\n# meta = {meta}\n{header}\n")
            np.savetxt(fh, self.data, delimiter=",", fmt="%.17g")
        return path

    @classmethod
    def from_csv(cls, path: str | Path) -> ContactTable:
        """Read a table written by :meth:`to_csv`.

        Raises
        ------
        ValueError
            Naming the file when the header, the columns or the y grid are not as written by
            :meth:`to_csv` (uniform step, every column present).
        """
        path = Path(path)
        lines = path.read_text(encoding="utf-8").splitlines()
        meta: dict[str, Any] = {}
        k = 0
        while k < len(lines) and lines[k].startswith("#"):
            if lines[k].startswith("# meta ="):
                try:
                    meta = json.loads(lines[k][len("# meta ="):])
                except json.JSONDecodeError as exc:
                    raise ValueError(f"{path}: cannot read the meta line: {exc}") from None
            k += 1
        if k >= len(lines):
            raise ValueError(f"{path}: no header line with the column names")
        names = [c.split("[")[0].strip() for c in lines[k].split(",")]
        missing = [c for c in COLUMNS if c not in names]
        if missing:
            raise ValueError(f"{path}: missing column {missing[0]!r} in the header")
        body = [ln for ln in lines[k + 1:] if ln.strip()]
        if not body:  # (numpy would warn, then report a shape)
            raise ValueError(f"{path}: a header and no data rows")
        try:
            raw = np.loadtxt(body, delimiter=",", dtype=np.float64, ndmin=2)
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None
        if raw.shape[0] < 2 or raw.shape[1] != len(names):
            raise ValueError(f"{path}: expected >= 2 rows of {len(names)} values, "
                             f"got shape {raw.shape}")
        data = raw[:, [names.index(c) for c in COLUMNS]]
        y = data[:, COL_Y]
        steps = np.diff(y)
        dy = float(np.mean(steps))
        if dy <= 0.0 or np.max(np.abs(steps - dy)) > 1e-6 * dy:
            raise ValueError(f"{path}: column y must be uniform and increasing")
        return cls(y_min=float(y[0]), dy=dy, data=data, meta=meta)

    # ------------------------------------------------------------ constructors
    @classmethod
    def conical(cls, conicity: float, r0: float, contact_half_distance: float = 0.75,
                y_max: float = 0.02, dy: float = 5e-5, *, rail_radius: float = 0.3
                ) -> ContactTable:
        """Analytic table of a pure cone on knife-edge rails, to first order in y.

        The wheels are cones of slope ``conicity`` = tan δ without flange (a vehicle model adds
        the flange as a separate clearance element); the contact points stay at ±b =
        ±``contact_half_distance`` in track axes, so that

        - r_left = r0 + λ y, r_right = r0 - λ y (Δr = 2 λ y), λ = ``conicity``;
        - roll φ = λ y / b (from the radius difference across 2b), z = 0;
        - γ_left = δ + φ, γ_right = δ - φ (track axes), δ = atan λ;
        - yc_left = b - y, yc_right = -b - y; s_left = -y, s_right = +y;
        - A = cos δ / (2 r) (the wheel's normal curvature cos δ / r in the rolling direction,
          straight rail), B = 1 / (2 ``rail_radius``) (straight cone generator against a rail
          head of transverse radius ``rail_radius``, default 0.3 m, the crown of 60E1).

        Parameters
        ----------
        conicity : float
            Cone slope λ = tan δ [-], > 0.
        r0 : float
            Rolling radius at y = 0 [m].
        contact_half_distance : float
            b, half the distance between the contact points [m].
        y_max, dy : float
            Half-width and step of the table [m].
        rail_radius : float
            Transverse radius of the rail head for B [m].

        References
        ----------
        Wickens, A. H. (2003), *Fundamentals of rail vehicle dynamics*, ch. 2 (the conical
        wheelset, roll and gravitational stiffness on knife-edge rails);
        Klingel, W. (1883), Über den Lauf der Eisenbahnwagen auf gerader Bahn, Organ für die
        Fortschritte des Eisenbahnwesens 38.
        """
        lam = _checks.positive("conicity", conicity)
        r0 = _checks.positive("r0", r0)
        b = _checks.positive("contact_half_distance", contact_half_distance)
        rail_radius = _checks.positive("rail_radius", rail_radius)
        y = lateral_grid(y_max, dy)
        if lam * float(y[-1]) >= 0.5 * r0:
            raise ValueError(f"conicity * y_max must be < r0/2, got {lam * y[-1]:.6g} m")
        delta = math.atan(lam)
        roll = lam * y / b
        data = np.zeros((y.size, N_COLUMNS))
        data[:, COL_Y] = y
        data[:, COL_R_LEFT] = r0 + lam * y
        data[:, COL_R_RIGHT] = r0 - lam * y
        data[:, COL_GAMMA_LEFT] = delta + roll
        data[:, COL_GAMMA_RIGHT] = delta - roll
        data[:, COL_ROLL] = roll
        data[:, COL_YC_LEFT] = b - y
        data[:, COL_YC_RIGHT] = -b - y
        data[:, COL_A_LEFT] = math.cos(delta) / (2.0 * data[:, COL_R_LEFT])
        data[:, COL_A_RIGHT] = math.cos(delta) / (2.0 * data[:, COL_R_RIGHT])
        data[:, COL_B_LEFT] = data[:, COL_B_RIGHT] = 0.5 / rail_radius
        data[:, COL_NPOINTS_LEFT] = data[:, COL_NPOINTS_RIGHT] = 1.0
        data[:, COL_S_LEFT] = -y
        data[:, COL_S_RIGHT] = y
        data[:, COL_DELTA_R] = 2.0 * lam * y
        _copy_primary_to_secondary(data)
        meta = {
            "kind": "conical", "conicity": lam, "r0": r0, "contact_half_distance": b,
            "rail_radius": rail_radius, "smoothing": 0.0,
            "note": "analytic pure cone on knife-edge rails, first order in y, no flange",
        }
        return cls(y_min=float(y[0]), dy=float(dy), data=data, meta=meta)


def _copy_primary_to_secondary(data: np.ndarray, where: np.ndarray | None = None) -> None:
    """Fill the second-point columns with the first point's values (rows ``where``)."""
    rows = slice(None) if where is None else where
    for dst, src in ((COL_R2_LEFT, COL_R_LEFT), (COL_R2_RIGHT, COL_R_RIGHT),
                     (COL_GAMMA2_LEFT, COL_GAMMA_LEFT), (COL_GAMMA2_RIGHT, COL_GAMMA_RIGHT),
                     (COL_YC2_LEFT, COL_YC_LEFT), (COL_YC2_RIGHT, COL_YC_RIGHT),
                     (COL_A2_LEFT, COL_A_LEFT), (COL_B2_LEFT, COL_B_LEFT),
                     (COL_A2_RIGHT, COL_A_RIGHT), (COL_B2_RIGHT, COL_B_RIGHT)):
        data[rows, dst] = data[rows, src]


#: public name of the second-point filler (external tables use it)
copy_primary_to_secondary = _copy_primary_to_secondary


def _json_default(obj: object) -> object:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    return str(obj)
