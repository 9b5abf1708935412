"""The element protocol: every registered element type's faces held against each other.

One example vehicle carries an element of every registered type: bogie6 (conical wheels with
a flange: the contact, the dead-zone flange) with a zero-clearance dead-zone spring, a force
table from (0, 0), a hydraulic yaw damper with blow-off and series stiffness, a friction
element and a lateral dashpot with blow-off (``tests/test_element_protocol.py`` must be given an
element of any new type: :func:`test_the_example_has_every_registered_type`). Per element:

- Taylor face = the central-difference Jacobian of the exact ``forces`` face at the
  equilibrium (O(h²): 1e-6 relative; on the conical wheels of the example the contact
  geometry is linear in y, so the table's own central difference in the Taylor face is exact);
- first-harmonic face -> Taylor face as the amplitude -> 0 (the describing function's
  small-amplitude limit, Gelb & Vander Velde 1968, ch. 1-2) — except Coulomb friction, whose
  first harmonic 4 F_f/(π A ω) (Den Hartog 1931) grows without bound while its Taylor face is
  the regularised (stuck) slope: held to its closed form instead;
- compiled kernel = NumPy ``forces`` to round-off (1e-12 of the largest force): two
  implementations of one law;
- the compiled right-hand side = the NumPy reference right-hand side (1e-12).
"""

import math

import numpy as np
import pytest

import railstab
from railstab.validation.reference_rhs import reference_rhs
from railstab.vehicle.builtin import YAW_DAMPER
from railstab.vehicle.elements import element_types
from railstab.vehicle.elements.base import HIGHEST_HARMONIC, Cycle, group_type, stack_packs
from railstab.vehicle.load import read_parameters
from railstab.vehicle.rhs import rhs_parameters, vehicle_rhs
from railstab.vehicle.spec import VEHICLE

SPEED = 40.0
#: typical sizes of (u, u', z) per element for random samples [m, m/s, m]
SCALES = {
    "ws1": ((8e-3, 3e-3), (0.05, 0.05), ()),
    "flange_ws1": ((0.012,), (0.1,), ()),
    "lateral_spring": ((0.01,), (0.1,), ()),
    "piecewise_spring": ((0.03,), (0.1,), ()),
    "yaw_damper": ((0.01,), (0.1,), (3 * YAW_DAMPER["blowoff_force"]
                                     / YAW_DAMPER["series_stiffness"],)),
    "friction_ws1": ((0.005,), (3e-3,), ()),
    "lateral_dashpot": ((0.01,), (0.1,), ()),
}


def example_parameters() -> dict:
    raw = read_parameters("bogie6")
    raw["stops"] = [
        {"name": "lateral_spring", "between": ["frame", "ground"], "at": [0.0, 0.0, 0.45],
         "clearance": 0.0, "stiffness": 2.0e5},
        {"name": "piecewise_spring", "between": ["frame", "ground"], "at": [0.3, 0.0, 0.45],
         "clearance": 0.0, "displacement": [0.0, 0.01, 0.02], "force": [0.0, 1.0e3, 4.0e3]},
    ]
    raw["dampers"] = [
        {"name": "yaw_damper", "kind": "maxwell", "between": ["frame", "ground"],
         "at": [0.0, 1.2, 0.5], "direction": "x",
         **{k: YAW_DAMPER[k] for k in ("series_stiffness", "damping", "blowoff_force",
                                       "damping_after")}},
        {"name": "friction_ws1", "kind": "friction", "between": ["frame", "ws1"],
         "at": [1.25, 1.0, 0.45], "direction": "y", "friction_force": 500.0,
         "regularisation_velocity": 1e-3},
        {"name": "lateral_dashpot", "kind": "dashpot", "between": ["frame", "ground"],
         "at": [0.0, 1.0, 0.45], "direction": "y", "damping": 2.0e4, "blowoff_force": 600.0,
         "damping_after": 2.0e3},
    ]
    return raw


@pytest.fixture(scope="module")
def model():
    return railstab.load(example_parameters())


def test_the_example_has_every_registered_type(model):
    kinds = {el.kind for el in model.elements}
    assert kinds == {cls.kind for cls in element_types()}
    assert {el.name for el in model.elements} >= set(SCALES)
    for cls in element_types():
        if cls.section is not None:
            assert cls.section in VEHICLE  # its section is in the vehicle-file schema


def _samples(el, rng, count=40):
    su, sv, sz = (np.asarray(s, dtype=float) for s in SCALES[el.name])
    u = rng.uniform(-1.0, 1.0, (count, el.m)) * su
    ud = rng.uniform(-1.0, 1.0, (count, el.m)) * sv
    z = rng.uniform(-1.0, 1.0, (count, el.n_states)) * sz + (u if el.n_states else 0.0)
    return u, ud, np.asarray(z).reshape(count, el.n_states)


@pytest.mark.parametrize("name", list(SCALES))
def test_compiled_kernel_equals_numpy_forces(model, name):
    el = model.element(name)
    u, ud, z = _samples(el, np.random.default_rng(5))
    f_np, zd_np = el.forces(u, ud, z, SPEED)
    count = u.shape[0]
    params = stack_packs(el.Params, [el.pack()] * count)  # the element at every sample
    assert isinstance(params, group_type(el.Params))
    f, zd = np.empty_like(u), np.empty_like(z)
    el.kernel(params, u, ud, z, SPEED, f, zd)
    scale = np.abs(f_np).max()
    assert scale > 0.0
    np.testing.assert_allclose(f, f_np, rtol=0, atol=1e-12 * scale)
    if el.n_states:
        np.testing.assert_allclose(zd, zd_np, rtol=0, atol=1e-12 * np.abs(zd_np).max())


def _steps(el):
    if el.kind == "contact":  # rates enter through u'/V: a larger step
        return np.array([1e-7, 1e-7]), 1e-5, 1e-7
    return np.full(el.m, 1e-7), 1e-7, 1e-7


@pytest.mark.parametrize("name", list(SCALES))
def test_taylor_is_the_jacobian_of_the_forces(model, name):
    el = model.element(name)
    m, s = el.m, el.n_states
    face = el.taylor()
    h_u, h_v, h_z = _steps(el)

    def jac(which, h):
        """(df/dx (m, c), dz'/dx (s, c)) by central differences, x = u, u' or z."""
        count = s if which == "z" else m
        df, dz = np.zeros((m, count)), np.zeros((s, count))
        for k in range(count):
            args = [np.zeros((2, m)), np.zeros((2, m)), np.zeros((2, s))]
            step = h[k] if np.ndim(h) else h
            index = {"u": 0, "v": 1, "z": 2}[which]
            args[index][0, k], args[index][1, k] = step, -step
            f, zd = el.forces(*args, SPEED)
            df[:, k] = (f[0] - f[1]) / (2 * step)
            dz[:, k] = (zd[0] - zd[1]) / (2 * step)
        return df, dz

    dfu, dzu = jac("u", h_u)
    dfv, dzv = jac("v", h_v)
    expected = [(dfu, face.stiffness), (dfv, face.damping_at(SPEED)), (dzu, face.input_matrix),
                (dzv, face.input_rate_matrix)]
    if s:
        dfz, dzz = jac("z", h_z)
        expected += [(dfz, face.output_matrix), (dzz, face.state_matrix)]
    for got, want in expected:
        if not want.size:
            continue
        scale = max(np.abs(want).max(), np.abs(got).max(), 1e-300)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-6 * scale)


@pytest.mark.parametrize("name", [n for n in SCALES if n != "friction_ws1"])
def test_first_harmonic_tends_to_taylor(model, name):
    el = model.element(name)
    omega = 2 * math.pi * 4.0
    direction = np.array([1.0, 0.3 - 0.2j])[:el.m]  # (y, ψ) out of phase for the contact
    taylor = el.taylor().complex_stiffness(omega, SPEED)
    errors = []
    for amp in (1e-4, 1e-5, 1e-6):
        n = el.first_harmonic(Cycle.harmonic(amp * direction, omega, SPEED)).stiffness
        scale = max(float(np.abs(taylor).max()), float(np.abs(n).max()), 1e-300)
        errors.append(float(np.abs(n - taylor).max()) / scale)
    assert errors[-1] < 1e-5, errors
    assert errors[-1] <= errors[0] + 1e-12


def test_friction_first_harmonic_is_den_hartogs(model):
    # Coulomb friction: c_eq = 4 F_f / (π A ω) (Den Hartog 1931) at every amplitude; its Taylor
    # face is the stuck slope F_f / v_r, which the first harmonic reaches only at A = 0
    el = model.element("friction_ws1")
    omega = 2 * math.pi * 4.0
    for amp in (1e-2, 1e-3, 1e-4):
        face = el.first_harmonic(Cycle.harmonic([amp], omega, SPEED))
        assert face.equivalent_damping[0, 0] == pytest.approx(
            4 * el.friction_force / (math.pi * amp * omega), rel=1e-12)
        assert face.equivalent_stiffness[0, 0] == 0.0
    zero = el.first_harmonic(Cycle.harmonic([0.0], omega, SPEED))
    assert zero.equivalent_damping[0, 0] == el.taylor().damping[0, 0]


@pytest.mark.parametrize("name", ["flange_ws1", "piecewise_spring", "yaw_damper",
                                  "lateral_dashpot"])
def test_first_harmonic_is_that_of_the_exact_force(model, name):
    # for these the equivalent stiffness is the first harmonic of the exact force over the
    # cycle (closed form, quadrature or the periodic solution): the force's own harmonics,
    # sampled at 1024 points (midpoint rule; O(1/P²) across the laws' kinks), agree with N û
    el = model.element(name)
    amp = 2.5 * float(SCALES[name][0][0]) if name != "yaw_damper" else 4e-3
    omega = 2 * math.pi * 3.0
    u_hat = np.array([amp * np.exp(0.7j)])
    face = el.first_harmonic(Cycle.harmonic(u_hat, omega, SPEED, points=1024))
    first = face.force_harmonics[1, 0]
    assert first == pytest.approx(face.stiffness[0, 0] * u_hat[0], rel=2e-4)
    assert abs(face.force_harmonics[0, 0]) < 1e-9 * abs(first)  # odd law: no mean
    assert face.force_harmonics.shape == (HIGHEST_HARMONIC + 1, 1)


def test_harmonic_cycle_and_samples():
    u_hat = np.array([2e-3 * np.exp(0.4j), 1e-3j])
    c = Cycle.harmonic(u_hat, 10.0, 30.0, points=64)
    back = Cycle.from_samples(c.u, 10.0, 30.0)
    np.testing.assert_allclose(back.u_hat, u_hat, rtol=1e-12)
    np.testing.assert_allclose(back.u_dot, c.u_dot, rtol=0, atol=1e-12 * np.abs(c.u_dot).max())
    with pytest.raises(ValueError, match="omega"):
        Cycle.harmonic(u_hat, 0.0, 30.0)


@pytest.mark.parametrize("irregularity", [0.0, 0.004])
@pytest.mark.slow
def test_compiled_rhs_equals_numpy_rhs(model, irregularity):
    f = reference_rhs(model, SPEED, irregularity, 15.0)
    p = rhs_parameters(model, SPEED, irregularity, 15.0)
    rng = np.random.default_rng(9)
    n = model.n_dof
    for _ in range(10):
        x = np.zeros(model.n_states)
        x[:n] = rng.normal(0.0, 3e-3, n)
        x[n:2 * n] = rng.normal(0.0, 5e-2, n)
        for w in model.wheelsets:
            x[w.i_y] = rng.uniform(-0.009, 0.009)
        for el in model.elements_of("maxwell"):
            x[model.state_slice(el)] = el.coordinates[0] @ x[:n] + rng.uniform(-1e-3, 1e-3)
        t = rng.uniform(0.0, 0.4)
        expected = f(t, x)
        got = np.empty_like(x)
        vehicle_rhs(t, x, p, got)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_packs_have_named_fields(model):
    for el in model.elements:
        pack = el.pack()
        assert isinstance(pack, el.Params) and pack._fields
        group = stack_packs(el.Params, [pack])
        numbers = [f for f in el.Params._fields if not isinstance(getattr(pack, f), np.ndarray)]
        assert list(group.scalars.dtype.names) == numbers


def test_unclaimed_and_bad_entries_are_named(model):
    raw = example_parameters()
    raw["dampers"][2]["series_stiffness"] = 1e6
    with pytest.raises(ValueError, match="dampers.lateral_dashpot"):
        railstab.load(raw)
    raw = example_parameters()
    raw["dampers"][0]["kind"] = "nope"
    with pytest.raises(ValueError, match="dampers.yaw_damper.kind: must be one of maxwell"):
        railstab.load(raw)
