"""The quasilinear method under random excitation: statistical linearisation of the contact.

On irregular track the wheelsets do not run a limit cycle but a random, nearly Gaussian
motion. Following Hedrick and Cooperrider's work for the US FRA (statistical linearisation of
the wheel-rail contact), each nonlinear function of the wheelset's lateral displacement
relative to its rails — rolling radii, contact angles, roll, contact patch — is replaced by its
random-input describing function, Booton's equivalent gain ``E[g(y) y] / σ²`` for a Gaussian
displacement of standard deviation σ (``contact.linearisation = gaussian``,
:func:`railstab.vehicle.wheel_rail.gaussian_slopes`). The equivalent linear model is driven by
the track's lateral alignment under each wheelset in turn (a delay ``l_w / V`` behind the
leading one); its response spectrum gives σ again, and the two are iterated to a fixed point:

    x̂(ω) = (iω I - A_σ)⁻¹ b(ω) ŷ_r(ω),   b(ω) = Σ_w e^{-iω l_w/V} [0; M⁻¹ Tᵀ (K_f + iω C_f) r_w]
    σ_w² = ∫ |ŷ_w(VΩ) - e^{-iVΩ l_w/V}|² S(Ω) dΩ   over the wavelength band

with ``S(Ω)`` the one-sided alignment spectrum [m²/(rad/m)] (ω = V Ω, so S dΩ is the
temporal spectrum's S_t dω). The rms of every output follows from the same integral: the
wheelset's displacement relative to its rails and the sum of guiding forces ΣY. The creep law
is kept at its Taylor (small-creepage) tangent: only the geometry is linearised statistically.

References
----------
Hedrick, J. K., Cooperrider, N. K. et al. (1978). *The application of quasi-linearization
techniques to rail vehicle dynamic analyses*, report DOT-TSC-902, US DOT / FRA. Booton, R. C.
(1954), *IRE Trans. Circuit Theory* 1(1), 9-18. Gelb, A., Vander Velde, W. E. (1968).
*Multiple-input describing functions and nonlinear system design*, ch. 6. Newland, D. E.
(1993). *An introduction to random vibrations, spectral and wavelet analysis*, ch. 7
(response of linear systems to stationary random input).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ... import _checks
from ...track import get_spectrum
from ...vehicle.load import load
from ...vehicle.model import VehicleModel
from ..linear.modes import state_matrix

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: the standard deviation the iteration starts from [m]
START_SIGMA = 1.0e-3
#: relative change of σ between iterations at which the fixed point is reached
SIGMA_TOL = 1.0e-3
MAX_ITERATIONS = 40
#: points of the wavenumber grid (logarithmic) over the band
N_OMEGA = 1200


@dataclass(frozen=True)
class RandomResponse:
    """The statistically linearised response to a track spectrum at one speed (SI).

    ``sigma_y`` (k,) rms of each wheelset's lateral displacement relative to its rails [m];
    ``sigma_sum_y`` (k,) rms of ΣY [N]; ``sigma_iterations`` the σ of every iteration
    (the leading wheelset's); ``converged``, ``message``."""

    speed: float
    spectrum: str
    band: tuple[float, float]
    sigma_y: np.ndarray
    sigma_sum_y: np.ndarray
    converged: bool
    message: str
    iterations: int
    sigma_history: list[float] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"speed_ms": self.speed, "spectrum": self.spectrum, "band_m": list(self.band),
                "sigma_y_m": [float(v) for v in self.sigma_y],
                "sigma_sum_y_N": [float(v) for v in self.sigma_sum_y],
                "converged": self.converged, "message": self.message,
                "iterations": self.iterations, "sigma_history_m": self.sigma_history}

    def plot(self, title: str = "") -> Figure:
        """The rms displacement [mm] and ΣY [kN] of each wheelset, and the σ of the
        linearisation per iteration [mm] (:func:`railstab.plots.track.plot_random_response`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ...plots.track import plot_random_response

        return plot_random_response(self, title=title)


def _linearised(model: VehicleModel, sigma: float) -> VehicleModel:
    params = dict(model.params)
    params["contact"] = dict(params["contact"], linearisation="gaussian",
                             linearisation_amplitude=float(sigma))
    return load(params)


def linear_response(model: VehicleModel, speed: float, omega_spatial: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Transfer functions from the track's lateral alignment at the leading wheelset to each
    wheelset's displacement relative to its rails (k, n_Ω) [-] and to its ΣY (k, n_Ω) [N/m], at
    the wavenumbers ``omega_spatial`` [rad/m], for the Taylor-linearised ``model``."""
    n, size = model.n_dof, model.n_states
    a = state_matrix(model, speed)
    minv = np.linalg.inv(model.mass)
    ws = model.wheelsets
    lags = model.wheelset_lags
    faces = [(el, face) for el, face in zip(model.elements, model.taylor_faces, strict=True)
             if el.track_wheelset is not None and not face.n_states]
    out_y = np.empty((len(ws), omega_spatial.size), dtype=complex)
    out_f = np.empty((len(ws), omega_spatial.size), dtype=complex)
    eye = np.eye(size)
    for j, big_omega in enumerate(omega_spatial):
        w = speed * big_omega
        delay = np.exp(-1j * w * lags / speed)
        b = np.zeros(size, dtype=complex)
        for el, face in faces:
            k = el.track_wheelset
            r = el.coordinates[:, ws[k].i_y]
            gain = (face.stiffness + 1j * w * face.damping_at(speed)) @ r
            b[n:2 * n] += delay[k] * (minv @ (el.coordinates.T @ gain))
        x = np.linalg.solve(1j * w * eye - a, b)
        q, qd = x[:n], x[n:2 * n]
        for k, wk in enumerate(ws):
            out_y[k, j] = q[wk.i_y] - delay[k]
        forces = np.zeros(len(ws), dtype=complex)
        for el, face in faces:
            k = el.track_wheelset
            r = el.coordinates[:, ws[k].i_y]
            u = el.coordinates @ q - r * delay[k]
            ud = el.coordinates @ qd - r * (1j * w * delay[k])
            f = face.stiffness @ u + face.damping_at(speed) @ ud
            forces[k] -= f @ el.coordinates[:, ws[k].i_y]  # the track on the wheelset
        out_f[:, j] = forces
    return out_y, out_f


def random_response(model: VehicleModel, speed: float, spectrum: str = "erri-high",
                    band: tuple[float, float] = (3.0, 70.0), *, tol: float = SIGMA_TOL,
                    max_iterations: int = MAX_ITERATIONS) -> RandomResponse:
    """Rms response of ``model`` at ``speed`` [m/s] to the lateral alignment of ``spectrum``
    over the wavelength ``band`` [m], by statistical linearisation of the contact geometry
    (module docstring), iterated until σ changes by less than ``tol``.

    Returns a :class:`RandomResponse`; ``converged`` False if the fixed point is not reached
    in ``max_iterations`` or the linearised model is unstable at ``speed`` (no stationary
    response: then the rms is infinite and reported as NaN).
    """
    v = _checks.positive("speed", speed)
    spec = get_spectrum(spectrum)
    lo, hi = float(band[0]), float(band[1])
    if not 0.0 < lo < hi:
        raise ValueError(f"band: (λ_min, λ_max) with 0 < λ_min < λ_max [m], got {band!r}")
    omega = np.geomspace(2.0 * math.pi / hi, 2.0 * math.pi / lo, N_OMEGA)
    density = spec.density("alignment", omega)
    sigma = START_SIGMA
    history: list[float] = []
    k = len(model.wheelsets)
    sig_y = np.full(k, math.nan)
    sig_f = np.full(k, math.nan)
    for it in range(1, max_iterations + 1):
        lin = _linearised(model, sigma)
        if np.linalg.eigvals(state_matrix(lin, v)).real.max() >= 0.0:
            return RandomResponse(v, spectrum, (lo, hi), np.full(k, math.nan),
                                  np.full(k, math.nan), False,
                                  f"the linearised model is unstable at {v:.6g} m/s (σ = "
                                  f"{sigma * 1e3:.3g} mm): no stationary response", it, history)
        h_y, h_f = linear_response(lin, v, omega)
        sig_y = np.sqrt(np.trapezoid(np.abs(h_y) ** 2 * density, omega, axis=1))
        sig_f = np.sqrt(np.trapezoid(np.abs(h_f) ** 2 * density, omega, axis=1))
        new = float(sig_y.max())
        history.append(new)
        if abs(new - sigma) <= tol * sigma:
            return RandomResponse(v, spectrum, (lo, hi), sig_y, sig_f, True,
                                  f"fixed point of σ in {it} iterations", it, history)
        sigma = 0.5 * (sigma + new) if it > 8 else new
    return RandomResponse(v, spectrum, (lo, hi), sig_y, sig_f, False,
                          f"σ not converged in {max_iterations} iterations", max_iterations,
                          history)
