"""Clearance stop (dead zone): the flange contact of conical wheels and linear bump stops.

On one relative displacement ``u`` [m] the force is zero inside the clearance ``c`` and
``f = k (|u| - c) sign(u)`` beyond it (a stiff flange, a linear bump stop). Vehicle file: an
entry of ``stops`` with ``stiffness`` (and no force table); the flange of every wheelset of a
``contact: conical`` vehicle with a ``flange_clearance`` (against the rail: ``track_wheelset``).

Faces: ``taylor`` — the slope at u = 0 (0 with a clearance); ``first_harmonic`` — the
describing function of the dead zone at the amplitude A = |û|,
``k [1 - (2/π)(asin r + r sqrt(1 - r²))]``, r = c/A (Gelb & Vander Velde 1968, ch. 2).

References
----------
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 2 (dead-zone describing function).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from ..kinematics import dof_vector
from ..schema import Field
from . import register, section_items
from .base import (
    BuildContext,
    NonlinearElement,
    ParameterField,
    TaylorFace,
    point_coordinates,
    point_fields,
    samples,
    stateless,
)
from .scalar import (
    CLEARANCE_FIELD,
    DisplacementLaw,
    check_clearance,
    clearance_parameters,
    saturation_shape,
)


class ClearanceParams(NamedTuple):
    clearance: float = 0.0
    stiffness: float = 0.0


@njit(cache=True)
def clearance_kernel(p, u, u_dot, z, speed, f, z_dot):
    """Dead-zone forces of a group: ``f = k (|u| - c) sign u`` beyond the clearance. A stop
    against the track (the flange) on a gauge deviation g [m] (the coordinate after u, given
    by the right-hand side's ``group_forces``; 0 for a stop between bodies) meets the left
    rail at u = c + g/2 and the right one at u = -(c + g/2)."""
    on_track = u.shape[1] >= 2
    for i in range(u.shape[0]):
        e = p.scalars[i]
        x = u[i, 0]
        g = u[i, 1] if on_track else 0.0
        f[i, 0] = gauge_flange(x, g, e.clearance, e.stiffness)  # g = 0: the plain dead zone


@njit(cache=True)
def gauge_flange(x, gauge, clearance, stiffness):
    """Force [N] of the two flanges at displacement ``x`` [m] relative to the track centre
    on a gauge deviation ``gauge`` [m]: each wheel's flange against its own rail, at
    ``x - g/2`` (left) and ``x + g/2`` (right), with ``clearance`` [m] and ``stiffness``
    [N/m]."""
    half = 0.5 * gauge
    return (stiffness * max(x - half - clearance, 0.0)
            + stiffness * min(x + half + clearance, 0.0))


def dead_zone_describing_function(stiffness: float, clearance: float, amplitude: float
                                  ) -> float:
    """k_eq [N/m] of a dead zone of ``stiffness`` k [N/m] and ``clearance`` c [m] for
    u = A sin θ: ``k [1 - (2/π)(asin r + r sqrt(1 - r²))]``, r = c/A (0 for A ≤ c)."""
    if amplitude <= clearance:
        return 0.0
    return stiffness * (1.0 - saturation_shape(clearance / amplitude))


@register
@dataclass(frozen=True, eq=False)
class ClearanceStop(DisplacementLaw, NonlinearElement):
    """A dead-zone stop on ``u = T q`` (SI): ``clearance`` c [m], ``stiffness`` k [N/m]."""

    kind = "clearance_stop"
    label = "clearance stop (dead zone)"
    order = 10
    section = "stops"
    fields = {
        **point_fields("y"),
        "clearance": CLEARANCE_FIELD,
        "stiffness": Field("float", required=True, check="positive", unit="N/m",
                           doc="linear stiffness beyond the clearance [N/m] (dead-zone spring)"),
    }
    section_default = True
    example = {"name": "lateral_spring", "kind": "clearance_stop", "between": ["frame", "ground"],
               "at": [0.0, 0.0, 0.45], "clearance": 0.0, "stiffness": 2.0e5}
    example_scales = ((0.01,), (0.1,), ())
    Params = ClearanceParams
    kernel = clearance_kernel

    name: str
    coordinates: np.ndarray
    track_wheelset: int | None
    clearance: float
    stiffness: float

    @classmethod
    def make(cls, name: str, coordinates: np.ndarray, clearance: float,
             stiffness: float | None, track_wheelset: int | None = None) -> ClearanceStop:
        """A stop from vehicle-file values; ``ValueError`` names the key path."""
        check_clearance(name, clearance)
        if stiffness is None or stiffness <= 0.0:
            raise ValueError(f"stops.{name}: give stiffness > 0 or a displacement/force table")
        return cls(name, np.atleast_2d(coordinates).astype(float), track_wheelset,
                   float(clearance), float(stiffness))

    @classmethod
    def build(cls, context: BuildContext) -> list[NonlinearElement]:
        out: list[NonlinearElement] = []
        for item in section_items(context.params, cls):
            for name, t in point_coordinates(item, context.frames, context.n_dof):
                out.append(cls.make(name, t, item["clearance"], item["stiffness"]))
        contact = context.params["contact"]
        if contact["profile"] == "conical" and contact["flange_clearance"]:
            for k, ws in enumerate(context.wheelsets):  # the flange, against the rail
                t = dof_vector(context.frames[ws.name], "y", context.n_dof)
                out.append(cls.make(f"flange_{ws.name}", t, contact["flange_clearance"],
                                    contact["flange_stiffness"], track_wheelset=k))
        return out

    @classmethod
    def parameter_fields(cls, item: dict[str, Any]) -> list[ParameterField]:
        out = clearance_parameters(item)
        if item.get("stiffness"):
            out.append(ParameterField("stiffness", float(item["stiffness"]), "stop"))
        return out

    @classmethod
    def global_parameters(cls, params: dict[str, Any]) -> list[tuple[str, float, str]]:
        c = params["contact"]
        if c["profile"] != "conical" or not c.get("flange_clearance"):
            return []
        return [(f"contact.{k}", float(c[k]), "contact")
                for k in ("flange_clearance", "flange_stiffness") if c.get(k)]

    # -------------------------------------------------------------- faces
    def law(self, u: np.ndarray) -> np.ndarray:
        """f(u) [N] at displacements u [m] (NumPy)."""
        return np.copysign(self.stiffness * np.maximum(np.abs(u) - self.clearance, 0.0), u)

    #: the ``forces`` face takes the track's gauge (``track=``, a stop against the rail)
    track_inputs = True

    def forces(self, u, u_dot, z, speed, track=None):
        """The NumPy face; ``track`` = (gauge deviation [m], cross-level [m]) at each sample
        (a flange against the rail, None: nominal gauge): each flange against its own rail,
        the left one engaged beyond u = c + g/2 and the right one below -(c + g/2)."""
        x = samples(u, 1)
        if track is None or not np.any(np.asarray(track[0]) != 0.0):
            return self.law(x), stateless(x)
        half = 0.5 * np.asarray(track[0], dtype=float).reshape(-1, 1)
        k, c = self.stiffness, self.clearance
        f = k * np.maximum(x - half - c, 0.0) + k * np.minimum(x + half + c, 0.0)
        return f, stateless(x)

    def taylor(self) -> TaylorFace:
        return TaylorFace.of(self.stiffness if self.clearance == 0.0 else 0.0)

    def engagement(self) -> float:
        return float(self.clearance)

    def kinks(self) -> tuple[float, ...]:
        return (self.clearance, -self.clearance)

    def describing_function(self, amplitude: float) -> float:
        """k_eq [N/m] for u = A sin θ (:func:`dead_zone_describing_function`)."""
        return dead_zone_describing_function(self.stiffness, self.clearance, amplitude)

    def pack(self) -> ClearanceParams:
        return ClearanceParams(self.clearance, self.stiffness)

    def peak_stiffness(self) -> np.ndarray:
        return np.array([[self.stiffness]])
