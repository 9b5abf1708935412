"""Force-table stop: progressive bump stops and piecewise-linear springs.

On one relative displacement ``u`` [m] the force is an odd function given by a table
``f(|u|)``: zero below its first point (the clearance), piecewise linear through the points,
extrapolated with the last slope — the Manchester coach's bump stops (Iwnicki 1998: 25 mm
free, 0.6 kN at 30 mm, 6.87 kN at 45 mm, 230 kN at 65 mm). With clearance 0 and a table from
(0, 0) it is a piecewise-linear spring. Vehicle file: an entry of ``stops`` with
``displacement`` and ``force`` lists.

Faces: ``taylor`` — the first slope of a table from (0, 0), else 0; ``first_harmonic`` — the
describing function ``k_eq = (1/(π A)) ∫ f(A sin θ) sin θ dθ`` at A = |û|, the numeric default
of every displacement law (:mod:`.describing`: Gauss-Legendre quadrature split at the table's
points; Gelb & Vander Velde 1968).

References
----------
Iwnicki, S. (1998). Manchester benchmarks for rail vehicle simulation. *Veh. Syst. Dyn.* 30,
295-313 (bump-stop force table).
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from ..schema import Field
from . import register, section_items
from .base import (
    BuildContext,
    NonlinearElement,
    ParameterField,
    TaylorFace,
    point_coordinates,
    point_fields,
)
from .scalar import CLEARANCE_FIELD, DisplacementLaw, check_clearance, clearance_parameters


class TableParams(NamedTuple):
    table_u: np.ndarray = np.zeros(2)
    table_f: np.ndarray = np.zeros(2)
    n_table: int = 0


@njit(cache=True)
def table_kernel(p, u, u_dot, z, speed, f, z_dot):
    """Force-table forces of a group (odd, zero below the first point, last slope beyond)."""
    for i in range(u.shape[0]):
        x = u[i, 0]
        tu = p.table_u[i]
        tf = p.table_f[i]
        n = p.scalars[i].n_table
        s = 1.0 if x >= 0.0 else -1.0
        ax = abs(x)
        if ax <= tu[0]:
            f[i, 0] = 0.0
            continue
        j = 1
        while j < n and ax > tu[j]:
            j += 1
        if j < n:
            w = (ax - tu[j - 1]) / (tu[j] - tu[j - 1])
            value = tf[j - 1] + w * (tf[j] - tf[j - 1])
        else:
            slope = (tf[n - 1] - tf[n - 2]) / (tu[n - 1] - tu[n - 2])
            value = tf[n - 1] + slope * (ax - tu[n - 1])
        f[i, 0] = s * value


@register
@dataclass(frozen=True, eq=False)
class TableStop(DisplacementLaw, NonlinearElement):
    """A force-table stop on ``u = T q`` (SI): ``table_u`` [m] from the clearance, ``table_f``
    [N] from 0."""

    kind = "table_stop"
    label = "stop with a force table"
    order = 11
    section = "stops"
    fields = {
        **point_fields("y"),
        "clearance": CLEARANCE_FIELD,
        "displacement": Field("floats", required=True, check="non_negative", unit="m",
                              doc="table: relative displacement [m] (from the clearance, "
                                  "increasing)"),
        "force": Field("floats", required=True, check="non_negative", unit="N",
                       doc="table: force [N] at each displacement (from 0)"),
    }
    implied_by = ("displacement", "force")
    example = {"name": "piecewise_spring", "kind": "table_stop", "between": ["frame", "ground"],
               "at": [0.3, 0.0, 0.45], "clearance": 0.0, "displacement": [0.0, 0.01, 0.02],
               "force": [0.0, 1.0e3, 4.0e3]}
    example_scales = ((0.03,), (0.1,), ())
    Params = TableParams
    kernel = table_kernel

    name: str
    coordinates: np.ndarray
    track_wheelset: int | None
    table_u: np.ndarray
    table_f: np.ndarray

    @property
    def clearance(self) -> float:
        return float(self.table_u[0])

    @classmethod
    def make(cls, name: str, coordinates: np.ndarray, clearance: float,
             displacement: list[float] | None, force: list[float] | None) -> TableStop:
        """A stop from vehicle-file values; ``ValueError`` names the key path."""
        check_clearance(name, clearance)
        if displacement is None or force is None or len(displacement) != len(force):
            raise ValueError(f"stops.{name}: displacement and force tables must have equal "
                             f"length")
        u = np.asarray(displacement, dtype=float)
        f = np.asarray(force, dtype=float)
        if u.size < 2:
            raise ValueError(f"stops.{name}.displacement: needs at least 2 points, got {u.size}")
        if np.any(np.diff(u) <= 0.0):
            raise ValueError(f"stops.{name}.displacement: must increase strictly, got "
                             f"{u.tolist()}")
        if np.any(np.diff(f) < 0.0):
            raise ValueError(f"stops.{name}.force: must not decrease, got {f.tolist()}")
        if abs(u[0] - clearance) > 1e-12 or f[0] != 0.0:
            raise ValueError(
                f"stops.{name}: the table must start at the clearance {clearance!r} with force "
                f"0, got ({u[0]!r}, {f[0]!r})")
        return cls(name, np.atleast_2d(coordinates).astype(float), None, u, f)

    @classmethod
    def build(cls, context: BuildContext) -> list[NonlinearElement]:
        return [cls.make(name, t, item["clearance"], item["displacement"], item["force"])
                for item in section_items(context.params, cls)
                for name, t in point_coordinates(item, context.frames, context.n_dof)]

    @classmethod
    def parameter_fields(cls, item: dict[str, Any]) -> list[ParameterField]:
        return [*clearance_parameters(item), ParameterField("force", 1.0, "stop", "scale")]

    # -------------------------------------------------------------- faces
    def law(self, u: np.ndarray) -> np.ndarray:
        """f(u) [N] at displacements u [m] (NumPy)."""
        tu, tf = self.table_u, self.table_f
        au = np.abs(u)
        slope = (tf[-1] - tf[-2]) / (tu[-1] - tu[-2])
        f = np.where(au <= tu[-1], np.interp(au, tu, tf), tf[-1] + slope * (au - tu[-1]))
        return np.copysign(np.where(au <= tu[0], 0.0, f), u)

    def engagement(self) -> float:
        return float(self.table_u[0])

    def taylor(self) -> TaylorFace:
        if self.table_u[0] == 0.0:
            return TaylorFace.of((self.table_f[1] - self.table_f[0]) / self.table_u[1])
        return TaylorFace.of(0.0)

    def kinks(self) -> tuple[float, ...]:
        """The table's points ±u [m]: the numeric describing function (the default of
        :class:`~.scalar.DisplacementLaw`) integrates between them."""
        return (*self.table_u, *(-self.table_u))

    def pack(self) -> TableParams:
        return TableParams(self.table_u, self.table_f, int(self.table_u.size))

    def peak_stiffness(self) -> np.ndarray:
        return np.array([[float(np.max(np.diff(self.table_f) / np.diff(self.table_u)))]])
