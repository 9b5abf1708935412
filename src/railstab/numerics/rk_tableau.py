"""The DOPRI5 tableau, the status codes and the model-independent pieces of the integrators.

Constants of Dormand & Prince (1980) as printed in Hairer, Nørsett & Wanner, Solving ODEs I
(1993), Table II.5.2, the continuous extension of II.6 (code DOPRI5, CONTD5) and the step-size
control of II.4. The helpers take no function argument, so numba caches them on disk.
"""

from __future__ import annotations

import math

from numba import njit

#: the kernels' status codes (``info[0]``)
OK, MAX_STEPS, STEP_TOO_SMALL, DIVERGED, INTERRUPTED = 0, 1, 2, 3, 4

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
def first_bad(y, bound):
    """Index of the first component that is non-finite or beyond its bound, else -1."""
    for i in range(y.size):
        if not (abs(y[i]) <= bound[i]):  # also catches NaN
            return i
    return -1


@njit(cache=True)
def comb(out, y, h, c1, k1, c2, k2, c3, k3, c4, k4, c5, k5):
    """``out = y + h (c1 k1 + ... + c5 k5)``."""
    for i in range(y.size):
        out[i] = y[i] + h * (c1 * k1[i] + c2 * k2[i] + c3 * k3[i] + c4 * k4[i] + c5 * k5[i])


@njit(cache=True)
def error_norm(h, y, ynew, k1, k3, k4, k5, k6, k7, rtol, atol):
    """RMS of the embedded error estimate scaled by ``atol + rtol max(|y|, |y_new|)``."""
    err = 0.0
    for i in range(y.size):
        e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
        err += (e / (atol[i] + rtol * max(abs(y[i]), abs(ynew[i])))) ** 2
    return math.sqrt(err / y.size)


@njit(cache=True)
def scaled_norms(y, f0, f1, h0, rtol, atol):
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
def dense(ts, ys, n_done, n_out, t0, dt_out, t, h, t_new, y, ynew, k1, k3, k4, k5, k6, k7, r):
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
