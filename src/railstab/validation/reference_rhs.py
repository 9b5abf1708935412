"""A plain-NumPy right-hand side of the nonlinear vehicle model, for validation and benchmarks.

This is what a user would write instead of the compiled :func:`railstab.vehicle.rhs.vehicle_rhs`:
the model's equations assembled in NumPy from the ``forces`` face of every nonlinear element
(:mod:`railstab.vehicle.elements`: plain NumPy, written independently of the compiled kernels;
elements with the same law, e.g. the contacts of wheelsets with equal loads, in one call),
for :func:`railstab.numerics.integrate.integrate_reference` (``scipy.integrate.solve_ivp``).

Shared with the compiled path (validated by their own tests): the assembled ``M, C, K`` of the
linear suspension, the elements' coordinates ``T`` and parameters, the contact table (geometry
vs lateral displacement) and, at set-up, the Hertz and Kalker functions of
:mod:`railstab.contact` through their Python API. Written anew (in the elements' ``forces``
and here): interpolation of the geometry, normal loads and the N^(1/3) scaling of the ellipse,
the creepages, Kalker's linear law and the Shen-Hedrick-Elkins saturation, the force and moment
resultants, the laws of stops and dampers (the inverse dashpot law of the hydraulic dampers
with series stiffness — bilinear with blow-off or a force-velocity table — and the
regularised Coulomb friction), and the track irregularity
(:func:`railstab.vehicle.irregularity.rail_shift`). FASTSIM and Polach, not re-implemented, go
through the public ``railstab.contact.creep_forces``.

Equations (track axes, left wheel s = +1 at +y; positive creepage, negative force on the wheel),
state ``x = (q, q', z)`` with ``z`` the internal states of the elements:

    M q'' = -K q - C q' - Σ_elements Tᵀ f(u, u', z),   u = T q (relative to the rail for
    elements against the track),   z' = g(u, u', z)
    contact: f = -(F_y, M_z),  N = Q / cos γ,   a, b = (a, b)(Q) (N/Q)^(1/3)
    ξ = (r0 - r)/r0 - y_c ψ'/V,   η = (y'/V - ψ)/cos γ,   φ = ψ' cos γ / V - s sin(γ - s φ_w)/r0
    F_y = Σ (-s N sin γ + F_η cos γ),   M_z = Σ (-y_c F_ξ + M_φ cos γ)
    hydraulic damper:  f = k_s (u - z),   z' = g⁻¹(f)
                (g⁻¹(F) = F/c1 for |F| <= F_b, else sign F (F_b/c1 + (|F| - F_b)/c2))
    friction:   f = F_f tanh(u' / v_r)

References
----------
Garg, V. K., Dukkipati, R. V. (1984). *Dynamics of railway vehicle systems*, ch. 4-5.
Shen, Z. Y., Hedrick, J. K., Elkins, J. A. (1983). A comparison of alternative creep force
models for rail vehicle dynamic analysis. Proc. 8th IAVSD Symposium, 591-605.
Kalker, J. J. (1990). *Three-dimensional elastic bodies in rolling contact*, Kluwer.
Alonso, A., Giménez, J. G., Gómez, E. (2011). Yaw damper modelling and its influence on
railway dynamic stability. *Veh. Syst. Dyn.* 49(9), 1367-1387 (Maxwell yaw damper).
Den Hartog, J. P. (1931). Forced vibrations with combined Coulomb and viscous friction.
*Trans. ASME* 53 (APM), 107-115.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from ..vehicle.elements.base import NonlinearElement, same_law
from ..vehicle.irregularity import rail_shift
from ..vehicle.model import VehicleModel


class ReferenceRHS:
    """``f(t, x) -> dx/dt`` of the nonlinear model at ``speed`` [m/s] in plain NumPy (SI).

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    speed : float
        [m/s].
    irregularity_amplitude, irregularity_wavelength : float
        A single full-sine lateral track irregularity [m], [m] (as in the compiled path).
    track : TrackIrregularity, optional
        Irregular track (:class:`railstab.track.TrackIrregularity`): its alignment shifts
        the rails, its gauge deviation and cross-level reach the elements against the track
        whose ``forces`` face takes them (``track_inputs``: the contact, the flange), each
        sampled by :func:`hermite_samples` under each wheelset.
    """

    def __init__(self, model: VehicleModel, speed: float, irregularity_amplitude: float = 0.0,
                 irregularity_wavelength: float = 20.0, track=None) -> None:
        self.track = track
        self.model = model
        self.n = model.n_dof
        self.n_states = model.n_states
        self.speed = float(speed)
        self.minv = np.linalg.inv(model.mass)
        self.k = model.stiffness
        self.c = model.damping
        self.lags = model.wheelset_lags
        self.irr_a = float(irregularity_amplitude)
        self.irr_l = float(irregularity_wavelength)
        # the elements in batches of one law (same type and parameters: one call of its
        # ``forces`` face with the samples of every member): their rows of T (P, m, n), rail
        # columns (P, m), wheelsets (P,) (0 where the rail column is 0) and states (P, s)
        groups: list[tuple[NonlinearElement, list[int]]] = []
        for e, el in enumerate(model.elements):
            for law, members in groups:
                if same_law(law, el):
                    members.append(e)
                    break
            else:
                groups.append((el, [e]))
        self.batches = []
        for law, members in groups:
            els = [model.elements[e] for e in members]
            t = np.array([el.coordinates for el in els])
            rails = np.zeros(t.shape[:2])
            wheelsets = np.zeros(len(els), dtype=int)
            for i, el in enumerate(els):
                if el.track_wheelset is not None:
                    wheelsets[i] = el.track_wheelset
                    rails[i] = el.coordinates[:, model.wheelsets[el.track_wheelset].i_y]
            states = np.array([np.arange(model.state_offsets[e], model.state_offsets[e]
                                         + law.n_states) for e in members], dtype=int)
            self.batches.append((law, t, rails, wheelsets, states.reshape(len(els), -1)))
        for law, t, _, _, states in self.batches:  # set-up cost (the contact's tables) here
            law.forces(np.zeros(t.shape[:2]), np.zeros(t.shape[:2]), np.zeros(states.shape),
                       self.speed)
        self.n_calls = 0

    def rail_shift(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Lateral rail position [m] and its rate [m/s] under each wheelset at time ``t`` [s]."""
        shift, rate = rail_shift(self.lags, self.speed, t, self.irr_a, self.irr_l)
        if self.track is not None:
            y, slope = self.track_component("alignment", t)
            shift, rate = shift + y, rate + self.speed * slope
        return shift, rate

    def track_component(self, name: str, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Value [m] and slope [-] of the track's component ``name`` under each wheelset at
        time ``t`` [s]."""
        tr = self.track
        s = self.speed * float(t) - np.asarray(self.lags, dtype=float)
        return hermite_samples(float(tr.distance[0]), tr.step, tr.component(name), s)

    def element_forces(self, t: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Generalized forces ``-Σ Tᵀ f`` of the nonlinear elements [N, N m] and the rates of
        their internal states at (t, x)."""
        n = self.n
        q, qd = x[:n], x[n:2 * n]
        shift, rate = self.rail_shift(t)
        gauge = cross = None
        if self.track is not None:
            gauge = self.track_component("gauge", t)[0]
            cross = self.track_component("cross_level", t)[0]
        force = np.zeros(n)
        zd = np.zeros(x.size)
        for law, t_el, rails, wheelsets, states in self.batches:
            u = t_el @ q - rails * shift[wheelsets][:, None]
            ud = t_el @ qd - rails * rate[wheelsets][:, None]
            if gauge is not None and getattr(law, "track_inputs", False):
                on = np.any(rails != 0.0, axis=1)  # the batch's members against the track
                f, z_dot = law.forces(u, ud, x[states], self.speed,
                                      track=(np.where(on, gauge[wheelsets], 0.0),
                                             np.where(on, cross[wheelsets], 0.0)))
            else:
                f, z_dot = law.forces(u, ud, x[states], self.speed)
            force -= np.einsum("pmn,pm->n", t_el, f)
            zd[states] = z_dot
        return force, zd[2 * n:]

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        self.n_calls += 1
        n = self.n
        if x.shape != (self.n_states,):
            raise ValueError(f"x: {self.n_states} states expected, got shape {x.shape}")
        q, qd = x[:n], x[n:2 * n]
        nonlinear, zd = self.element_forces(t, x)
        force = -self.k @ q - self.c @ qd + nonlinear
        return np.concatenate((qd, self.minv @ force, zd))


def hermite_samples(s0: float, ds: float, y: np.ndarray, s: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Value and slope d/ds of samples ``y`` [m] (from ``s0`` in steps ``ds`` [m]) at
    distances ``s`` [m]: the cubic Hermite interpolant with the central-difference (Catmull-
    Rom) slopes, zero samples taken beyond both ends and zero outside ``[s0, s0 + (n-1) ds)``
    (``scipy.interpolate.CubicHermiteSpline``: written apart from the compiled
    ``sampled_alignment``)."""
    y = np.asarray(y, dtype=float)
    padded = np.concatenate(([0.0], y, [0.0]))
    slopes = 0.5 * (padded[2:] - padded[:-2]) / ds
    grid = s0 + ds * np.arange(y.size)
    spline = CubicHermiteSpline(grid, y, slopes, extrapolate=False)
    s = np.asarray(s, dtype=float)
    inside = (s >= grid[0]) & (s < grid[-1])
    value = np.where(inside, np.nan_to_num(spline(s)), 0.0)
    slope = np.where(inside, np.nan_to_num(spline(s, 1)), 0.0)
    return value, slope


def reference_rhs(model: VehicleModel, speed: float, irregularity_amplitude: float = 0.0,
                  irregularity_wavelength: float = 20.0, track=None
                  ) -> Callable[[float, np.ndarray], np.ndarray]:
    """The plain-NumPy ``f(t, x)`` of ``model`` at ``speed`` [m/s] (see :class:`ReferenceRHS`)."""
    return ReferenceRHS(model, speed, irregularity_amplitude, irregularity_wavelength, track)
