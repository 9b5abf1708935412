"""Synthetic wear states (normal-offset interpolation between a new and a worn wheel).

Sources: the closed form of a cone and a parallel cone (their normal distance is the vertical
offset times cos(atan λ)); EN 13715 (S1002: flange height 28 mm, thickness 32.5 mm); the worn
wheel is the third-party measured file ``../shared/reference/profiles/worn_high_mileage.prw``
(tests skip without it).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from railstab.geometry import (
    INCLINATION_1_20,
    Profile,
    TrackSetup,
    equivalent_conicity,
    make_contact_table,
    rail_60e1,
    read_prw,
    s1002,
)
from railstab.geometry.wear import interpolate_wear, normal_offsets

WORN = Path(__file__).resolve().parents[2] / "shared" / "reference" / "profiles" / \
    "worn_high_mileage.prw"


def _cone(lam: float, shift: float = 0.0) -> Profile:
    s = np.linspace(-0.06, 0.06, 601)
    return Profile("wheel", s, -lam * s + shift, name=f"cone{lam}", source="test")


@pytest.fixture(scope="module")
def worn():
    if not WORN.is_file():
        pytest.skip("worn_high_mileage.prw not available")
    return read_prw(WORN)


def test_parallel_cones_closed_form():
    """Worn = the cone lowered by c: its normal offset is -c cos(atan λ) everywhere, and the
    state w is the cone lowered by w c."""
    lam, c = 0.1, 2e-3
    s, d, _ = normal_offsets(_cone(lam), _cone(lam, -c))
    np.testing.assert_allclose(d, -c / math.hypot(1.0, lam), rtol=1e-10)
    for w in (0.0, 1 / 3, 0.5, 1.0):
        p = interpolate_wear(_cone(lam), _cone(lam, -c), w)
        np.testing.assert_allclose(p.height, -lam * p.lateral - w * c, atol=1e-12)
        assert "synthetic" in p.source


def test_end_states_are_the_two_profiles(worn):
    new = s1002()
    p0 = interpolate_wear(new, worn, 0.0)
    np.testing.assert_allclose(p0.height, np.interp(p0.lateral, new.lateral, new.height),
                               atol=1e-15)
    p1 = interpolate_wear(new, worn, 1.0)
    fw = CubicSpline(worn.lateral, worn.height)
    np.testing.assert_allclose(p1.height, fw(p1.lateral), atol=1e-9)
    # only where the S1002 normals meet the worn data (the file starts 66 mm from the back)
    assert worn.lateral[0] - 1e-9 <= p1.lateral[0] and p1.lateral[-1] <= worn.lateral[-1]
    assert p0.lateral[0] > new.lateral[0] + 0.005


def test_intermediate_states_scale_the_offsets(worn):
    """The offsets of state w from S1002, measured again along the S1002 normals, are w times
    the worn's; flange height and thickness move monotonically from S1002's to the worn's."""
    new = s1002()
    s, d, _ = normal_offsets(new, worn)
    heights, thick = [], []
    for w in (0.0, 1 / 3, 2 / 3, 1.0):
        p = interpolate_wear(new, worn, w)
        sw, dw, _ = normal_offsets(new, p)
        common = np.isin(s, sw)
        np.testing.assert_allclose(dw, w * d[common], atol=2e-8)
        heights.append(p.flange_height)
        thick.append(p.flange_thickness)
    assert heights[0] == pytest.approx(0.028, abs=1e-6)
    assert thick[0] == pytest.approx(0.0325, abs=1e-5)
    assert np.all(np.diff(heights) > 0) and np.all(np.diff(thick) < 0)
    assert heights[-1] == pytest.approx(worn.flange_height, abs=1e-6)


@pytest.mark.parametrize("inclination", [math.atan(1 / 40), INCLINATION_1_20])
@pytest.mark.parametrize("w", [1 / 3, 2 / 3])
@pytest.mark.slow
def test_intermediate_states_build_tables(worn, w, inclination):
    """Both contact models build the ±12 mm table of the wear states on 60E1 at 1:40 and
    1:20 (the validation matrix's rails); odd Δr, flange contact inside the table."""
    setup = TrackSetup(interpolate_wear(s1002(), worn, w), rail_60e1(), inclination=inclination)
    for model in ("rigid", "elastic"):
        t = make_contact_table(setup, contact_model=model, wheel_load=55e3)
        dr = t.column("delta_r")
        np.testing.assert_allclose(dr, -dr[::-1], atol=1e-11)
        res = equivalent_conicity(t, np.array([1e-3, 3e-3, 6e-3]))
        assert np.all(res.tan_gamma_e > 0) and res.flange_contact["left"] < 0.012


def test_bad_input():
    with pytest.raises(ValueError, match="w must lie"):
        interpolate_wear(_cone(0.1), _cone(0.1, -1e-3), 1.5)
    with pytest.raises(ValueError, match="not a wheel"):
        interpolate_wear(_cone(0.1), rail_60e1(), 0.5)
