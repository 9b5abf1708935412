"""Faces of the wheel-rail contact surface and of the stops held against each other.

The Taylor face of the wheel-rail contact must equal the finite-difference Jacobian of its
exact (compiled) forces at the equilibrium; the describing function of the stops equals an
independent quadrature of (1/(πA)) ∫ f(A sin θ) sin θ dθ (Gelb & Vander Velde 1968, ch. 2).
The faces of every registered element type against each other: tests/test_element_protocol.py.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from railstab.vehicle.elements.base import Cycle
from railstab.vehicle.elements.clearance_stop import ClearanceStop
from railstab.vehicle.elements.table_stop import TableStop
from railstab.vehicle.load import load
from railstab.vehicle.wheel_rail import OUT_FY, OUT_MZ
from railstab.vehicle.wheel_rail_taylor import contact_jacobian

T = np.array([[1.0]])


def _k_eq(stop, amp):
    """Equivalent stiffness of the first-harmonic face at amplitude A [N/m]."""
    return float(stop.first_harmonic(Cycle.harmonic([amp], 1.0, 0.0)).stiffness[0, 0].real)


def _fd_jacobian(element, speed, loads, h):
    jac = np.empty((2, 4))
    for k in range(4):
        state = np.zeros((2, 4))
        state[0, k], state[1, k] = h[k], -h[k]
        out = element.forces(state[:, 0], state[:, 1], state[:, 2], state[:, 3], speed, loads)
        jac[:, k] = (out[0, [OUT_FY, OUT_MZ]] - out[1, [OUT_FY, OUT_MZ]]) / (2 * h[k])
    return jac


@pytest.mark.parametrize("law", ["linear", "she"])
def test_contact_taylor_equals_fd_jacobian_conical(law):
    model = load("bogie6", [f"contact.law={law}"])
    el = model.contact
    loads = model.wheelsets[0].wheel_loads
    speed = 30.0
    k_c, c_c = contact_jacobian(el, speed, loads)
    h = [el.half_width, 1e-6, 1e-5, 1e-5]
    jac = _fd_jacobian(el, speed, loads, h)
    np.testing.assert_allclose(-jac[:, :2], k_c, rtol=1e-5, atol=1e-3 * np.abs(k_c).max())
    np.testing.assert_allclose(-jac[:, 2:], c_c, rtol=1e-5, atol=1e-3 * np.abs(c_c).max())


@pytest.mark.parametrize("table", [
    # S1002/60E1: the raw rigid table's Δr jumps near y = 0.2 mm, so its Jacobian at 0 depends
    # on the step; on a rigid table smoothed over 2 mm both sides converge as O(h²)
    ["contact.contact_model=rigid", "contact.table_smoothing=0.002"],
    # the coach's own elastic (Kik-Piotrowski) table: its patch integrals are smooth in y
    # (docs/geometry.md), so no smoothing is needed
    [],
])
def test_contact_taylor_equals_fd_jacobian_real_profiles(table):
    # with h = dy the second-order terms are below 1 %
    model = load("coach", [*table, "contact.linearisation=derivative",
                           "contact.derivative_half_width=5.0e-5"])
    el = model.contact
    loads = model.wheelsets[0].wheel_loads
    k_c, c_c = contact_jacobian(el, 40.0, loads)
    jac = _fd_jacobian(el, 40.0, loads, [5.0e-5, 1e-6, 1e-5, 1e-5])
    np.testing.assert_allclose(-jac[:, :2], k_c, rtol=1e-2, atol=1e-3 * np.abs(k_c).max())
    np.testing.assert_allclose(-jac[:, 2:], c_c, rtol=1e-4, atol=1e-4 * np.abs(c_c).max())


def test_contact_forces_are_mirror_symmetric():
    model = load("bogie6")
    el = model.contact
    loads = model.wheelsets[0].wheel_loads
    s = np.array([2e-3, 1e-3, 0.01, -0.02])
    plus = el.forces(*s, 30.0, loads)[0]
    minus = el.forces(*(-s), 30.0, loads)[0]
    assert plus[OUT_FY] == pytest.approx(-minus[OUT_FY], rel=1e-9)
    assert plus[OUT_MZ] == pytest.approx(-minus[OUT_MZ], rel=1e-9)


def test_deadzone_stop_faces():
    # Taylor face: zero slope inside a clearance, k without one; first harmonic against an
    # independent quadrature of (1/(πA)) ∫ f(A sin θ) sin θ dθ (Gelb & Vander Velde 1968)
    stop = ClearanceStop.make("flange", T, 0.006, 1.0e7)
    assert stop.taylor().stiffness[0, 0] == 0.0
    assert ClearanceStop.make("flange", T, 0.0, 1.0e7).taylor().stiffness[0, 0] == 1.0e7
    for amp in (0.004, 0.0061, 0.008, 0.02):
        ref = quad(lambda th, a=amp: stop.law(a * math.sin(th)) * math.sin(th), 0,
                   2 * math.pi, limit=200, points=[math.pi / 2, math.pi, 1.5 * math.pi])[0]
        assert _k_eq(stop, amp) == pytest.approx(ref / (math.pi * amp), rel=1e-7, abs=1e-6)


def test_table_stop_faces():
    u = [0.025, 0.030, 0.035, 0.040, 0.065]
    f = [0.0, 600.0, 1760.0, 3730.0, 230000.0]
    stop = TableStop.make("bump", T, 0.025, u, f)
    assert stop.taylor().stiffness[0, 0] == 0.0
    assert stop.law(0.0325) == pytest.approx(1180.0)
    assert stop.law(-0.0325) == pytest.approx(-1180.0)
    for amp in (0.02, 0.031, 0.05, 0.07):
        ref = quad(lambda th, a=amp: stop.law(a * math.sin(th)) * math.sin(th), 0,
                   2 * math.pi, limit=400)[0]
        assert _k_eq(stop, amp) == pytest.approx(ref / (math.pi * amp), rel=1e-6, abs=1e-3)


@pytest.mark.parametrize("u,f,pattern", [
    ([0.025, 0.03, 0.028], [0, 1, 2], "must increase strictly"),
    ([0.025, 0.03], [0, -1], "must not decrease"),
    ([0.02, 0.03], [0, 1], "must start at the clearance"),
])
def test_bad_stop_tables(u, f, pattern):
    with pytest.raises(ValueError, match=pattern):
        TableStop.make("bump", T, 0.025, u, f)
