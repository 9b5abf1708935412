"""Compiled explicit Runge-Kutta integrators for ``y' = f(t, y)``: DOPRI5 and RK4.

The model supplies a numba-jitted right-hand side written in place, ``rhs(t, y, params, dydt)``
(t [s], y and dydt (n,) arrays), where ``params`` is any numba-typeable object (typically a tuple
of arrays and floats) passed through untouched. ``method="dopri5"``: Dormand-Prince 5(4) with
local extrapolation, Hairer's PI step-size control and his order-4 continuous extension for the
samples every ``dt_out``; ``method="rk4"``: classical RK4 stepping exactly onto the output times
with the step ``dt_out / ceil(dt_out / step)``.

Compilation: with numba 0.68 a jitted function that takes a dispatcher as argument, or closes
over one, misses the on-disk cache in every new process (the key holds the dispatcher's
identity) and writes a new entry each time. So :func:`make_integrator` builds the kernels per
right-hand side, compiled lazily at their first call, memoised in the process and never cached
on disk; the model-independent pieces (stage sums, error norm, dense output) are cached. A new
rhs costs about 1 s (DOPRI5) and 0.5 s (RK4) of compile, plus numba's start-up once per process.
Everything also runs under ``NUMBA_DISABLE_JIT=1`` (then ``rhs`` may be a plain function).

References
----------
Dormand, J. R. & Prince, P. J. (1980). A family of embedded Runge-Kutta formulae.
    J. Comput. Appl. Math. 6(1), 19-26.
Hairer, E., Nørsett, S. P. & Wanner, G. (1993). Solving Ordinary Differential Equations I,
    2nd ed., Springer: II.4 (step-size selection, starting step), II.5 (DOPRI5), II.6 (dense
    output; code DOPRI5). Hairer & Wanner (1996), Solving ODEs II, IV.2 (PI step control).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numba import config, njit
from numba.extending import is_jitted

from railstab import _checks

if TYPE_CHECKING:
    from matplotlib.figure import Figure

OK, MAX_STEPS, STEP_TOO_SMALL, DIVERGED, INTERRUPTED = 0, 1, 2, 3, 4
STATUSES = ("OK", "MAX_STEPS", "STEP_TOO_SMALL", "DIVERGED", "INTERRUPTED")
#: entries of the kernels' ``info`` array: status, samples written, accepted steps, rhs calls,
#: rejected steps, index of the bad component, stop request (set by the caller)
N_INFO, INFO_SAMPLES, INFO_STOP = 7, 1, 6
METHODS = ("dopri5", "rk4")

# Dormand-Prince 5(4) tableau (Dormand & Prince 1980; HNW I, Table II.5.2).
C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0
A64, A65 = 49.0 / 176.0, -5103.0 / 18656.0
A71, A73, A74, A75, A76 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
# E = b(order 5) - b(order 4), the error estimate.
E1, E3, E4, E5 = 71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0
E6, E7 = 22.0 / 525.0, -1.0 / 40.0
# Continuous extension of order 4 (HNW I, II.6; code DOPRI5, CONTD5).
D1, D3 = -12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0
D4 = -10690763975.0 / 1880347072.0
D5, D6, D7 = 701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0
# Step-size control (HNW I, II.4 and the code DOPRI5): safety, bounds of h_new/h, PI exponent.
SAFE, FAC_MIN, FAC_MAX, BETA = 0.9, 0.2, 10.0, 0.04
EXPO1 = 0.2 - 0.75 * BETA
UROUND = 2.3e-16


# Model-independent pieces: cached on disk (no dispatcher in their types), compiled once.
@njit(cache=True)
def _first_bad(y, bound):
    """Index of the first component that is non-finite or beyond its bound, else -1."""
    for i in range(y.size):
        if not (abs(y[i]) <= bound[i]):  # also catches NaN
            return i
    return -1


@njit(cache=True)
def _comb(out, y, h, c1, k1, c2, k2, c3, k3, c4, k4, c5, k5):
    """``out = y + h (c1 k1 + ... + c5 k5)``."""
    for i in range(y.size):
        out[i] = y[i] + h * (c1 * k1[i] + c2 * k2[i] + c3 * k3[i] + c4 * k4[i] + c5 * k5[i])


@njit(cache=True)
def _error_norm(h, y, ynew, k1, k3, k4, k5, k6, k7, rtol, atol):
    """RMS of the embedded error estimate scaled by ``atol + rtol max(|y|, |y_new|)``."""
    err = 0.0
    for i in range(y.size):
        e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
        err += (e / (atol[i] + rtol * max(abs(y[i]), abs(ynew[i])))) ** 2
    return math.sqrt(err / y.size)


@njit(cache=True)
def _scaled_norms(y, f0, f1, h0, rtol, atol):
    """Norms ``||y||``, ``||f0||``, ``||f1 - f0|| / h0`` of the starting-step estimate."""
    d0, d1, d2 = 0.0, 0.0, 0.0
    for i in range(y.size):
        sc = atol[i] + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    n = y.size
    return math.sqrt(d0 / n), math.sqrt(d1 / n), math.sqrt(d2 / n) / h0


@njit(cache=True)
def _dense(ts, ys, n_done, n_out, t0, dt_out, t, h, t_new, y, ynew, k1, k3, k4, k5, k6, k7, r):
    """Write the samples in (t, t_new] from the order-4 continuous extension; new n_done."""
    if n_done >= n_out or t0 + n_done * dt_out > t_new:
        return n_done
    for i in range(y.size):  # r[0..3] = rcont2..rcont5 of the code DOPRI5 (CONTD5)
        ydiff = ynew[i] - y[i]
        bspl = h * k1[i] - ydiff
        r[0, i] = ydiff
        r[1, i] = bspl
        r[2, i] = ydiff - h * k7[i] - bspl
        r[3, i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i]
                       + D7 * k7[i])
    while n_done < n_out and t0 + n_done * dt_out <= t_new:
        t_out = t0 + n_done * dt_out
        th = min(1.0, max(0.0, (t_out - t) / h))
        th1 = 1.0 - th
        ts[n_done] = t_out
        for i in range(y.size):
            ys[n_done, i] = y[i] + th * (r[0, i] + th1 * (r[1, i] + th * (r[2, i]
                                                                           + th1 * r[3, i])))
        n_done += 1
    return n_done


class Integrator(NamedTuple):
    """The compiled kernels of one right-hand side (see :func:`make_integrator`)."""

    rhs: Callable[..., None]
    dopri5: Callable[..., tuple]
    rk4: Callable[..., tuple]


_MEMO: dict[int, Integrator] = {}


def make_integrator(rhs: Callable[..., None]) -> Integrator:
    """Build (once per process and per ``rhs``) the DOPRI5 and RK4 kernels for ``rhs``.

    The kernels are ``@njit`` closures over ``rhs``, compiled at their first call (per ``params``
    type) and memoised here; they can also be called from other jitted code. Kernel arguments:

    - ``dopri5(params, y0, t0, dt_out, n_out, rtol, atol, h_max, h_init, max_steps, bound,
      info)``
    - ``rk4(params, y0, t0, dt_out, n_out, n_sub, max_steps, bound, info)``

    ``atol`` and ``bound`` are float arrays of the state's size; ``h_init <= 0`` selects Hairer's
    starting-step estimate. ``info`` is an int64 array of ``N_INFO`` zeros that the kernel fills
    as it goes: ``[status, n_samples, n_steps, n_rhs, n_rejected, bad_index, stop]``;
    ``n_samples`` is kept current (another thread may read it: the kernels release the GIL), and
    a nonzero ``stop`` set by another thread ends the run with status ``INTERRUPTED``. Both
    return ``(t, y, info, t_final, y_final)``.
    """
    key = id(rhs)
    if key in _MEMO and _MEMO[key].rhs is rhs:
        return _MEMO[key]

    @njit(nogil=True)
    def dopri5(params, y0, t0, dt_out, n_out, rtol, atol, h_max, h_init, max_steps, bound,
               info):
        n = y0.size
        ts, ys = np.empty(n_out), np.empty((n_out, n))
        k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
        k5, k6, k7 = np.empty(n), np.empty(n), np.empty(n)
        y, ynew, yt, r = y0.copy(), np.empty(n), np.empty(n), np.empty((4, n))
        t_last = t0 + (n_out - 1) * dt_out
        ts[0], ys[0, :] = t0, y0
        n_done, n_steps, n_rej, n_attempt, t = 1, 0, 0, 0, t0
        rhs(t, y, params, k1)
        n_rhs = 1
        bad = _first_bad(k1, np.full(n, np.inf))
        status = DIVERGED if bad >= 0 else OK
        h = min(h_init, h_max)
        if status == OK and h <= 0.0:  # starting step (HNW I, II.4)
            d0, d1, _ = _scaled_norms(y, k1, k1, 1.0, rtol, atol)
            h0 = min(0.01 * d0 / d1 if (d0 > 1e-10 and d1 > 1e-10) else 1e-6, h_max)
            _comb(yt, y, h0, 1.0, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
            rhs(t + h0, yt, params, k2)
            n_rhs += 1
            _, _, d2 = _scaled_norms(y, k1, k2, h0, rtol, atol)
            der = max(d1, d2)
            h1 = (0.01 / der) ** 0.2 if der > 1e-15 else max(1e-6, 1e-3 * h0)
            h = min(100.0 * h0, h1, h_max)
        facold, rejected, nonfinite = 1e-4, False, False
        while status == OK and n_done < n_out:
            if n_attempt >= max_steps:
                status = MAX_STEPS
                break
            if info[6] != 0:
                status = INTERRUPTED
                break
            if 0.1 * h <= abs(t) * UROUND or h < 1e-300:
                status = DIVERGED if nonfinite else STEP_TOO_SMALL
                break
            last = t + 1.01 * h >= t_last
            if last:
                h = t_last - t
            n_attempt += 1
            _comb(yt, y, h, A21, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
            rhs(t + C2 * h, yt, params, k2)
            _comb(yt, y, h, A31, k1, A32, k2, 0.0, k1, 0.0, k1, 0.0, k1)
            rhs(t + C3 * h, yt, params, k3)
            _comb(yt, y, h, A41, k1, A42, k2, A43, k3, 0.0, k1, 0.0, k1)
            rhs(t + C4 * h, yt, params, k4)
            _comb(yt, y, h, A51, k1, A52, k2, A53, k3, A54, k4, 0.0, k1)
            rhs(t + C5 * h, yt, params, k5)
            _comb(yt, y, h, A61, k1, A62, k2, A63, k3, A64, k4, A65, k5)
            rhs(t + h, yt, params, k6)
            _comb(ynew, y, h, A71, k1, A73, k3, A74, k4, A75, k5, A76, k6)
            t_new = t_last if last else t + h
            rhs(t_new, ynew, params, k7)
            n_rhs += 6
            err = _error_norm(h, y, ynew, k1, k3, k4, k5, k6, k7, rtol, atol)
            if not math.isfinite(err):  # overflow or NaN inside the step: retry much smaller
                nonfinite, rejected = True, True
                n_rej += 1
                h *= 0.1
                continue
            nonfinite = False
            fac11 = err**EXPO1
            fac = max(1.0 / FAC_MAX, min(1.0 / FAC_MIN, fac11 / facold**BETA / SAFE))
            h_new = h / fac  # PI (Lund-stabilised) control, HNW I, II.4 and code DOPRI5
            if err <= 1.0:
                bad = _first_bad(ynew, bound)
                if bad >= 0:
                    status = DIVERGED
                    break
                facold = max(err, 1e-4)
                n_steps += 1
                n_done = _dense(ts, ys, n_done, n_out, t0, dt_out, t, h, t_new, y, ynew,
                                k1, k3, k4, k5, k6, k7, r)
                info[1] = n_done
                y, ynew = ynew, y
                k1, k7 = k7, k1  # first same as last
                t = t_new
                h_new = min(h_new, h_max)
                if rejected:
                    h_new = min(h_new, h)
                rejected = False
            else:
                h_new = h / min(1.0 / FAC_MIN, fac11 / SAFE)
                rejected = True
                n_rej += 1
            h = h_new
        info[0], info[1], info[2], info[3], info[4], info[5] = (
            status, n_done, n_steps, n_rhs, n_rej, bad)
        return ts, ys, info, t, y

    @njit(nogil=True)
    def rk4(params, y0, t0, dt_out, n_out, n_sub, max_steps, bound, info):
        n = y0.size
        ts, ys = np.empty(n_out), np.empty((n_out, n))
        k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
        y, yt = y0.copy(), np.empty(n)
        ts[0], ys[0, :] = t0, y0
        h = dt_out / n_sub
        status, bad, n_done, n_steps, t = OK, -1, 1, 0, t0
        while n_done < n_out and status == OK:
            if info[6] != 0:
                status = INTERRUPTED
                break
            for j in range(n_sub):
                if n_steps >= max_steps:
                    status = MAX_STEPS
                    break
                t = t0 + (n_done - 1) * dt_out + j * h  # no accumulated round-off in t
                rhs(t, y, params, k1)
                _comb(yt, y, 0.5 * h, 1.0, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
                rhs(t + 0.5 * h, yt, params, k2)
                _comb(yt, y, 0.5 * h, 1.0, k2, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
                rhs(t + 0.5 * h, yt, params, k3)
                _comb(yt, y, h, 1.0, k3, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
                rhs(t + h, yt, params, k4)
                _comb(yt, y, h / 6.0, 1.0, k1, 2.0, k2, 2.0, k3, 1.0, k4, 0.0, k1)
                bad = _first_bad(yt, bound)
                if bad >= 0:
                    status = DIVERGED
                    break
                y, yt = yt, y
                n_steps += 1
                t = t0 + (n_done - 1) * dt_out + (j + 1) * h
            if status == OK:
                t = t0 + n_done * dt_out
                ts[n_done], ys[n_done, :] = t, y
                n_done += 1
                info[1] = n_done
        n_rhs = 4 * (n_steps + (status == DIVERGED))  # a failed step made its 4 calls too
        info[0], info[1], info[2], info[3], info[5] = status, n_done, n_steps, n_rhs, bad
        return ts, ys, info, t, y

    kernels = Integrator(rhs, dopri5, rk4)
    _MEMO[key] = kernels
    return kernels


@dataclass(frozen=True, eq=False)
class IntegrationResult:
    """A time-integration run: samples, status and cost.

    Attributes
    ----------
    t : (m,) sample times [s], ``t0 + k dt_out``, up to where the run stopped.
    y : (m, n) states at ``t`` [state units]; never NaN (a failing run stops before).
    status : ``"OK"``, ``"MAX_STEPS"``, ``"STEP_TOO_SMALL"``, ``"DIVERGED"`` or
        ``"INTERRUPTED"`` (never returned: an interrupted run re-raises the interrupt).
    message : one line saying why the run stopped.
    method : ``"dopri5"``, ``"rk4"`` or ``"solve_ivp:<METHOD>"``.
    n_steps, n_rhs, n_rejected : accepted steps, right-hand-side calls, rejected steps
        (-1 where the reference solver does not report it).
    t_final, y_final : the last accepted state [s], [state units] (where a restart would begin).
    """

    t: np.ndarray
    y: np.ndarray
    status: str
    message: str
    method: str
    n_steps: int
    n_rhs: int
    n_rejected: int
    t_final: float
    y_final: np.ndarray

    @property
    def converged(self) -> bool:
        """True when the run reached the last output time (status ``"OK"``)."""
        return self.status == "OK"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no arrays)."""
        return {
            "method": self.method, "status": self.status, "converged": self.converged,
            "message": self.message, "n_samples": int(self.t.size),
            "t_final": float(self.t_final), "n_steps": self.n_steps, "n_rhs": self.n_rhs,
            "n_rejected": self.n_rejected,
        }

    def plot(self, states: Any = None, labels: Any = None, title: str = "",
             ax: Any = None) -> Figure:
        """States vs time [s] (:func:`railstab.plots.nonlinear.plot_integration`).

        Parameters
        ----------
        states : sequence of int, optional
            Columns of ``y`` to draw (default: all, at most 12).
        labels : sequence of str, optional
            Their names (default ``x[i]``).
        title : str
            Figure title.
        ax : matplotlib.axes.Axes, optional
            Draw on this axes (default: a new figure).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.nonlinear import plot_integration

        return plot_integration(self, states=states, labels=labels, title=title, ax=ax)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def _message(status: int, t_final: float, bad: int, max_steps: int) -> str:
    if status == OK:
        return f"reached the last output time t = {t_final:.6g} s"
    if status == MAX_STEPS:
        return f"stopped after max_steps = {max_steps} step attempts at t = {t_final:.6g} s"
    if status == STEP_TOO_SMALL:
        return f"step size fell to the round-off limit at t = {t_final:.6g} s"
    if status == INTERRUPTED:
        return f"interrupted at t = {t_final:.6g} s"
    what = f"component {bad}" if bad >= 0 else "the right-hand side"
    return f"diverged after t = {t_final:.6g} s: {what} non-finite or beyond divergence_bound"


def _grid(t0: float, t_end: float, dt_out: float) -> int:
    """Number of samples ``t0 + k dt_out <= t_end`` (k = 0, 1, ...)."""
    return int(math.floor((t_end - t0) / dt_out + 1e-9)) + 1


def _check_span(t0: float, t_end: float, dt_out: float) -> tuple[float, float, float]:
    t0 = _checks.finite("t0", t0)
    t_end = _checks.finite("t_end", t_end)
    if not t_end > t0:
        raise ValueError(f"t_end must be > t0 = {t0:g}, got {t_end:.6g}")
    dt_out = _checks.positive("dt_out", dt_out)
    if dt_out > (t_end - t0) * (1.0 + 1e-12):
        raise ValueError(f"dt_out must be <= t_end - t0 = {t_end - t0:.6g}, got {dt_out:.6g}")
    return t0, t_end, dt_out


def _per_state(name: str, value: float | np.ndarray, n: int, allow_inf: bool) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.size != n):
        raise ValueError(f"{name} must be a scalar or have {n} entries, got shape {arr.shape}")
    if allow_inf:
        bad = np.isnan(arr) | (arr <= 0.0)
        if bad.any():
            raise ValueError(f"{name} must be > 0, got {float(arr.ravel()[np.argmax(bad)]):.6g}")
    else:
        _checks.positive_array(name, arr)
    return np.ascontiguousarray(np.broadcast_to(arr, (n,)), dtype=np.float64)


def integrate(
    rhs: Callable[..., None],
    params: Any,
    y0: np.ndarray,
    t_end: float,
    *,
    dt_out: float,
    method: str = "dopri5",
    rtol: float = 1e-6,
    atol: float | np.ndarray = 1e-9,
    h_max: float | None = None,
    step: float | None = None,
    max_steps: int = 1_000_000,
    divergence_bound: float | np.ndarray = 1e8,
    t0: float = 0.0,
    progress: Callable[[float, float], None] | None = None,
) -> IntegrationResult:
    """Integrate ``y' = rhs(t, y, params)`` from ``t0`` and sample it every ``dt_out``.

    Parameters
    ----------
    rhs : numba ``@njit`` function ``rhs(t, y, params, dydt) -> None`` writing ``dydt`` in place
        (any Python callable under ``NUMBA_DISABLE_JIT=1``).
    params : anything numba can type (tuple of arrays and floats, ...), passed to ``rhs``.
    y0 : (n,) initial state [state units].
    t_end : end time [s], > t0. Samples are ``t0 + k dt_out <= t_end``; the run ends on the last.
    dt_out : output interval [s], 0 < dt_out <= t_end - t0.
    method : ``"dopri5"`` (adaptive, dense output) or ``"rk4"`` (fixed step).
    rtol, atol : DOPRI5 relative and absolute tolerances [-], [state units]; ``atol`` may be
        per component. Error norm: RMS of ``err_i / (atol_i + rtol max(|y_i|, |y_new_i|))``.
    h_max : largest DOPRI5 step [s]; default ``t_end - t0``.
    step : RK4 step [s], required, 0 < step <= dt_out; the step used is
        ``dt_out / ceil(dt_out / step)``. For DOPRI5 an optional initial step [s].
    max_steps : limit on step attempts (DOPRI5: accepted + rejected) -> ``"MAX_STEPS"``.
    divergence_bound : scalar or per component [state units]; a state beyond it, or non-finite,
        stops the run with ``"DIVERGED"``.
    t0 : start time [s].
    progress : optional ``progress(t_done, t_end)`` [s], called about ten times a second while
        the run goes on. The compiled kernel then runs in a thread (it releases the GIL), so
        that the calling thread stays responsive: an interrupt (Ctrl-C, or SIGTERM turned into
        an exception) stops the kernel at its next step and is re-raised. The samples are the
        same as without ``progress``.

    Returns
    -------
    IntegrationResult
        Samples up to where the run stopped, status, message and counts.

    Raises
    ------
    ValueError
        For an argument out of range (named in the message with its value).

    References
    ----------
    Dormand & Prince (1980); Hairer, Nørsett & Wanner, Solving ODEs I, II.4-II.6.
    """
    _checks.one_of("method", method, METHODS)
    if not callable(rhs) or (not config.DISABLE_JIT and not is_jitted(rhs)):
        raise ValueError(f"rhs must be a numba @njit function rhs(t, y, params, dydt), got {rhs!r}")
    y0 = np.ascontiguousarray(_checks.finite_array("y0", y0))
    if y0.ndim != 1 or y0.size == 0:
        raise ValueError(f"y0 must be a non-empty 1-D array, got shape {y0.shape}")
    n = y0.size
    t0, t_end, dt_out = _check_span(t0, t_end, dt_out)
    if isinstance(max_steps, bool) or int(max_steps) != max_steps or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    bound = _per_state("divergence_bound", divergence_bound, n, allow_inf=True)
    if np.any(np.abs(y0) > bound):
        i = int(np.argmax(np.abs(y0) > bound))
        raise ValueError(f"y0 must lie within divergence_bound, got y0[{i}] = {y0[i]:.6g}")
    n_out = _grid(t0, t_end, dt_out)
    kernels = make_integrator(rhs)
    if method == "rk4":
        if step is None:
            raise ValueError("step must be given for method 'rk4', got None")
        step = _checks.positive("step", step)
        if step > dt_out * (1.0 + 1e-12):
            raise ValueError(f"step must be <= dt_out = {dt_out:.6g} for rk4, got {step:.6g}")
        n_sub = max(1, math.ceil(dt_out / step - 1e-9))
        args = (params, y0, t0, dt_out, n_out, n_sub, int(max_steps), bound)
        ts, ys, info, t_f, y_f = _run(kernels.rk4, args, progress, t0, dt_out, t_end)
    else:
        rtol = _checks.positive("rtol", rtol)
        atol_v = _per_state("atol", atol, n, allow_inf=False)
        h_max = (t_end - t0) if h_max is None else _checks.positive("h_max", h_max)
        h_init = 0.0 if step is None else _checks.positive("step", step)
        args = (params, y0, t0, dt_out, n_out, rtol, atol_v, h_max, h_init, int(max_steps),
                bound)
        ts, ys, info, t_f, y_f = _run(kernels.dopri5, args, progress, t0, dt_out, t_end)
    status, m = int(info[0]), int(info[1])
    return IntegrationResult(
        t=_frozen(ts[:m]), y=_frozen(ys[:m]), status=STATUSES[status],
        message=_message(status, float(t_f), int(info[5]), int(max_steps)), method=method,
        n_steps=int(info[2]), n_rhs=int(info[3]), n_rejected=int(info[4]),
        t_final=float(t_f), y_final=_frozen(np.array(y_f)),
    )


def _run(kernel: Callable[..., Any], args: tuple, progress: Callable[[float, float], None] | None,
         t0: float, dt_out: float, t_end: float) -> tuple:
    """Call a kernel; with ``progress``, in a thread watched by the calling one (see
    :func:`integrate`)."""
    info = np.zeros(N_INFO, dtype=np.int64)
    if progress is None:
        return kernel(*args, info)
    out: dict[str, Any] = {}

    def target() -> None:
        try:
            out["result"] = kernel(*args, info)
        except BaseException as exc:  # noqa: BLE001  (re-raised in the calling thread)
            out["error"] = exc

    thread = threading.Thread(target=target, name="railstab-integrate", daemon=True)
    thread.start()
    try:
        while thread.is_alive():
            thread.join(0.1)
            progress(min(t0 + max(int(info[INFO_SAMPLES]) - 1, 0) * dt_out, t_end), t_end)
    except BaseException:
        info[INFO_STOP] = 1  # the kernel stops at its next step
        thread.join()
        raise
    if "error" in out:
        raise out["error"]
    return out["result"]


def integrate_reference(
    rhs_py: Callable[[float, np.ndarray], np.ndarray],
    y0: np.ndarray,
    t_end: float,
    dt_out: float,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    *,
    method: str = "DOP853",
    t0: float = 0.0,
) -> IntegrationResult:
    """Reference run through :func:`scipy.integrate.solve_ivp` on the same output grid.

    Parameters
    ----------
    rhs_py : plain Python ``f(t, y) -> dydt``.
    y0, t_end, dt_out, t0 : as in :func:`integrate` ([state units], [s]).
    rtol, atol : solve_ivp tolerances [-], [state units].
    method : ``"DOP853"`` (default) or ``"RK45"``.

    Returns
    -------
    IntegrationResult
        ``n_rejected`` is -1 (solve_ivp does not report it); ``"STEP_TOO_SMALL"`` when solve_ivp
        fails, ``"DIVERGED"`` when it returns non-finite values (samples cut before them).

    References
    ----------
    Virtanen et al. (2020), SciPy 1.0, Nature Methods 17: ``solve_ivp``; Hairer, Nørsett &
    Wanner, Solving ODEs I, II.5 (DOP853).
    """
    from scipy.integrate import solve_ivp

    _checks.one_of("method", method, ("DOP853", "RK45"))
    y0 = np.ascontiguousarray(_checks.finite_array("y0", y0))
    t0, t_end, dt_out = _check_span(t0, t_end, dt_out)
    rtol = _checks.positive("rtol", rtol)
    atol = _checks.positive("atol", atol)
    t_grid = t0 + dt_out * np.arange(_grid(t0, t_end, dt_out))
    sol = solve_ivp(rhs_py, (t0, t_grid[-1]), y0, method=method, rtol=rtol, atol=atol,
                    dense_output=True)
    t_grid = t_grid[t_grid <= sol.t[-1] + 1e-9 * dt_out]
    ys = sol.sol(t_grid).T if sol.sol is not None else y0[None, :]
    m = int(np.argmin(np.all(np.isfinite(ys), axis=1))) if not np.isfinite(ys).all() else None
    status = "OK" if sol.status == 0 else "STEP_TOO_SMALL"
    message = "solve_ivp returned non-finite values" if m is not None else str(sol.message)
    return IntegrationResult(
        t=_frozen(t_grid[:m]), y=_frozen(ys[:m]), status="DIVERGED" if m is not None else status,
        message=message, method=f"solve_ivp:{method}", n_steps=int(sol.t.size - 1),
        n_rhs=int(sol.nfev), n_rejected=-1, t_final=float(sol.t[-1]),
        y_final=_frozen(sol.y[:, -1].copy()),
    )
