"""Nonlinear suspension elements: the three faces of dampers, stops and piecewise springs.

Sources: a linear Maxwell element's exact complex stiffness k* = k_s iωc/(k_s + iωc)
(viscoelastic standard result); Coulomb friction's equivalent damping c_eq = 4F/(πAω)
(Den Hartog 1931); the describing function as the in-phase/quadrature first harmonic
(Gelb & Vander Velde 1968).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import railstab
from railstab.analysis.linear import critical_speed, state_matrix
from railstab.vehicle.elements.base import Cycle
from railstab.vehicle.elements.friction import FrictionDamper
from railstab.vehicle.elements.maxwell import MaxwellDamper
from railstab.vehicle.elements.table_stop import TableStop

T = np.array([[1.0]])


def _maxwell(**kw):
    return MaxwellDamper("yd", T, None, series_stiffness=kw.pop("ks", 5e6),
                         damping=kw.pop("c", 1e5), **kw)


def _harmonic(element, amp, omega):
    """(k_eq, c_eq) of the first-harmonic face for u = A sin(ωt)."""
    face = element.first_harmonic(Cycle.harmonic([-1j * amp], omega, 0.0))
    return float(face.equivalent_stiffness[0, 0]), float(face.equivalent_damping[0, 0])


@pytest.mark.parametrize("amp,omega", [(1e-3, 30.0), (5e-3, 10.0), (2e-4, 60.0)])
def test_linear_maxwell_first_harmonic_is_its_complex_stiffness(amp, omega):
    ks, c = 5e6, 1e5
    k_eq, c_eq = _harmonic(_maxwell(ks=ks, c=c), amp, omega)
    exact = ks * 1j * omega * c / (ks + 1j * omega * c)
    assert k_eq == pytest.approx(exact.real, rel=1e-8)
    assert c_eq == pytest.approx(exact.imag / omega, rel=1e-8)


def test_blowoff_maxwell_first_harmonic_against_independent_integration():
    d = _maxwell(blowoff_force=5e3, damping_after=5e3)
    amp, omega = 3e-3, 2 * math.pi * 5.0

    def rhs(t, z):
        f = d.series_stiffness * (amp * math.sin(omega * t) - z[0])
        # inverse of the bilinear law, written out independently
        vb = 5e3 / 1e5
        v = f / 1e5 if abs(f) <= 5e3 else math.copysign(vb + (abs(f) - 5e3) / 5e3, f)
        return [v]

    period = 2 * math.pi / omega
    sol = solve_ivp(rhs, (0, 40 * period), [0.0], rtol=1e-11, atol=1e-14, dense_output=True)
    t = 39 * period + np.linspace(0, period, 4001)
    f = d.series_stiffness * (amp * np.sin(omega * t) - sol.sol(t)[0])
    theta = omega * (t - 39 * period)
    k_ref = np.trapezoid(f * np.sin(theta), theta) / (math.pi * amp)
    c_ref = np.trapezoid(f * np.cos(theta), theta) / (math.pi * amp * omega)
    k_eq, c_eq = _harmonic(d, amp, omega)
    assert k_eq == pytest.approx(k_ref, rel=1e-4)
    assert c_eq == pytest.approx(c_ref, rel=1e-4)
    # blow-off limits the force: less damping than the linear element's
    k_lin, c_lin = _harmonic(_maxwell(), amp, omega)
    assert c_eq < c_lin
    assert np.abs(d.periodic_force(amp, omega)).max() < np.abs(
        _maxwell().periodic_force(amp, omega)).max()


@pytest.mark.parametrize("amp,omega", [(1e-3, 20.0), (4e-3, 35.0)])
def test_coulomb_first_harmonic_closed_form(amp, omega):
    d = FrictionDamper("fr", T, None, friction_force=2e3, regularisation_velocity=1e-4)
    k_eq, c_eq = _harmonic(d, amp, omega)
    assert k_eq == 0.0
    assert c_eq == pytest.approx(4 * 2e3 / (math.pi * amp * omega), rel=1e-12)
    # and the regularised law used in time integration has nearly the same first harmonic
    theta = (np.arange(4096) + 0.5) * 2 * math.pi / 4096
    f = d.law(amp * omega * np.cos(theta))
    c_reg = 2 * np.mean(f * np.cos(theta)) / (amp * omega)
    assert c_reg == pytest.approx(c_eq, rel=2e-2)


def test_damper_law_taylor_is_its_slope():
    # the Taylor face is the linear Maxwell element (k_s, c1 = g'(0)): z' = (k_s/c1)(u - z)
    d = _maxwell(blowoff_force=5e3, damping_after=5e3)
    h = 1e-6
    slope = float((d.dashpot_force(h) - d.dashpot_force(-h)) / (2 * h))
    face = d.taylor()
    assert face.stiffness[0, 0] == 5e6 and face.output_matrix[0, 0] == -5e6
    assert face.state_matrix[0, 0] == pytest.approx(-5e6 / slope, rel=1e-9)
    assert face.input_matrix[0, 0] == pytest.approx(5e6 / slope, rel=1e-9)


@pytest.mark.slow
def test_augmented_state_matrix_equals_complex_stiffness_at_the_hopf_point():
    # at the Hopf point of coach_yd the Maxwell elements, replaced by their complex stiffness
    # at the hunting frequency, leave a mode of zero damping (two builds of one physics)
    from railstab.analysis.linear import first_order_matrix

    model = railstab.load("coach_yd")
    res = critical_speed(model, v_max=150.0)
    assert res.critical_speed_ms is not None
    omega = 2 * math.pi * res.frequency_hz
    m, c, k = model.linear_matrices(res.critical_speed_ms)
    dampers = model.elements_of("maxwell")
    for d in dampers:
        k_eq, c_eq = _harmonic(d, 0.0, omega)
        k = k + k_eq * d.coordinates.T @ d.coordinates
        c = c + c_eq * d.coordinates.T @ d.coordinates
    lam = np.linalg.eigvals(first_order_matrix(m, c, k))
    near = lam[np.argmin(np.abs(lam - 1j * omega))]
    assert abs(near.real) < 1e-6 * omega
    assert state_matrix(model, 50.0).shape[0] == 2 * model.n_dof + len(dampers)


@pytest.mark.parametrize("item,pattern", [
    ({"series_stiffness": -1.0}, "series_stiffness"),
    ({"series_stiffness": None}, "series_stiffness"),
    ({"velocity": [0.0, 0.1, 0.05], "force": [0.0, 1e3, 2e3]}, "must increase strictly"),
    ({"velocity": [0.0, 0.1, 0.2], "force": [0.0, 3e3, 2e3]}, "monotonic"),
    ({"blowoff_force": 5e3, "damping_after": None}, "damping_after"),
])
def test_bad_damper_input(item, pattern):
    base = {"kind": "maxwell", "series_stiffness": 5e6, "damping": 1e5, "blowoff_force": None,
            "damping_after": None, "velocity": None, "force": None, "friction_force": None,
            "regularisation_velocity": 1e-3}
    base.update(item)
    with pytest.raises(ValueError, match=pattern):
        MaxwellDamper.make("yd", T, base)


def test_bad_clearance_in_vehicle_file():
    raw = railstab.vehicle.load.read_parameters("coach")
    raw["stops"][0]["clearance"] = -0.01
    with pytest.raises(ValueError, match="stops.bump_stop_frame1.clearance"):
        railstab.load(raw)


def test_piecewise_linear_spring_faces():
    # a stop with zero clearance and a table from (0, 0) is a piecewise-linear spring
    spring = TableStop.make("pwl", T, 0.0, [0.0, 0.01, 0.02], [0.0, 1e4, 4e4])
    assert spring.taylor().stiffness[0, 0] == pytest.approx(1e6)
    # below the first kink the first harmonic is the initial slope; beyond it larger
    assert _harmonic(spring, 0.005, 1.0)[0] == pytest.approx(1e6, rel=1e-9)
    assert _harmonic(spring, 0.015, 1.0)[0] > 1e6
