"""Shared faces of the one-coordinate elements whose force is a function of one quantity.

Two mixins, put before :class:`~railstab.vehicle.elements.base.NonlinearElement` in an element
class's bases:

- :class:`DisplacementLaw` (the stops): ``f = law(u)``; its first harmonic is the describing
  function ``k_eq(A)`` of ``law`` for ``u = A sin θ``, a real stiffness;
- :class:`RateLaw` (the dampers without internal states): ``f = law(u')``; its first harmonic is
  the equivalent damping ``c_eq(A ω)`` for ``u' = A ω cos θ``, an imaginary stiffness ``i ω c_eq``.

The element supplies ``law``; ``describing_function(amplitude)`` and
``equivalent_damping(velocity_amplitude)`` default to the numeric describing function of
``law`` (:func:`.describing.describing_function`, split at the law's ``kinks()``), which a type
may replace by a closed form; at zero amplitude both fall back on the Taylor face.
The fields and sensitivity parameters that two element types share (a stop's clearance, the
bilinear damper law with blow-off) are declared here once.

References
----------
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 1-2 (the describing function of a single-valued odd law).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..schema import Field
from .base import (
    HIGHEST_HARMONIC,
    Cycle,
    HarmonicFace,
    ParameterField,
    harmonics_of,
    sampled_face,
    samples,
    stateless,
)
from .describing import describing_function

#: the free play of a stop (both stop types)
CLEARANCE_FIELD = Field("float", required=True, check="non_negative", unit="m",
                        doc="free play [m]")

#: the bilinear damper law with blow-off (the dashpot and the Maxwell damper)
BILINEAR_FIELDS = {
    "damping": Field("float", check="positive", unit="N s/m", doc="c1 below the blow-off [N s/m]"),
    "blowoff_force": Field("float", check="positive", unit="N",
                           doc="blow-off force F_b [N] (none: no blow-off)"),
    "damping_after": Field("float", check="positive", unit="N s/m",
                           doc="c2 beyond the blow-off [N s/m] (required with a blow-off)"),
}


def clearance_parameters(item: dict[str, Any]) -> list[ParameterField]:
    """The clearance of a stop entry as a sensitivity parameter (none when it is 0)."""
    if not item.get("clearance"):
        return []
    return [ParameterField("clearance", float(item["clearance"]), "stop", "free_play")]


def bilinear_parameters(item: dict[str, Any]) -> list[ParameterField]:
    """c1, F_b, c2 of a damper entry as sensitivity parameters (those given)."""
    return [ParameterField(key, float(item[key]), group)
            for key, group in (("damping", "damping"), ("blowoff_force", "damper"),
                               ("damping_after", "damping")) if item.get(key)]


def check_clearance(name: str, clearance: float) -> None:
    """``ValueError`` naming ``stops.NAME.clearance`` when it is negative."""
    if clearance < 0.0:
        raise ValueError(f"stops.{name}.clearance: must be >= 0, got {clearance!r}")


def saturation_shape(r: float) -> float:
    """``(2/π)(asin r + r sqrt(1 - r²))`` for ``0 ≤ r ≤ 1`` [-]: the first-harmonic gain of a
    unit-slope saturation at ``r`` = (saturation level)/(amplitude) of a sine (Gelb & Vander
    Velde 1968, ch. 2). A dead zone of width c is 1 minus this at r = c/A; a dashpot with
    blow-off mixes its two slopes with it at r = v_b/V."""
    return 2.0 / math.pi * (math.asin(r) + r * math.sqrt(1.0 - r * r))


class DisplacementLaw:
    """Faces of an element whose force is ``law(u)`` of its one coordinate u [m]."""

    def forces(self, u, u_dot, z, speed):
        x = samples(u, 1)
        return self.law(x), stateless(x)

    def engagement(self) -> float:
        """|u| [m] up to which the law carries no force (its free play; default 0)."""
        return 0.0

    def kinks(self) -> tuple[float, ...]:
        """Displacements u [m] where ``law`` has a kink (default none)."""
        return ()

    def describing_function(self, amplitude: float) -> float:
        """k_eq [N/m] for u = A sin θ: the numeric describing function of ``law`` (Gelb &
        Vander Velde 1968), split at its ``kinks``."""
        return describing_function(self.law, amplitude, self.kinks())

    def first_harmonic(self, cycle: Cycle) -> HarmonicFace:
        """Never engaged over the cycle: the Taylor face and no force; on a sinusoid the
        classical describing function of the law (``describing_function``); on a waveform with
        higher harmonics the exact describing function over its samples (:func:`sampled_face`:
        ``N û = f̂₁``)."""
        amp = float(cycle.amplitude[0])
        u = cycle.u[:, 0]
        if amp <= 0.0 or not float(np.max(np.abs(u), initial=0.0)) > self.engagement():
            k0 = complex(self.taylor().stiffness[0, 0])
            zero = np.zeros((HIGHEST_HARMONIC + 1, 1), dtype=complex)
            return HarmonicFace(np.array([[k0]]), cycle.omega,
                                {"amplitude_m": amp, "equivalent_stiffness": k0.real},
                                harmonics=lambda: zero)
        if cycle.is_sinusoid:
            k = self.describing_function(amp)
            return HarmonicFace(np.array([[complex(k)]]), cycle.omega,
                                {"amplitude_m": amp, "equivalent_stiffness": k},
                                harmonics=lambda: harmonics_of(self.law(cycle.u)))
        face = sampled_face(self.taylor(), cycle, self.law(cycle.u))
        face.coefficients.update(amplitude_m=amp,
                                 equivalent_stiffness=float(face.equivalent_stiffness[0, 0]))
        return face


class RateLaw:
    """Faces of an element whose force is ``law(u')`` of the rate u' [m/s] of its coordinate."""

    def harmonic_report(self, velocity_amplitude: float) -> dict[str, Any]:
        """Element-specific entries of the first-harmonic report (default none)."""
        del velocity_amplitude
        return {}

    def kinks(self) -> tuple[float, ...]:
        """Rates u' [m/s] where ``law`` has a kink (default none)."""
        return ()

    def equivalent_damping(self, velocity_amplitude: float) -> float:
        """c_eq [N s/m] for u' = V cos θ, V = A ω [m/s]: the numeric describing function of
        ``law`` (Gelb & Vander Velde 1968), split at its ``kinks``; the Taylor damping at
        V = 0."""
        if velocity_amplitude <= 0.0:
            return float(self.taylor().damping[0, 0])
        return describing_function(self.law, velocity_amplitude, self.kinks())

    def forces(self, u, u_dot, z, speed):
        v = samples(u_dot, 1)
        return self.law(v), stateless(v)

    def first_harmonic(self, cycle: Cycle) -> HarmonicFace:
        amp, omega = float(cycle.amplitude[0]), cycle.omega
        c = self.equivalent_damping(amp * omega)
        entry: dict[str, Any] = {"amplitude_m": amp, "equivalent_stiffness": 0.0,
                                 "equivalent_damping": c, **self.harmonic_report(amp * omega)}
        return HarmonicFace(np.array([[1j * omega * c]]), omega, entry,
                            harmonics=lambda: harmonics_of(self.law(cycle.u_dot)))
