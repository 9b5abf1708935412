"""Hydraulic damper with series stiffness (a Maxwell element): the yaw damper.

A dashpot with a nonlinear force-velocity law ``F = g(v)`` — bilinear with blow-off (slope
``c1`` up to the blow-off force ``F_b``, then ``c2``) or a piecewise-linear table from (0, 0)
— in series with a stiffness ``k_s`` (rubber bushes, oil compressibility), on one relative
displacement ``u`` [m] between two bodies. Its internal state is the dashpot displacement z:

    f = k_s (u - z),     z' = g⁻¹(f)

Vehicle file: an entry of ``dampers`` with ``kind: maxwell`` (the default).

Faces: ``forces`` — the law above; ``taylor`` — the linear Maxwell element with ``c1 = g'(0)``
(one first-order state: ``z' = (k_s/c1)(u - z)``); ``first_harmonic`` — the periodic solution
of the element itself under ``u = A sin ωt`` (shooting on its half-wave symmetry, RK4 with
``PERIOD_STEPS`` per period), whose in-phase and quadrature parts give ``f ≈ k_eq u + c_eq u'``;
for a linear element the exact complex stiffness ``k* = k_s iωc/(k_s + iωc)``.

References
----------
Alonso, A., Giménez, J. G., Gómez, E. (2011). Yaw damper modelling and its influence on
railway dynamic stability. *Veh. Syst. Dyn.* 49(9), 1367-1387.
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions*, ch. 1-2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from ..schema import Field
from . import register, section_items
from .base import (
    HIGHEST_HARMONIC,
    BuildContext,
    Cycle,
    HarmonicFace,
    LoopExtras,
    NonlinearElement,
    ParameterField,
    TaylorFace,
    finite_or_huge,
    point_coordinates,
    point_fields,
    samples,
)
from .scalar import BILINEAR_FIELDS, bilinear_parameters

#: steps per period of the periodic-solution integration (RK4)
PERIOD_STEPS = 512


class MaxwellParams(NamedTuple):
    series_stiffness: float = 0.0
    damping: float = 1.0
    blowoff_force: float = 1e300
    damping_after: float = 1.0
    table_v: np.ndarray = np.zeros(2)
    table_f: np.ndarray = np.zeros(2)
    n_table: int = 0


@njit(cache=True)
def damper_velocity(force, c1, blowoff, c2, tv, tf, nt):
    """Inverse dashpot law v = g⁻¹(F) [m/s]: bilinear (nt == 0) or the table (g increasing)."""
    s = 1.0 if force >= 0.0 else -1.0
    af = abs(force)
    if nt == 0:
        if af <= blowoff:
            return force / c1
        return s * (blowoff / c1 + (af - blowoff) / c2)
    for i in range(1, nt):
        if af <= tf[i]:
            w = (af - tf[i - 1]) / (tf[i] - tf[i - 1])
            return s * (tv[i - 1] + w * (tv[i] - tv[i - 1]))
    slope = (tf[nt - 1] - tf[nt - 2]) / (tv[nt - 1] - tv[nt - 2])
    return s * (tv[nt - 1] + (af - tf[nt - 1]) / slope)


@njit(cache=True)
def maxwell_kernel(p, u, u_dot, z, speed, f, z_dot):
    """Forces and dashpot velocities of a group: f = k_s (u - z), z' = g⁻¹(f)."""
    for i in range(u.shape[0]):
        e = p.scalars[i]
        force = e.series_stiffness * (u[i, 0] - z[i, 0])
        f[i, 0] = force
        z_dot[i, 0] = damper_velocity(force, e.damping, e.blowoff_force, e.damping_after,
                                      p.table_v[i], p.table_f[i], e.n_table)


@njit(cache=True)
def _half_wave(z0, amp, omega, ks, c1, blowoff, c2, tv, tf, nt, steps, out_f):
    """RK4 over half a period of u = A sin ωt from z(0) = z0; forces into out_f; z(T/2)."""
    h = math.pi / omega / steps
    z = z0
    for k in range(steps):
        t = k * h
        out_f[k] = ks * (amp * math.sin(omega * t) - z)
        k1 = damper_velocity(ks * (amp * math.sin(omega * t) - z), c1, blowoff, c2, tv, tf, nt)
        zt = z + 0.5 * h * k1
        k2 = damper_velocity(ks * (amp * math.sin(omega * (t + 0.5 * h)) - zt), c1, blowoff,
                             c2, tv, tf, nt)
        zt = z + 0.5 * h * k2
        k3 = damper_velocity(ks * (amp * math.sin(omega * (t + 0.5 * h)) - zt), c1, blowoff,
                             c2, tv, tf, nt)
        zt = z + h * k3
        k4 = damper_velocity(ks * (amp * math.sin(omega * (t + h)) - zt), c1, blowoff, c2,
                             tv, tf, nt)
        z = z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return z


def linear_maxwell(ks: float, c: float, omega: float) -> complex:
    """Exact complex stiffness of a linear Maxwell element: k* = k_s iωc / (k_s + iωc)."""
    return ks * 1j * omega * c / (ks + 1j * omega * c)


@register
@dataclass(frozen=True, eq=False)
class MaxwellDamper(NonlinearElement):
    """A hydraulic damper with series stiffness on ``u = T q`` (SI).

    Attributes
    ----------
    series_stiffness : float
        k_s [N/m].
    damping : float
        c1 [N s/m], the slope of the law at rest (the table's first slope for a table).
    blowoff_force : float
        F_b [N] (inf: no blow-off; tables: inf).
    damping_after : float
        c2 [N s/m] beyond the blow-off.
    table_v, table_f : numpy.ndarray
        Force-velocity table from (0, 0) [m/s], [N] (empty for the bilinear law).
    """

    kind = "maxwell"
    label = "hydraulic damper with series stiffness"
    order = 30
    section = "dampers"
    fields = {
        **point_fields("x"),
        "series_stiffness": Field("float", required=True, check="positive", unit="N/m",
                                  doc="series stiffness k_s [N/m]"),
        **BILINEAR_FIELDS,
        "velocity": Field("floats", check="non_negative", unit="m/s",
                          doc="force-velocity table: velocities [m/s] from 0 (replaces c1, c2)"),
        "force": Field("floats", check="non_negative", unit="N",
                       doc="force-velocity table: forces [N] from 0, increasing"),
    }
    section_default = True
    example = {"name": "yaw_damper", "kind": "maxwell", "between": ["frame", "ground"],
               "at": [0.0, 1.2, 0.5], "direction": "x", "series_stiffness": 5.0e6,
               "damping": 100.0e3, "blowoff_force": 3.0e3, "damping_after": 5.0e3}
    # z: a few times the series spring's stretch at the blow-off force
    example_scales = ((0.01,), (0.1,), (3 * 3.0e3 / 5.0e6,))
    n_states = 1
    Params = MaxwellParams
    kernel = maxwell_kernel
    exact_label = "exact (periodic solution)"

    name: str
    coordinates: np.ndarray
    track_wheelset: int | None
    series_stiffness: float
    damping: float
    blowoff_force: float = math.inf
    damping_after: float = 0.0
    table_v: np.ndarray = field(default_factory=lambda: np.zeros(0))
    table_f: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @classmethod
    def make(cls, name: str, coordinates: np.ndarray, item: dict[str, Any]) -> MaxwellDamper:
        """A damper from its vehicle-file entry; ``ValueError`` names the key path."""
        where = f"dampers.{name}"
        t = np.atleast_2d(coordinates).astype(float)
        ks = item["series_stiffness"]
        if ks is None or ks <= 0.0:
            raise ValueError(f"{where}.series_stiffness: must be > 0, got {ks!r}")
        tv = np.asarray(item["velocity"] or [], dtype=float)
        tf = np.asarray(item["force"] or [], dtype=float)
        if tv.size or tf.size:
            if tv.size != tf.size or tv.size < 2:
                raise ValueError(f"{where}: velocity and force tables need >= 2 points of "
                                 f"equal length, got {tv.size} and {tf.size}")
            if tv[0] != 0.0 or tf[0] != 0.0:
                raise ValueError(f"{where}: the table must start at (0, 0), got ({tv[0]!r}, "
                                 f"{tf[0]!r})")
            if np.any(np.diff(tv) <= 0.0):
                raise ValueError(f"{where}.velocity: must increase strictly, got {tv.tolist()}")
            if np.any(np.diff(tf) <= 0.0):
                raise ValueError(f"{where}.force: must increase strictly (a monotonic damper "
                                 f"law), got {tf.tolist()}")
            return cls(name, t, None, float(ks), float(tf[1] / tv[1]), table_v=tv, table_f=tf)
        c1 = item["damping"]
        if c1 is None or c1 <= 0.0:
            raise ValueError(f"{where}.damping: must be > 0, got {c1!r}")
        blow = item["blowoff_force"]
        c2 = item["damping_after"]
        if blow is not None:
            if blow <= 0.0:
                raise ValueError(f"{where}.blowoff_force: must be > 0, got {blow!r}")
            if c2 is None or c2 <= 0.0:
                raise ValueError(f"{where}.damping_after: must be > 0 with a blow-off, got "
                                 f"{c2!r}")
        return cls(name, t, None, float(ks), float(c1),
                   math.inf if blow is None else float(blow), float(c2 or c1))

    @classmethod
    def build(cls, context: BuildContext) -> list[NonlinearElement]:
        return [cls.make(name, t, item) for item in section_items(context.params, cls)
                for name, t in point_coordinates(item, context.frames, context.n_dof)]

    @classmethod
    def parameter_fields(cls, item: dict[str, Any]) -> list[ParameterField]:
        out = [ParameterField("series_stiffness", float(item["series_stiffness"]), "stiffness")]
        if item.get("force"):
            return out + [ParameterField("force", 1.0, "damper", "scale")]
        return out + bilinear_parameters(item)

    # -------------------------------------------------------------- the law (NumPy)
    @property
    def tabled(self) -> bool:
        return bool(self.table_v.size)

    def dashpot_force(self, v: Any) -> np.ndarray:
        """Dashpot law g(v) [N] at velocities v [m/s]."""
        v = np.asarray(v, dtype=float)
        av = np.abs(v)
        if self.tabled:
            tv, tf = self.table_v, self.table_f
            slope = (tf[-1] - tf[-2]) / (tv[-1] - tv[-2])
            f = np.where(av <= tv[-1], np.interp(av, tv, tf), tf[-1] + slope * (av - tv[-1]))
        else:
            vb = self.blowoff_force / self.damping
            f = np.where(av <= vb, self.damping * av,
                         self.blowoff_force + self.damping_after * (av - vb))
        return np.copysign(f, v)

    def dashpot_velocity(self, force: Any) -> np.ndarray:
        """Inverse law v = g⁻¹(F) [m/s] at forces F [N]: F/c1 up to the blow-off force,
        F_b/c1 + (|F| - F_b)/c2 beyond; for a table its inverse (the last slope beyond it)."""
        force = np.asarray(force, dtype=float)
        af = np.abs(force)
        if self.tabled:
            tv, tf = self.table_v, self.table_f
            slope = (tf[-1] - tf[-2]) / (tv[-1] - tv[-2])
            v = np.where(af <= tf[-1], np.interp(af, tf, tv), tv[-1] + (af - tf[-1]) / slope)
        else:
            fb = self.blowoff_force
            v = af / self.damping if math.isinf(fb) else np.where(
                af <= fb, af / self.damping, fb / self.damping + (af - fb) / self.damping_after)
        return np.copysign(v, force)

    # -------------------------------------------------------------- faces
    def forces(self, u, u_dot, z, speed):
        x = samples(u, 1)
        f = self.series_stiffness * (x - samples(z, 1))
        return f, self.dashpot_velocity(f)

    def taylor(self) -> TaylorFace:
        ks, rate = self.series_stiffness, self.series_stiffness / self.damping
        return TaylorFace.of(ks, state_matrix=[[-rate]], input_matrix=[[rate]],
                             output_matrix=[[-ks]])

    def law_args(self) -> tuple:
        """Arguments of the compiled inverse law after the force: ``(c1, F_b, c2, table_v,
        table_f, n_table)``."""
        return (self.damping, finite_or_huge(self.blowoff_force),
                self.damping_after if self.damping_after > 0 else self.damping,
                self.table_v, self.table_f, self.table_v.size)

    def periodic_force(self, amplitude: float, omega: float, steps: int = PERIOD_STEPS
                       ) -> np.ndarray:
        """Force [N] at the midpoints of the first half period of the periodic solution under
        u = A sin ωt (the second half is its negative)."""
        args = self.law_args()
        ks = self.series_stiffness
        # RK4 on z' = g⁻¹(k_s (u - z)) is stable for h k_s / c < 2.78: refine the step for stiff
        # series springs or a soft slope beyond the blow-off (c the smallest slope of the law)
        c_min = min(args[0], args[2]) if args[5] == 0 else float(
            np.min(np.diff(args[4]) / np.diff(args[3])))
        period = 2.0 * math.pi / omega
        steps = max(steps, 2 * math.ceil(0.5 * period * ks / (2.0 * c_min)))
        if steps > 2_000_000:
            raise ValueError(f"dampers.{self.name}: series stiffness {ks:.6g} N/m against a "
                             f"damping slope of {c_min:.6g} N s/m is too stiff a Maxwell "
                             f"element for its periodic solution at {omega:.6g} rad/s")
        half = steps // 2
        buf = np.empty(half)
        # start from the periodic z(0) of the linear element: F(0) = A ω c_eq, z0 = -F(0)/k_s
        c_lin = linear_maxwell(ks, self.damping, omega).imag / omega
        z0 = -amplitude * omega * c_lin / ks
        f0 = _half_wave(z0, amplitude, omega, ks, *args, half, buf) + z0
        z1 = 0.9 * z0 - 1e-9
        f1 = _half_wave(z1, amplitude, omega, ks, *args, half, buf) + z1
        for _ in range(50):
            if f1 == f0:
                break
            z2 = z1 - f1 * (z1 - z0) / (f1 - f0)
            z0, f0 = z1, f1
            z1 = z2
            f1 = _half_wave(z1, amplitude, omega, ks, *args, half, buf) + z1
            if abs(f1) <= 1e-12 * max(amplitude, 1e-12):
                break
        # forces at the midpoints: integrate again with half steps and take odd samples
        fine = np.empty(2 * half)
        _half_wave(z1, amplitude, omega, ks, *args, 2 * half, fine)
        return fine[1::2]

    def first_harmonic(self, cycle: Cycle) -> HarmonicFace:
        """``N = k_eq + iω c_eq`` from the periodic solution at A = |û| (the linear complex
        stiffness at A = 0) under the sinusoid of the cycle's first harmonic (the cycle's
        higher harmonics are not seen by this stateful element's face); coefficients:
        amplitude, k_eq, c_eq and, with a blow-off, the peak force and whether it exceeds
        F_b."""
        amp, omega = float(cycle.amplitude[0]), cycle.omega
        entry: dict[str, Any] = {"amplitude_m": amp}
        if amp <= 0.0:
            n = complex(linear_maxwell(self.series_stiffness, self.damping, omega))
            force = np.zeros(2)
        else:
            force = self.periodic_force(amp, omega)
            half = force.size
            theta = (np.arange(half) + 0.5) * (math.pi / half)  # midpoints of the half period
            # F over the whole period is odd-symmetric: the half period carries both harmonics
            k_eq = 2.0 / (half * amp) * float(np.sum(force * np.sin(theta)))
            c_eq = 2.0 / (half * amp * omega) * float(np.sum(force * np.cos(theta)))
            n = complex(k_eq, omega * c_eq)
        entry["equivalent_stiffness"] = n.real
        entry["equivalent_damping"] = n.imag / omega
        if math.isfinite(self.blowoff_force) and not self.tabled:
            peak = float(np.abs(force).max()) if amp > 0 else 0.0
            entry["peak_force"] = peak
            entry["blowoff_active"] = bool(peak > self.blowoff_force)
        u_hat = complex(cycle.u_hat[0])
        shift = np.exp(1j * (np.angle(u_hat) + 0.5 * math.pi))

        def harmonics() -> np.ndarray:
            # the odd harmonics of the half-wave symmetric periodic force under A sin(ωt),
            # turned to the cycle's phase (u = A cos(θ + arg û) = A sin(θ + arg û + π/2))
            half = force.size
            phi = (np.arange(half) + 0.5) * (math.pi / half)
            out = np.zeros((HIGHEST_HARMONIC + 1, 1), dtype=complex)
            if amp > 0.0:
                for h in range(1, HIGHEST_HARMONIC + 1, 2):
                    out[h, 0] = 2.0 / half * np.sum(force * np.exp(-1j * h * phi)) * shift**h
            else:
                out[1, 0] = n * u_hat
            return out

        return HarmonicFace(np.array([[n]]), omega, entry,
                            state_harmonics=np.array([u_hat - n * u_hat / self.series_stiffness]),
                            harmonics=harmonics)

    def pack(self) -> MaxwellParams:
        c1, blow, c2, tv, tf, nt = self.law_args()
        return MaxwellParams(self.series_stiffness, c1, blow, c2,
                             tv if nt else np.zeros(2), tf if nt else np.zeros(2), int(nt))

    def relaxed_states(self, u: np.ndarray) -> np.ndarray:
        return np.array([float(np.asarray(u).ravel()[0])])

    def loop_extras(self, u, u_dot) -> LoopExtras:
        levels = {}
        if math.isfinite(self.blowoff_force) and not self.tabled:
            levels["blowoff_force"] = ("blow-off force", float(self.blowoff_force))
        return LoopExtras({}, levels)
