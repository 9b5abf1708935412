"""Elastic (Kik–Piotrowski) contact geometry: patch numerics, Hertzian limit, tables.

Sources:
- Kik & Piotrowski (1996); Piotrowski & Kik (2008), Veh. Syst. Dyn. 46, 27-48: virtual
  penetration ε δ, pressure P √(h - A x²), condition at the geometric contact point.
- Johnson (1985), *Contact mechanics*, §3.6: the centre displacement of an elliptical Hertz
  pressure, p0 b_min K(e) / E* — which makes KP's patch on an elliptic gap an ellipse of
  semi-axes √(εδ/A), √(εδ/B) with a closed-form approach (``_kp_closed_form``).
- Closed forms for the cone (Klingel 1883; docs/geometry.md "Cone on a circular head").
- EN 15302:2021 for the equivalent conicity and its tolerance ±min(0.05, 0.5 tanγe).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import ellipk

from railstab.contact.hertz import combined_elastic_constants
from railstab.geometry import (
    INCLINATION_1_20,
    TrackSetup,
    conical_wheel,
    contact_points,
    equivalent_conicity,
    flange_contact,
    make_contact_table,
    patch,
    rail_60e1,
    read_ascii,
    read_prw,
    s1002,
    simple_rail,
)
from railstab.geometry.elastic import PENETRATION_RATIO, elastic_contact

REF = Path(__file__).resolve().parents[2] / "shared" / "reference"
WORN = REF / "profiles" / "worn_high_mileage.prw"
Q = 55.0e3  # static wheel load of the Manchester coach, 44.5 t on 8 wheels [N]
E_STAR = combined_elastic_constants()[2]


def _kp_closed_form(a_sum: float, b_sum: float, normal: float, eps: float = PENETRATION_RATIO):
    """KP on the elliptic gap A x² + B s²: (approach, half-length, half-width) [m].

    a = √(εδ/A), b = √(εδ/B), N = (2π/3) p0 a b and δ = p0 b_min K(e)/E* give
    δ^(3/2) = 3 N √(AB) K(e) / (2π E* √ε √max(A, B)).
    """
    k = float(ellipk(1.0 - min(a_sum, b_sum) / max(a_sum, b_sum)))
    delta = (3.0 * normal * math.sqrt(a_sum * b_sum) * k
             / (2.0 * math.pi * E_STAR * math.sqrt(eps) * math.sqrt(max(a_sum, b_sum)))) ** (2 / 3)
    return delta, math.sqrt(eps * delta / a_sum), math.sqrt(eps * delta / b_sum)


# ------------------------------------------------------------------------------ patch numerics
@pytest.mark.parametrize("L, eta", [(1.0, 0.3), (2.0, 1e-4), (0.5, 30.0), (1e-3, 2e-3)])
def test_strip_kernel_against_quadrature(L, eta):
    ref = quad(lambda x: math.sqrt(L * L - x * x) / math.sqrt(x * x + eta * eta), -L, L,
               points=[0.0], limit=200, epsabs=0.0, epsrel=1e-12)[0]
    assert patch.strip_kernel(L, eta) == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize("n, offset", [(101, 0.0), (101, 0.37), (401, 0.1)])
def test_point_integral_of_a_hertzian_region(n, offset):
    """h = h0 (1 - s²/b²), A const: KP's point integral is Hertz's π √h0 b_min K(e)."""
    h0, a_sum, b = 40e-6, 1.1, 5e-3
    ds = 2 * b / (n - 1)
    s = (np.arange(n) - (n - 1) / 2 + offset) * ds
    inside = np.abs(s) < b
    s = s[inside]
    h = h0 * (1 - s**2 / b**2)
    u = patch.point_integral(s, h, np.full(s.size, a_sum), 0, s.size - 1, 0.0, h0, -b, b)
    ref = patch.ellipse_point_integral(h0, math.sqrt(h0 / a_sum), b)
    assert ref == pytest.approx(math.pi * math.sqrt(h0) * b * float(
        ellipk(1 - (b / math.sqrt(h0 / a_sum)) ** 2)), rel=1e-9)
    # trapezoidal error of the regular part: O(ds^1.5) at the square-root ends
    assert u == pytest.approx(ref, rel=5e-4 if n < 200 else 5e-5)


def _clipped_reference(h0, h1, x0, x1, ds, p=1.0, weighted=True):
    """∫ max(h, 0)^p X ds by adaptive quadrature (h, X linear over [0, ds])."""
    def integrand(t):
        h = h0 + (h1 - h0) * t / ds
        x = x0 + (x1 - x0) * t / ds if weighted else 1.0
        return max(h, 0.0) ** p * x

    kink = [ds * h0 / (h0 - h1)] if h0 * h1 < 0 else None
    return quad(integrand, 0.0, ds, points=kink)[0]


def test_clipped_rules_are_exact_for_linear_h():
    rng = np.random.default_rng(4)
    for _ in range(50):
        h0, h1, x0, x1 = rng.normal(size=4)
        ds = rng.uniform(0.1, 2.0)
        w0, w1 = patch.clipped_weights(h0, h1, ds)
        assert w0 * x0 + w1 * x1 == pytest.approx(_clipped_reference(h0, h1, x0, x1, ds),
                                                  rel=1e-9, abs=1e-12)
        for p in (0.5, 1.5):
            assert patch.clipped_power(h0, h1, ds, p) == pytest.approx(
                _clipped_reference(h0, h1, 0.0, 0.0, ds, p, weighted=False), rel=1e-8,
                abs=1e-12)


# ------------------------------------------------------------------------- Hertzian limit: cone
@pytest.fixture(scope="module")
def cone_setup():
    return TrackSetup(conical_wheel(0.05), simple_rail(crown_radius=0.3), inclination=0.0)


def test_local_amplitude_is_kp_point_condition_on_an_ellipse():
    """P = π E* (h0/ε) / U of a Hertzian region, U in closed form, for any size."""
    for a_sum, b_sum in ((1.09, 0.3), (1.0, 3.9), (0.5, 63.0), (2.0, 2.0)):
        p_local = patch.local_amplitude(np.array([a_sum]), np.array([b_sum]), 0.55, E_STAR)[0]
        for h0 in (1e-6, 4e-5):
            u = patch.ellipse_point_integral(h0, math.sqrt(h0 / a_sum), math.sqrt(h0 / b_sum))
            assert p_local == pytest.approx(math.pi * E_STAR * (h0 / 0.55) / u, rel=1e-12)


@pytest.mark.parametrize("roll", [False, True])
def test_cone_on_rounded_rail_keeps_the_cone_delta_r(cone_setup, roll):
    """A cone is straight across the patch: the load-weighted radius is the radius at the
    centre of a symmetric patch, so Δr is the rigid one (2λy without roll)."""
    y = np.linspace(-3e-3, 3e-3, 13)
    cp = contact_points(cone_setup, y, roll=roll)
    el = elastic_contact(cone_setup, cp, 60e3)
    np.testing.assert_allclose(el.delta_r, cp.delta_r, rtol=0, atol=1e-9)
    if not roll:
        np.testing.assert_allclose(el.delta_r, 0.1 * y, rtol=0, atol=1e-9)


@pytest.mark.parametrize("normalisation", ["local", "point"])
def test_cone_on_rounded_rail_is_kp_closed_form(cone_setup, normalisation):
    """Constant curvatures: the numerical KP patch is the closed-form one (with KP's point
    condition and with its local form), and the equivalent ellipse gives back the rigid
    curvature sums."""
    y = np.array([-3e-3, 0.0, 3e-3])
    cp = contact_points(cone_setup, y)
    el = elastic_contact(cone_setup, cp, 60e3, normalisation=normalisation)
    for side in ("left", "right"):
        rig, ela = getattr(cp, side), getattr(el, side)
        for i in range(y.size):
            a_sum, b_sum = rig.a[i, 0], rig.b[i, 0]
            delta, half_length, half_width = _kp_closed_form(
                a_sum, b_sum, 60e3 / math.cos(rig.gamma[i, 0]))
            # gap not exactly parabolic (circle vs line), A varies with r across the patch
            assert ela.approach[i] == pytest.approx(delta, rel=2e-4)
            assert ela.half_width[i] == pytest.approx(half_width, rel=1e-3)
            assert ela.half_length[i] == pytest.approx(half_length, rel=1e-3)
            assert ela.a[i] == pytest.approx(a_sum, rel=1e-3)
            assert ela.b[i] == pytest.approx(b_sum, rel=1e-3)
            assert ela.npoints[i] == 1
        # the patch carries the wheel load: vertical component of the resultant = Q
        np.testing.assert_allclose(ela.normal_load * np.cos(ela.gamma), 60e3, rtol=1e-8)


# ------------------------------------------------------------------------ S1002 on 60E1 1:40
@pytest.fixture(scope="module")
def s1002_setup():
    return TrackSetup(s1002(), rail_60e1())


@pytest.fixture(scope="module")
def s1002_tables(s1002_setup):
    rigid = make_contact_table(s1002_setup)
    elastic = make_contact_table(s1002_setup, contact_model="elastic", wheel_load=Q)
    return rigid, elastic


def test_mirror_symmetry(s1002_tables):
    _, el = s1002_tables
    rev = slice(None, None, -1)
    for a, b, sign in (("r_left", "r_right", 1), ("gamma_left", "gamma_right", 1),
                       ("yc_left", "yc_right", -1), ("s_left", "s_right", 1),
                       ("a_left", "a_right", 1), ("b_left", "b_right", 1)):
        np.testing.assert_allclose(el.column(a), sign * el.column(b)[rev], rtol=0,
                                   atol=1e-10 if a[0] in "rys" else 1e-7, err_msg=a)
    np.testing.assert_allclose(el.column("delta_r"), -el.column("delta_r")[rev], atol=1e-11)
    np.testing.assert_allclose(el.column("roll"), -el.column("roll")[rev], atol=1e-12)


def test_tends_to_rigid_where_the_rigid_contact_is_smooth(s1002_setup):
    """Between the jumps (0.225 and 4.975 mm) the rigid functions are smooth; the patch
    averages differ from them at second order in the patch width (width ∝ Q^(1/3), so the
    difference falls by 4 for each factor 8 in load), and at the real load by less than
    κ b², κ = the S1002 tread curvature bound |F''| ≤ 6 1/m there, b the half-width."""
    y = np.array([3.0, 3.5, 4.0]) * 1e-3
    cp = contact_points(s1002_setup, y)
    diffs = []
    for q in (Q, Q / 8, Q / 64, Q / 512):
        el = elastic_contact(s1002_setup, cp, q)
        diffs.append((np.abs(el.delta_r - cp.delta_r), np.abs(el.left.gamma - cp.left.gamma[:, 0]),
                      el.left.half_width))
    dr0, _, b0 = diffs[0]
    assert np.all(dr0 <= 2 * 6.0 * b0**2)
    for k in (2, 3):  # asymptotic range: ratio 4 (second order)
        for j in (0, 1):
            ratio = diffs[k - 1][j] / diffs[k][j]
            assert np.all((ratio > 3.5) & (ratio < 4.5)), (k, j, ratio)


def test_local_normalisation_is_continuous_at_the_rigid_jump(s1002_setup):
    """Near y = 0.225 mm the rigid point jumps between the two tread humps (gaps equal).
    KP's point condition moves with the highest hump, so its approach jumps there (a step 40
    times the typical one on a 5 µm grid); the local normalisation keeps the approach
    continuous (only a kink, that of the rigid wheelset height it is measured from) and the
    second differences of Δr an order of magnitude smaller."""
    y = np.arange(0.15, 0.30001, 0.005) * 1e-3
    cp = contact_points(s1002_setup, y)
    out = {}
    for norm in ("local", "point"):
        el = elastic_contact(s1002_setup, cp, Q, normalisation=norm)
        step = np.abs(np.diff(el.left.approach / np.cos(cp.left.gamma[:, 0])))
        out[norm] = (step.max() / np.median(step), np.max(np.abs(np.diff(el.delta_r, 2))))
    assert out["point"][0] > 10.0
    assert out["local"][0] < 3.0
    assert out["local"][1] < 0.1 * out["point"][1]


def test_slope_at_centre_is_stable(s1002_setup):
    """The Taylor face's central difference over ±0.1 mm: the same for table steps 0.03,
    0.05 and 0.1 mm and patch steps 0.025 … 0.1 mm (the raw rigid table jumps at 0.225 mm)."""
    slopes = []
    for dy in (3e-5, 5e-5, 1e-4):
        t = make_contact_table(s1002_setup, y_max=6e-4, dy=dy, contact_model="elastic",
                               wheel_load=Q)
        v = t.at(np.array([-1e-4, 1e-4]))
        slopes.append((v["delta_r"][1] - v["delta_r"][0]) / 2e-4)
    cp = contact_points(s1002_setup, np.array([-1e-4, 1e-4]))
    for step in (2.5e-5, 1e-4):
        el = elastic_contact(s1002_setup, cp, Q, step=step)
        slopes.append((el.delta_r[1] - el.delta_r[0]) / 2e-4)
    assert max(slopes) - min(slopes) < 1e-3 * abs(slopes[0])


def test_equivalent_conicity_elastic_vs_rigid(s1002_tables):
    """EN 15302 of the elastic table: the patch spreads the rigid jump at 0.2 mm, so tanγe
    falls at 1 mm; from 3 mm on (cycles well beyond the jump) it stays within the standard's
    tolerance ±min(0.05, 0.5 tanγe) of the rigid value, and at 3 mm within ±0.02 of the
    indicative 0.18 (a rigid computation cross-checked against Vollebregt's CONTACT; two
    digits)."""
    rigid, el = s1002_tables
    amps = np.arange(1, 7) * 1e-3
    tr = equivalent_conicity(rigid, amps).tan_gamma_e
    te = equivalent_conicity(el, amps).tan_gamma_e
    assert te[0] < tr[0] - 0.05
    for k in (2, 3, 4, 5):
        assert abs(te[k] - tr[k]) <= min(0.05, 0.5 * tr[k])
    assert te[2] == pytest.approx(0.18, abs=0.02)


def test_elastic_table_meta_and_columns(s1002_tables):
    rigid, el = s1002_tables
    assert el.meta["contact_model"] == "elastic" and rigid.meta["contact_model"] == "rigid"
    assert el.meta["wheel_load"] == Q and el.meta["penetration_ratio"] == PENETRATION_RATIO
    np.testing.assert_array_equal(el.column("roll"), rigid.column("roll"))
    np.testing.assert_array_equal(el.column("z"), rigid.column("z"))
    # two regions at the flange root (rigid two-point contact near 5 mm)
    assert el.at(5.0e-3)["npoints_left"] == 2
    assert el.at(0.0)["npoints_left"] == 1  # at the centre the two tread points merge


def test_bad_input_names_the_field(s1002_setup):
    with pytest.raises(ValueError, match="wheel_load"):
        make_contact_table(s1002_setup, contact_model="elastic")
    with pytest.raises(ValueError, match="contact_model"):
        make_contact_table(s1002_setup, contact_model="soft", wheel_load=Q)
    cp = contact_points(s1002_setup, [0.0])
    with pytest.raises(ValueError, match="penetration_ratio"):
        elastic_contact(s1002_setup, cp, Q, penetration_ratio=1.5)
    with pytest.raises(ValueError, match="wheel_load"):
        elastic_contact(s1002_setup, cp, -1.0)


# ---------------------------------------------------------------------- 1:20 and the worn wheel
@pytest.mark.slow
def test_s1002_on_60e1_1_20_matches_the_en15302_rail_file():
    """60E1 at 1:20 from the analytic head and from EN 15302's rail A file (60E1 canted 1:20):
    S1002 runs on the field side of the crown with a very small conicity on both."""
    d = REF / "en15302"
    if not d.is_dir():
        pytest.skip("EN 15302 reference data not available")
    rail_a = read_ascii(d / "SUIC519A.dat", "rail", inclination=math.atan(1 / 20),
                        gauge_point_mm=(-32.5, -14.0))
    amps = np.arange(1, 6) * 1e-3
    out = []
    for rail in (rail_60e1(), rail_a):
        setup = TrackSetup(s1002(), rail, inclination=INCLINATION_1_20)
        for model in ("rigid", "elastic"):
            t = make_contact_table(setup, contact_model=model, wheel_load=Q)
            out.append(equivalent_conicity(t, amps).tan_gamma_e)
            assert t.at(0.0)["u_left"] > 0.036  # field side of the crown (half head 36 mm)
    np.testing.assert_allclose(out[0], out[2], atol=0.005)  # the two rails, rigid
    np.testing.assert_allclose(out[1], out[3], atol=0.005)
    assert np.all(np.array(out) < 0.05)


@pytest.mark.parametrize("inclination", [math.atan(1 / 40), INCLINATION_1_20])
def test_worn_wheel_tables(inclination):
    if not WORN.is_file():
        pytest.skip("worn_high_mileage.prw not available")
    setup = TrackSetup(read_prw(WORN), rail_60e1(), inclination=inclination)
    rigid = make_contact_table(setup)
    el = make_contact_table(setup, contact_model="elastic", wheel_load=Q)
    dr = el.column("delta_r")
    np.testing.assert_allclose(dr, -dr[::-1], atol=1e-11)
    # on the tread (below flange contact) the patch spreads the rigid jumps of the hollow
    # tread (1.8 mm and 2.6 mm of Δr within one 0.05 mm row) over several rows
    onset = flange_contact(rigid)["left"]
    tread = (rigid.y[1:] > 0.0) & (rigid.y[1:] < onset - 5e-4)
    step_el = np.max(np.abs(np.diff(dr))[tread])
    step_rig = np.max(np.abs(np.diff(rigid.column("delta_r")))[tread])
    assert step_rig > 1e-3 and step_el < 0.25 * step_rig
    assert flange_contact(el)["left"] == pytest.approx(onset, abs=2 * el.dy)
    np.testing.assert_allclose(dr[[0, -1]], rigid.column("delta_r")[[0, -1]],
                               rtol=0.05)  # deep in flange contact both are the flange's


# --------------------------------------------------------------------------- vehicle files
def test_vehicle_file_contact_model():
    """``contact.contact_model``: the coach is elastic, unsmoothed, at its own static wheel
    load (its weight over 8 wheels); ``rigid`` gives the raw rigid table (no smoothing), and
    ``table_smoothing`` still smooths it; a real profile without the field gets the elastic
    model."""
    from railstab.vehicle.builtin import builtin_parameters
    from railstab.vehicle.contact_geometry import contact_table_for
    from railstab.vehicle.load import load
    from railstab.vehicle.model import build_model

    meta = load("coach").contact.table.meta
    weight = (32000.0 + 2 * 2615.0 + 4 * 1813.0) * 9.81  # masses: Iwnicki (1998)
    assert meta["contact_model"] == "elastic" and meta["wheel_load"] == pytest.approx(weight / 8)
    assert meta["smoothing"] == 0.0
    raw = load("coach", ["contact.contact_model=rigid"]).contact.table.meta
    assert raw["contact_model"] == "rigid" and raw["smoothing"] == 0.0
    smoothed = load("coach", ["contact.contact_model=rigid", "contact.table_smoothing=0.001"])
    # the moving average spans an odd number of 0.05 mm steps: 21 steps = 1.05 mm
    assert smoothed.contact.table.meta["smoothing"] == pytest.approx(0.00105)
    raw = builtin_parameters("coach")
    for key in ("contact_model", "table_smoothing", "elastic_wheel_load"):
        raw["contact"].pop(key)
    seen = {}

    def factory(params):
        seen.update(params)
        return contact_table_for(params)

    build_model(raw, factory)
    # without the field the patch is built at the vehicle's mean static wheel load
    assert seen["contact_model"] == "elastic"
    assert seen["elastic_wheel_load"] == pytest.approx(weight / 8)
