"""Equivalent conicity tanγe as a function of the amplitude of the wheelset's lateral motion.

Two methods, both from a rolling-radius difference function Δr(y) = r_left - r_right
(y to the left; a contact table or a given (y, Δr) table):

``"en15302"`` — the integration (kinematic) method of EN 15302. The wheelset follows Klingel's
kinematic motion y'' = -Δr(y)/(e r0) along the track, so that with P(y) = ∫ Δr dy

    y'² = (2/(e r0)) [P(y1) - P(y)],   half wavelength = ∫_{y1}^{y2} dy / y',

between the turning points y1 < y2 with P(y1) = P(y2) and y2 - y1 = 2ŷ. The bias
ȳ = (y1 + y2)/2 is solved for (zero on symmetric profiles). Substituting y = ȳ + ŷ sin t removes
the endpoint singularity: the integrand ŷ cos t / sqrt(P(y1) - P(y)) stays finite. Equating the
wavelength λ with Klingel's λ = 2π sqrt(e r0 / (2 tanγe)) gives

    tanγe = 2π² e r0 / λ² = (π / I)²,
    I = ∫_{-π/2}^{π/2} ŷ cos t dt / sqrt(P(y1) - P(ȳ + ŷ sin t)),

in which e r0 cancels. (EN 15302 writes the same with S(y) = -∫Δr dy in its own sign
convention.) For a cone Δr = 2λy it returns λ at every amplitude.

``"harmonic"`` — the first harmonic of Δr over y = ȳ + ŷ sin θ (harmonic linearisation,
:mod:`railstab.geometry.harmonic`, the one home of the harmonic linearisations of Δr):

    tanγe = (1/(2π ŷ)) ∫_0^{2π} Δr(ȳ + ŷ sin θ) sin θ dθ,

with the bias ȳ chosen so that the mean of Δr over the cycle vanishes (asymmetric profiles).

References
----------
EN 15302:2021, *Railway applications - Method for determining the equivalent conicity*
(integration method, reference cases and their tolerance ±min(0.05, 0.5 tanγe)); UIC 519
(2004); Klingel, W. (1883), Organ für die Fortschritte des Eisenbahnwesens 38 (kinematic
wavelength); Polach, O. (2005), On non-linear methods of bogie stability assessment using
computer simulations, Proc. IMechE F 220 (harmonic linearisation of Δr).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _checks
from .build import flange_contact
from .harmonic import harmonic_conicity, mean_delta_r
from .tables import COL_DELTA_R, ContactTable

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_PANELS, _NODES = 128, 8
_GL_X, _GL_W = np.polynomial.legendre.leggauss(_NODES)
_N_THETA = 4096


@dataclass(frozen=True, eq=False)
class ConicityResult:
    """Equivalent conicity over a range of amplitudes.

    Attributes
    ----------
    amplitude : ndarray
        Amplitudes ŷ of the lateral motion [m].
    tan_gamma_e : ndarray
        Equivalent conicity tanγe [-].
    bias : ndarray
        Centre ȳ of the oscillation [m] (0 for symmetric profiles).
    method : str
        ``"en15302"`` or ``"harmonic"``.
    wavelength : ndarray or None
        Klingel wavelength 2π sqrt(e r0 / (2 tanγe)) [m], if e and r0 are known.
    contact_distance : float or None
        e, the distance between the contact points at y = 0 [m].
    r0 : float or None
        Nominal rolling radius [m].
    flange_contact : dict
        Lateral displacement [m] at which flange-flank contact begins, ``{"left": y > 0,
        "right": y < 0}`` (None when unknown or outside the table).
    meta : dict
        Where Δr came from.
    """

    amplitude: np.ndarray
    tan_gamma_e: np.ndarray
    bias: np.ndarray
    method: str
    wavelength: np.ndarray | None = None
    contact_distance: float | None = None
    r0: float | None = None
    flange_contact: dict[str, float | None] = field(default_factory=dict)
    meta: dict[str, object] = field(default_factory=dict)

    @property
    def flange_clearance(self) -> float | None:
        """Smallest |y| of flange-flank contact over both sides [m], or None."""
        vals = [abs(v) for v in self.flange_contact.values() if v is not None]
        return min(vals) if vals else None

    def at(self, amplitude: float) -> float:
        """tanγe at ``amplitude`` [m] by linear interpolation; ValueError outside the range."""
        a = _checks.finite("amplitude", amplitude)
        lo, hi = float(self.amplitude[0]), float(self.amplitude[-1])
        if not lo - 1e-12 <= a <= hi + 1e-12:
            raise ValueError(f"amplitude = {a * 1e3:.6g} mm is outside the computed range "
                             f"[{lo * 1e3:.6g}, {hi * 1e3:.6g}] mm")
        return float(np.interp(a, self.amplitude, self.tan_gamma_e))

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly dict; lengths in metres, with millimetre copies for reading."""
        out: dict[str, object] = {
            "method": self.method,
            "amplitude_m": self.amplitude.round(12).tolist(),
            "amplitude_mm": (1e3 * self.amplitude).round(9).tolist(),
            "tan_gamma_e": self.tan_gamma_e.tolist(),
            "bias_m": self.bias.tolist(),
            "contact_distance_m": self.contact_distance,
            "r0_m": self.r0,
            "flange_contact_m": dict(self.flange_contact),
            "flange_clearance_m": self.flange_clearance,
            "meta": dict(self.meta),
        }
        if self.wavelength is not None:
            out["wavelength_m"] = self.wavelength.tolist()
        return out

    def plot(self, title: str = "", ax: Any = None) -> Figure:
        """Equivalent conicity tanγe [-] vs amplitude ŷ [mm], the onset of flange contact
        dotted (:func:`railstab.plots.studies.plot_conicity`).

        Parameters
        ----------
        title : str
            Panel title.
        ax : matplotlib.axes.Axes, optional
            Draw on this axes (default: a new figure).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.studies import plot_conicity

        return plot_conicity(self, title=title, ax=ax)


class _DeltaR:
    """Piecewise-linear Δr(y) and its exact integral P(y) (piecewise quadratic)."""

    def __init__(self, y: np.ndarray, dr: np.ndarray) -> None:
        self.y, self.dr = y, dr
        h = np.diff(y)
        self.p = np.concatenate([[0.0], np.cumsum(0.5 * h * (dr[:-1] + dr[1:]))])
        self.slope = np.diff(dr) / h

    def delta_r(self, x: np.ndarray) -> np.ndarray:
        return np.interp(x, self.y, self.dr)

    def integral(self, x: np.ndarray) -> np.ndarray:
        i = np.clip(np.searchsorted(self.y, x, side="right") - 1, 0, self.y.size - 2)
        t = x - self.y[i]
        return self.p[i] + self.dr[i] * t + 0.5 * self.slope[i] * t * t


def _bisect(fun, lo: np.ndarray, hi: np.ndarray, iters: int = 80) -> np.ndarray:
    """Vectorised bisection of an increasing function on [lo, hi] (NaN where no sign change)."""
    flo, fhi = fun(lo), fun(hi)
    ok = (flo <= 0.0) & (fhi >= 0.0)
    lo, hi = lo.copy(), hi.copy()
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        fm = fun(mid)
        lo = np.where(fm < 0.0, mid, lo)
        hi = np.where(fm < 0.0, hi, mid)
    return np.where(ok, 0.5 * (lo + hi), np.nan)


def _en15302(dr: _DeltaR, amp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lo = dr.y[0] + amp
    hi = dr.y[-1] - amp
    bias = _bisect(lambda c: dr.integral(c + amp) - dr.integral(c - amp), lo, hi)
    edges = np.linspace(-0.5 * math.pi, 0.5 * math.pi, _PANELS + 1)
    half = 0.5 * (edges[1] - edges[0])
    t = ((edges[:-1, None] + edges[1:, None]) * 0.5 + half * _GL_X[None, :]).ravel()
    w = np.tile(_GL_W * half, _PANELS)
    out = np.full(amp.size, np.nan)
    for k in range(amp.size):
        if not np.isfinite(bias[k]):
            continue
        y = bias[k] + amp[k] * np.sin(t)
        p1 = 0.5 * (dr.integral(bias[k] + amp[k]) + dr.integral(bias[k] - amp[k]))
        depth = p1 - dr.integral(y)
        if np.any(depth <= 0.0):
            out[k] = -1.0  # not an oscillation between these turning points
            continue
        integral = float(np.sum(w * amp[k] * np.cos(t) / np.sqrt(depth)))
        out[k] = (math.pi / integral) ** 2
    return out, bias


def _harmonic(dr: _DeltaR, amp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lo = dr.y[0] + amp
    hi = dr.y[-1] - amp
    bias = _bisect(lambda c: mean_delta_r(dr.y, dr.dr, amp, _N_THETA, c), lo, hi)
    tg = harmonic_conicity(dr.y, dr.dr, amp, _N_THETA, np.nan_to_num(bias))
    return np.where(np.isfinite(bias), tg, np.nan), bias


def equivalent_conicity(source: ContactTable | tuple[np.ndarray, np.ndarray],
                        amplitudes: float | np.ndarray, *, method: str = "en15302"
                        ) -> ConicityResult:
    """Equivalent conicity tanγe(ŷ) for every amplitude in one call.

    Parameters
    ----------
    source : ContactTable or (y, delta_r)
        A contact table, or a Δr table: lateral displacements y [m] (increasing) and
        Δr = r_left - r_right [m].
    amplitudes : float or array_like
        Amplitudes ŷ [m], > 0.
    method : {"en15302", "harmonic"}
        Integration method of EN 15302, or the first harmonic of Δr (module docstring).

    Returns
    -------
    ConicityResult

    Raises
    ------
    ValueError
        An amplitude whose turning points lie beyond the table (naming it), a non-increasing
        or non-finite Δr table.

    References
    ----------
    EN 15302:2021; UIC 519 (2004); Klingel (1883).
    """
    _checks.one_of("method", method, ("en15302", "harmonic"))
    amp = np.atleast_1d(_checks.positive_array("amplitude", amplitudes)).astype(float).ravel()
    contact_distance = r0 = None
    flange: dict[str, float | None] = {"left": None, "right": None}
    if isinstance(source, ContactTable):
        y, d = source.y, source.data[:, COL_DELTA_R]
        if source.y_min <= 0.0 <= source.y_max:
            row = source.at(0.0)
            contact_distance = float(row["yc_left"] - row["yc_right"])
        r0 = source.meta.get("r0")
        flange = flange_contact(source)
        meta = {k: source.meta[k] for k in ("kind", "wheel_left", "wheel_right", "rail_left",
                                            "rail_right", "gauge", "inclination",
                                            "flange_back", "r0", "roll", "smoothing",
                                            "conicity") if k in source.meta}
    else:
        try:
            y_in, d_in = source
        except (TypeError, ValueError):
            raise ValueError("source must be a ContactTable or a pair (y, delta_r)") from None
        y = np.asarray(_checks.finite_array("y", y_in), dtype=float).ravel()
        d = np.asarray(_checks.finite_array("delta_r", d_in), dtype=float).ravel()
        if y.size != d.size or y.size < 3:
            raise ValueError(f"y and delta_r must have the same length >= 3, got {y.size} "
                             f"and {d.size}")
        if np.any(np.diff(y) <= 0.0):
            raise ValueError("y must be strictly increasing")
        meta = {"kind": "delta_r table", "points": int(y.size)}
    span = float(y[-1] - y[0])
    too_big = amp > 0.5 * span
    if too_big.any():
        a = float(amp[np.flatnonzero(too_big)[0]])
        raise ValueError(f"amplitude = {a * 1e3:.6g} mm is beyond the table "
                         f"(y from {y[0] * 1e3:.6g} to {y[-1] * 1e3:.6g} mm)")
    dr = _DeltaR(y, d)
    tg, bias = (_en15302 if method == "en15302" else _harmonic)(dr, amp)
    bad = ~np.isfinite(tg)
    if bad.any():
        a = float(amp[np.flatnonzero(bad)[0]])
        raise ValueError(f"amplitude = {a * 1e3:.6g} mm: the turning points of the oscillation "
                         f"lie beyond the table (y from {y[0] * 1e3:.6g} to {y[-1] * 1e3:.6g} mm)")
    if np.any(tg < 0.0):
        a = float(amp[np.flatnonzero(tg < 0.0)[0]])
        raise ValueError(f"amplitude = {a * 1e3:.6g} mm: Δr(y) does not give an oscillation "
                         "between the turning points (Δr must increase with y)")
    wavelength = None
    if contact_distance is not None and r0 is not None:
        wavelength = 2.0 * math.pi * np.sqrt(contact_distance * float(r0) / (2.0 * tg))
    return ConicityResult(amplitude=amp, tan_gamma_e=tg, bias=bias, method=method,
                          wavelength=wavelength, contact_distance=contact_distance,
                          r0=None if r0 is None else float(r0), flange_contact=flange, meta=meta)
