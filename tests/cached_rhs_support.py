"""Two right-hand sides cached on disk, for the integrator-cache test (test_integrate_cache.py).

Module level and ``@njit(cache=True)``, as the vehicle's right-hand side is: the DOPRI5 kernels
built for them are then cached on disk too, one set per right-hand side.
"""

from numba import njit


@njit(cache=True)
def decay_one(t, y, params, dydt):
    """y' = -y: y(t) = y0 exp(-t)."""
    for i in range(y.size):
        dydt[i] = -params[0] * y[i]


@njit(cache=True)
def decay_two(t, y, params, dydt):
    """y' = -2 y: y(t) = y0 exp(-2 t) (the same bytecode shape and argument types as
    ``decay_one``: the two must not share a cached kernel)."""
    for i in range(y.size):
        dydt[i] = -2.0 * params[0] * y[i]
