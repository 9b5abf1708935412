"""Response of a time-integration run: decaying, limit cycle (sustained hunting) or diverging.

Model-independent signal analysis of one or several wheelset lateral displacements ``x(t)``,
and the EN 14363 instability criterion on the sum of guiding forces.

Cycle detection. The extrema of ``x`` are found with a hysteresis ("zig-zag") detector: a
maximum is confirmed once the signal has fallen from it by more than ``max(floor, 0.3 x last
swing)``, and likewise for a minimum, so that noise smaller than about a third of the motion
and a DC offset are ignored. Each pair of successive extrema is a half cycle with amplitude
``|x_max - x_min| / 2`` (offset-free); extremum values are refined by a least-squares parabola
over +-1/24 period, bounded by the samples (noise averaged, flat tops kept flat). The
frequency comes from the mid-level crossings of the last cycles (linear interpolation), the
growth rate from a least-squares fit of ``log(amplitude)`` against time over the last
``n_cycles`` cycles.

References
----------
EN 14363:2016, Railway applications - Testing and simulation for the acceptance of running
    characteristics of railway vehicles - Running behaviour and stationary tests, CEN
    (and EN 14363:2005), running-stability assessment by the sum of guiding forces.
Polach, O. (2006). On non-linear methods of bogie stability assessment using computer
    simulations. Proc. IMechE Part F 220, 13-27 (limit cycles as the stability measure).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from railstab import _checks
from railstab.records import finite_or_none

from ..criterion import HuntingCriterion

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_DEFAULT = HuntingCriterion()

KINDS = ("decaying", "limit_cycle", "diverging")
_HYSTERESIS = 0.3  # a reversal must exceed this fraction of the previous swing


@dataclass(frozen=True)
class ResponseClassification:
    """What a run does at its end.

    Attributes
    ----------
    kind : ``"decaying"``, ``"limit_cycle"`` or ``"diverging"``.
    amplitude : current half peak-to-peak amplitude [unit of x] (mean over the last cycles for
        a limit cycle, the fitted value at the last half cycle otherwise).
    frequency_hz : oscillation frequency [Hz] (NaN without two cycles).
    growth_rate : exponential growth rate of the amplitude [1/s] (< 0 decaying).
    n_cycles : number of cycles the estimates rest on.
    channel : index of the governing signal (column of ``x``) when several were given.
    """

    kind: str
    amplitude: float
    frequency_hz: float
    growth_rate: float
    n_cycles: int
    channel: int = 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (NaN -> None; the amplitude in metres, as railstab classifies
        wheelset displacements)."""
        return {
            "kind": self.kind, "amplitude_m": finite_or_none(self.amplitude),
            "frequency_hz": finite_or_none(self.frequency_hz),
            "growth_rate_1ps": finite_or_none(self.growth_rate), "n_cycles": self.n_cycles,
            "channel": self.channel,
        }


def _signal(t: object, x: object) -> tuple[np.ndarray, np.ndarray]:
    t = _checks.finite_array("t", t)
    x = _checks.finite_array("x", x)
    if t.ndim != 1 or t.size < 3:
        raise ValueError(f"t must be a 1-D array of >= 3 samples, got shape {t.shape}")
    if np.any(np.diff(t) <= 0.0):
        i = int(np.argmax(np.diff(t) <= 0.0))
        raise ValueError(f"t must be strictly increasing, got t[{i + 1}] = {t[i + 1]:.6g}")
    x2 = x.reshape(-1, 1) if x.ndim == 1 else x
    if x2.ndim != 2 or x2.shape[0] != t.size:
        raise ValueError(f"x must have shape ({t.size},) or ({t.size}, k), got {x.shape}")
    return t, x2


def _zigzag(x: np.ndarray, floor: float) -> np.ndarray:
    """Indices of alternating confirmed extrema (hysteresis detector on the local extrema)."""
    d = np.diff(x)
    cand = np.flatnonzero(np.sign(d[1:]) != np.sign(d[:-1])) + 1  # local extrema and plateaus
    cand = np.concatenate(([0], cand, [x.size - 1]))
    delta = max(floor, _HYSTERESIS * float(np.ptp(x[-max(x.size // 4, 2):])), 1e-300)
    ext: list[int] = []
    hi = lo = int(cand[0])
    mode = 0  # 0 undetermined, +1 tracking a maximum, -1 tracking a minimum
    for i in cand[1:]:
        v = x[i]
        if mode == 0:
            hi = int(i) if v > x[hi] else hi
            lo = int(i) if v < x[lo] else lo
            if x[hi] - x[lo] > delta:
                ext.append(min(hi, lo))
                mode = 1 if hi > lo else -1
        elif mode == 1:
            if v > x[hi]:
                hi = int(i)
            elif x[hi] - v > delta:
                delta = max(floor, _HYSTERESIS * float(x[hi] - x[ext[-1]]), 1e-300)
                ext.append(hi)
                mode, lo = -1, int(i)
        else:
            if v < x[lo]:
                lo = int(i)
            elif v - x[lo] > delta:
                delta = max(floor, _HYSTERESIS * float(x[ext[-1]] - x[lo]), 1e-300)
                ext.append(lo)
                mode, hi = 1, int(i)
    ext_arr = np.array(ext, dtype=np.int64)
    return ext_arr[(ext_arr > 0) & (ext_arr < x.size - 1)]


def _refine(t: np.ndarray, x: np.ndarray, idx: np.ndarray, period: float) -> np.ndarray:
    """Extremum values: least-squares parabola over +-period/24, kept within the samples' range.

    The parabola averages noise and interpolates between samples (bias w^4/280 = 1.7e-5 of the
    amplitude of a sinusoid, w = pi/12); bounding it by the window's sample extremum keeps flat
    (flange-limited) or sharp tops from overshooting.
    """
    dt = (t[-1] - t[0]) / (t.size - 1)
    w = max(1, int(round(period / 24.0 / dt)))
    out = x[idx].astype(float)
    for j, i in enumerate(idx):
        a, b = max(0, i - w), min(x.size, i + w + 1)
        if b - a < 3:
            continue
        s = t[a:b] - t[i]
        c2, c1, c0 = np.polyfit(s, x[a:b], 2)
        s_v = min(max(-c1 / (2.0 * c2) if c2 != 0.0 else 0.0, s[0]), s[-1])
        v = c0 + c1 * s_v + c2 * s_v * s_v
        is_max = (j + 1 < idx.size and x[idx[j + 1]] < x[i]) or (j > 0 and x[idx[j - 1]] < x[i])
        out[j] = min(v, x[a:b].max()) if is_max else max(v, x[a:b].min())
    return out


def _crossings(t: np.ndarray, x: np.ndarray, idx: np.ndarray, val: np.ndarray) -> np.ndarray:
    """Time of the first crossing of the mid level between successive extrema [s]."""
    tc = np.empty(max(idx.size - 1, 0))
    for j in range(idx.size - 1):
        a, b = idx[j], idx[j + 1]
        level = 0.5 * (val[j] + val[j + 1])
        seg = x[a : b + 1] - level
        k = int(np.argmax(seg >= 0.0) if val[j + 1] > val[j] else np.argmax(seg <= 0.0))
        k = max(k, 1)
        f0, f1 = seg[k - 1], seg[k]
        frac = f0 / (f0 - f1) if f0 != f1 else 0.0
        tc[j] = t[a + k - 1] + frac * (t[a + k] - t[a + k - 1])
    return tc


def _half_cycles(t: np.ndarray, x: np.ndarray, floor: float):
    idx = _zigzag(x, floor)
    if idx.size < 2:
        return idx, np.empty(0), np.empty(0), np.empty(0), np.empty(0)
    period = 2.0 * float(np.median(np.diff(t[idx])))
    val = _refine(t, x, idx, period)
    amp = 0.5 * np.abs(np.diff(val))
    t_mid = 0.5 * (t[idx[1:]] + t[idx[:-1]])
    return idx, val, amp, t_mid, _crossings(t, x, idx, val)


def peak_amplitude_history(
    t: np.ndarray, x: np.ndarray, *, amplitude_floor: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Half-cycle amplitudes of an oscillation, offset-free.

    Parameters
    ----------
    t : (n,) strictly increasing times [s], uniformly sampled.
    x : (n,) signal [any unit], e.g. a wheelset lateral displacement [m].
    amplitude_floor : swings smaller than this peak-to-peak are not cycles [unit of x].

    Returns
    -------
    t_mid : (m,) time midway between the two extrema of each half cycle [s].
    amplitude : (m,) ``|x_max - x_min| / 2`` of each half cycle [unit of x].
    """
    t, x2 = _signal(t, x)
    if x2.shape[1] != 1:
        raise ValueError(f"x must be 1-D for peak_amplitude_history, got shape {x2.shape}")
    floor = _checks.non_negative("amplitude_floor", amplitude_floor)
    _, _, amp, t_mid, _ = _half_cycles(t, x2[:, 0], floor)
    return t_mid, amp


def _classify_one(t, x, floor, n_cycles, rel_change) -> ResponseClassification:
    idx, _, amp, t_mid, tc = _half_cycles(t, x, floor)
    if amp.size < 4:  # fewer than two cycles: judge from the last two quarters of the record
        q = max(t.size // 4, 1)
        r_last, r_prev = float(np.ptp(x[-q:])), float(np.ptp(x[-2 * q : -q]))
        growth = (math.log(r_last / r_prev) / (t[-q] - t[-2 * q]) if r_last > 0 and r_prev > 0
                  else math.nan)  # exact for an exponential: equal-length quarters
        moving = r_last / 2.0 >= floor and r_last >= (1.0 - rel_change) * r_prev
        return ResponseClassification("diverging" if moving else "decaying", r_last / 2.0,
                                      math.nan, float(growth), 0)
    m = min(2 * n_cycles, amp.size)  # half cycles used
    k = min(n_cycles, (tc.size - 1) // 2)
    freq = k / (tc[-1] - tc[-1 - 2 * k]) if k >= 1 else 0.5 / float(np.mean(np.diff(t_mid)))
    slope, icpt = np.polyfit(t_mid[-m:], np.log(amp[-m:]), 1)
    change = math.expm1(slope * (t_mid[-1] - t_mid[-m]))
    settled = (t[-1] - t[idx[-1]]) > 2.0 / freq  # no confirmed swing in the last two periods
    a_end = math.exp(icpt + slope * t_mid[-1])
    if settled or a_end < floor or change < -rel_change:
        kind, a = "decaying", a_end
    elif change > rel_change:
        kind, a = "diverging", a_end
    else:
        kind, a = "limit_cycle", float(np.mean(amp[-m:]))
    return ResponseClassification(kind, a, float(freq), float(slope), m // 2)


def classify_response(
    t: np.ndarray,
    x: np.ndarray,
    *,
    amplitude_floor: float = _DEFAULT.amplitude_floor,
    n_cycles: int = _DEFAULT.n_cycles,
    rel_change: float = _DEFAULT.rel_change,
) -> ResponseClassification:
    """Classify the end of a run as ``decaying``, ``limit_cycle`` or ``diverging``.

    The defaults are those of the one hunting criterion,
    :class:`railstab.analysis.criterion.HuntingCriterion` (whose :meth:`classify
    <railstab.analysis.criterion.HuntingCriterion.classify>` calls this function).

    Parameters
    ----------
    t : (n,) strictly increasing, uniformly sampled times [s].
    x : (n,) or (n, k) signals, e.g. wheelset lateral displacements [m]; a DC offset is harmless.
    amplitude_floor : amplitude below which the motion counts as decayed [unit of x]
        (default 1e-4 m = 0.1 mm); also the smallest peak-to-peak swing taken as a cycle.
    n_cycles : number of last cycles the amplitude, frequency and growth rest on (20).
    rel_change : relative amplitude change over those cycles within which the motion is
        sustained (a limit cycle); beyond it, growing -> diverging, shrinking -> decaying
        (0.02).

    Returns
    -------
    ResponseClassification
        For several signals, the governing one: diverging before limit cycle before decaying,
        then the largest amplitude; ``channel`` says which column.

    Notes
    -----
    A record with fewer than two cycles above the floor is judged from the ranges of its last
    two quarters: diverging if the last is at least ``2 amplitude_floor`` and not smaller by
    ``rel_change`` (a drift or a non-oscillatory divergence), decaying otherwise.

    References
    ----------
    Polach (2006), limit cycles of the wheelset lateral motion as the stability measure.
    """
    t, x2 = _signal(t, x)
    floor = _checks.non_negative("amplitude_floor", amplitude_floor)
    if isinstance(n_cycles, bool) or int(n_cycles) != n_cycles or n_cycles < 2:
        raise ValueError(f"n_cycles must be an integer >= 2, got {n_cycles!r}")
    rel_change = _checks.in_open_interval("rel_change", rel_change, 0.0, 1.0)
    results = [
        _classify_one(t, x2[:, j], floor, int(n_cycles), rel_change) for j in range(x2.shape[1])
    ]
    rank = {k: i for i, k in enumerate(KINDS)}
    j = max(range(len(results)), key=lambda i: (rank[results[i].kind], results[i].amplitude))
    r = results[j]
    return ResponseClassification(r.kind, r.amplitude, r.frequency_hz, r.growth_rate,
                                  r.n_cycles, j)


# --------------------------------------------------------------------------------------------
# EN 14363 instability criterion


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

    t, y2 = _signal(t, sum_y)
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
