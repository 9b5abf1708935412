"""Hertz normal contact: literature cases, closed forms, scaling, compiled path, bad input."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.special import ellipe, ellipk, ellipkm1

from railstab.contact import (
    STEEL_E,
    STEEL_NU,
    combined_elastic_constants,
    hertz_contact,
    hertz_from_curvatures,
    hertz_semi_axes_kernel,
)
from railstab.contact.hertz import elliptic_ke_kernel

# Vollebregt's CONTACT program, its worked example examples/tractcurv (Hertz part):
# A = 0.8 1/m, B = 0.2814 1/m, N = 106.7 kN, G = 82 GPa, nu = 0.28
# -> a = 6.304 mm, b = 12.61 mm, delta = 76.51 um, p0 ~ 641 MPa.
G_TC, NU_TC = 82e9, 0.28
E_TC = 2.0 * G_TC * (1.0 + NU_TC)  # same material on both sides, so G = 82 GPa exactly
TRACTCURV = {"E_wheel": E_TC, "nu_wheel": NU_TC, "E_rail": E_TC, "nu_rail": NU_TC}


def test_tractcurv_case_of_contact():
    """CONTACT examples/tractcurv; 0.2 % covers the 4-digit rounding of the quoted values."""
    h = hertz_contact(0.8, 0.2814, 106.7e3, **TRACTCURV)
    assert h.a == pytest.approx(6.304e-3, rel=2e-3)
    assert h.b == pytest.approx(12.61e-3, rel=2e-3)
    assert h.delta == pytest.approx(76.51e-6, rel=2e-3)
    assert h.p0 == pytest.approx(641e6, rel=2e-3)
    assert h.G == pytest.approx(G_TC, rel=1e-12)
    assert h.nu == pytest.approx(NU_TC, rel=1e-12)
    # CONTACT's contact modulus E* = G/(1 - nu) for equal materials (m_hertz.f90, hzsol)
    assert h.e_star == pytest.approx(G_TC / (1.0 - NU_TC), rel=1e-12)
    assert h.a < h.b  # the larger curvature (A, rolling) gives the shorter axis


def test_circle_when_curvatures_equal_matches_closed_form():
    """A = B: circle of radius (3 N R / (4 E*))^(1/3), R = 1/(2A) (Johnson 1985, eq. 4.22/4.23)."""
    A, N = 1.5, 90e3
    h = hertz_contact(A, A, N)
    _G, _nu, e_star = combined_elastic_constants()
    R = 1.0 / (2.0 * A)
    radius = (3.0 * N * R / (4.0 * e_star)) ** (1.0 / 3.0)
    assert h.g == 1.0
    assert h.a == pytest.approx(radius, rel=1e-12)
    assert h.b == pytest.approx(radius, rel=1e-12)
    assert h.delta == pytest.approx(radius**2 / R, rel=1e-12)
    assert h.p0 == pytest.approx(3.0 * N / (2.0 * math.pi * radius**2), rel=1e-12)


def test_semi_axes_scale_with_cube_root_of_load():
    """Hertz: a, b ∝ N^(1/3), δ ∝ N^(2/3), shape independent of N."""
    h1 = hertz_contact(0.9, 0.3, 10e3)
    h8 = hertz_contact(0.9, 0.3, 80e3)
    assert h8.a / h1.a == pytest.approx(2.0, rel=1e-12)
    assert h8.b / h1.b == pytest.approx(2.0, rel=1e-12)
    assert h8.delta / h1.delta == pytest.approx(4.0, rel=1e-12)
    assert h8.g == h1.g


def test_axes_swap_with_curvatures():
    h = hertz_contact(0.8, 0.2814, 106.7e3)
    s = hertz_contact(0.2814, 0.8, 106.7e3)
    assert s.a == pytest.approx(h.b, rel=1e-12)
    assert s.b == pytest.approx(h.a, rel=1e-12)
    assert s.a_over_b == pytest.approx(1.0 / h.a_over_b, rel=1e-12)


@pytest.mark.parametrize("ratio", [1e-4, 0.01, 0.1, 0.3514, 0.7, 0.99, 0.999999, 1.0])
def test_ratio_equation_is_satisfied(ratio):
    """The solved g satisfies (K − E)/(E/g² − K) = A_min/A_max (Kalker 1990, App. E)."""
    h = hertz_contact(1.0, ratio, 50e3)
    if h.g < 1.0:
        m = 1.0 - h.g**2
        K, E = ellipk(m), ellipe(m)
        assert (K - E) / (E / h.g**2 - K) == pytest.approx(ratio, rel=1e-8)
    else:
        assert ratio == 1.0


@pytest.mark.parametrize("g", [1e-6, 1e-3, 0.05, 0.3, 0.5, 0.9, 0.999, 1.0])
def test_agm_elliptic_integrals_match_scipy(g):
    K, E, s = elliptic_ke_kernel(g)
    m = 1.0 - g * g
    K_ref = ellipkm1(g * g)  # K from the complementary parameter: no cancellation in 1 - g²
    assert K == pytest.approx(K_ref, rel=1e-13)
    assert E == pytest.approx(ellipe(m), rel=1e-13)
    assert K * s == pytest.approx(K_ref - ellipe(m), rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("A,B", [(0.8, 0.2814), (0.2814, 0.8), (1.0, 1.0), (50.0, 0.01),
                                 (0.01, 50.0), (2.17, 1.67), (1.0, 0.999999)])
def test_compiled_semi_axes_match_scipy_path(A, B):
    h = hertz_contact(A, B, 75e3)
    a, b = hertz_semi_axes_kernel(A, B, 75e3, h.e_star)
    assert a == pytest.approx(h.a, rel=1e-9)
    assert b == pytest.approx(h.b, rel=1e-9)


def test_zero_load_gives_empty_contact():
    h = hertz_contact(0.8, 0.2814, 0.0)
    assert (h.a, h.b, h.delta, h.p0) == (0.0, 0.0, 0.0, 0.0)
    assert 0.0 < h.g < 1.0
    assert hertz_semi_axes_kernel(0.8, 0.2814, 0.0, 1e11) == (0.0, 0.0)


def test_from_curvatures_combines_half_sums():
    """A = ½(k_wx + k_rx), B = ½(k_wy + k_ry); concave wheel profile enters negative."""
    h = hertz_from_curvatures(1 / 0.46, -1 / 0.5, 0.0, 1 / 0.3, 80e3)
    ref = hertz_contact(0.5 / 0.46, 0.5 * (1 / 0.3 - 1 / 0.5), 80e3)
    assert h.to_dict() == pytest.approx(ref.to_dict(), rel=1e-15)


def test_to_dict_is_json():
    d = json.loads(json.dumps(hertz_contact(0.8, 0.2814, 1e5).to_dict()))
    assert set(d) >= {"a", "b", "c", "delta", "p0", "g", "G", "nu", "a_over_b"}
    assert d["c"] == pytest.approx(math.sqrt(d["a"] * d["b"]), rel=1e-12)


def test_steel_defaults_are_stated():
    # the defaults as docs/contact.md states them: "E = 210 GPa, ν = 0.28 (G = 82.03 GPa)"
    doc = (Path(__file__).resolve().parents[1] / "docs" / "contact.md").read_text()
    e_gpa, nu_doc, g_gpa = (float(x) for x in re.search(
        r"E = ([0-9.]+) GPa, ν = ([0-9.]+) \(G = ([0-9.]+) GPa\)", doc).groups())
    assert (STEEL_E, STEEL_NU) == (e_gpa * 1e9, nu_doc)
    # G = E / (2 (1 + ν)) for one material
    assert g_gpa * 1e9 == pytest.approx(STEEL_E / (2 * (1 + STEEL_NU)), abs=0.005e9)
    G, nu, e_star = combined_elastic_constants()
    assert G == pytest.approx(210e9 / 2.56) and nu == pytest.approx(0.28)
    assert e_star == pytest.approx(210e9 / (2 * (1 - 0.28**2)))


def test_dissimilar_materials_combine():
    """2/G = 1/G1 + 1/G2 and ν/G = ½(ν1/G1 + ν2/G2) (Kalker 1990 §1.4)."""
    G, nu, e_star = combined_elastic_constants(210e9, 0.3, 105e9, 0.25)
    G1, G2 = 210e9 / 2.6, 105e9 / 2.5
    assert G == pytest.approx(2 / (1 / G1 + 1 / G2))
    assert nu / G == pytest.approx(0.5 * (0.3 / G1 + 0.25 / G2))
    assert 1 / e_star == pytest.approx((1 - 0.09) / 210e9 + (1 - 0.0625) / 105e9)


@pytest.mark.parametrize(
    "args,kwargs,match",
    [
        ((0.0, 0.3, 1e4), {}, "A "),
        ((-0.1, 0.3, 1e4), {}, "A "),
        ((0.8, 0.0, 1e4), {}, "B "),
        ((0.8, 0.3, -1.0), {}, "normal_load"),
        ((0.8, np.nan, 1e4), {}, "B "),
        ((0.8, 0.3, 1e4), {"E_rail": 0.0}, "E_rail"),
        ((0.8, 0.3, 1e4), {"nu_wheel": 0.5}, "nu_wheel"),
        ((0.8, 0.3, 1e4), {"nu_rail": -0.1}, "nu_rail"),
    ],
)
def test_bad_input_names_argument(args, kwargs, match):
    with pytest.raises(ValueError, match=match):
        hertz_contact(*args, **kwargs)


def test_non_convex_curvatures_rejected():
    with pytest.raises(ValueError, match="wheel_ky \\+ rail_ky"):
        hertz_from_curvatures(1 / 0.46, -1 / 0.3, 0.0, 1 / 0.31, 80e3)
    with pytest.raises(ValueError, match="wheel_kx \\+ rail_kx"):
        hertz_from_curvatures(0.0, 0.0, 0.0, 1 / 0.3, 80e3)
    with pytest.raises(ValueError, match="wheel_kx"):
        hertz_from_curvatures(np.inf, 0.0, 0.0, 1 / 0.3, 80e3)
