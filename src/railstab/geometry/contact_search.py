"""Rigid contact-point search for a wheelset displaced laterally on straight track.

For each lateral displacement y of the wheelset centre (yaw neglected: the contact points then
lie in the vertical plane through the axle, and the problem is two-dimensional and exact for
rigid bodies), the roll φ and the vertical position z are found such that both wheels touch
their rails without penetration:

    m_σ(y, φ) = min_S [Z_wheel(S; y, φ) - Z_rail(Y_wheel(S; y, φ))],   m_left = m_right = -z.

At a touching point of two smooth profiles the vertical distance is stationary, so the
minimum-vertical-gap point is the rigid contact point (the surfaces are tangent there) and the
contact normal is the common normal. The minimum is taken over a 0.1 mm grid on the wheel and
refined by Newton's method on the cubic splines of both profiles; the roll is solved by a
safeguarded Newton iteration (the derivative of m with respect to φ follows from the envelope
theorem), vectorised over all y. Every further local minimum of the gap that is separated from
the first by a ridge of at least ``ridge_tol`` and whose gap is within ``separation_tol``
counts as a second, simultaneous contact point (two-point contact): it is reported, never
dropped.

References
----------
EN 15302:2021, *Railway applications - Method for determining the equivalent conicity*
(rigid contact-point computation); UIC 519 (2004);
Shabana, A. A., Zaazaa, K. E., Sugiyama, H. (2008), *Railroad vehicle dynamics: a
computational approach*, CRC Press, ch. 3-4 (contact-point search, two-point contact).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import _checks
from .track import PlacedSide, TrackSetup

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: default gap below which a second local minimum counts as a second contact point [m]
#: (a fraction of the Hertzian approach, ~50-80 µm at nominal wheel loads)
SEPARATION_TOL = 2.0e-5
#: ridge the gap must rise between two minima for them to be distinct contact points [m]
RIDGE_TOL = 1.0e-6
_BIG = 1.0e3
_PHI_MAX = 0.3
_PHI_STEP = 0.01  # largest Newton step of the roll [rad] (rolls on the flange are ~0.02 rad)


@dataclass(frozen=True, eq=False)
class SideContact:
    """Contact points of one wheel for n lateral displacements; arrays (n, 2) are
    (first, second point), the second NaN where there is none.

    Attributes
    ----------
    s : ndarray
        Contact position on the wheel, S from the taping line (negative towards the flange) [m].
    u : ndarray
        Contact position on the rail from its gauge point, positive to the field side [m].
    r : ndarray
        Rolling radius [m].
    gamma : ndarray
        Contact angle in track axes [rad] (see :mod:`railstab.geometry.tables`).
    delta : ndarray
        Contact angle relative to the wheelset axle [rad] (gamma ∓ roll).
    yc, zc : ndarray
        Contact point in track axes: lateral relative to the wheelset centre, height relative to
        the top of rail [m].
    kw, kr : ndarray
        Lateral curvatures of the wheel and rail profiles at the contact, convex positive [1/m].
    kx : ndarray
        Curvature of the wheel in the rolling direction, cos(delta)/r [1/m].
    a, b : ndarray
        Hertz curvature sums A = kx/2, B = (kw + kr)/2 [1/m] (not clamped).
    gap : ndarray
        0 for the first point; for the second, its gap [m] (the best further distinct local
        minimum, also when beyond the tolerance; NaN if there is none).
    npoints : ndarray of int, shape (n,)
        1, or 2 where the second gap is within the separation tolerance.
    """

    s: np.ndarray
    u: np.ndarray
    r: np.ndarray
    gamma: np.ndarray
    delta: np.ndarray
    yc: np.ndarray
    zc: np.ndarray
    kw: np.ndarray
    kr: np.ndarray
    kx: np.ndarray
    a: np.ndarray
    b: np.ndarray
    gap: np.ndarray
    npoints: np.ndarray


@dataclass(frozen=True, eq=False)
class ContactPoints:
    """Result of :func:`contact_points`: wheelset position and both wheels' contacts.

    Attributes
    ----------
    y : ndarray
        Lateral displacements of the wheelset centre [m].
    roll : ndarray
        Wheelset roll [rad] (right-hand about x: positive lifts the left wheel).
    z : ndarray
        Height of the wheelset centre above its nominal position r0 over the top of rail [m].
    left, right : SideContact
        Contact points of each wheel.
    with_roll : bool
        False when each wheel was lowered onto its rail on its own (roll neglected).
    """

    y: np.ndarray
    roll: np.ndarray
    z: np.ndarray
    left: SideContact
    right: SideContact
    with_roll: bool = True

    @property
    def delta_r(self) -> np.ndarray:
        """Rolling-radius difference r_left - r_right of the first points [m]."""
        return self.left.r[:, 0] - self.right.r[:, 0]

    def to_dict(self) -> dict[str, object]:
        """JSON-friendly dict (lists), SI units."""
        out: dict[str, object] = {"y": self.y.tolist(), "roll": self.roll.tolist(),
                                  "z": self.z.tolist(), "with_roll": self.with_roll}
        for name, side in (("left", self.left), ("right", self.right)):
            out[name] = {k: _jsonable(v) for k, v in vars(side).items()}
        return out

    def plot(self, title: str = "") -> Figure:
        """Δr [mm], the contact position on each wheel [mm] and the contact angles [°] vs the
        wheelset's lateral displacement [mm], second points ringed
        (:func:`railstab.plots.geometry.plot_contact_points`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        # lazy: importing railstab must not import matplotlib
        from ..plots.geometry import plot_contact_points

        return plot_contact_points(self, title=title)


def _jsonable(v: np.ndarray) -> list | float | None:
    """Array -> nested lists of floats, NaN as None."""
    arr = np.asarray(v, dtype=float)
    if arr.ndim == 0:
        return float(arr) if np.isfinite(arr) else None
    return [_jsonable(x) for x in arr]


def _coarse_gap(side: PlacedSide, y, phi, r0c, spline: bool = False):
    """Gap (n, m) on the wheel grid for z = 0, and the lateral positions Y (n, m)."""
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    sg = side.s_grid[None, :]
    wy = side.sigma * (side.offset + sg)
    wz = -(side.r0 + side.f_grid[None, :])
    py = y[:, None] + c * wy - s * wz
    pz = r0c + s * wy + c * wz
    if spline:
        inside = (py >= side.rail_y[0]) & (py <= side.rail_y[-1])
        h = np.where(inside, side.rail_h(np.clip(py, side.rail_y[0], side.rail_y[-1])), -_BIG)
    else:
        h = np.interp(py, side.rail_y, side.rail_z, left=-_BIG, right=-_BIG)
    return pz - h, py


def _refine(side: PlacedSide, y, phi, r0c, s0, lo, hi, iters: int = 6):
    """Newton on dg/dS = 0 within [lo, hi]; returns a dict of contact quantities (z = 0)."""
    c, sn = np.cos(phi), np.sin(phi)
    sig = side.sigma
    s = s0.copy()
    for _ in range(iters):
        f1 = side.wheel_f(s, 1)
        f2 = side.wheel_f(s, 2)
        f0 = side.wheel_f(s)
        wy = sig * (side.offset + s)
        wz = -(side.r0 + f0)
        py = y + c * wy - sn * wz
        dpy = c * sig + sn * f1
        dpz = sn * sig - c * f1
        d2py = sn * f2
        d2pz = -c * f2
        h1 = side.rail_h(py, 1)
        h2 = side.rail_h(py, 2)
        g1 = dpz - h1 * dpy
        g2 = d2pz - h2 * dpy * dpy - h1 * d2py
        step = np.where(g2 > 0.0, -g1 / np.where(g2 > 0.0, g2, 1.0),
                        -np.sign(g1) * 0.25 * (hi - lo))
        s = np.clip(s + step, lo, hi)
    f0 = side.wheel_f(s)
    f1 = side.wheel_f(s, 1)
    f2 = side.wheel_f(s, 2)
    wy = sig * (side.offset + s)
    wz = -(side.r0 + f0)
    py = y + c * wy - sn * wz
    pz = r0c + sn * wy + c * wz
    h0 = side.rail_h(py)
    h1 = side.rail_h(py, 1)
    h2 = side.rail_h(py, 2)
    gap = pz - h0
    dgdphi = (c * wy - sn * wz) - h1 * (-sn * wy - c * wz)
    return {"s": s, "f": f0, "f1": f1, "f2": f2, "py": py, "h0": h0, "h1": h1, "h2": h2,
            "gap": gap, "dgdphi": dgdphi}


def _side_min(side: PlacedSide, y, phi, r0c):
    g, _ = _coarse_gap(side, y, phi, r0c)
    k = np.argmin(g, axis=1)
    sg = side.s_grid
    m = sg.size
    res = _refine(side, y, phi, r0c, sg[k], sg[np.maximum(k - 1, 0)], sg[np.minimum(k + 1, m - 1)])
    res["k"] = k
    res["coarse"] = g[np.arange(y.size), k]
    return res


def _solve_roll(setup: TrackSetup, y: np.ndarray, r0c: float, tol: float = 1e-11,
                max_iter: int = 60) -> np.ndarray:
    """Roll φ(y) at which both wheels touch (m_left = m_right), safeguarded Newton."""
    left, right = setup.left, setup.right
    phi = np.zeros_like(y)
    lo = np.full_like(y, -_PHI_MAX)
    hi = np.full_like(y, _PHI_MAX)
    todo = np.arange(y.size)
    last = np.zeros_like(y)  # last roll at which both wheels were over their rails
    for _ in range(max_iter):
        yy, pp = y[todo], phi[todo]
        a = _side_min(left, yy, pp, r0c)
        b = _side_min(right, yy, pp, r0c)
        f = a["gap"] - b["gap"]
        fp = a["dgdphi"] - b["dgdphi"]
        # a wheel beyond the end of its rail (sentinel gap): no information on the sign of f;
        # step back halfway towards the last valid roll instead of moving the bracket
        off = (np.abs(a["coarse"]) > 0.5 * _BIG) | (np.abs(b["coarse"]) > 0.5 * _BIG)
        done = (np.abs(f) < tol) & ~off
        lo[todo] = np.where((f < 0.0) & ~off, pp, lo[todo])
        hi[todo] = np.where((f > 0.0) & ~off, pp, hi[todo])
        last[todo] = np.where(off, last[todo], pp)
        # Newton within a trust region of _PHI_STEP, else bisection of the bracket
        new = pp - np.clip(f / np.where(fp > 0.0, fp, np.nan), -_PHI_STEP, _PHI_STEP)
        bad = ~((new > lo[todo]) & (new < hi[todo]))
        new = np.where(bad, 0.5 * (lo[todo] + hi[todo]), new)
        new = np.where(off, 0.5 * (pp + last[todo]), new)
        phi[todo] = np.where(done, pp, new)
        todo = todo[~done]
        if todo.size == 0:
            return phi
    raise ValueError(f"contact search: the wheelset roll did not converge at y = "
                     f"{y[todo[0]] * 1e3:.4g} mm (both wheels on their flanges? check gauge and "
                     "flange_back, or reduce the lateral range)")


def _edge_check(side: PlacedSide, name: str, y, res) -> None:
    k = res["k"]
    m = side.s_grid.size
    bad = np.flatnonzero(res["coarse"] > 0.5 * _BIG)
    if bad.size:
        raise ValueError(f"the {name} wheel cannot touch its rail at y = {y[bad[0]] * 1e3:.4g} mm"
                         " (no lateral overlap): check gauge and flange_back")
    for where, label in ((k == 0, "flange tip"), (k == m - 1, "outer edge")):
        if where.any():
            i = int(np.flatnonzero(where)[0])
            raise ValueError(
                f"the {name} wheel touches its rail at the {label} of the wheel profile "
                f"{side.wheel.name!r} at y = {y[i] * 1e3:.4g} mm: the wheel cannot rest on the "
                "rail there (check gauge, flange_back, or reduce the lateral range)")
    margin = 2.0 * float(np.max(np.diff(side.rail_y)))
    near = (res["py"] < side.rail_y[0] + margin) | (res["py"] > side.rail_y[-1] - margin)
    if near.any():
        i = int(np.flatnonzero(near)[0])
        raise ValueError(
            f"the {name} wheel touches the rail profile {side.rail.name!r} at its edge at y = "
            f"{y[i] * 1e3:.4g} mm: the rail profile is too short there, or the wheel cannot "
            "rest on the rail (check gauge, flange_back, or reduce the lateral range)")


def _second_points(side: PlacedSide, y, phi, r0c, first, ridge_tol):
    """Best further distinct local minimum of the gap per row.

    Returns (rows that have one, their refined contact quantities or None, gap per row [m],
    NaN where there is none).
    """
    g, _ = _coarse_gap(side, y, phi, r0c, spline=True)
    mins = (g[:, 1:-1] <= g[:, :-2]) & (g[:, 1:-1] < g[:, 2:]) & (g[:, 1:-1] < 0.5 * _BIG)
    rows, cols = np.nonzero(mins)
    cols = cols + 1
    k1 = first["k"]
    best_k = np.full(y.size, -1)
    best_g = np.full(y.size, np.inf)
    for i, j in zip(rows.tolist(), cols.tolist(), strict=True):
        p = int(k1[i])
        if abs(j - p) <= 1:
            continue
        lo, hi = (j, p) if j < p else (p, j)
        ridge = g[i, lo: hi + 1].max() - max(g[i, j], g[i, p])
        if ridge >= ridge_tol and g[i, j] < best_g[i]:
            best_g[i], best_k[i] = g[i, j], j
    idx = np.flatnonzero(best_k >= 0)
    gap = np.full(y.size, np.nan)
    if idx.size == 0:
        return idx, None, gap
    sg = side.s_grid
    kk = best_k[idx]
    res = _refine(side, y[idx], phi[idx], r0c, sg[kk], sg[kk - 1], sg[kk + 1])
    gap[idx] = np.maximum(res["gap"] - first["gap"][idx], 0.0)
    return idx, res, gap


def _quantities(side: PlacedSide, res, phi, y):
    """Contact quantities from a refined point (see :class:`SideContact`)."""
    sig = side.sigma
    r = side.r0 + res["f"]
    gamma = np.arctan(sig * res["h1"])
    delta = gamma - sig * phi
    kw = -res["f2"] / (1.0 + res["f1"] ** 2) ** 1.5
    kr = -res["h2"] / (1.0 + res["h1"] ** 2) ** 1.5
    kx = np.cos(delta) / r
    return {"s": res["s"], "u": side.rail_u(res["py"]), "r": r, "gamma": gamma,
            "delta": delta, "yc": res["py"] - y, "zc": res["h0"], "kw": kw, "kr": kr,
            "kx": kx, "a": 0.5 * kx, "b": 0.5 * (kw + kr)}


def contact_points(setup: TrackSetup, y: float | np.ndarray, *, roll: bool = True,
                   separation_tol: float = SEPARATION_TOL,
                   ridge_tol: float = RIDGE_TOL) -> ContactPoints:
    """Rigid contact points of a wheelset displaced laterally by ``y`` (yaw neglected).

    Parameters
    ----------
    setup : TrackSetup
        Profiles and track.
    y : float or array_like
        Lateral displacement(s) of the wheelset centre [m], positive to the left.
    roll : bool
        True (default): the rigid wheelset rolls so that both wheels touch. False: each wheel
        is lowered onto its rail on its own and the roll is taken as zero (the simplification
        of some EN 15302 reference computations).
    separation_tol : float
        Gap [m] below which a further local minimum is a second contact point (default
        20 µm, a fraction of the Hertzian approach at nominal wheel loads).
    ridge_tol : float
        Rise of the gap between two minima [m] for them to be distinct (default 1 µm).

    Returns
    -------
    ContactPoints

    Raises
    ------
    ValueError
        When a wheel cannot touch its rail (no overlap, contact at the flange tip or at the
        edge of a profile), naming the side and y.

    References
    ----------
    EN 15302:2021; Shabana, Zaazaa & Sugiyama (2008), ch. 3-4.
    """
    ya = np.atleast_1d(_checks.finite_array("y", y)).astype(np.float64).ravel()
    sep = _checks.non_negative("separation_tol", separation_tol)
    ridge = _checks.non_negative("ridge_tol", ridge_tol)
    r0c = setup.r0_mean
    if roll:
        phi = _solve_roll(setup, ya, r0c)
    else:
        phi = np.zeros_like(ya)
    firsts = {}
    for name, side in (("left", setup.left), ("right", setup.right)):
        res = _side_min(side, ya, phi, r0c)
        _edge_check(side, name, ya, res)
        firsts[name] = res
    # with roll both gaps are equal (to 1e-11 m); without, each wheel drops on its own and z is
    # the mean of the two drops
    z = -0.5 * (firsts["left"]["gap"] + firsts["right"]["gap"])
    sides = {}
    for name, side in (("left", setup.left), ("right", setup.right)):
        first = firsts[name]
        q1 = _quantities(side, first, phi, ya)
        idx, res2, gap2 = _second_points(side, ya, phi, r0c, first, ridge)
        arrays = {}
        for key, v1 in q1.items():
            v = np.full((ya.size, 2), np.nan)
            v[:, 0] = v1
            arrays[key] = v
        if res2 is not None:
            q2 = _quantities(side, res2, phi[idx], ya[idx])
            for key, v2 in q2.items():
                arrays[key][idx, 1] = v2
        gap = np.column_stack([np.zeros(ya.size), gap2])
        npts = np.where(np.nan_to_num(gap2, nan=np.inf) <= sep, 2, 1)
        sides[name] = SideContact(gap=gap, npoints=npts, **arrays)
    return ContactPoints(y=ya, roll=phi, z=z, left=sides["left"], right=sides["right"],
                         with_roll=bool(roll))
