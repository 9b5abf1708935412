"""Wheel and rail profiles: the :class:`Profile` object and the built-in profiles.

Internal coordinates (SI, metres), stated once for the whole package:

- **wheel**: ``lateral`` = S, the distance from the taping line (nominal rolling circle, 70 mm
  from the flange back for S1002), *positive outwards* (away from the flange, towards the
  field side), so that the flange lies at S < 0 and the flange back of S1002 at S = -0.070;
  ``height`` = F(S), the radius above the taping-line radius, so that the rolling radius is
  r = r0 + F(S) and F is positive towards the flange tip (F = 0.028 at the S1002 tip).
- **rail**: ``lateral`` = u, *positive towards the field side* (gauge side at u < 0);
  ``height`` = h, upwards. The built-in 60E1 has its origin at the crown of the upright rail.
  A rail profile records the inclination (cant) already contained in its coordinates; the
  track setup rotates it by the remainder. Its reference points are the top of rail (highest
  point) and the gauge point (innermost point within 14 mm below the top, EN 13674-1).

Canting a rail by an angle δ > 0 (inwards, towards the track centre) is the rotation
(u, h) → (u cos δ - h sin δ, u sin δ + h cos δ): the running surface then rises towards the
field side, as the conical tread of the wheel does.

References
----------
EN 13715:2020, *Railway applications - Wheelsets and bogies - Wheels - Tread profile* (S1002);
UIC 510-2 (2004), *Trailing stock: wheels and wheelsets* (S1002, flange dimensions, qR);
EN 13674-1:2011, *Railway applications - Track - Rail - Part 1: Vignole railway rails 46 kg/m
and above* (60E1 head, gauge point 14 mm below the top of rail).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .. import _checks

#: fewest points a profile may have
MIN_POINTS = 10
#: depth of the gauge point below the top of rail [m] (EN 13674-1, EN 15302)
GAUGE_DEPTH = 0.014

# --------------------------------------------------------------------------- S1002 (EN 13715)
# S [mm] from the taping line, negative towards the flange; F(S) [mm]; sections H ... A
_S1002_BREAKS = (-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071, -35.0,
                 -26.0, 32.15796, 60.0)
_POLY_B = (0.0, -3.358537058e-2, 1.565681624e-3, -2.810427944e-5, 5.844240864e-8,
           -1.562379023e-8, 5.309217349e-15, -5.957839843e-12, 2.646656573e-13)
_POLY_C = (-4.320221063e3, -1.038384026e3, -1.065501873e2, -6.051367875, -2.054332446e-1,
           -4.169739389e-3, -4.687195829e-5, -2.252755540e-7)
#: S1002 breakpoints [m] (sections H | G | F | E | D | C | B | A)
S1002_BREAKPOINTS = tuple(1e-3 * b for b in _S1002_BREAKS)


def _circle(s, a, b, c, sign):
    """F = a + sign*sqrt(b² - (s + c)²) and its first two derivatives (mm)."""
    q = np.sqrt(np.maximum(b * b - (s + c) ** 2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        d1 = -sign * (s + c) / q
        d2 = -sign * b * b / q**3
    return a + sign * q, d1, d2


def _poly(s, coef):
    p = np.polynomial.Polynomial(coef)
    return p(s), p.deriv(1)(s), p.deriv(2)(s)


def s1002_f(s: np.ndarray | float, derivative: int = 0) -> np.ndarray:
    """The analytic S1002 wheel profile F(S) of EN 13715, or its derivatives.

    Parameters
    ----------
    s : array_like
        S [m] from the taping line, negative towards the flange, in [-0.070, 0.060].
    derivative : int
        0 for F [m], 1 for dF/dS [-], 2 for d²F/dS² [1/m].

    Returns
    -------
    ndarray
        F(S) [m] (radius above the taping-line radius) or its derivative.

    References
    ----------
    EN 13715:2020, annex (S1002 tread profile); UIC 510-2.
    """
    _checks.one_of("derivative", str(derivative), ("0", "1", "2"))
    sm = np.atleast_1d(_checks.finite_array("S", s)) * 1e3
    lo, hi = _S1002_BREAKS[0], _S1002_BREAKS[-1]
    if sm.min() < lo - 1e-9 or sm.max() > hi + 1e-9:
        raise ValueError(f"S must lie in [{lo:g}, {hi:g}] mm for S1002, got "
                         f"{sm.min() if sm.min() < lo else sm.max():.6g} mm")
    sections = (
        lambda x: _circle(x, 9.519259302, 20.5, 49.5, +1.0),                    # H
        lambda x: _circle(x, 16.0, 12.0, 55.0, +1.0),                           # G
        lambda x: _circle(x, 8.834924130, 20.0, 58.558326413, +1.0),            # F
        lambda x: (-93.576667419 - 2.747477419 * x, np.full_like(x, -2.747477419),
                   np.zeros_like(x)),                                          # E
        lambda x: _circle(x, 16.446, 13.0, 26.210665, -1.0),                    # D
        lambda x: _poly(x, _POLY_C),                                            # C
        lambda x: _poly(x, _POLY_B),                                            # B
        lambda x: (1.364323640 - 0.066666667 * x, np.full_like(x, -0.066666667),
                   np.zeros_like(x)),                                          # A
    )
    out = np.empty_like(sm)
    idx = np.clip(np.searchsorted(_S1002_BREAKS, sm, side="right") - 1, 0, len(sections) - 1)
    for k, fun in enumerate(sections):
        m = idx == k
        if m.any():
            out[m] = fun(sm[m])[derivative]
    scale = (1e-3, 1.0, 1e3)[derivative]
    out *= scale
    return out if np.ndim(s) else out[0]


#: the lateral extent a profile may span [m]: a wheel is about 140 mm wide, a rail head about
#: 70 mm; outside this window the numbers are in another unit than the reader assumed (a wheel
#: in metres read as mm is 0.14 mm wide; in µm read as mm, 140 m) and the contact search
#: would fail at the flange tip or not end
PROFILE_WIDTH = (0.005, 2.0)
#: the largest height range of a profile [m] (a wheel's flange is about 30 mm high)
PROFILE_HEIGHT = 1.0


def _check_extent(who: str, kind: str, lat: np.ndarray, hgt: np.ndarray) -> None:
    """Refuse a profile whose extent says its unit is wrong, naming the likely mistake."""
    low, high = PROFILE_WIDTH
    width = float(lat[-1] - lat[0])
    typical = 0.14 if kind == "wheel" else 0.07
    if not low <= width <= high:
        guess = ""
        for factor, unit in ((1e-3, "millimetres read as metres, or micrometres read as mm"),
                             (1e3, "metres read as millimetres"),
                             (1e-6, "micrometres read as metres")):
            if low <= width * factor <= high:
                guess = f"; the numbers look like {unit}"
                break
        raise ValueError(f"{who}: {width * 1e3:.6g} mm wide, where a {kind} profile is about "
                         f"{typical * 1e3:.0f} mm (allowed {low * 1e3:g} mm to {high:g} m)"
                         f"{guess}: check the unit of the file (ASCII: mm; SIMPACK: "
                         "units.len.f)")
    span = float(hgt.max() - hgt.min())
    if span > PROFILE_HEIGHT:
        raise ValueError(f"{who}: its heights span {span:.6g} m, more than {PROFILE_HEIGHT:g} "
                         "m: check the unit of the height column")


# ---------------------------------------------------------------------------- Profile object
@dataclass(frozen=True, eq=False)
class Profile:
    """A wheel or rail profile in railstab's internal coordinates (SI, see the module doc).

    Attributes
    ----------
    kind : str
        ``"wheel"`` or ``"rail"``.
    lateral : ndarray
        Wheel: S [m] from the taping line, positive outwards. Rail: u [m], positive towards
        the field side. Strictly increasing (the contact search needs a single-valued profile).
    height : ndarray
        Wheel: F [m], radius above the taping-line radius. Rail: h [m], upwards.
    name : str
        Short name used in messages and plots.
    source : str
        Where the profile comes from (analytic definition or file and its conventions).
    inclination : float
        Rail only: the cant already contained in the coordinates [rad].
    flange_back : float
        Wheel only: S of the flange back [m] (-0.070 for S1002 and EN 13715 profiles).
    gauge_point : tuple of float or None
        Rail only: an explicit gauge point (u, h) [m] in these coordinates; ``None`` locates
        it by the 14 mm rule (:meth:`find_gauge_point`).
    """

    kind: str
    lateral: np.ndarray
    height: np.ndarray
    name: str = "profile"
    source: str = ""
    inclination: float = 0.0
    flange_back: float = -0.070
    gauge_point: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        _checks.one_of("kind", self.kind, ("wheel", "rail"))
        who = f"{self.kind} profile {self.name!r}"
        lat = np.ascontiguousarray(self.lateral, dtype=np.float64).ravel()
        hgt = np.ascontiguousarray(self.height, dtype=np.float64).ravel()
        if lat.size != hgt.size:
            raise ValueError(f"{who}: {lat.size} lateral but {hgt.size} height values")
        if lat.size < MIN_POINTS:
            raise ValueError(f"{who}: too few points ({lat.size} < {MIN_POINTS})")
        for label, arr in (("lateral", lat), ("height", hgt)):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise ValueError(f"{who}: {label} coordinate is {arr[bad[0]]} at point "
                                 f"{bad[0]}")
        step = np.diff(lat)
        bad = np.flatnonzero(step <= 0.0)
        if bad.size:
            i = int(bad[0]) + 1
            what = "duplicated" if step[i - 1] == 0.0 else "overhanging (going back)"
            raise ValueError(
                f"{who}: {what} point {i} at lateral {lat[i] * 1e3:.6g} mm after "
                f"{lat[i - 1] * 1e3:.6g} mm; the lateral coordinate must increase strictly "
                "(a multi-valued profile makes the contact search ill-posed)")
        _check_extent(who, self.kind, lat, hgt)
        lat.setflags(write=False)
        hgt.setflags(write=False)
        object.__setattr__(self, "lateral", lat)
        object.__setattr__(self, "height", hgt)
        object.__setattr__(self, "inclination", _checks.finite("inclination", self.inclination))
        object.__setattr__(self, "flange_back", _checks.finite("flange_back", self.flange_back))
        if self.gauge_point is not None:
            gp = tuple(_checks.finite("gauge_point", v) for v in self.gauge_point)
            if len(gp) != 2:
                raise ValueError(f"{who}: gauge_point must be (lateral, height), got {gp}")
            object.__setattr__(self, "gauge_point", gp)
        if self.kind == "wheel":
            s_tip = self.flange_tip[0]
            if s_tip > 0.0:
                raise ValueError(
                    f"{who}: its highest point (flange tip) is at S = {s_tip * 1e3:.4g} mm > 0; "
                    "S must be negative towards the flange: check the mirror and origin "
                    "conventions of the data")
            if not lat[0] <= 0.0 <= lat[-1]:
                raise ValueError(f"{who}: the taping line S = 0 is outside the profile "
                                 f"[{lat[0] * 1e3:.4g}, {lat[-1] * 1e3:.4g}] mm")

    # ------------------------------------------------------------------ common
    #: unit of ``lateral`` and ``height`` (always SI)
    units = "m"

    @property
    def n(self) -> int:
        """Number of points."""
        return int(self.lateral.size)

    def to_mm(self) -> np.ndarray:
        """The points as an (n, 2) array [mm]."""
        return 1e3 * np.column_stack([self.lateral, self.height])

    def with_name(self, name: str) -> Profile:
        """A copy with another name."""
        return replace(self, name=name)

    # ------------------------------------------------------------------- wheel
    @property
    def taping_line(self) -> tuple[float, float]:
        """(S, F) of the taping line [m]: the origin of a wheel profile, (0, 0)."""
        self._need("wheel")
        return 0.0, 0.0

    @property
    def flange_tip(self) -> tuple[float, float]:
        """(S, F) of the highest point of a wheel profile [m] (the flange tip)."""
        self._need("wheel")
        k = int(np.argmax(self.height))
        return float(self.lateral[k]), float(self.height[k])

    @property
    def flange_height(self) -> float:
        """Flange height: F at the flange tip [m] (S1002: 0.028)."""
        return self.flange_tip[1]

    def flank_position(self, f: float) -> float:
        """S [m] where the outer face of the flange (tip → tread) has height F = ``f`` [m]."""
        self._need("wheel")
        k_tip = int(np.argmax(self.height))
        s, h = self.lateral[k_tip:], self.height[k_tip:]
        below = np.flatnonzero(h <= f)
        if below.size == 0 or below[0] == 0:
            raise ValueError(f"wheel profile {self.name!r}: no flange face at F = "
                             f"{f * 1e3:.4g} mm")
        j = int(below[0])
        t = (h[j - 1] - f) / (h[j - 1] - h[j])
        return float(s[j - 1] + t * (s[j] - s[j - 1]))

    @property
    def flange_thickness(self) -> float:
        """Flange thickness Sd [m]: flange back to the flank at F = 10 mm (UIC 510-2)."""
        return self.flank_position(0.010) - self.flange_back

    @property
    def qr(self) -> float:
        """qR [m]: lateral distance between the flank at F = 10 mm and at 2 mm below the tip."""
        return self.flank_position(0.010) - self.flank_position(self.flange_height - 0.002)

    # -------------------------------------------------------------------- rail
    @property
    def top(self) -> tuple[float, float]:
        """(u, h) of the highest point of a rail profile [m] (the top of rail)."""
        self._need("rail")
        k = int(np.argmax(self.height))
        return float(self.lateral[k]), float(self.height[k])

    def find_gauge_point(self, depth: float = GAUGE_DEPTH) -> tuple[float, float]:
        """Gauge point (u, h) [m]: the explicit one, or the innermost point ``depth`` [m] below
        the top of rail in these (possibly canted) coordinates (EN 13674-1).

        Raises
        ------
        ValueError
            If the gauge face of the profile does not reach ``depth`` below the top.
        """
        self._need("rail")
        if self.gauge_point is not None:
            return self.gauge_point
        u_top, h_top = self.top
        level = h_top - depth
        k_top = int(np.argmax(self.height))
        u, h = self.lateral[: k_top + 1], self.height[: k_top + 1]
        below = np.flatnonzero(h < level)
        if below.size == 0:
            raise ValueError(
                f"rail profile {self.name!r}: the gauge face does not reach {depth * 1e3:g} mm "
                f"below the top of rail (lowest gauge-side point {(h_top - h[0]) * 1e3:.4g} mm "
                "below it): give the gauge point explicitly")
        j = int(below[-1])
        t = (level - h[j]) / (h[j + 1] - h[j])
        return float(u[j] + t * (u[j + 1] - u[j])), float(level)

    def canted(self, angle: float, keep_depth: float | None = None) -> Profile:
        """The rail rotated inwards by ``angle`` [rad] (added to :attr:`inclination`).

        ``keep_depth`` [m], if given, keeps only the contiguous part within that depth below
        the new top of rail (what the contact search may touch), so that a flank that becomes
        vertical or overhanging after canting does not matter.
        """
        self._need("rail")
        angle = _checks.finite("angle", angle)
        c, s = math.cos(angle), math.sin(angle)
        u = c * self.lateral - s * self.height
        h = s * self.lateral + c * self.height
        gp = self.gauge_point
        if gp is not None:
            gp = (c * gp[0] - s * gp[1], s * gp[0] + c * gp[1])
        if keep_depth is not None:
            k = int(np.argmax(h))
            ok = h >= h[k] - keep_depth
            lo = k
            while lo > 0 and ok[lo - 1]:
                lo -= 1
            hi = k
            while hi < h.size - 1 and ok[hi + 1]:
                hi += 1
            u, h = u[lo: hi + 1], h[lo: hi + 1]
        return replace(self, lateral=u, height=h, inclination=self.inclination + angle,
                       gauge_point=gp)

    def _need(self, kind: str) -> None:
        if self.kind != kind:
            raise ValueError(f"{self.name!r} is a {self.kind} profile, not a {kind} profile")


# ------------------------------------------------------------------------- built-in profiles
def arc_points(centre, radius, theta0, theta1, step):
    """Points of an arc centre + R (sin θ, cos θ), θ from theta0 to theta1, about ``step`` apart."""
    n = max(2, int(math.ceil(abs(theta1 - theta0) * radius / step)) + 1)
    th = np.linspace(theta0, theta1, n)
    return centre[0] + radius * np.sin(th), centre[1] + radius * np.cos(th)


def s1002(step: float = 1e-4) -> Profile:
    """The S1002 wheel profile from its analytic definition (EN 13715), S from -70 to +60 mm.

    Parameters
    ----------
    step : float
        Spacing of the points along the profile [m] (arc length; default 0.1 mm). The points
        lie exactly on the analytic curve; every breakpoint is one of them.

    References
    ----------
    EN 13715:2020 (S1002); UIC 510-2.
    """
    step = _checks.in_open_interval("step", step, 0.0, 0.005)
    pieces = []
    brk = np.array(S1002_BREAKPOINTS)
    for a, b in zip(brk[:-1], brk[1:], strict=True):
        # fine auxiliary grid (denser near a's vertical tangent at S = -70 mm), arc length
        t = np.linspace(0.0, 1.0, 4001)
        s = a + (b - a) * (t**2 if a == brk[0] else t)
        f = s1002_f(s)
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(s), np.diff(f)))])
        n = max(2, int(math.ceil(arc[-1] / step)) + 1)
        pieces.append(np.interp(np.linspace(0.0, arc[-1], n), arc, s)[:-1])
    s = np.concatenate(pieces + [brk[-1:]])
    s = np.unique(np.concatenate([s, brk, [-0.055]]))
    return Profile("wheel", s, s1002_f(s), name="S1002",
                   source="EN 13715 S1002, analytic definition", flange_back=-0.070)


def rail_60e1(step: float = 1e-4, depth: float | None = None) -> Profile:
    """The 60E1 (UIC60) rail head from its arcs (EN 13674-1), upright, origin at the crown.

    R300 centred (0, -300) to |u| = 10.228 mm; R80 centred (±7.5005, -80.1279) to |u| = 26.0265;
    R13 centred (±23.016, -14.9491) to |u| = 36.000 (h ≈ -14.30 mm); then, if ``depth`` is
    given, the 1:20 head flank down to h = -``depth``.

    Parameters
    ----------
    step : float
        Spacing of the points along the profile [m] (default 0.1 mm).
    depth : float, optional
        Depth [m] below the crown to which the 1:20 flank is drawn (e.g. 0.035); by default
        the profile ends with the R13 arcs, 14.3 mm below the crown.

    References
    ----------
    EN 13674-1:2011, 60E1 profile drawing.
    """
    step = _checks.in_open_interval("step", step, 0.0, 0.005)
    right: list[tuple[np.ndarray, np.ndarray]] = []
    th300 = math.asin(10.228 / 300.0)
    right.append(arc_points((0.0, -300.0), 300.0, 0.0, th300, step * 1e3))
    c80 = (7.5005, -80.1279)
    th80a = math.asin((10.228 - c80[0]) / 80.0)
    th80b = math.asin((26.0265 - c80[0]) / 80.0)
    right.append(arc_points(c80, 80.0, th80a, th80b, step * 1e3))
    c13 = (23.016, -14.9491)
    th13a = math.asin((26.0265 - c13[0]) / 13.0)
    th13b = math.asin((36.000 - c13[0]) / 13.0)
    right.append(arc_points(c13, 13.0, th13a, th13b, step * 1e3))
    if depth is not None:
        depth_mm = _checks.in_open_interval("depth", depth, 0.0143, 0.06) * 1e3
        u0, h0 = right[-1][0][-1], right[-1][1][-1]
        length = (h0 + depth_mm) * math.hypot(1.0, 1.0 / 20.0)
        n = max(2, int(math.ceil(length / (step * 1e3))) + 1)
        dh = np.linspace(0.0, h0 + depth_mm, n)
        right.append((u0 + dh / 20.0, h0 - dh))
    u = np.concatenate([p[0][1:] if k else p[0] for k, p in enumerate(right)])
    h = np.concatenate([p[1][1:] if k else p[1] for k, p in enumerate(right)])
    keep = np.concatenate([[True], np.diff(u) > 1e-9])
    u, h = u[keep], h[keep]
    uu = np.concatenate([-u[:0:-1], u]) * 1e-3
    hh = np.concatenate([h[:0:-1], h]) * 1e-3
    return Profile("rail", uu, hh, name="60E1", source="EN 13674-1 60E1 head, analytic arcs")
