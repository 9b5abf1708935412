"""The compiled nonlinear path against an independent plain-NumPy model under solve_ivp.

Sources: the equations of the wheelset-track contact (Garg & Dukkipati 1984, ch. 4-5;
written out in ``railstab.validation.reference_rhs``) implemented twice (the compiled kernels
and the elements' NumPy ``forces`` faces); SciPy's DOP853/RK45
(Hairer, Nørsett & Wanner, Solving ODEs I, II.5) as the reference integrator. Tolerances: the
two right-hand sides evaluate the same formulas in a different order, so they agree to
round-off (1e-12 relative); the time histories agree to the integrators' own accuracy, which
is limited to a few nm by the kinks of the model (flange dead zone, piecewise-linear table).
"""

import numpy as np
import pytest

from railstab.analysis.nonlinear import Perturbation, initial_state, simulate
from railstab.numerics.integrate import integrate_reference
from railstab.validation.reference_rhs import reference_rhs
from railstab.vehicle.load import load
from railstab.vehicle.rhs import rhs_parameters, vehicle_rhs


def _random_states(model, rng, count=12, y_max=0.009):
    n = model.n_dof
    for _ in range(count):
        x = np.zeros(2 * n)
        x[:n] = rng.normal(0.0, 3e-3, n)
        x[n:] = rng.normal(0.0, 5e-2, n)
        for w in model.wheelsets:
            x[w.i_y] = rng.uniform(-y_max, y_max)
            x[w.i_psi] = rng.normal(0.0, 2e-3)
        yield rng.uniform(0.0, 0.6), x


@pytest.mark.parametrize("name,sets,rel", [
    ("bogie6", [], 1e-12),
    ("coach", [], 1e-12),
    ("coach", ["contact.law=linear"], 1e-12),
    ("bogie6", ["contact.spin=false", "contact.gravitational_stiffness=false"], 1e-12),
    # FASTSIM goes through the public creep_forces on the NumPy side: same kernel, other path
    ("bogie6", ["contact.law=fastsim"], 1e-10),
])
@pytest.mark.parametrize("irregularity", [0.0, 0.004])
def test_rhs_equals_numpy_rhs(name, sets, rel, irregularity):
    model = load(name, sets)
    speed = 50.0
    f = reference_rhs(model, speed, irregularity, 20.0)
    p = rhs_parameters(model, speed, irregularity, 20.0)
    rng = np.random.default_rng(7)
    for t, x in _random_states(model, rng):
        expected = f(t, x)
        got = np.empty_like(x)
        vehicle_rhs(t, x, p, got)
        np.testing.assert_allclose(got, expected, rtol=0, atol=rel * np.abs(expected).max())


def test_contact_follows_a_shifted_track():
    # a wheelset displaced with the rails (y = y_rail, y' = V dy_rail/dx) sees the centred
    # contact: only the suspension acts (the contact forces of the centred wheelset cancel)
    model = load("bogie6")
    speed, a, wl = 40.0, 0.004, 20.0
    f = reference_rhs(model, speed, a, wl)
    p = rhs_parameters(model, speed, a, wl)
    p0 = rhs_parameters(model, speed)
    n = model.n_dof
    t = 0.12
    shift, rate = f.rail_shift(t)
    assert np.all(np.abs(shift) > 1e-3)  # both wheelsets are on the irregularity
    x = np.zeros(2 * n)
    for k, w in enumerate(model.wheelsets):
        x[w.i_y] = shift[k]
        x[n + w.i_y] = rate[k]
    got = np.empty(2 * n)
    vehicle_rhs(t, x, p, got)
    centred = np.empty(2 * n)
    vehicle_rhs(t, np.zeros(2 * n), p0, centred)  # zero: the equilibrium
    np.testing.assert_allclose(centred, 0.0, atol=1e-9)
    suspension = -np.linalg.solve(model.mass, model.stiffness @ x[:n] + model.damping @ x[n:])
    np.testing.assert_allclose(got[n:], suspension, rtol=1e-9, atol=1e-9)


def _compare(name, speed, duration, method, ref_rtol, tolerances):
    model = load(name)
    pert = Perturbation(0.005)
    x0 = initial_state(model, speed, pert)
    ref = integrate_reference(reference_rhs(model, speed), x0, duration, 0.002, rtol=ref_rtol,
                              atol=ref_rtol * 1e-3, method=method)
    assert ref.status == "OK"
    errors = []
    for rtol in tolerances:
        sim = simulate(model, speed, duration, pert, rtol=rtol, atol=rtol * 1e-3)
        assert sim.status == "OK"
        errors.append(float(np.abs(sim.x[:, :model.n_dof] - ref.y[:, :model.n_dof]).max()))
    return model, ref, errors


def test_compiled_equals_solve_ivp_bogie6_hunting():
    # 2 s of flange-bounded hunting (amplitude 8 mm) from a 5 mm mode-shaped start
    _, ref, errors = _compare("bogie6", 65.0, 2.0, "DOP853", 1e-10, (1e-4, 1e-6, 1e-8, 1e-10))
    assert np.abs(ref.y[:, 0]).max() > 0.007  # the run reaches the flange (6 mm)
    # convergence with the tolerance: about 30-100x per 100x in rtol down to the floor
    assert errors[0] > 10 * errors[1] > 100 * errors[2]
    assert errors[2] < 2e-8 and errors[3] < 1e-8  # 1e-8 / 8 mm ~ 1e-6 relative


# The coach's contact table (elastic, 0.05 mm steps) is piecewise linear: at its nodes the
# right-hand side is only Lipschitz, and the error of the 5(4) pair falls there more slowly than
# the tolerance, about as its square root (~10x per 100x in rtol). The tests ask for half of
# that rate: > 5x per 100x in rtol, > 10x per 1000x.


def test_compiled_equals_solve_ivp_coach_short():
    _, _, errors = _compare("coach", 60.0, 0.5, "RK45", 1e-9, (1e-4, 1e-6, 1e-9))
    assert errors[0] > 5 * errors[1] > 50 * errors[2]
    assert errors[2] < 2e-8


@pytest.mark.slow
def test_compiled_equals_solve_ivp_coach_seconds():
    # 3 s of the coach on S1002/60E1 (17 DOF) against DOP853 at 1e-10: a few minutes
    _, _, errors = _compare("coach", 60.0, 3.0, "DOP853", 1e-10, (1e-6, 1e-8, 1e-10))
    assert errors[0] > 5 * errors[1] > 25 * errors[2]
    assert errors[2] < 1e-8


@pytest.mark.slow
def test_compiled_equals_solve_ivp_bogie6_with_irregularity():
    model = load("bogie6")
    speed = 55.0
    pert = Perturbation(0.0, irregularity_amplitude=0.006, irregularity_wavelength=15.0)
    x0 = initial_state(model, speed, pert)
    ref = integrate_reference(reference_rhs(model, speed, 0.006, 15.0), x0, 3.0, 0.002,
                              rtol=1e-10, atol=1e-13)
    sim = simulate(model, speed, 3.0, pert, rtol=1e-10, atol=1e-13)
    assert np.abs(ref.y[:, 0]).max() > 0.003
    assert np.abs(sim.x - ref.y)[:, :model.n_dof].max() < 1e-8
