"""Time integration with nonlinear dampers: the compiled path against the NumPy reference.

Sources: the Maxwell yaw-damper model (a dashpot with blow-off in series with a stiffness,
internal state z: F = k_s (u - z), z' = g⁻¹(F); Alonso, Giménez & Gómez, Veh. Syst. Dyn. 49,
2011) and the tanh-regularised Coulomb friction (Den Hartog 1931), written twice: in the
compiled kernels of ``vehicle_rhs`` and, independently, in the elements' NumPy ``forces`` faces
that ``railstab.validation.reference_rhs`` assembles;
SciPy's RK45 (Dormand & Prince 1980, Hairer, Nørsett & Wanner, Solving ODEs I, II.5) as the
reference integrator. Tolerances: the two right-hand sides evaluate the same formulas in a
different order, so they agree to round-off (1e-12 relative); the time histories agree to the
integrators' accuracy, which the law's kinks (the blow-off, the contact table) limit to a few
nm for displacements of 5 mm.
"""

import math

import numpy as np
import pytest

import railstab
from railstab.analysis.linear import eigen
from railstab.analysis.nonlinear import Perturbation, initial_state, simulate
from railstab.analysis.quasilinear import quasilinear_point
from railstab.numerics.integrate import integrate_reference
from railstab.validation.reference_rhs import reference_rhs
from railstab.vehicle.builtin import YAW_DAMPER
from railstab.vehicle.elements.base import Cycle
from railstab.vehicle.elements.maxwell import MaxwellDamper
from railstab.vehicle.load import read_parameters
from railstab.vehicle.rhs import rhs_parameters, vehicle_rhs

#: a lateral friction element in the primary suspension of the leading wheelset (as the Lenoir
#: link of a freight bogie), both sides: F_f = 1 kN, regularised over 5 mm/s
FRICTION = {"name": "primary_friction_ws1", "kind": "friction", "between": ["frame1", "ws1"],
            "at": [10.78, 1.0, 0.46], "direction": "y", "mirror": True,
            "friction_force": 1.0e3, "regularisation_velocity": 5.0e-3}


def _with_friction(base: str) -> railstab.vehicle.model.VehicleModel:
    """``base`` with the friction elements of FRICTION, inserted FIRST among the dampers
    (so the hydraulic dampers' states do not line up with the damper indices)."""
    raw = read_parameters(base)
    raw["dampers"] = [dict(FRICTION)] + list(raw.get("dampers", []))
    return railstab.load(raw)


def _random_states(model, rng, count=10):
    n = model.n_dof
    for _ in range(count):
        x = np.zeros(model.n_states)
        x[:n] = rng.normal(0.0, 3e-3, n)
        x[n:2 * n] = rng.normal(0.0, 5e-2, n)
        for w in model.wheelsets:
            x[w.i_y] = rng.uniform(-0.009, 0.009)
            x[w.i_psi] = rng.normal(0.0, 2e-3)
        # dashpot states: element forces from well below to well beyond the blow-off
        for d in model.elements_of("maxwell"):
            u = float(d.coordinates[0] @ x[:n])
            x[model.state_slice(d)] = u - rng.uniform(-3.0, 3.0) * \
                YAW_DAMPER["blowoff_force"] / d.series_stiffness
        yield rng.uniform(0.0, 0.5), x


@pytest.mark.parametrize("build", [lambda: railstab.load("coach_yd"),
                                   lambda: _with_friction("coach_yd"),
                                   lambda: _with_friction("coach")])
@pytest.mark.slow
def test_compiled_rhs_equals_numpy_rhs_with_dampers(build):
    model = build()
    speed = 60.0
    f = reference_rhs(model, speed)
    p = rhs_parameters(model, speed)
    assert f.n_states == model.n_states
    for t, x in _random_states(model, np.random.default_rng(3)):
        expected = f(t, x)
        got = np.empty_like(x)
        vehicle_rhs(t, x, p, got)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_numpy_damper_laws_by_hand():
    # bilinear law of YAW_DAMPER-like numbers: c1 = 100 kN s/m to F_b = 3 kN, then 5 kN s/m
    t1 = np.array([[1.0]])
    d = MaxwellDamper("d", t1, None, series_stiffness=5e6, damping=1e5, blowoff_force=3e3,
                      damping_after=5e3)
    assert d.dashpot_velocity(2e3) == pytest.approx(0.02, rel=1e-14)
    assert d.dashpot_velocity(-8e3) == pytest.approx(-(0.03 + 5e3 / 5e3), rel=1e-14)
    # a force-velocity table (0,0), (0.05, 4 kN), (0.3, 6 kN): inverse by hand, and beyond
    # its end the last slope 8 kN s/m
    t = MaxwellDamper("t", t1, None, series_stiffness=5e6, damping=8e4,
                      table_v=np.array([0.0, 0.05, 0.3]), table_f=np.array([0.0, 4e3, 6e3]))
    assert t.dashpot_velocity(2e3) == pytest.approx(0.025, rel=1e-14)
    assert t.dashpot_velocity(-5e3) == pytest.approx(-0.175, rel=1e-14)
    assert t.dashpot_velocity(7e3) == pytest.approx(0.3 + 1e3 / 8e3, rel=1e-14)
    # and the element's own forward law inverts it (the two are written independently)
    for force in (-7e3, -2.5e3, 1e3, 3.9e3, 5.5e3):
        for el in (d, t):
            assert el.dashpot_force(el.dashpot_velocity(force)) == pytest.approx(force,
                                                                                 rel=1e-12)


@pytest.mark.slow
def test_compiled_equals_solve_ivp_coach_yd():
    # 2 s of coach_yd at 80 m/s from a 5 mm mode-shaped start: the yaw dampers go through
    # blow-off on every swing of the start, then settle below it
    model = railstab.load("coach_yd")
    n = model.n_dof
    speed, duration = 80.0, 2.0
    pert = Perturbation(0.005)
    x0 = initial_state(model, speed, pert)
    ref = integrate_reference(reference_rhs(model, speed), x0, duration, 0.002, rtol=1e-9,
                              atol=1e-12, method="RK45")
    assert ref.status == "OK" and ref.y.shape[1] == model.n_states
    forces = np.array([model.element_forces(d, ref.y, speed)[:, 0]
                       for d in model.elements_of("maxwell")])
    blowoff = YAW_DAMPER["blowoff_force"]
    assert np.abs(forces).max() > 1.1 * blowoff  # beyond the blow-off: the kink is crossed
    assert np.abs(forces[:, -100:]).max() < blowoff  # and back below it at the end
    errors, z_errors = [], []
    for rtol in (1e-5, 1e-7, 1e-9):
        sim = simulate(model, speed, duration, pert, rtol=rtol, atol=rtol * 1e-3)
        assert sim.status == "OK"
        errors.append(float(np.abs(sim.x[:, :n] - ref.y[:, :n]).max()))
        z_errors.append(float(np.abs(sim.x[:, 2 * n:] - ref.y[:, 2 * n:]).max()))
    # convergence with the tolerance (DOPRI5's global error ~ rtol, less across kinks)
    assert errors[0] > 5 * errors[1] > 25 * errors[2]
    assert z_errors[0] > 5 * z_errors[1] > 25 * z_errors[2]
    # down to the reference's own accuracy at rtol 1e-9: 2e-8 m of a 5 mm motion (4e-6)
    assert errors[2] < 2e-8 and z_errors[2] < 2e-8


@pytest.mark.slow
def test_friction_damper_model_runs_in_all_three_faces():
    model = _with_friction("coach")
    speed = 60.0
    assert model.n_states == 2 * model.n_dof  # friction carries no state
    # time integration: compiled and reference agree over 0.5 s; the wheelsets start offset
    # by 4 mm from the frames, whose primary springs (3.9 MN/m) then overcome the friction
    pert = Perturbation(0.004, shape="uniform")
    x0 = initial_state(model, speed, pert)
    ref = integrate_reference(reference_rhs(model, speed), x0, 0.5, 0.002, rtol=1e-9,
                              atol=1e-12, method="RK45")
    sim = simulate(model, speed, 0.5, pert, rtol=1e-9, atol=1e-12)
    assert sim.status == "OK" and ref.status == "OK"
    n = model.n_dof
    assert np.abs(sim.x[:, :n] - ref.y[:, :n]).max() < 1e-8
    d = model.element("primary_friction_ws1")
    rate = sim.x[:, n:2 * n] @ d.coordinates[0]
    assert np.abs(rate).max() > 10 * d.regularisation_velocity  # it slides, not only sticks
    # linear face: the stuck (regularised) damper, c = F_f / v_r, enters the eigen-analysis
    face = d.taylor()
    assert face.stiffness[0, 0] == 0.0 and face.n_states == 0
    assert face.damping[0, 0] == pytest.approx(1e3 / 5e-3)
    assert eigen(model, speed).modes
    # quasilinear face: Den Hartog's c_eq = 4 F_f / (π A ω) at the cycle's amplitude
    point = quasilinear_point(model, speed, 0.003)
    entry = point.coefficients[d.name]
    omega = 2 * math.pi * point.mode.frequency_hz
    # the element's amplitude is a difference of coordinates of the 3 mm cycle: where the cycle
    # leaves the friction nearly stuck (free-rolling wheelsets: 4e-13 m) it carries the
    # round-off of 3 mm, eps * 3e-3 / A, relative
    cancel = 1e3 * np.finfo(float).eps * 0.003 / entry["amplitude_m"]
    assert entry["equivalent_damping"] == pytest.approx(
        4 * 1e3 / (math.pi * entry["amplitude_m"] * omega), rel=1e-6 + cancel)
    # and on a sliding cycle of 1 mm, the element's face itself
    face = d.first_harmonic(Cycle.harmonic([1e-3], omega, speed))
    assert face.equivalent_damping[0, 0] == pytest.approx(4 * 1e3 / (math.pi * 1e-3 * omega),
                                                         rel=1e-6)
