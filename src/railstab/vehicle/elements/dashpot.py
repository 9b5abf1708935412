"""Hydraulic dashpot with blow-off, without series stiffness: a lateral (secondary) damper.

A force-velocity law on one relative displacement ``u`` [m] between two bodies, bilinear with
blow-off: ``f = g(u')`` with slope ``c1`` up to the blow-off force ``F_b`` (velocity
``v_b = F_b / c1``), then ``c2``; without ``blowoff_force`` a linear dashpot. No internal state
(the dashpot of a Maxwell element with a rigid series spring). Vehicle file: an entry of
``dampers`` with ``kind: dashpot``, ``damping`` (c1) and optionally ``blowoff_force`` with
``damping_after`` (c2).

Faces: ``forces`` — ``g(u')``; ``taylor`` — the slope ``c1`` at rest; ``first_harmonic`` — for
``u = A sin ωt`` the velocity amplitude is ``V = A ω`` and, since
``g(v) = c2 v + (c1 - c2) sat(v)`` with ``sat`` the unit saturation at ``v_b``, the describing
function of the saturation (Gelb & Vander Velde 1968, ch. 2) gives the closed form

    c_eq = c1                                                   for V <= v_b,
    c_eq = c2 + (c1 - c2) (2/π) [asin r + r sqrt(1 - r²)],  r = v_b / V,   beyond,

``k_eq = 0``: the force is in phase with the velocity.

References
----------
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 2 (describing function of the saturation).
Alonso, A., Giménez, J. G., Gómez, E. (2011). Yaw damper modelling and its influence on
railway dynamic stability. *Veh. Syst. Dyn.* 49(9), 1367-1387 (bilinear damper law with
blow-off).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from . import register, section_items
from .base import (
    BuildContext,
    LoopExtras,
    NonlinearElement,
    ParameterField,
    TaylorFace,
    finite_or_huge,
    point_coordinates,
    point_fields,
)
from .scalar import BILINEAR_FIELDS, RateLaw, bilinear_parameters, saturation_shape


class DashpotParams(NamedTuple):
    damping: float = 1.0
    blowoff_force: float = 1e300
    damping_after: float = 1.0


@njit(cache=True)
def dashpot_kernel(p, u, u_dot, z, speed, f, z_dot):
    """Bilinear dashpot forces of a group: c1 v up to F_b, then F_b + c2 (|v| - v_b)."""
    for i in range(u.shape[0]):
        e = p.scalars[i]
        v = u_dot[i, 0]
        av = abs(v)
        vb = e.blowoff_force / e.damping
        if av <= vb:
            f[i, 0] = e.damping * v
        else:
            f[i, 0] = math.copysign(e.blowoff_force + e.damping_after * (av - vb), v)


@register
@dataclass(frozen=True, eq=False)
class Dashpot(RateLaw, NonlinearElement):
    """A dashpot with blow-off on ``u = T q`` (SI): ``damping`` c1 [N s/m], ``blowoff_force``
    F_b [N] (inf: linear), ``damping_after`` c2 [N s/m]."""

    kind = "dashpot"
    label = "hydraulic dashpot with blow-off"
    order = 32
    section = "dampers"
    fields = {
        **point_fields("x"),
        **BILINEAR_FIELDS,
        "damping": dataclasses.replace(BILINEAR_FIELDS["damping"], required=True),
    }
    example = {"name": "lateral_dashpot", "kind": "dashpot", "between": ["frame", "ground"],
               "at": [0.0, 1.0, 0.45], "direction": "y", "damping": 2.0e4,
               "blowoff_force": 600.0, "damping_after": 2.0e3}
    example_scales = ((0.01,), (0.1,), ())
    Params = DashpotParams
    kernel = dashpot_kernel

    name: str
    coordinates: np.ndarray
    track_wheelset: int | None
    damping: float
    blowoff_force: float = math.inf
    damping_after: float = 0.0

    @classmethod
    def build(cls, context: BuildContext) -> list[NonlinearElement]:
        out: list[NonlinearElement] = []
        for item in section_items(context.params, cls):
            where = f"dampers.{item['name']}"
            c1, blow, c2 = item["damping"], item["blowoff_force"], item["damping_after"]
            if blow is not None and c2 is None:
                raise ValueError(f"{where}.damping_after: must be > 0 with a blow-off, got None")
            for name, t in point_coordinates(item, context.frames, context.n_dof):
                out.append(cls(name, t, None, float(c1),
                               math.inf if blow is None else float(blow), float(c2 or c1)))
        return out

    @classmethod
    def parameter_fields(cls, item: dict[str, Any]) -> list[ParameterField]:
        return bilinear_parameters(item)

    # -------------------------------------------------------------- faces
    @property
    def blowoff_velocity(self) -> float:
        """v_b = F_b / c1 [m/s] (inf without a blow-off)."""
        return self.blowoff_force / self.damping

    def law(self, v: Any) -> np.ndarray:
        """g(v) [N] at velocities v [m/s] (NumPy)."""
        v = np.asarray(v, dtype=float)
        if not math.isfinite(self.blowoff_force):
            return self.damping * v
        av = np.abs(v)
        vb = self.blowoff_velocity
        return np.copysign(np.where(av <= vb, self.damping * av,
                                    self.blowoff_force + self.damping_after * (av - vb)), v)

    def taylor(self) -> TaylorFace:
        return TaylorFace.of(0.0, self.damping)

    def equivalent_damping(self, velocity_amplitude: float) -> float:
        """c_eq [N s/m] at the velocity amplitude V = A ω [m/s] (closed form, module doc)."""
        vb = self.blowoff_velocity
        if velocity_amplitude <= vb:
            return self.damping
        shape = saturation_shape(vb / velocity_amplitude)
        return self.damping_after + (self.damping - self.damping_after) * shape

    def kinks(self) -> tuple[float, ...]:
        vb = self.blowoff_velocity
        return (vb, -vb) if math.isfinite(vb) else ()

    def harmonic_report(self, velocity_amplitude: float) -> dict[str, Any]:
        """Peak force [N] and whether the blow-off acts, at the velocity amplitude [m/s]."""
        if not math.isfinite(self.blowoff_force):
            return {}
        return {"peak_force": float(np.abs(self.law(velocity_amplitude))),
                "blowoff_active": bool(velocity_amplitude > self.blowoff_velocity)}

    def pack(self) -> DashpotParams:
        return DashpotParams(self.damping, finite_or_huge(self.blowoff_force),
                             self.damping_after)

    def loop_extras(self, u, u_dot) -> LoopExtras:
        levels = {}
        if math.isfinite(self.blowoff_force):
            levels["blowoff_force"] = ("blow-off force", float(self.blowoff_force))
        return LoopExtras({}, levels)
