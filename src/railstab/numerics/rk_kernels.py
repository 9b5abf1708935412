"""The DOPRI5 and RK4 kernels, written against a module-level ``rhs``.

This file is not imported as such: :func:`railstab.numerics.integrate.make_integrator` loads a
fresh copy of it per right-hand side, binds that copy's global ``rhs`` and compiles the two
functions with numba. A global (unlike a closure cell or an argument) keeps the dispatcher's
identity out of numba's cache key, so a right-hand side that is itself cached on disk gets its
kernels from the disk cache in a new process too. See ``make_integrator`` for the kernels'
arguments and results.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from railstab.numerics.rk_tableau import (
    A21,
    A31,
    A32,
    A41,
    A42,
    A43,
    A51,
    A52,
    A53,
    A54,
    A61,
    A62,
    A63,
    A64,
    A65,
    A71,
    A73,
    A74,
    A75,
    A76,
    BETA,
    C2,
    C3,
    C4,
    C5,
    DIVERGED,
    EXPO1,
    FAC_MAX,
    FAC_MIN,
    INTERRUPTED,
    MAX_STEPS,
    OK,
    SAFE,
    STEP_TOO_SMALL,
    UROUND,
    comb,
    dense,
    error_norm,
    first_bad,
    scaled_norms,
)

#: the right-hand side ``rhs(t, y, params, dydt)``, bound by the loader before the first call
rhs: Callable[..., None] | None = None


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
    bad = first_bad(k1, np.full(n, np.inf))
    status = DIVERGED if bad >= 0 else OK
    h = min(h_init, h_max)
    if status == OK and h <= 0.0:  # starting step (HNW I, II.4)
        d0, d1, _ = scaled_norms(y, k1, k1, 1.0, rtol, atol)
        h0 = min(0.01 * d0 / d1 if (d0 > 1e-10 and d1 > 1e-10) else 1e-6, h_max)
        comb(yt, y, h0, 1.0, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
        rhs(t + h0, yt, params, k2)
        n_rhs += 1
        _, _, d2 = scaled_norms(y, k1, k2, h0, rtol, atol)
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
        comb(yt, y, h, A21, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
        rhs(t + C2 * h, yt, params, k2)
        comb(yt, y, h, A31, k1, A32, k2, 0.0, k1, 0.0, k1, 0.0, k1)
        rhs(t + C3 * h, yt, params, k3)
        comb(yt, y, h, A41, k1, A42, k2, A43, k3, 0.0, k1, 0.0, k1)
        rhs(t + C4 * h, yt, params, k4)
        comb(yt, y, h, A51, k1, A52, k2, A53, k3, A54, k4, 0.0, k1)
        rhs(t + C5 * h, yt, params, k5)
        comb(yt, y, h, A61, k1, A62, k2, A63, k3, A64, k4, A65, k5)
        rhs(t + h, yt, params, k6)
        comb(ynew, y, h, A71, k1, A73, k3, A74, k4, A75, k5, A76, k6)
        t_new = t_last if last else t + h
        rhs(t_new, ynew, params, k7)
        n_rhs += 6
        err = error_norm(h, y, ynew, k1, k3, k4, k5, k6, k7, rtol, atol)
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
            bad = first_bad(ynew, bound)
            if bad >= 0:
                status = DIVERGED
                break
            facold = max(err, 1e-4)
            n_steps += 1
            n_done = dense(ts, ys, n_done, n_out, t0, dt_out, t, h, t_new, y, ynew,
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
            comb(yt, y, 0.5 * h, 1.0, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
            rhs(t + 0.5 * h, yt, params, k2)
            comb(yt, y, 0.5 * h, 1.0, k2, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
            rhs(t + 0.5 * h, yt, params, k3)
            comb(yt, y, h, 1.0, k3, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1)
            rhs(t + h, yt, params, k4)
            comb(yt, y, h / 6.0, 1.0, k1, 2.0, k2, 2.0, k3, 1.0, k4, 0.0, k1)
            bad = first_bad(yt, bound)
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
