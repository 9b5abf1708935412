"""Gauge and cross-level irregularities in time integration (issue 21, items 1-2).

Sources: the contact table itself looked up at each wheel's own rail (y ∓ g/2, an independent
NumPy interpolation), the closed forms of a conical wheelset (Δr = 2λy whatever the gauge; the
flange of clearance C meets the rail at y = C + g/2), the static balance of the linearised
wheelset under the tilted normal loads -(Q_L + Q_R) c / (2 b0) (Taylor faces, an independent
linearisation), and the plain-NumPy reference right-hand side (validation/reference_rhs.py).
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from railstab import load
from railstab.analysis.nonlinear import simulate
from railstab.geometry.tables import COL_GAMMA_LEFT, COL_GAMMA_RIGHT, COL_YC_LEFT, COL_YC_RIGHT
from railstab.numerics.integrate import integrate
from railstab.track import TrackIrregularity
from railstab.validation.reference_rhs import reference_rhs
from railstab.vehicle.elements.base import stack_packs
from railstab.vehicle.rhs import rhs_parameters, vehicle_rhs
from railstab.vehicle.wheel_rail import OUT_XI_L, OUT_XI_R


def _element(model, kind):
    return next(el for el in model.elements if el.kind == kind and el.track_wheelset == 0)


def _kernel(el, u):
    """The element's compiled kernel on coordinates ``u`` (P, m + 2) at rest."""
    params = stack_packs(type(el).Params, [el.pack()] * u.shape[0])
    f = np.zeros_like(u)
    el.kernel(params, u, np.zeros_like(u), np.zeros((u.shape[0], 0)), 40.0, f,
              np.zeros((u.shape[0], 0)))
    return f[:, :el.m]


def _interp(table, column, y):
    grid = table.y_min + table.dy * np.arange(table.n)
    return np.interp(y, grid, table.data[:, column])


@pytest.mark.parametrize("name,changes", [("bogie6", 1e-7), ("coach", 1e-2)])
def test_gauge_widening_moves_each_wheel_to_its_own_rail(name, changes):
    # without spin, at rest (η = 0) the lateral force is the normal loads' only,
    # F_y = -Q_L tan γ_L(y - g/2) + Q_R tan γ_R(y + g/2) (N = Q / cos γ); on cones the two
    # shifts nearly cancel (γ almost linear in y), on S1002 / 60E1 they do not
    model = load(name, ["contact.spin=false"])
    el = _element(model, "contact")
    dg = 0.004
    y = np.linspace(-0.004, 0.004, 17)
    u = np.zeros((y.size, 4))
    u[:, 0], u[:, 2] = y, dg
    got = -_kernel(el, u)[:, 0]
    table = model.contact.table
    q_l, q_r = el.wheel_loads
    expected = (-q_l * np.tan(_interp(table, COL_GAMMA_LEFT, y - dg / 2))
                + q_r * np.tan(_interp(table, COL_GAMMA_RIGHT, y + dg / 2)))
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * q_l)
    nominal = -_kernel(el, np.column_stack((y, np.zeros((y.size, 3)))))[:, 0]
    assert np.max(np.abs(got - nominal)) > changes * q_l  # the gauge did change the force


def test_flange_contact_begins_at_clearance_plus_half_the_widening():
    model = load("bogie6")
    el = _element(model, "clearance_stop")
    c, k, dg = el.clearance, el.stiffness, 0.004
    edge = c + dg / 2
    y = np.array([edge - 1e-6, edge + 1e-4, -edge + 1e-6, -edge - 1e-4, 0.0])
    u = np.column_stack((y, np.full(y.size, dg), np.zeros(y.size)))
    f = _kernel(el, u)[:, 0]
    np.testing.assert_allclose(f, [0.0, k * 1e-4, 0.0, -k * 1e-4, 0.0], rtol=1e-9, atol=0.0)
    # and a narrowing closes the clearance by as much
    u[:, 1] = -dg
    y_in = c - dg / 2 + 1e-4
    u[0, 0] = y_in
    assert _kernel(el, u[:1])[0, 0] == pytest.approx(k * 1e-4, rel=1e-9)
    # the NumPy face agrees
    np.testing.assert_allclose(el.forces(u[:, :1], u[:, :1] * 0, None, 40.0,
                                         track=(u[:, 1], u[:, 2]))[0][:, 0],
                               _kernel(el, u)[:, 0], rtol=1e-12)


def test_conical_rolling_radius_difference_does_not_depend_on_the_gauge():
    # conical wheels, r = r0 ± λ (y ∓ g/2): Δr = 2 λ y (Wickens 2003, ch. 2) for any g
    model = load("wheelset", ["contact.wheelset_spin=fixed"])
    sf, w = model.contact, model.wheelsets[0]
    lam, r0 = float(model.params["contact"]["conicity"]), sf.rolling_radius
    y = np.linspace(-0.005, 0.005, 11)
    for dg in (0.0, 0.006, -0.004):
        out = sf.forces(y, 0.0, 0.0, 0.0, 30.0, w.wheel_loads, gauge=np.full(y.size, dg))
        delta_r = r0 * (out[:, OUT_XI_R] - out[:, OUT_XI_L])
        np.testing.assert_allclose(delta_r, 2.0 * lam * y, rtol=0, atol=1e-12)


def test_constant_cross_level_settles_on_the_static_offset():
    # the `wheelset` built-in (lateral spring k, yaw springs, linear creep, no gravitational
    # stiffness): the rail plane rolled by φ_c = c / (2 b0) pushes it by -(Q_L + Q_R) φ_c;
    # the linear limit is the static balance (K + Tᵀ K_contact T) q = F of the Taylor faces
    model = load("wheelset")
    w = model.wheelsets[0]
    table = model.contact.table
    b0 = 0.5 * (_interp(table, COL_YC_LEFT, 0.0) - _interp(table, COL_YC_RIGHT, 0.0))
    assert b0 == pytest.approx(float(model.params["contact"]["contact_half_distance"]),
                               rel=1e-6)
    c = 0.003
    phi_c = c / (2.0 * b0)
    force = -sum(w.wheel_loads) * phi_c
    el = _element(model, "contact")
    u = np.array([[0.0, 0.0, 0.0, c]])
    assert -_kernel(el, u)[0, 0] == pytest.approx(force, rel=1e-12)
    k_total = model.stiffness.copy()
    for e in model.elements:
        t = e.coordinates
        k_total += t.T @ np.atleast_2d(e.taylor().stiffness) @ t
    load_vector = np.zeros(model.n_dof)
    load_vector[w.i_y] = force
    q_static = np.linalg.solve(k_total, load_vector)
    speed, length = 20.0, 200.0
    s = np.arange(0.0, length + 1.0, 1.0)
    zero = np.zeros(s.size)
    level = np.where(s >= 2.0, c, 0.0)
    track = TrackIrregularity(s, zero, zero, level, zero)
    sim = simulate(model, speed, 6.0, x0=np.zeros(model.n_states), track=track)
    assert sim.status == "OK"
    np.testing.assert_allclose(sim.x[-1, :model.n_dof], q_static, rtol=2e-3,
                               atol=2e-3 * abs(q_static[w.i_y]))
    assert abs(q_static[w.i_y]) > 1e-5  # a real offset [m]


@pytest.mark.parametrize("name", ["bogie6", "coach"])
def test_compiled_equals_numpy_rhs_with_gauge_and_cross_level(name):
    model = load(name)
    speed = 50.0
    # FRA class 6 (the ERRI spectra have no gauge): gauge and cross-level of ~7 mm peak
    track = TrackIrregularity.from_spectrum("fra-6", 80.0, 3)
    assert np.abs(track.gauge).max() > 3e-3 and np.abs(track.cross_level).max() > 3e-3
    f = reference_rhs(model, speed, track=track)
    p = rhs_parameters(model, speed, **track.applied_arrays())
    rng = np.random.default_rng(11)
    n = model.n_dof
    for _ in range(12):
        x = np.zeros(model.n_states)
        x[:n] = rng.normal(0.0, 3e-3, n)
        x[n:2 * n] = rng.normal(0.0, 5e-2, n)
        for w in model.wheelsets:
            x[w.i_y] = rng.uniform(-0.008, 0.008)
            x[w.i_psi] = rng.normal(0.0, 2e-3)
        t = rng.uniform(0.1, 1.0)
        expected = f(t, x)
        got = np.empty_like(x)
        vehicle_rhs(t, x, p, got)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-11 * np.abs(expected).max())
        # the gauge and the cross-level each act: without either the right-hand side differs
        for drop in ("gauge", "cross_level"):
            arrays = {k: v for k, v in track.applied_arrays().items() if k != drop}
            other = np.empty_like(x)
            vehicle_rhs(t, x, rhs_parameters(model, speed, **arrays), other)
            assert np.max(np.abs(other - got)) > 1e-6 * np.abs(got).max()


def test_zero_gauge_and_cross_level_are_bit_for_bit_the_alignment_only_run():
    model = load("coach")
    speed = 40.0
    track = TrackIrregularity.from_spectrum("erri-high", 80.0, 2)
    empty = rhs_parameters(model, speed, alignment=track.arrays())
    zeros = np.zeros_like(track.gauge)
    tp = empty.model.path._replace(gauge_y=zeros, cross_y=zeros.copy())
    filled = empty._replace(model=empty.model._replace(path=tp))
    assert filled.model.path.gauge_y.size == track.gauge.size
    x0 = np.zeros(model.n_states)
    a = integrate(vehicle_rhs, empty, x0, 0.5, dt_out=0.005)
    b = integrate(vehicle_rhs, filled, x0, 0.5, dt_out=0.005)
    assert np.max(np.abs(np.asarray(a.y))) > 1e-5  # the alignment moved the vehicle
    assert np.array_equal(np.asarray(a.y), np.asarray(b.y))
    assert np.array_equal(np.asarray(a.t), np.asarray(b.t))


def test_cli_components_change_the_guiding_forces_and_bad_components_exit_2(cli, tmp_path):
    # erri-high has no gauge (docs/track.md): the difference is its cross-level's
    base = ["simulate", "coach", "--speed", "160km/h", "--spectrum", "erri-high", "--seed",
            "1", "--time", "2"]
    sum_y = {}
    for comps in ("alignment", "alignment,gauge,cross_level"):
        path = tmp_path / f"{comps.count(',')}.csv"
        code, out, err = cli(*base, "--components", comps, "-o", str(path))
        assert code == 0, err
        with path.open() as fh:
            rows = list(csv.DictReader(fh))
        sum_y[comps] = np.array([[float(r[k]) for k in r if k.endswith(".sum_Y_N")]
                                 for r in rows])
    a, b = sum_y["alignment"], sum_y["alignment,gauge,cross_level"]
    assert a.shape == b.shape and a.shape[1] == 4
    assert np.max(np.abs(a - b)) > 0.01 * np.max(np.abs(a))  # the components are applied
    code, out, err = cli(*base, "--components", "alignment,level")
    assert code == 2
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "--components" in lines[0] and "'level'" in lines[0]


def test_wheel_forces_carry_the_guiding_force_on_gauge_and_cross_level():
    # ΣY from the elements' exact forces (contact and flange, each at its own rail) equals
    # Y_left + Y_right of the wheel forces, with each wheel's γ at y ∓ g/2 and its share of
    # the tilted loads; the flange part goes on the wheel it pushes
    from railstab.analysis.nonlinear.irregular import run_on_track, track_quantities

    model = load("bogie6")
    track = TrackIrregularity.from_spectrum("fra-6", 200.0, 5)
    sim = run_on_track(model, 30.0, track, 150.0)
    assert sim.status == "OK"
    tq = track_quantities(sim)
    np.testing.assert_allclose(tq.Y.sum(axis=2), tq.sum_y, rtol=1e-9, atol=1e-6)
    gauge, cross = sim.rail_gauge_and_cross_level()
    assert np.abs(gauge).max() > 1e-3 and np.abs(cross).max() > 1e-3
