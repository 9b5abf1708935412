"""The wheelset's spin: free (the axle's moment balance), fixed and dynamic, in every face.

Sources: the spin equation of a wheelset, ``I_y Ω' = T - Σ r_i F_x,i`` (Garg & Dukkipati 1984,
ch. 5; DYTSI's wheelset, Bigoni 2011), whose quasi-static limit is the constraint
``Σ r_i F_x,i = T`` (free), with the longitudinal creepage ``ξ_i = (V - y_c ψ' - Ω r_i)/V``;
for Kalker's linear law ``F_x,i = -C_i ξ_i`` the constraint has the closed form
``β = r0 (T + Σ C_i r_i ξ0_i) / Σ C_i r_i²`` and the spin's time constant is
``I_y V / Σ C_i r_i²``.
"""

import math

import numpy as np
import pytest

from railstab.analysis.linear import critical_speed, state_matrix
from railstab.analysis.nonlinear import bisection
from railstab.vehicle.elements.base import group_type, stack_packs
from railstab.vehicle.load import load
from railstab.vehicle.wheel_rail import (
    OUT_FX_L,
    OUT_FX_R,
    OUT_FY,
    OUT_MZ,
    OUT_ROLLING_MOMENT,
    OUT_SPIN,
    OUT_XI_L,
    OUT_XI_R,
    SPIN_TOLERANCE,
)


def _states(rng, n, y_max):
    return (rng.uniform(-y_max, y_max, n), rng.uniform(-3e-3, 3e-3, n),
            rng.uniform(-0.2, 0.2, n), rng.uniform(-0.1, 0.1, n))


def _radii(surface, y):
    rows = surface.rows(np.asarray(y))
    from railstab.vehicle.wheel_rail import R_L, R_R

    return rows[:, R_L], rows[:, R_R]


@pytest.mark.parametrize("torque", [0.0, 4.0e3, -6.0e3])
@pytest.mark.parametrize("law", ["she", "fastsim", "polach"])
def test_free_spin_balances_the_axle_at_every_evaluation(law, torque):
    """Σ r F_x = T at every state, flange contact included (the coach's elastic table up to
    9.5 mm), for a trailer axle and under traction and braking torques."""
    model = load("coach", [f"contact.law={law}"])
    sf = model.contact
    loads = model.wheelsets[0].wheel_loads
    y, psi, vy, vpsi = _states(np.random.default_rng(3), 200, 9.5e-3)
    out = sf.forces(y, psi, vy, vpsi, 50.0, loads, torque)
    r_l, r_r = _radii(sf, y)
    moment = r_l * out[:, OUT_FX_L] + r_r * out[:, OUT_FX_R]
    scale = abs(torque) + sf.friction * sf.rolling_radius * sum(loads)
    assert np.all(np.isfinite(out[:, OUT_SPIN]))
    np.testing.assert_allclose(moment, torque, rtol=0, atol=100 * SPIN_TOLERANCE * scale)
    np.testing.assert_allclose(out[:, OUT_ROLLING_MOMENT], moment, rtol=1e-12, atol=1e-9)


def test_free_spin_closed_form_on_conical_wheels():
    """Kalker's linear law on conical wheels: β equals the closed form, and the lateral force
    (independent of ξ under the linear law) equals the fixed spin's to round-off."""
    model = load("wickens", ["contact.wheelset_spin=free"])
    fixed = load("wickens", ["contact.wheelset_spin=fixed"]).contact
    sf = model.contact
    loads = model.wheelsets[0].wheel_loads
    y, psi, vy, vpsi = _states(np.random.default_rng(4), 100, 8e-3)
    free_out = sf.forces(y, psi, vy, vpsi, 40.0, loads)
    fixed_out = fixed.forces(y, psi, vy, vpsi, 40.0, loads)
    r_l, r_r = _radii(sf, y)
    r0 = sf.rolling_radius
    # C_i from the fixed spin's forces: F_x,i = -C_i ξ0_i
    xi0 = fixed_out[:, [OUT_XI_L, OUT_XI_R]]
    c = -fixed_out[:, [OUT_FX_L, OUT_FX_R]] / xi0
    radii = np.stack([r_l, r_r], axis=1)
    beta = r0 * (c * radii * xi0).sum(axis=1) / (c * radii**2).sum(axis=1)
    np.testing.assert_allclose(free_out[:, OUT_SPIN], beta, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(free_out[:, OUT_FY], fixed_out[:, OUT_FY], rtol=1e-12,
                               atol=1e-9)
    # the mean radius is constant: β is of second order, (λ y)(ξ) / r0
    assert np.max(np.abs(beta)) < 0.2 * np.max(np.abs(xi0))


@pytest.mark.parametrize("name", ["bogie6", "wickens", "coach"])
def test_linear_critical_speed_does_not_see_the_spin_on_symmetric_tables(name):
    """The mean rolling radius is even in y: no first-order term, so the Taylor face (and the
    linear critical speed) of free, fixed and dynamic spins agree (to 1e-9)."""
    speeds = [critical_speed(load(name, [f"contact.wheelset_spin={s}"])).critical_speed_ms
              for s in ("free", "fixed", "dynamic")]
    assert speeds[0] == pytest.approx(speeds[1], rel=1e-9)
    assert speeds[2] == pytest.approx(speeds[0], rel=1e-9)


def test_numpy_face_equals_kernel_under_torque():
    """The element's NumPy face (its own bisection on the moment balance) equals the compiled
    kernel (Newton on the law's tangent) under an axle torque."""
    model = load("coach", ["wheelsets.ws1.axle_torque=5000.0"])
    el = model.element("ws1")
    assert el.axle_torque == 5000.0
    rng = np.random.default_rng(8)
    n = 40
    u = np.stack([rng.uniform(-8e-3, 8e-3, n), rng.uniform(-2e-3, 2e-3, n)], axis=1)
    ud = np.stack([rng.uniform(-0.2, 0.2, n), rng.uniform(-0.05, 0.05, n)], axis=1)
    z = np.zeros((n, 0))
    f_np, _ = el.forces(u, ud, z, 45.0)
    params = stack_packs(el.Params, [el.pack()] * n)
    assert isinstance(params, group_type(el.Params))
    f = np.empty_like(u)
    el.kernel(params, u, ud, z, 45.0, f, np.empty((n, 0)))
    np.testing.assert_allclose(f, f_np, rtol=0, atol=1e-9 * np.abs(f_np).max())


def test_taylor_face_under_torque_equals_fd_jacobian():
    """With a traction torque the centred equilibrium carries longitudinal creep; the Taylor
    face (β eliminated by the moment balance) equals central differences of the forces."""
    # the geometry slopes over the difference step itself (as in test_vehicle_faces.py)
    model = load("coach", ["wheelsets.ws1.axle_torque=5000.0", "contact.contact_model=rigid",
                           "contact.table_smoothing=0.002", "contact.derivative_half_width=5e-5"])
    el = model.element("ws1")
    face = el.taylor()
    speed = 40.0
    h = [5e-5, 1e-6, 1e-5, 1e-5]
    jac = np.empty((2, 4))
    for k in range(4):
        s = np.zeros((2, 4))
        s[0, k], s[1, k] = h[k], -h[k]
        out = el.surface.forces(s[:, 0], s[:, 1], s[:, 2], s[:, 3], speed, el.wheel_loads,
                                el.axle_torque)
        jac[:, k] = (out[0, [OUT_FY, OUT_MZ]] - out[1, [OUT_FY, OUT_MZ]]) / (2 * h[k])
    k_c, c_c = face.stiffness, face.damping_at(speed)
    np.testing.assert_allclose(-jac[:, :2], k_c, rtol=1e-2, atol=1e-3 * np.abs(k_c).max())
    np.testing.assert_allclose(-jac[:, 2:], c_c, rtol=1e-4, atol=1e-4 * np.abs(c_c).max())


def test_torque_equilibrium_and_checks():
    """A driven centred wheelset carries F_x = T / (2 r0) on each wheel (the moment balance of
    a symmetric axle); a torque beyond half the adhesion limit, or on a fixed spin, is refused
    by name."""
    torques = [f"wheelsets.{w}.axle_torque=6000.0" for w in ("ws1", "ws2", "ws3", "ws4")]
    driven = load("coach", torques)
    el = driven.element("ws3")
    out = el.surface.forces(0.0, 0.0, 0.0, 0.0, 50.0, el.wheel_loads, el.axle_torque)[0]
    r0 = el.surface.rolling_radius
    np.testing.assert_allclose(out[[OUT_FX_L, OUT_FX_R]], 6000.0 / (2 * r0), rtol=1e-9)
    with pytest.raises(ValueError, match=r"wheelsets\.ws1\.axle_torque.*adhesion"):
        load("coach", ["wheelsets.ws1.axle_torque=1e6"])
    with pytest.raises(ValueError, match=r"wheelsets\.ws1\.axle_torque.*fixed"):
        load("coach", ["wheelsets.ws1.axle_torque=100.0", "contact.wheelset_spin=fixed"])
    with pytest.raises(ValueError, match="wheelset_spin"):
        load("coach", ["contact.wheelset_spin=braked"])


def test_dynamic_spin_time_constant_closed_form():
    """Conical wheels, Kalker's linear law, no spin creepage: the spin state's eigenvalue is
    ``-Σ C_i r_i² / (I_y V) = -2 C r0² / (I_y V)`` (C = G a b c11 of the centred wheel)."""
    model = load("wheelset", ["contact.wheelset_spin=dynamic", "wheelsets.ws.spin_inertia=110.0"])
    speed = 30.0
    sf = model.contact
    out = sf.forces(np.array([1e-9]), 0.0, 0.0, 0.0, speed, model.wheelsets[0].wheel_loads)
    c = -out[0, OUT_FX_L] / out[0, OUT_XI_L]
    r0 = sf.rolling_radius
    expected = -2.0 * c * r0**2 / (110.0 * speed)
    eig = np.linalg.eigvals(state_matrix(model, speed))
    real = eig[np.abs(eig.imag) < 1e-9].real
    assert np.min(np.abs(real - expected)) <= 1e-6 * abs(expected)


def test_dynamic_spin_rests_in_the_moment_balance():
    """At the free spin's β the dynamic spin's rate vanishes and its forces are the free
    spin's."""
    dyn = load("coach", ["contact.wheelset_spin=dynamic"]).element("ws2")
    free = load("coach").element("ws2")
    u = np.array([[4e-3, 1e-3]])
    ud = np.array([[0.05, -0.02]])
    beta = dyn.surface.forces(4e-3, 1e-3, 0.05, -0.02, 50.0, dyn.wheel_loads)[0, OUT_SPIN]
    f_dyn, rate = dyn.forces(u, ud, np.array([[beta]]), 50.0)
    f_free, _ = free.forces(u, ud, np.zeros((1, 0)), 50.0)
    np.testing.assert_allclose(f_dyn, f_free, rtol=1e-9)
    assert abs(rate[0, 0]) < 1e-9
    assert math.isfinite(beta) and beta != 0.0


@pytest.mark.slow
def test_dynamic_and_free_spin_agree_on_the_nonlinear_critical_speed():
    """The spin's lag (I_y V / Σ C r² ≈ 1 ms against a 150 ms hunting period) is negligible:
    the DOF form and the constraint form find the same nonlinear critical speed (0.5 %) on the
    coach's raw rigid table, where the mean radius rises steeply with the amplitude."""
    sets = ["contact.contact_model=rigid", "contact.table_smoothing=0.0"]
    speeds = [bisection(load("coach", [*sets, f"contact.wheelset_spin={s}"]), v_min=35.0,
                        v_max=55.0, tol=0.05).critical_speed_ms for s in ("free", "dynamic")]
    assert speeds[1] == pytest.approx(speeds[0], rel=5e-3)
