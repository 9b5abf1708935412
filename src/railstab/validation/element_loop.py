"""The exact cycles of single suspension elements beside their first-harmonic face.

:func:`element_loop` drives one element of one coordinate (a damper, a stop) with
``u = A sin ωt`` and returns its exact cycle from the element's NumPy ``forces`` face (for an
element with internal states, e.g. a hydraulic damper, its periodic solution by shooting with
``solve_ivp``, independent of the compiled periodic solution behind the damper's
``first_harmonic``) beside its first-harmonic face ``F = k_eq u + c_eq u'``: the
force-displacement loop of ``railstab element-loop`` and ``docs/suspension.md``. It works on
any registered element type of one coordinate (:mod:`railstab.vehicle.elements`).

References
----------
Alonso, A., Giménez, J. G., Gómez, E. (2011). Yaw damper modelling and its influence on
railway dynamic stability. *Veh. Syst. Dyn.* 49(9), 1367-1387 (Maxwell yaw damper).
Den Hartog, J. P. (1931). Forced vibrations with combined Coulomb and viscous friction.
*Trans. ASME* 53 (APM), 107-115.
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, root

from .._checks import positive
from ..vehicle.elements.base import Cycle, NonlinearElement
from ..vehicle.model import VehicleModel

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: samples per period of an element loop
LOOP_SAMPLES = 720


@dataclass(frozen=True)
class ElementLoop:
    """One nonlinear suspension element driven by ``u = A sin(ωt)`` over one period (SI).

    The exact cycle comes from the element's NumPy ``forces`` face (for an element with
    internal states: its periodic solution, found here by shooting with ``solve_ivp``); the
    equivalent one from the element's first-harmonic face, ``F = k_eq u + c_eq u'`` (an
    ellipse in the force-displacement plane; a straight line for a stop).

    Attributes
    ----------
    element, kind : str
        Element name and its registered kind (``"maxwell"``, ``"friction"``,
        ``"table_stop"``, ...).
    label : str
        Legend of the exact cycle (the type's ``exact_label``).
    amplitude, frequency : float
        A [m] of the element's own relative displacement and f [Hz].
    theta : numpy.ndarray
        Phase ωt over one period [rad].
    displacement, velocity : numpy.ndarray
        u [m], u' [m/s].
    force : numpy.ndarray
        Exact element force [N] (positive with u; the bodies are pushed with -t F).
    equivalent_force : numpy.ndarray
        k_eq u + c_eq u' [N].
    equivalent_stiffness, equivalent_damping : float
        k_eq [N/m], c_eq [N s/m] from the element's ``first_harmonic``.
    dissipated_energy, equivalent_dissipated_energy : float
        ∮ F du of the exact cycle and π c_eq ω A² of the ellipse [J] (equal for an exact
        first harmonic: the energy balance that defines c_eq).
    peak_force : float
        max |F| over the cycle [N].
    references : dict
        Reference curves of the element (key -> (legend, forces [N])), e.g. friction's ideal
        Coulomb law under ``coulomb_force``.
    levels : dict
        Force levels (key -> (legend, [N])), e.g. a hydraulic damper's ``blowoff_force``.
    """

    element: str
    kind: str
    label: str
    amplitude: float
    frequency: float
    theta: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    force: np.ndarray
    equivalent_force: np.ndarray
    equivalent_stiffness: float
    equivalent_damping: float
    dissipated_energy: float
    equivalent_dissipated_energy: float
    peak_force: float
    references: dict[str, tuple[str, np.ndarray]] = field(default_factory=dict)
    levels: dict[str, tuple[str, float]] = field(default_factory=dict)

    @property
    def coulomb_force(self) -> np.ndarray | None:
        """Friction: the ideal Coulomb law F_f sign(u') [N] (``force`` is its regularisation)."""
        ref = self.references.get("coulomb_force")
        return None if ref is None else ref[1]

    @property
    def blowoff_force(self) -> float | None:
        """F_b [N] of a bilinear hydraulic damper (None without a blow-off)."""
        level = self.levels.get("blowoff_force")
        return None if level is None else level[1]

    @property
    def blowoff_active(self) -> bool | None:
        """Whether the cycle reaches the blow-off force (None: no blow-off)."""
        return None if self.blowoff_force is None else bool(self.peak_force > self.blowoff_force)

    def to_dict(self, samples: bool = True) -> dict[str, Any]:
        out: dict[str, Any] = {
            "element": self.element, "kind": self.kind, "amplitude_m": self.amplitude,
            "frequency_hz": self.frequency,
            "equivalent_stiffness_n_per_m": self.equivalent_stiffness,
            "equivalent_damping_ns_per_m": self.equivalent_damping,
            "dissipated_energy_j": self.dissipated_energy,
            "equivalent_dissipated_energy_j": self.equivalent_dissipated_energy,
            "peak_force_n": self.peak_force, "blowoff_force_n": self.blowoff_force,
            "blowoff_active": self.blowoff_active,
        }
        if samples:
            out["samples"] = {"theta_rad": self.theta.tolist(),
                              "displacement_m": self.displacement.tolist(),
                              "velocity_m_per_s": self.velocity.tolist(),
                              "force_n": self.force.tolist(),
                              "equivalent_force_n": self.equivalent_force.tolist()}
            for key, (_, values) in self.references.items():
                out["samples"][f"{key}_n"] = values.tolist()
        return out

    def plot(self, title: str = "") -> Figure:
        """Force [kN] vs relative displacement [mm] over the cycle, exact and first harmonic
        (:func:`railstab.plots.suspension.plot_element_loop`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.suspension import plot_element_loop

        return plot_element_loop(self, title=title)


def element_names(model: VehicleModel) -> list[str]:
    """Names of the model's nonlinear elements of one coordinate (stops, flanges, dampers;
    model order)."""
    return [el.name for el in model.elements if el.m == 1]


def find_element(model: VehicleModel, name: str) -> NonlinearElement:
    """The element of one coordinate called ``name``; ``ValueError`` lists the names there
    are."""
    for el in model.elements:
        if el.name == name and el.m == 1:
            return el
    have = ", ".join(element_names(model)) or "none"
    raise ValueError(f"element: model {model.name!r} has no element {name!r} (elements: {have})")


def periodic_states(element: NonlinearElement, amplitude: float, omega: float) -> np.ndarray:
    """z(0) (s,) of the element's periodic solution under ``u = A sin ωt``: shooting on
    ``z(T) = z(0)`` with ``solve_ivp`` on the element's NumPy ``forces`` face, started at the
    periodic solution of its Taylor face (one state: Brent's method on a bracket widened
    around it; more: ``scipy.optimize.root``)."""
    a, w = float(amplitude), float(omega)
    period = 2.0 * math.pi / w

    def rates(t, z):
        u = np.array([[a * math.sin(w * t)]])
        ud = np.array([[a * w * math.cos(w * t)]])
        return element.forces(u, ud, z[None, :], 0.0)[1][0]

    def gap(z0: np.ndarray) -> np.ndarray:
        sol = solve_ivp(rates, (0.0, period), np.atleast_1d(z0), method="RK45", rtol=1e-11,
                        atol=1e-13 * a)
        return sol.y[:, -1] - np.atleast_1d(z0)

    face = element.taylor()
    u_hat = -1j * a  # u = A sin θ = Re(-iA e^{iθ})
    z_hat = np.linalg.solve(1j * w * np.eye(face.n_states) - face.state_matrix,
                            (face.input_matrix + 1j * w * face.input_rate_matrix)[:, 0] * u_hat)
    guess = z_hat.real
    if face.n_states > 1:
        return np.asarray(root(gap, guess, tol=1e-13 * a).x)

    def scalar_gap(z0: float) -> float:
        return float(gap(np.array([z0]))[0])

    z_lin = float(guess[0])
    g0 = scalar_gap(z_lin)
    step = max(abs(z_lin), 1e-3 * a)
    for _ in range(60):  # widen a bracket around the linear guess until the gap changes sign
        for other in (z_lin - step, z_lin + step):
            if g0 == 0.0 or scalar_gap(other) * g0 <= 0.0:
                if g0 == 0.0:
                    return guess
                return np.array([brentq(scalar_gap, min(z_lin, other), max(z_lin, other),
                                        xtol=1e-13 * a)])
        step *= 2.0
    raise ValueError(f"{element.name}: no periodic solution found at A = {a:.6g} m, "
                     f"ω = {w:.6g} rad/s")


def element_loop(model: VehicleModel, name: str, amplitude: float, frequency: float,
                 samples: int = LOOP_SAMPLES) -> ElementLoop:
    """The exact and the first-harmonic cycles of element ``name`` (see :class:`ElementLoop`).

    Parameters
    ----------
    model : VehicleModel
        The vehicle holding the element.
    name : str
        An element of one coordinate (``element_names``), e.g. ``"yaw_damper_frame1"``.
    amplitude : float
        A [m] of the element's relative displacement u = A sin(ωt).
    frequency : float
        f [Hz], ω = 2π f.
    samples : int
        Points per period.

    References
    ----------
    Alonso, Giménez & Gómez (2011) (the yaw damper's periodic cycle and its equivalent
    stiffness and damping); Den Hartog (1931) (c_eq = 4 F_f/(π A ω)); Gelb & Vander Velde
    (1968) ch. 2 (describing functions of stops).
    """
    a = positive("amplitude", amplitude)
    f = positive("frequency", frequency)
    if int(samples) != samples or samples < 16:
        raise ValueError(f"samples must be an integer >= 16, got {samples!r}")
    el = find_element(model, name)
    omega = 2.0 * math.pi * f
    theta = np.arange(int(samples)) * (2.0 * math.pi / samples)
    u = a * np.sin(theta)
    ud = a * omega * np.cos(theta)
    if el.n_states:
        z0 = periodic_states(el, a, omega)

        def rates(t, z):
            uu = np.array([[a * math.sin(omega * t)]])
            vv = np.array([[a * omega * math.cos(omega * t)]])
            return el.forces(uu, vv, z[None, :], 0.0)[1][0]

        sol = solve_ivp(rates, (0.0, 2.0 * math.pi / omega), z0, method="RK45", rtol=1e-11,
                        atol=1e-13 * a, dense_output=True)
        z = sol.sol(theta / omega).T
    else:
        z = np.zeros((theta.size, 0))
    force = el.forces(u[:, None], ud[:, None], z, 0.0)[0][:, 0]
    face = el.first_harmonic(Cycle.harmonic([-1j * a], omega, 0.0))
    k_eq = float(face.equivalent_stiffness[0, 0])
    c_eq = float(face.equivalent_damping[0, 0])
    extras = el.loop_extras(u, ud)
    dt = 2.0 * math.pi / omega / samples
    return ElementLoop(el.name, el.kind, el.exact_label, a, f, theta, u, ud, force,
                       k_eq * u + c_eq * ud, k_eq, c_eq, float(np.sum(force * ud) * dt),
                       float(math.pi * c_eq * omega * a * a), float(np.abs(force).max()),
                       dict(extras.references), dict(extras.levels))
