"""The element protocol: every registered element type's faces held against each other.

One example vehicle carries an element of every registered type: bogie6 (conical wheels with
a flange: the contact, the dead-zone flange) with the ``example`` entry that every type built
from a section declares (a zero-clearance dead-zone spring, a force table from (0, 0), a
hydraulic yaw damper with blow-off and series stiffness, a friction element, a lateral dashpot
with blow-off, and whatever type is registered next: this file needs no edit for it). Per
element, with the type's ``example_scales`` for random samples:

- Taylor face = the central-difference Jacobian of the exact ``forces`` face at the
  equilibrium (O(h²): 1e-6 relative; on the conical wheels of the example the contact
  geometry is linear in y, so the table's own central difference in the Taylor face is exact);
- first-harmonic face -> Taylor face as the amplitude -> 0 (the describing function's
  small-amplitude limit, Gelb & Vander Velde 1968, ch. 1-2) — except Coulomb friction, whose
  first harmonic 4 F_f/(π A ω) (Den Hartog 1931) grows without bound while its Taylor face is
  the regularised (stuck) slope: held to its closed form instead;
- first-harmonic face = the first harmonic of the exact force, where the type says so;
- compiled kernel = NumPy ``forces`` to round-off (1e-12 of the largest force): two
  implementations of one law;
- the compiled right-hand side = the NumPy reference right-hand side (1e-12).
"""

import math

import numpy as np
import pytest

import railstab
from railstab.validation.reference_rhs import reference_rhs
from railstab.vehicle.elements import element_type, element_types
from railstab.vehicle.elements.base import HIGHEST_HARMONIC, Cycle, group_type, stack_packs
from railstab.vehicle.load import read_parameters
from railstab.vehicle.rhs import rhs_parameters, vehicle_rhs
from railstab.vehicle.spec import VEHICLE

SPEED = 40.0
#: elements of the host vehicle itself (not from an ``example`` entry) and their types: a
#: wheelset's contact and the flange of conical wheels (a dead zone with a clearance)
HOST_ELEMENTS = {"ws1": "contact", "flange_ws1": "clearance_stop"}


def example_parameters() -> dict:
    raw = read_parameters("bogie6")
    for section in ("stops", "dampers"):
        raw[section] = []
    for cls in element_types():
        if cls.example is not None:
            raw.setdefault(cls.section, []).append(dict(cls.example))
    return raw


#: element name -> its type, for every element the tests below take
CASES = {**HOST_ELEMENTS, **{cls.example["name"]: cls.kind for cls in element_types()
                            if cls.example is not None}}


@pytest.fixture(scope="module")
def model():
    return railstab.load(example_parameters())


def test_the_example_has_every_registered_type(model):
    kinds = {el.kind for el in model.elements}
    assert kinds == {cls.kind for cls in element_types()}
    assert {el.name for el in model.elements} >= set(CASES)
    for name, kind in CASES.items():
        assert model.element(name).kind == kind
    for cls in element_types():
        if cls.section is not None:
            assert cls.section in VEHICLE  # its section is in the vehicle-file schema
            assert cls.example["kind"] == cls.kind


def _samples(el, rng, count=40):
    su, sv, sz = (np.asarray(s, dtype=float) for s in el.example_scales)
    u = rng.uniform(-1.0, 1.0, (count, el.m)) * su
    ud = rng.uniform(-1.0, 1.0, (count, el.m)) * sv
    z = rng.uniform(-1.0, 1.0, (count, el.n_states)) * sz + (u if el.n_states else 0.0)
    return u, ud, np.asarray(z).reshape(count, el.n_states)


@pytest.mark.parametrize("name", list(CASES))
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


@pytest.mark.parametrize("name", list(CASES))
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


@pytest.mark.parametrize("name", [n for n, k in CASES.items()
                                  if element_type(k).harmonic_tends_to_taylor])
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


@pytest.mark.parametrize("name", [n for n, k in CASES.items()
                                  if element_type(k).harmonic_of_exact_law])
def test_first_harmonic_is_that_of_the_exact_force(model, name):
    # for these the equivalent stiffness is the first harmonic of the exact force over the
    # cycle (closed form, quadrature, the periodic solution or the contact's exact describing
    # function): the force's own harmonics, sampled at 1024 points (midpoint rule; O(1/P²)
    # across the laws' kinks), agree with N û, at the typical amplitudes of the type
    el = model.element(name)
    omega = 2 * math.pi * 3.0
    direction = np.array([1.0, 0.3 - 0.2j])[:el.m]
    u_hat = np.asarray(el.example_scales[0]) * direction * np.exp(0.7j)
    face = el.first_harmonic(Cycle.harmonic(u_hat, omega, SPEED, points=1024))
    first = face.force_harmonics[1]
    np.testing.assert_allclose(first, face.stiffness @ u_hat, rtol=0,
                               atol=2e-4 * np.abs(first).max())
    assert np.abs(face.force_harmonics[0]).max() < 1e-9 * np.abs(first).max()  # odd: no mean
    assert face.force_harmonics.shape == (HIGHEST_HARMONIC + 1, el.m)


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


def _index(raw, section, name):
    return next(i for i, item in enumerate(raw[section]) if item["name"] == name)


def test_an_entry_is_checked_against_its_own_kind_only():
    # a key of another type of the section is unknown for this kind: the message names the
    # section, the entry (name and index), the key and the keys this kind allows
    raw = example_parameters()
    i = _index(raw, "dampers", "lateral_dashpot")
    raw["dampers"][i]["series_stiffness"] = 1e6
    allowed = ", ".join(["name", "kind", *element_type("dashpot").fields.keys() - {"name"}])
    with pytest.raises(ValueError) as info:
        railstab.load(raw)
    message = str(info.value)
    assert message.startswith("dampers.lateral_dashpot.series_stiffness: unknown key for kind "
                              "dashpot")
    assert f"entry {i} of dampers" in message
    assert set(message.split("allowed for dashpot: ")[1].rstrip(")").split(", ")) == \
        set(allowed.split(", "))
    raw = example_parameters()
    raw["dampers"][0]["kind"] = "nope"
    with pytest.raises(ValueError, match=r"dampers\.\w+\.kind: must be one of .*maxwell"):
        railstab.load(raw)


def test_entries_without_kind_are_read_as_before_kinds():
    # vehicle files from before kinds: a stop with a force table is a table stop, any other
    # stop a dead zone; a damper without kind the Maxwell damper (docs/vehicle.md)
    raw = example_parameters()
    for section in ("stops", "dampers"):
        for item in raw[section]:
            if item["kind"] in ("clearance_stop", "table_stop", "maxwell"):
                del item["kind"]
    model = railstab.load(raw)
    for cls in element_types():
        if cls.example is not None:
            assert model.element(cls.example["name"]).kind == cls.kind
    # a kind-less dashpot entry is a Maxwell damper, which needs a series stiffness
    raw = example_parameters()
    del raw["dampers"][_index(raw, "dampers", "lateral_dashpot")]["kind"]
    with pytest.raises(ValueError, match=r"dampers\.lateral_dashpot\.series_stiffness: missing"):
        railstab.load(raw)
