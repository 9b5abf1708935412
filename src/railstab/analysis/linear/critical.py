"""The linear (Taylor) method, part 2: eigenvalues vs speed and the linear critical speed.

The critical speed is the lowest speed at which any eigenvalue of the state matrix
(:func:`~railstab.analysis.linear.modes.state_matrix`) has a non-negative real part (a Hopf
point for a complex pair), located by Brent's method on the largest real part after a scan
over a speed grid.

References
----------
Wickens, A. H. (2003). *Fundamentals of rail vehicle dynamics*, ch. 3-5.
Alonso, A., Giménez, J. G. (seed paper), §2 (the Taylor method).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.optimize import brentq, linear_sum_assignment

from ... import limits
from ..._checks import increasing_positive, positive
from ...vehicle.load import as_model
from ...vehicle.model import VehicleModel
from ..results import CriticalSpeedResult
from ..status import Status
from .modes import KMH, eigen, modes_of, state_matrix

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: lowest and highest speed [m/s] of the linear and quasilinear critical-speed searches unless
#: given: 1 m/s, and 150 m/s = 540 km/h, above every service speed
V_MIN, V_MAX = 1.0, 150.0
#: highest speed [m/s] scanned where the linear critical speed only serves as a reference (the
#: nonlinear search range, the bifurcation grid): twice V_MAX, so that a vehicle whose linear
#: critical speed lies above V_MAX still gets one
V_MAX_REFERENCE = 300.0
#: the definition of the linear critical speed (every result states it)
DEFINITION = ("Hopf point of the Taylor-linearised model: the lowest speed at which a mode "
              "has zero damping")


@dataclass(frozen=True)
class EigenSweep:
    """Eigenvalues vs speed with modes tracked across the speeds (not re-sorted).

    ``eigenvalues[k, j]`` is mode ``j`` at ``speeds[k]`` [1/s]; only one eigenvalue of each
    complex-conjugate pair is kept (Im ≥ 0). ``labels[j]`` names mode ``j`` by its dominant
    DOF at the first speed.
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray
    labels: tuple[str, ...]
    wheelset_energy: np.ndarray

    @property
    def damping_ratio(self) -> np.ndarray:
        lam = self.eigenvalues
        return -lam.real / np.maximum(np.abs(lam), 1e-300)

    @property
    def frequency_hz(self) -> np.ndarray:
        return np.abs(self.eigenvalues.imag) / (2 * np.pi)

    #: the columns of :meth:`iter_rows`
    ROW_FIELDS = ("speed_ms", "speed_kmh", "mode", "label", "real", "imag", "frequency_hz",
                  "damping_ratio")

    def iter_rows(self) -> Iterator[dict[str, Any]]:
        """One row per (speed, mode), made as they are consumed (for large sweeps)."""
        zeta, freq = self.damping_ratio, self.frequency_hz
        for k, v in enumerate(self.speeds):
            for j, label in enumerate(self.labels):
                yield {"speed_ms": float(v), "speed_kmh": float(v * KMH), "mode": j,
                       "label": label, "real": float(self.eigenvalues[k, j].real),
                       "imag": float(self.eigenvalues[k, j].imag),
                       "frequency_hz": float(freq[k, j]), "damping_ratio": float(zeta[k, j])}

    def to_rows(self) -> list[dict[str, Any]]:
        """One row per (speed, mode) for CSV output."""
        return list(self.iter_rows())

    def plot(self, title: str = "", max_frequency_hz: float = 30.0,
             critical_speed_ms: float | None = None) -> Figure:
        """Root locus, damping ratio and frequency vs speed
        (:func:`railstab.plots.linear.plot_eigen_sweep`).

        Parameters
        ----------
        title : str
            Figure title.
        max_frequency_hz : float
            Modes whose frequency exceeds this [Hz] are left out.
        critical_speed_ms : float, optional
            Drawn as a vertical line [m/s].

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ...plots.linear import plot_eigen_sweep

        return plot_eigen_sweep(self, title=title, max_frequency_hz=max_frequency_hz,
                                critical_speed_ms=critical_speed_ms)


def eigen_sweep(model: VehicleModel, speeds: np.ndarray,
                progress: Callable[[int, int], None] | None = None) -> EigenSweep:
    """Eigenvalues at every speed [m/s], tracked by eigenvalue proximity and mode shape (MAC).

    At most :data:`railstab.limits.MAX_EIGEN_SPEEDS` speeds; ``progress(done, total)`` is called
    after every speed.
    """
    model = as_model(model)
    if isinstance(speeds, (str, bytes)):
        raise ValueError(f"speeds: must be an array of speeds [m/s], got the text {speeds!r}"[:200]
                         + " (a START:STOP:STEP text is for the command line; here use "
                           "numpy.arange or numpy.linspace)")
    limits.check_count("speeds", np.size(speeds), limits.MAX_EIGEN_SPEEDS, "speeds",
                       " of one eigenvalue sweep; use a coarser step")
    speeds = increasing_positive("speeds", speeds)
    n2 = state_matrix(model, float(speeds[0])).shape[0]
    all_lam = np.empty((speeds.size, n2), dtype=complex)
    prev_lam = prev_vec = None
    energy = np.empty((speeds.size, n2))
    labels_k: list[list[str]] = []
    for k, v in enumerate(speeds):
        lam, vec = np.linalg.eig(state_matrix(model, v))
        vec = vec / np.linalg.norm(vec, axis=0)
        if prev_lam is not None:
            scale = np.maximum(np.abs(prev_lam)[:, None], 1e-9)
            dist = np.abs(prev_lam[:, None] - lam[None, :]) / scale
            mac = np.abs(prev_vec.conj().T @ vec) ** 2
            _, cols = linear_sum_assignment(dist + (1.0 - mac))
            lam, vec = lam[cols], vec[:, cols]
        modes_k = modes_of(model, lam, vec, v)
        energy[k] = [m.wheelset_energy for m in modes_k]
        labels_k.append([m.label() for m in modes_k])
        all_lam[k] = lam
        prev_lam, prev_vec = lam, vec
        if progress is not None:
            progress(k + 1, speeds.size)
    # keep one of each conjugate pair: the members with Im >= 0 at the first speed
    keep = np.flatnonzero(all_lam[0].imag >= 0.0)
    lam_kept = all_lam[:, keep].copy()
    lam_kept.imag = np.abs(lam_kept.imag)
    # each mode is named by its shape where it is least damped while oscillating
    zeta = -lam_kept.real / np.maximum(np.abs(lam_kept), 1e-300)
    zeta = np.where(lam_kept.imag > 1e-9, zeta, np.inf)
    labels = []
    for col, j in enumerate(keep):
        k = int(np.argmin(zeta[:, col])) if np.isfinite(zeta[:, col]).any() else 0
        labels.append(labels_k[k][j])
    order = np.argsort(np.abs(lam_kept[-1].imag))
    return EigenSweep(speeds, lam_kept[:, order], tuple(labels[j] for j in order),
                      energy[:, keep][:, order])


def _resolved(model: VehicleModel, v: float, alpha: float) -> None:
    """Refuse a verdict of instability that the state matrix cannot resolve: a largest real
    part within the round-off of the eigen-solution (n ε ‖A‖) has no sign, and reporting it
    gave "already unstable" with a damped mode."""
    a = state_matrix(model, v)
    noise = 1e3 * a.shape[0] * np.finfo(float).eps * float(np.linalg.norm(a, 1))
    if not np.isfinite(noise) or abs(alpha) <= noise:
        raise ValueError(f"model: the eigenvalues at {v:g} m/s are not resolved (largest real "
                         f"part {alpha:.3g} 1/s within the round-off {noise:.3g} 1/s of a state "
                         "matrix whose entries span too many decades): a mass, inertia, "
                         "stiffness or load far out of scale?")


@dataclass(frozen=True, kw_only=True)
class CriticalSpeed(CriticalSpeedResult):
    """The linear critical speed (a :class:`~railstab.analysis.results.CriticalSpeedResult`)
    with the mode that becomes unstable there (``mode``, a ``Mode``); ``critical_speed_ms`` is
    None when no instability was found in the range. No fields of its own: the geometry
    linearisation and the range are in ``settings``."""

    method: str = "linear"
    definition: str = DEFINITION

    def plot(self, model: VehicleModel, speeds: np.ndarray | None = None, title: str = "",
             max_frequency_hz: float = 30.0) -> Figure:
        """The root locus the critical speed comes from: eigenvalues, damping ratio and
        frequency vs speed of ``model`` (:func:`eigen_sweep`, drawn by
        :func:`railstab.plots.linear.plot_eigen_sweep`), the critical speed as a line.

        The result holds no eigenvalues of its own, so the sweep is computed here: pass the
        model the result was computed for.

        Parameters
        ----------
        model : VehicleModel
            The vehicle of this result.
        speeds : numpy.ndarray, optional
            Speeds of the sweep [m/s]; default 60 speeds over the searched range
            (``settings["v_min_ms"]`` to ``settings["v_max_ms"]``).
        title : str
            Figure title.
        max_frequency_hz : float
            Modes whose frequency exceeds this [Hz] are left out.

        Returns
        -------
        matplotlib.figure.Figure
        """
        if speeds is None:
            speeds = np.linspace(self.settings.get("v_min_ms", V_MIN),
                                 self.settings.get("v_max_ms", V_MAX), 60)
        return eigen_sweep(model, speeds).plot(title=title, max_frequency_hz=max_frequency_hz,
                                               critical_speed_ms=self.critical_speed_ms)


def critical_speed(model: VehicleModel, v_min: float = V_MIN, v_max: float = V_MAX,
                   step: float = 2.0, tol: float = 1e-6) -> CriticalSpeed:
    """Linear critical speed [m/s]: the lowest V in [v_min, v_max] with max Re(λ) = 0.

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    v_min, v_max : float
        Speed range searched [m/s].
    step : float
        Scan step [m/s]; each sign change of max Re(λ) is then refined by Brent's method.
    tol : float
        Relative tolerance on the speed [-].

    Returns
    -------
    CriticalSpeed
        ``critical_speed_ms`` None when the model is stable up to ``v_max`` (status
        ``stable_in_range``) or already unstable at ``v_min`` (``unstable_at_v_min``); ``mode``
        the mode that becomes unstable.
    """
    model = as_model(model)
    v_lo = positive("v_min", v_min)
    v_hi = positive("v_max", v_max)
    if v_hi <= v_lo:
        raise ValueError(f"v_max must exceed v_min, got {v_hi!r} <= {v_lo!r}")
    positive("step", step)
    positive("tol", tol)
    limits.check_count("v_max", (v_hi - v_lo) / step + 1.0, limits.MAX_EIGEN_SPEEDS,
                       f"speeds (a scan of {v_lo:g} to {v_hi:.6g} m/s by {step:g} m/s)",
                       "; lower v_max or raise step")
    settings = {"v_min_ms": v_lo, "v_max_ms": v_hi, "scan_step_ms": step, "rel_tol": tol,
                "geometry_linearisation": model.contact.linearisation,
                "creep_law": model.contact.law}
    if model.contact.linearisation == "harmonic":
        settings["linearisation_amplitude_m"] = model.contact.amplitude

    def alpha(v: float) -> float:
        return float(np.linalg.eigvals(state_matrix(model, v)).real.max())

    grid = np.unique(np.append(np.arange(v_lo, v_hi, step), v_hi))
    prev_v, prev_a = grid[0], alpha(grid[0])
    if prev_a >= 0.0:
        _resolved(model, v_lo, prev_a)
        return CriticalSpeed(critical_speed_ms=None, mode=eigen(model, v_lo).least_damped(),
                             status=Status.UNSTABLE_AT_V_MIN,
                             message=f"already unstable at v_min = {v_lo:g} m/s",
                             settings=settings)
    for v in grid[1:]:
        a = alpha(v)
        if a >= 0.0:
            vc = brentq(alpha, prev_v, v, xtol=tol * v, rtol=4 * np.finfo(float).eps)
            analysis = eigen(model, vc)
            mode = max(analysis.modes, key=lambda m: m.eigenvalue.real) if analysis.modes \
                else None
            freq = mode.frequency_hz if mode is not None else 0.0
            return CriticalSpeed(critical_speed_ms=float(vc), frequency_hz=freq, mode=mode,
                                 status=Status.FOUND,
                                 message="Hopf point located" if mode is not None else
                                 "real eigenvalue crosses zero (divergence)", settings=settings)
        prev_v, prev_a = v, a
    return CriticalSpeed(critical_speed_ms=None, status=Status.STABLE_IN_RANGE,
                         message=f"stable up to v_max = {v_hi:g} m/s", settings=settings)
