"""The numeric describing function (vehicle/elements/describing.py), the default first harmonic
of every stateless one-coordinate element, against closed forms of Gelb & Vander Velde (1968),
*Multiple-Input Describing Functions and Nonlinear System Design*, ch. 2, and against the
hand-written faces of the element types that have one."""

import math

import numpy as np
import pytest

import railstab
from railstab.vehicle.elements import element_type
from railstab.vehicle.elements.describing import describing_function
from railstab.vehicle.elements.scalar import DisplacementLaw, RateLaw
from railstab.vehicle.load import read_parameters


def _shape(r):
    """(2/π)(asin r + r sqrt(1 - r²)), Gelb & Vander Velde (1968) ch. 2 (written here anew)."""
    return 2.0 / math.pi * (math.asin(r) + r * math.sqrt(1.0 - r * r))


@pytest.mark.parametrize("amplitude", [0.011, 0.02, 0.1])
def test_dead_zone(amplitude):
    # dead zone of width c and slope k: N = k [1 - shape(c/A)] for A > c
    k, c = 3.0e6, 0.01
    law = lambda x: np.sign(x) * k * np.maximum(np.abs(x) - c, 0.0)  # noqa: E731
    got = describing_function(law, amplitude, (c, -c))
    assert got == pytest.approx(k * (1.0 - _shape(c / amplitude)), rel=1e-12)


@pytest.mark.parametrize("amplitude", [0.5e-3, 2e-3, 1e-2])
def test_saturation(amplitude):
    # saturation at δ with slope k: N = k shape(δ/A) for A > δ, k below
    k, delta = 2.0e5, 1e-3
    law = lambda x: k * np.clip(x, -delta, delta)  # noqa: E731
    want = k if amplitude <= delta else k * _shape(delta / amplitude)
    assert describing_function(law, amplitude, (delta, -delta)) == pytest.approx(want, rel=1e-12)


def test_smooth_law_without_kinks():
    # f = k x³: N = 3 k A² / 4 (Gelb & Vander Velde 1968, ch. 2, the cubic)
    k, a = 7.0e9, 4e-3
    assert describing_function(lambda x: k * x**3, a) == pytest.approx(0.75 * k * a * a,
                                                                       rel=1e-13)


def test_an_undeclared_kink_still_converges():
    # a law with its kinks not declared: algebraic convergence, still within 1e-4 here
    k, c, a = 3.0e6, 0.01, 0.02
    law = lambda x: np.sign(x) * k * np.maximum(np.abs(x) - c, 0.0)  # noqa: E731
    want = k * (1.0 - _shape(c / a))
    assert describing_function(law, a) == pytest.approx(want, rel=1e-4)


def test_bad_amplitude():
    with pytest.raises(ValueError, match="amplitude"):
        describing_function(np.sin, 0.0)


@pytest.fixture(scope="module")
def elements():
    raw = read_parameters("bogie6")
    raw["dampers"] = [dict(element_type("dashpot").example)]
    raw["stops"] = []
    raw["stops"].append({"name": "dead_zone", "kind": "clearance_stop",
                         "between": ["frame", "ground"], "at": [0.0, 0.0, 0.45],
                         "clearance": 0.004, "stiffness": 2.0e6})
    raw["stops"].append({"name": "dead_zone_table", "kind": "table_stop",
                         "between": ["frame", "ground"], "at": [0.0, 0.0, 0.45],
                         "clearance": 0.004, "displacement": [0.004, 0.014],
                         "force": [0.0, 2.0e4]})
    return railstab.load(raw)


@pytest.mark.parametrize("amplitude", [0.005, 0.01, 0.05])
def test_default_equals_the_hand_written_dead_zone(elements, amplitude):
    # the clearance stop's closed form against the protocol's numeric default applied to it,
    # and the force-table stop (no hand-written one) on a table that is the same dead zone
    stop = elements.element("dead_zone")
    closed = stop.describing_function(amplitude)
    assert DisplacementLaw.describing_function(stop, amplitude) == pytest.approx(closed,
                                                                                 rel=1e-12)
    table = elements.element("dead_zone_table")
    assert table.describing_function(amplitude) == pytest.approx(closed, rel=1e-12)


@pytest.mark.parametrize("velocity", [0.01, 0.05, 0.5])
def test_default_equals_the_hand_written_dashpot(elements, velocity):
    # the dashpot with blow-off: its closed form c2 + (c1 - c2) shape(v_b/V) against the default
    dashpot = elements.element(element_type("dashpot").example["name"])
    closed = dashpot.equivalent_damping(velocity)
    assert velocity > dashpot.blowoff_velocity or closed == dashpot.damping
    assert RateLaw.equivalent_damping(dashpot, velocity) == pytest.approx(closed, rel=1e-12)
