"""The EN 14363 instability criterion on the sum of guiding forces of a run.

The classification of a run (decaying, limit cycle, diverging) is the one hunting criterion's:
:func:`railstab.analysis.criterion.classify_response`.

References
----------
EN 14363:2016, Railway applications - Testing and simulation for the acceptance of running
    characteristics of railway vehicles - Running behaviour and stationary tests, CEN
    (and EN 14363:2005), running-stability assessment by the sum of guiding forces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ... import _checks
from ..criterion import sampled_signals

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def en14363_limit(static_wheelset_load: float) -> float:
    """Limit of the rms sum of guiding forces, ``(10 kN + P0/3) / 2`` [N].

    Parameters
    ----------
    static_wheelset_load : static vertical wheelset force P0 [N] (= 2 Q0, Q0 the wheel force).

    Returns
    -------
    float
        ``(ΣY)_rms,lim`` [N]: half the track-shift (Prud'homme) limit ``10 kN + P0/3`` with
        alpha = 1, written ``10 + 2 Q0/3`` [kN] in EN 14363:2005. For P0 = 160 kN: 31.67 kN.

    References
    ----------
    EN 14363:2016 / EN 14363:2005, running-stability limit on the sum of guiding forces.
    """
    p0 = _checks.positive("static_wheelset_load", static_wheelset_load)
    return 0.5 * (10.0e3 + p0 / 3.0)


@dataclass(frozen=True, eq=False)
class EN14363Result:
    """Sliding rms of the band-passed sum of guiding forces against the EN 14363 limit.

    Attributes
    ----------
    f0_hz : instability frequency used for the band-pass [Hz].
    band_hz : (low, high) band-pass edges [Hz] (low = 0 means a low-pass, f0 <= half band).
    limit : ``(ΣY)_rms,lim`` [N].
    window_start : (w,) start of each window along the track [m].
    rms : (w, k) sliding rms per window and wheelset [N].
    max_rms : largest rms over windows and wheelsets [N].
    exceeded : ``max_rms > limit`` (unstable by the criterion).
    """

    f0_hz: float
    band_hz: tuple[float, float]
    limit: float
    window_start: np.ndarray
    rms: np.ndarray
    max_rms: float
    exceeded: bool

    @property
    def ratio(self) -> float:
        """``max_rms / limit`` [-]."""
        return self.max_rms / self.limit

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {
            "f0_hz": self.f0_hz, "band_hz": list(self.band_hz), "limit": self.limit,
            "max_rms": self.max_rms, "ratio": self.ratio, "exceeded": self.exceeded,
            "n_windows": int(self.window_start.size),
            "max_rms_per_wheelset": [float(v) for v in self.rms.max(axis=0)],
        }

    def plot(self, title: str = "") -> Figure:
        """Sliding rms of the band-passed ΣY [kN] per wheelset vs the window start [m], with
        the limit (:func:`railstab.plots.nonlinear.plot_en14363`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ...plots.nonlinear import plot_en14363

        return plot_en14363(self, title=title)


def _dominant_frequency(x: np.ndarray, fs: float) -> float:
    """Frequency of the largest peak of the summed periodogram above 0.5 Hz [Hz]."""
    from scipy.signal import periodogram

    nfft = 1 << int(math.ceil(math.log2(8 * x.shape[0])))
    f, p = periodogram(x, fs=fs, window="hann", nfft=nfft, detrend="constant", axis=0)
    p = p.sum(axis=1)
    p[f < 0.5] = 0.0
    i = int(np.argmax(p))
    if 0 < i < p.size - 1 and p[i - 1] > 0 and p[i + 1] > 0:  # parabola through log power
        a, b, c = np.log(p[i - 1 : i + 2])
        den = a - 2 * b + c
        return float(f[i] + (0.5 * (a - c) / den if den != 0 else 0.0) * (f[1] - f[0]))
    return float(f[i])


def en14363_instability(
    t: np.ndarray,
    sum_y: np.ndarray,
    speed: float | np.ndarray,
    static_wheelset_load: float,
    f0: float | None = None,
    *,
    window_length: float = 100.0,
    window_step: float = 10.0,
    half_band: float = 2.0,
    filter_order: int = 4,
) -> EN14363Result:
    """EN 14363 instability criterion: sliding rms of ΣY band-passed at f0 +- 2 Hz vs its limit.

    Parameters
    ----------
    t : (n,) uniformly sampled times [s].
    sum_y : (n,) or (n, k) sum of guiding forces ΣY = Y_left + Y_right per wheelset [N].
    speed : running speed [m/s], scalar or (n,); the distance is its time integral.
    static_wheelset_load : static vertical wheelset force P0 [N] (same for every wheelset).
    f0 : instability frequency [Hz]; default: the largest spectral peak above 0.5 Hz.
    window_length, window_step : sliding window along the track and its step [m] (100, 10).
    half_band : half width of the band-pass [Hz] (2).
    filter_order : Butterworth order (applied forward and backward, zero phase).

    Returns
    -------
    EN14363Result

    Notes
    -----
    What was used, and where from. EN 14363 assesses running stability by the sum of guiding
    forces ΣY of each wheelset, band-pass filtered at f0 +- 2 Hz around the instability
    frequency f0, as a sliding rms over 100 m of track moved in steps of 10 m, against
    ``(ΣY)_rms,lim = (ΣY)_max,lim / 2 = (10 + P0/3) / 2`` [kN] (alpha = 1; ``10 + 2 Q0/3`` with
    the wheel force Q0 = P0/2 in the 2005 edition). The filter band f0 +- 2 Hz and the
    "sliding r.m.s." method for ΣY were confirmed in the table of assessment quantities of a
    UIC 518 / EN 14363 course (gensys.se/course/UIC518_tests.html). The full text of the
    standard could not be consulted here: the 100 m window, the 10 m step and the limit are the
    standard's values as we know them (not verified against the text) and must be checked
    against EN 14363:2016 before any acceptance use. The filter type (Butterworth, order 4, zero
    phase via ``sosfiltfilt``) and the low-pass used when f0 <= 2 Hz are our choices.

    References
    ----------
    EN 14363:2016 (and EN 14363:2005), CEN, running-stability assessment by ΣY; the
    track-shift limit ``10 + P0/3`` [kN] is Prud'homme's.
    """
    from scipy.signal import butter, sosfiltfilt

    t, y2 = sampled_signals(t, sum_y)
    dt = np.diff(t)
    if np.ptp(dt) > 1e-6 * float(np.mean(dt)):
        raise ValueError(f"t must be uniformly sampled, got steps from {dt.min():.6g} "
                         f"to {dt.max():.6g} s")
    fs = 1.0 / float(np.mean(dt))
    v = np.broadcast_to(_checks.positive_array("speed", speed), t.shape)
    limit = en14363_limit(static_wheelset_load)
    window_length = _checks.positive("window_length", window_length)
    window_step = _checks.positive("window_step", window_step)
    half_band = _checks.positive("half_band", half_band)
    if isinstance(filter_order, bool) or int(filter_order) != filter_order or filter_order < 1:
        raise ValueError(f"filter_order must be a positive integer, got {filter_order!r}")
    f0 = _dominant_frequency(y2, fs) if f0 is None else _checks.positive("f0", f0)
    lo, hi = f0 - half_band, f0 + half_band
    if hi >= 0.5 * fs:
        raise ValueError(f"f0 must be < fs/2 - half_band = {0.5 * fs - half_band:.6g} Hz for "
                         f"the sampling rate {fs:.6g} Hz, got {f0:.6g}")
    if lo > 0.0:
        sos = butter(int(filter_order), [lo, hi], btype="bandpass", fs=fs, output="sos")
    else:
        lo = 0.0
        sos = butter(int(filter_order), hi, btype="lowpass", fs=fs, output="sos")
    yf = sosfiltfilt(sos, y2 - y2.mean(axis=0), axis=0)
    s = np.concatenate(([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)))  # distance [m]
    n_win = int(math.floor((s[-1] - window_length) / window_step + 1e-9)) + 1
    if s[-1] < window_length * (1.0 - 1e-9):
        raise ValueError(f"window_length must not exceed the distance run {s[-1]:.6g} m, "
                         f"got {window_length:.6g}")
    starts = window_step * np.arange(n_win)
    a = np.searchsorted(s, starts - 1e-9 * window_length, side="left")
    b = np.searchsorted(s, starts + window_length - 1e-9 * window_length, side="left")
    c = np.concatenate((np.zeros((1, yf.shape[1])), np.cumsum(yf * yf, axis=0)))
    rms = np.sqrt((c[b] - c[a]) / (b - a)[:, None])
    max_rms = float(rms.max())
    return EN14363Result(float(f0), (float(lo), float(hi)), limit, starts, rms, max_rms,
                         bool(max_rms > limit))
