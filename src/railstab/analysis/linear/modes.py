"""The linear (Taylor) method, part 1: the state matrix and the eigenmodes at one speed.

Every nonlinear element is replaced by its Taylor face at the centred equilibrium; the
first-order form ``x' = A(V) x`` with ``x = (q, q')`` and

    A = [[0, I], [-M^-1 K(V), -M^-1 C(V)]]

gives eigenvalues ``λ = -ζ ω_n ± i ω_d`` and the modes (:class:`Mode`, :func:`modes_of`), among
them the hunting mode (:func:`hunting_mode_of`). The sweep over speeds and the critical speed are
in :mod:`railstab.analysis.linear.critical`.

References
----------
Wickens, A. H. (2003). *Fundamentals of rail vehicle dynamics*, ch. 3-5.
Alonso, A., Giménez, J. G. (seed paper), §2 (the Taylor method).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._checks import positive
from ...units import KMH
from ...vehicle.load import as_model
from ...vehicle.model import VehicleModel


def state_matrix(model: VehicleModel, speed: float) -> np.ndarray:
    """First-order state matrix A(V) [1/s] of the Taylor-linearised model at ``speed`` [m/s].

    States ``(q, q', z)``: ``z`` are the internal states of the elements that have them (the
    dashpot displacements of dampers with series stiffness), which make the linearised model
    first order. Each such element's Taylor face ``f ≈ K u + C u' + D z``,
    ``z' ≈ A z + B u + B_r u'`` (``u = T q``) enters generically: ``Tᵀ K T`` in the stiffness,
    ``-M⁻¹ Tᵀ D`` on its states, ``(B T, B_r T, A)`` in its rows.
    """
    mass, damping, stiffness = model.linear_matrices(speed)
    with_states = [(el, face, k) for el, face, k in zip(
        model.elements, model.taylor_faces, model.state_offsets, strict=True) if face.n_states]
    if not with_states:
        return first_order_matrix(mass, damping, stiffness)
    n, size = model.n_dof, model.n_states
    minv = np.linalg.inv(mass)
    k_full = stiffness.copy()
    c_full = damping.copy()
    a = np.zeros((size, size))
    for el, face, k in with_states:
        t, z = el.coordinates, slice(k, k + face.n_states)
        k_full += t.T @ face.stiffness @ t
        if np.any(face.damping) or np.any(face.damping_per_speed):
            c_full += t.T @ face.damping_at(speed) @ t
        a[n:2 * n, z] = -minv @ (t.T @ face.output_matrix)  # the element pulls on the bodies
        a_z, b_z, b_rz = face.state_equation(speed)
        a[z, :n] = b_z @ t
        a[z, n:2 * n] = b_rz @ t
        a[z, z] = a_z
    a[:n, n:2 * n] = np.eye(n)
    a[n:2 * n, :n] = -minv @ k_full
    a[n:2 * n, n:2 * n] = -minv @ c_full
    return a


def first_order_matrix(mass: np.ndarray, damping: np.ndarray, stiffness: np.ndarray
                       ) -> np.ndarray:
    """``A = [[0, I], [-M^-1 K, -M^-1 C]]`` [1/s] of ``M q'' + C q' + K q = 0``, ``x = (q, q')``."""
    n = mass.shape[0]
    minv = np.linalg.inv(mass)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -minv @ stiffness
    a[n:, n:] = -minv @ damping
    return a


@dataclass(frozen=True)
class Mode:
    """One eigenmode of the linearised model at one speed.

    Attributes
    ----------
    eigenvalue : complex
        λ [1/s].
    frequency_hz : float
        Damped frequency Im(λ)/(2π) [Hz].
    damping_ratio : float
        ζ = -Re(λ)/|λ| [-] (negative: unstable).
    shape : numpy.ndarray
        Complex amplitudes of the generalized coordinates q, scaled so that the largest
        wheelset lateral amplitude is 1 m with zero phase (or the largest entry, if the mode
        does not move the wheelsets).
    dof_names : tuple of str
        Names of the coordinates.
    """

    eigenvalue: complex
    frequency_hz: float
    damping_ratio: float
    shape: np.ndarray
    dof_names: tuple[str, ...]
    wheelset_energy: float = 0.0
    mass_diagonal: np.ndarray | None = None
    kinematic_residual: float = math.inf

    def describe(self, threshold: float = 0.05) -> list[dict[str, Any]]:
        """Dominant DOFs: name, amplitude [m or rad per m of reference], phase [deg]."""
        mags = np.abs(self.shape)
        scale = mags.max() if mags.max() > 0 else 1.0
        out = []
        for i in np.argsort(-mags):
            if mags[i] < threshold * scale:
                break
            out.append({"dof": self.dof_names[i], "amplitude": float(mags[i]),
                        "phase_deg": float(np.degrees(np.angle(self.shape[i])))})
        return out

    def label(self) -> str:
        """A short name from the two DOFs with most kinetic energy, e.g. ``'ws1.y/frame.y'``."""
        mass = self.mass_diagonal if self.mass_diagonal is not None else np.ones(len(self.shape))
        energy = mass * np.abs(self.shape) ** 2
        order = np.argsort(-energy)
        names = [self.dof_names[order[0]]]
        if len(order) > 1 and energy[order[1]] > 0.3 * energy[order[0]]:
            names.append(self.dof_names[order[1]])
        return "/".join(names)

    def to_dict(self) -> dict[str, Any]:
        return {
            "eigenvalue": [float(self.eigenvalue.real), float(self.eigenvalue.imag)],
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "label": self.label(),
            "wheelset_energy_fraction": self.wheelset_energy,
            "shape": self.describe(),
        }


#: smallest wheelset share of a mode's kinetic energy for it to count as a hunting mode
HUNTING_ENERGY_SHARE = 0.10
#: largest kinematic residual (lateral creepage per unit yaw) of a hunting mode
KINEMATIC_LIMIT = 0.5


def hunting_mode_of(modes: list[Mode]) -> Mode:
    """The hunting mode among ``modes``.

    Among the oscillatory modes in which the wheelsets carry at least ``HUNTING_ENERGY_SHARE``
    of the kinetic energy, those whose wheelset motion is close to kinematic rolling
    (``Mode.kinematic_residual`` = Σ|λ y/V − ψ|² / Σ|ψ|² below ``KINEMATIC_LIMIT``); of these
    the least damped; without such a mode the most nearly kinematic one. The hunting mode of a
    bogie vehicle shares its energy about equally between wheelsets and frames, and at low
    speed a frame-yaw mode can be as little damped as it: both criteria are needed.
    (Klingel's kinematic motion has y' = V ψ, residual 0; hunting modes of the built-in
    models have 0.1-0.3, other modes about 1 and more.)
    """
    moving = [m for m in modes if m.wheelset_energy >= HUNTING_ENERGY_SHARE] or list(modes)
    near = [m for m in moving if m.kinematic_residual < KINEMATIC_LIMIT]
    if near:
        return min(near, key=lambda m: m.damping_ratio)
    return min(moving, key=lambda m: m.kinematic_residual)


def modes_of(model: VehicleModel, eigenvalues: np.ndarray, vectors: np.ndarray,
             speed: float | None = None) -> list[Mode]:
    """The :class:`Mode` of every eigenpair (columns of ``vectors``, first ``n_dof`` rows = q):
    shapes scaled to the largest wheelset lateral entry, the wheelsets' share of the kinetic
    energy and, given ``speed`` [m/s], the kinematic residual."""
    n = model.n_dof
    ws_psi = [ws.i_psi for ws in model.wheelsets]
    ws_idx = [i for ws in model.wheelsets for i in (ws.i_y, ws.i_psi)]
    ws_y = [ws.i_y for ws in model.wheelsets]
    diag_m = np.diag(model.mass)
    modes = []
    for lam, vec in zip(eigenvalues, vectors.T, strict=True):
        q = vec[:n]
        ref = ws_y[int(np.argmax(np.abs(q[ws_y])))]
        if abs(q[ref]) < 1e-12 * max(np.abs(q).max(), 1e-300):
            ref = int(np.argmax(np.abs(q)))
        shape = q / q[ref] if abs(q[ref]) > 0 else q
        energy = diag_m * np.abs(shape) ** 2
        ws_energy = float(energy[ws_idx].sum() / energy.sum()) if energy.sum() > 0 else 0.0
        mag = abs(lam)
        zeta = float(-lam.real / mag) if mag > 0 else 0.0
        residual = math.inf
        if speed is not None:
            psi = shape[ws_psi]
            eta = lam * shape[ws_y] / speed - psi
            residual = float(np.sum(np.abs(eta) ** 2) / max(float(np.sum(np.abs(psi) ** 2)),
                                                             1e-300))
        modes.append(Mode(complex(lam), float(abs(lam.imag) / (2 * np.pi)), zeta, shape,
                          model.dof_names, ws_energy, diag_m, residual))
    return modes


@dataclass(frozen=True)
class EigenAnalysis:
    """Eigenvalues and modes at one speed; oscillatory modes (Im λ > 0) sorted by frequency."""

    speed: float
    modes: tuple[Mode, ...]
    eigenvalues: np.ndarray

    @property
    def max_real_part(self) -> float:
        """Largest real part of all eigenvalues [1/s]."""
        return float(self.eigenvalues.real.max())

    def least_damped(self) -> Mode:
        """The oscillatory mode with the lowest damping ratio."""
        return min(self.modes, key=lambda m: m.damping_ratio)

    def hunting_mode(self) -> Mode:
        """The hunting mode at this speed (see :func:`hunting_mode_of`)."""
        return hunting_mode_of(list(self.modes))

    def to_dict(self) -> dict[str, Any]:
        return {"speed_ms": self.speed, "speed_kmh": self.speed * KMH,
                "modes": [m.to_dict() for m in self.modes]}


def eigen(model: VehicleModel, speed: float) -> EigenAnalysis:
    """Eigen-analysis of the Taylor-linearised model at ``speed`` [m/s] (``model``: a
    VehicleModel, or what :func:`railstab.vehicle.load.as_model` takes)."""
    model = as_model(model)
    v = positive("speed", speed)
    lam, vec = np.linalg.eig(state_matrix(model, v))
    keep = lam.imag > 1e-6 * np.maximum(1.0, np.abs(lam))
    modes = sorted(modes_of(model, lam[keep], vec[:, keep], v), key=lambda m: m.frequency_hz)
    return EigenAnalysis(v, tuple(modes), lam)
