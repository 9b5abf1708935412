"""One home for the harmonic linearisation of the rolling-radius difference Δr(y), and of any
function g(y) of the wheelset's lateral displacement y (contact angle, roll, normal load, ...).

Over one cycle ``y = ȳ + A sin θ`` the in-phase first harmonic of g, divided by the amplitude,
is the describing function (Gelb & Vander Velde 1968, ch. 1-2) — for Δr twice the equivalent
conicity of the harmonic linearisation (EN 15302:2021; Polach 2006):

    (1/(π A)) ∫_0^{2π} g(ȳ + A sin θ) sin θ dθ,      tanγe(A) = (1/(2π A)) ∫ Δr sin θ dθ.

It is evaluated by the midpoint rule over P phases θ_p = 2π (p + ½)/P (exact for
trigonometric polynomials of degree below P: spectral for a smooth g, O(1/P²) across a kink):
:func:`sampler` gives the points and weights, which the contact element's first-harmonic
Jacobian uses for every geometric function (:mod:`railstab.vehicle.wheel_rail_taylor`);
:func:`harmonic_conicity` is the equivalent conicity of a Δr table, which the conicity
command (:func:`railstab.geometry.conicity.equivalent_conicity`, ``method="harmonic"``, with
its bias ȳ centring the cycle) and the quasilinear fold search's amplitude grid
(:mod:`railstab.analysis.quasilinear.fold`) call.

References
----------
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 1-2.
EN 15302:2021. Railway applications — Vehicle-track interaction — Parameters of wheel-rail
contact geometry (the equivalent conicity; its harmonic linearisation of Δr).
Polach, O. (2006). Comparability of the non-linear and linearized stability assessment
during railway vehicle design. *Veh. Syst. Dyn.* 44 (sup1), 129-138.
"""

from __future__ import annotations

import numpy as np


def phases(points: int) -> np.ndarray:
    """θ_p = 2π (p + ½)/P [rad], p = 0 … P-1."""
    if int(points) != points or points < 4:
        raise ValueError(f"points must be an integer >= 4, got {points!r}")
    return (np.arange(int(points)) + 0.5) * (2.0 * np.pi / int(points))


def sampler(amplitude: float, points: int, bias: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(y_p [m], w_p [1/m]) with ``Σ w_p g(y_p) = (1/(π A)) ∫ g(ȳ + A sin θ) sin θ dθ``.

    Parameters
    ----------
    amplitude : float
        A > 0 [m].
    points : int
        Phases P of the midpoint rule.
    bias : float
        Centre ȳ of the cycle [m].
    """
    if not amplitude > 0.0:
        raise ValueError(f"amplitude must be > 0, got {amplitude!r}")
    s = np.sin(phases(points))
    return float(bias) + amplitude * s, 2.0 * s / (s.size * amplitude)


def harmonic_conicity(y: np.ndarray, delta_r: np.ndarray, amplitudes: np.ndarray,
                      points: int, bias: np.ndarray | float = 0.0) -> np.ndarray:
    """Equivalent conicity ``(1/(2π A)) ∫ Δr(ȳ + A sin θ) sin θ dθ`` [-] of a Δr table for
    every amplitude A [m] (Δr interpolated linearly in the table, y [m] increasing, Δr =
    r_left - r_right [m]), over cycles centred at ``bias`` ȳ [m] (one per amplitude, or one
    for all). No monotonicity check: a Δr that falls somewhere gives a lower or negative value.
    """
    amp = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    if np.any(~(amp > 0.0)):
        raise ValueError(f"amplitudes must be > 0, got {amp.tolist()}")
    s = np.sin(phases(points))
    centre = np.broadcast_to(np.asarray(bias, dtype=float), amp.shape)
    dr = np.interp(centre[:, None] + amp[:, None] * s[None, :], y, delta_r)
    return np.mean(dr * s[None, :], axis=1) / amp


def mean_delta_r(y: np.ndarray, delta_r: np.ndarray, amplitudes: np.ndarray, points: int,
                 bias: np.ndarray) -> np.ndarray:
    """Mean of Δr [m] over the cycles ``ȳ + A sin θ`` (the bias with zero mean centres an
    asymmetric profile's cycle)."""
    s = np.sin(phases(points))
    return np.mean(np.interp(np.asarray(bias)[:, None] + np.asarray(amplitudes)[:, None]
                             * s[None, :], y, delta_r), axis=1)
