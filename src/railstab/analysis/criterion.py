"""When a time integration hunts: the one hunting criterion of railstab.

Every nonlinear run — one :func:`~railstab.analysis.nonlinear.simulation.simulate` call, the
runs of the bisection and the ramp, the continuation runs of the bifurcation diagram and the
short runs of the quasilinear fold refinement — is judged by the same
:class:`HuntingCriterion`, so that the critical speeds of different searches measure the same
thing. Its settings are recorded in the ``settings`` of every result built on runs.

:data:`HUNTING_AMPLITUDE` is the project's stated "hunting" amplitude: a wheelset lateral
amplitude below it counts as no hunting (decayed) in every method.

The classification (:func:`classify_response`) is model-independent signal analysis of one or
several wheelset lateral displacements ``x(t)``.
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
Polach, O. (2006). On non-linear methods of bogie stability assessment using computer
simulations. *Proc. IMechE Part F* 220, 13-27 (limit cycles of the wheelset lateral motion as
the stability measure).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .. import _checks
from ..records import finite_or_none

#: wheelset lateral amplitude [m] below which a motion counts as decayed (no hunting), in every
#: method: 0.1 mm, a tenth of the smallest flange clearance the models are run with and well
#: above the integrator's absolute tolerance (1e-9 m by default)
HUNTING_AMPLITUDE = 1e-4

#: classifications that count as hunting: a sustained cycle, or a motion still growing
HUNTING_KINDS = ("limit_cycle", "diverging")


@dataclass(frozen=True)
class HuntingCriterion:
    """How the end of a run is judged: decaying, sustained hunting or growing.

    The wheelset lateral displacements over the analysis window at the end of the run are
    classified by :func:`classify_response`: the amplitude
    of each half cycle (offset-free), and a least-squares fit of log(amplitude) against time
    over the last ``n_cycles`` cycles. The run hunts when the motion is a limit cycle or grows
    (:data:`HUNTING_KINDS`).

    Attributes
    ----------
    amplitude_floor : float
        Amplitude [m] below which the motion counts as decayed, and the smallest peak-to-peak
        swing taken as a cycle (default :data:`HUNTING_AMPLITUDE`, 0.1 mm).
    n_cycles : int
        Number of last cycles the amplitude trend, frequency and growth rate are fitted over
        (default 20; a shorter window uses what it has).
    rel_change : float
        Relative amplitude change over those cycles within which the motion counts as
        sustained (a limit cycle) [-]; beyond it, growing counts as diverging and shrinking as
        decaying (default 0.02).
    analysis_window : float or None
        Length [s] of the end of the run that is classified; None (default): the last half.

    Notes
    -----
    Why 20 cycles and 2 %: a relative change within ``rel_change`` over ``n_cycles`` periods
    T is a growth rate ``|σ| < ln(1 + rel_change) / (n_cycles T)``, about 0.005 1/s at 5 Hz.
    Near the Hopf point the largest real part σ of the linearised model changes by 0.19-0.35
    1/s per m/s of speed on the built-in models (wickens, bogie6, coach_yd, coach), so the band
    of speeds whose slow growth or decay the criterion takes for a limit cycle is 0.015-0.026
    m/s wide: below 0.05 % of their critical speeds, well inside the ~0.1 % the searches
    resolve. 5 cycles and 5 % give a band ten times wider (up to 0.4 %), the size of the
    differences between the methods that the validation measures (0.2-0.5 %). The criterion
    wants an analysis window of 20 cycles (10 s at 2 Hz; a shorter one uses what it holds):
    the searches' runs are 20-40 s long, the fold refinement's 40 cycles.

    References
    ----------
    Polach (2006), limit cycles as the stability measure; True, H. (1999). On the theory of
    nonlinear dynamics and its applications in vehicle systems dynamics. *Veh. Syst. Dyn.* 31,
    393-421 (a limit cycle is an orbit of constant amplitude; growth and decay about it).
    """

    amplitude_floor: float = HUNTING_AMPLITUDE
    n_cycles: int = 20
    rel_change: float = 0.02
    analysis_window: float | None = None

    def __post_init__(self) -> None:
        _checks.positive("amplitude_floor", self.amplitude_floor)
        n = self.n_cycles
        if isinstance(n, bool) or not isinstance(n, int) or n < 2:
            raise ValueError(f"n_cycles must be an integer >= 2, got {n!r}")
        _checks.in_open_interval("rel_change", self.rel_change, 0.0, 1.0)
        if self.analysis_window is not None:
            _checks.positive("analysis_window", self.analysis_window)

    def window(self, duration: float) -> float:
        """The analysis window [s] of a run of ``duration`` [s]."""
        return 0.5 * duration if self.analysis_window is None else float(self.analysis_window)

    @staticmethod
    def hunts(kind: str) -> bool:
        """Whether a classification ``kind`` counts as hunting."""
        return kind in HUNTING_KINDS

    def classify(self, t: Any, x: Any) -> ResponseClassification:
        """Classify ``x(t)`` (wheelset lateral displacements [m] over the analysis window)."""
        return classify_response(t, x, amplitude_floor=self.amplitude_floor,
                                 n_cycles=self.n_cycles, rel_change=self.rel_change)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready settings (units in the names)."""
        d = asdict(self)
        return {"amplitude_floor_m": d["amplitude_floor"], "n_cycles": d["n_cycles"],
                "rel_change": d["rel_change"], "analysis_window_s": d["analysis_window"]}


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


def sampled_signals(t: object, x: object) -> tuple[np.ndarray, np.ndarray]:
    """The checked times ``t`` (n,) [s], strictly increasing, and signals ``x`` as (n, k)
    (``ValueError`` naming ``t`` or ``x``)."""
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
    t, x2 = sampled_signals(t, x)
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
    t, x2 = sampled_signals(t, x)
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
