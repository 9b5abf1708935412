"""Friction damper: Coulomb friction on one relative displacement (a Lenoir link, a friction
wedge).

``f = F_f sign(u')``, regularised for time integration as ``F_f tanh(u'/v_r)``. Vehicle file:
an entry of ``dampers`` with ``kind: friction``.

Faces: ``taylor`` — the regularised slope ``F_f / v_r`` (a stuck damper: the linear method
cannot represent dry friction); ``first_harmonic`` — the classical closed form
``c_eq = 4 F_f / (π A ω)``, ``k_eq = 0`` (Den Hartog 1931), at A = |û|.

References
----------
Den Hartog, J. P. (1931). Forced vibrations with combined Coulomb and viscous friction.
*Trans. ASME* 53 (APM), 107-115 (equivalent viscous damping of Coulomb friction).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from ..schema import Field
from . import register, section_items
from .base import (
    BuildContext,
    LoopExtras,
    NonlinearElement,
    ParameterField,
    TaylorFace,
    point_coordinates,
    point_fields,
)
from .scalar import RateLaw


class FrictionParams(NamedTuple):
    friction_force: float = 0.0
    regularisation_velocity: float = 1.0


@njit(cache=True)
def friction_kernel(p, u, u_dot, z, speed, f, z_dot):
    """Regularised Coulomb forces of a group: F_f tanh(u'/v_r)."""
    for i in range(u.shape[0]):
        e = p.scalars[i]
        f[i, 0] = e.friction_force * math.tanh(u_dot[i, 0] / e.regularisation_velocity)


@register
@dataclass(frozen=True, eq=False)
class FrictionDamper(RateLaw, NonlinearElement):
    """Coulomb friction on ``u = T q``: ``friction_force`` F_f [N], regularised over
    ``regularisation_velocity`` v_r [m/s]."""

    kind = "friction"
    label = "friction damper (Coulomb)"
    order = 31
    section = "dampers"
    fields = {
        **point_fields("x"),
        "friction_force": Field("float", required=True, check="positive", unit="N",
                                doc="friction force F_f [N]"),
        "regularisation_velocity": Field("float", default=1.0e-3, check="positive", unit="m/s",
                                         doc="v_r of tanh(v/v_r) [m/s]"),
    }
    example = {"name": "friction_ws1", "kind": "friction", "between": ["frame", "ws1"],
               "at": [1.25, 1.0, 0.45], "direction": "y", "friction_force": 500.0,
               "regularisation_velocity": 1e-3}
    example_scales = ((0.005,), (3e-3,), ())
    # its first harmonic is ideal Coulomb's 4 F_f/(π A ω) (Den Hartog 1931), which grows
    # without bound as A -> 0, not the regularised law's Taylor slope
    harmonic_of_exact_law = False
    harmonic_tends_to_taylor = False
    Params = FrictionParams
    kernel = friction_kernel
    exact_label = "regularised tanh law"

    name: str
    coordinates: np.ndarray
    track_wheelset: int | None
    friction_force: float
    regularisation_velocity: float = 1e-3

    @classmethod
    def build(cls, context: BuildContext) -> list[NonlinearElement]:
        out: list[NonlinearElement] = []
        for item in section_items(context.params, cls):
            ff = item["friction_force"]
            for name, t in point_coordinates(item, context.frames, context.n_dof):
                if ff is None or ff <= 0.0:
                    raise ValueError(f"dampers.{name}.friction_force: must be > 0, got {ff!r}")
                out.append(cls(name, t, None, float(ff),
                               float(item["regularisation_velocity"])))
        return out

    @classmethod
    def parameter_fields(cls, item: dict[str, Any]) -> list[ParameterField]:
        return [ParameterField("friction_force", float(item["friction_force"]), "damper")]

    def law(self, u_dot: np.ndarray) -> np.ndarray:
        """F_f tanh(u'/v_r) [N] at rates u' [m/s] (NumPy)."""
        return self.friction_force * np.tanh(u_dot / self.regularisation_velocity)

    def taylor(self) -> TaylorFace:
        return TaylorFace.of(0.0, self.friction_force / self.regularisation_velocity)

    def equivalent_damping(self, velocity_amplitude: float) -> float:
        """c_eq [N s/m] at the velocity amplitude V = A ω [m/s]: ``4 F_f/(π V)`` (ideal
        Coulomb, Den Hartog 1931), the Taylor ``F_f/v_r`` at V = 0."""
        if velocity_amplitude <= 0.0:
            return self.friction_force / self.regularisation_velocity
        return 4.0 * self.friction_force / (math.pi * velocity_amplitude)

    def pack(self) -> FrictionParams:
        return FrictionParams(self.friction_force, self.regularisation_velocity)

    def loop_extras(self, u, u_dot) -> LoopExtras:
        return LoopExtras({"coulomb_force": ("ideal Coulomb",
                                             self.friction_force * np.sign(u_dot))}, {})
