"""The numeric describing function of a stateless single-valued law: the default first harmonic
of the one-coordinate elements (:mod:`.scalar`), so that a new element type needs no
hand-written one.

For ``x = A sin θ`` the first harmonic of ``f(x)`` is in phase with x (a single-valued law has
no quadrature part) and its gain is the describing function (Gelb & Vander Velde 1968, ch. 1-2)

    N(A) = (1/(π A)) ∫_0^{2π} f(A sin θ) sin θ dθ = (2/(π A)) ∫_{-π/2}^{π/2} f(A sin φ) sin φ dφ,

the second form because θ -> π - θ leaves sin θ unchanged. On φ in [-π/2, π/2] the argument
A sin φ is monotonic, so a kink of f at x_k (a clearance, a table point, a blow-off) is one
breakpoint φ_k = asin(x_k/A): composite Gauss-Legendre rules between the breakpoints converge
spectrally for a law that is smooth between its kinks (exact to round-off for the piecewise
linear laws of the stops and dashpots). The same integral with ``V = A ω`` and ``f(v)`` is the
equivalent damping ``c_eq(V)`` of a rate law ``f(u')``, ``u' = V cos θ``.

References
----------
Gelb, A., Vander Velde, W. E. (1968). *Multiple-input describing functions and nonlinear
system design*, McGraw-Hill, ch. 1-2.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np

#: Gauss-Legendre points per panel, and panels per interval between two breakpoints (a kink
#: that a law does not declare costs accuracy only in its panel)
GAUSS_POINTS = 16
PANELS = 8
_GAUSS = np.polynomial.legendre.leggauss(GAUSS_POINTS)


def describing_function(law: Callable[[np.ndarray], np.ndarray], amplitude: float,
                        kinks: Iterable[float] = ()) -> float:
    """N(A) = (1/(π A)) ∫_0^{2π} f(A sin θ) sin θ dθ of a single-valued law (module doc).

    Parameters
    ----------
    law : callable
        ``f(x)`` vectorised over a 1-D array of x [element unit -> N].
    amplitude : float
        A > 0 [m, or m/s for a rate law].
    kinks : iterable of float
        Arguments x where f has a kink or a jump (both signs for an odd law); those within
        (-A, A) split the quadrature. Without them a kinked law converges only algebraically.

    Returns
    -------
    float
        N(A) [N/m, or N s/m for a rate law].
    """
    a = float(amplitude)
    if not (a > 0.0 and math.isfinite(a)):
        raise ValueError(f"amplitude must be finite and > 0, got {amplitude!r}")
    inner = sorted({math.asin(float(x) / a) for x in kinks if -a < float(x) < a})
    breaks = [-0.5 * math.pi, *inner, 0.5 * math.pi]
    nodes, weights = _GAUSS
    total = 0.0
    for lo, hi in zip(breaks[:-1], breaks[1:], strict=True):
        if hi <= lo:
            continue
        edges = np.linspace(lo, hi, PANELS + 1)
        half = 0.5 * np.diff(edges)[:, None]
        phi = (half * nodes[None, :] + 0.5 * (edges[:-1] + edges[1:])[:, None]).ravel()
        s = np.sin(phi)
        f = np.asarray(law(a * s), dtype=float)
        total += float(np.sum((half * weights[None, :]).ravel() * f * s))
    return 2.0 * total / (math.pi * a)
