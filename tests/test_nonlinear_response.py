"""Time histories of a run: wheelset motion, creep and normal forces, ΣY, EN 14363, the
single lateral irregularity.

Checks against independent quantities: ΣY equals the wheelset's share of the contact and
flange forces of the plain-NumPy model (``reference_rhs``); the creep forces of the saturating
SHE law never exceed μN (Shen, Hedrick & Elkins 1983); the normal load is Q / cos γ (the
model's vertical balance, ``railstab.vehicle.wheel_rail``); the EN 14363 limit is
(10 + P0/3)/2 kN with P0 the static wheelset load (EN 14363:2005/2016).
"""

import numpy as np
import pytest

from railstab.analysis.nonlinear import Perturbation, simulate
from railstab.analysis.nonlinear.irregular import run_rows
from railstab.validation.reference_rhs import reference_rhs
from railstab.vehicle.load import load
from railstab.vehicle.wheel_rail import (
    OUT_FX_L,
    OUT_FX_R,
    OUT_FY_L,
    OUT_FY_R,
    OUT_N_L,
    OUT_N_R,
)


@pytest.fixture(scope="module")
def hunting():
    model = load("bogie6", ["contact.flange_clearance=0.010"])
    return simulate(model, 70.0, 6.0, Perturbation(0.012))


def test_guiding_forces_equal_the_numpy_model(hunting):
    sim = hunting
    model = sim.model
    f = reference_rhs(model, sim.speed)
    sy = sim.guiding_force_sum()
    iy = [w.i_y for w in model.wheelsets]
    assert {el.kind for el in model.elements} == {"contact", "clearance_stop"}
    for k in range(0, sim.t.size, 250):
        # bogie6's only nonlinear elements on the wheelsets' lateral DOFs are the contact and
        # the flange: their generalized force there, from the NumPy faces, is ΣY
        force, _ = f.element_forces(float(sim.t[k]), sim.x[k])
        np.testing.assert_allclose(sy[k], force[iy], rtol=1e-10, atol=1e-6)
    assert np.abs(sy).max() > 20e3  # flange contact on a 14 mm cycle with 10 mm clearance


def test_creep_and_normal_forces(hunting):
    sim = hunting
    model = sim.model
    mu = model.params["contact"]["friction"]
    for k, w in enumerate(model.wheelsets):
        h = sim.contact_history(k)
        for fx, fy, nn in ((OUT_FX_L, OUT_FY_L, OUT_N_L), (OUT_FX_R, OUT_FY_R, OUT_N_R)):
            assert np.all(np.hypot(h[:, fx], h[:, fy]) <= mu * h[:, nn] * (1 + 1e-12))
        q = w.wheel_loads[0]
        assert np.all(h[:, OUT_N_L] >= q) and np.all(h[:, OUT_N_L] < 1.05 * q)
    assert sim.wheelset_lateral().shape == sim.wheelset_yaw().shape == (sim.t.size, 2)


def test_time_history_rows(hunting):
    rows = run_rows(hunting, every=100)
    assert len(rows) == (hunting.t.size + 99) // 100
    keys = set(rows[0])
    for name in ("t_s", "ws1.y_m", "ws1.psi_rad", "ws1.sum_Y_N", "ws2.N_left_N",
                 "ws2.Fx_right_N", "ws1.xi_left", "ws1.phi_right_1pm"):
        assert name in keys
    # every 100th sample of the run itself: the state, ΣY and the contact history
    sim, every = hunting, slice(None, None, 100)
    w1, w2 = sim.model.wheelsets
    column = {name: np.array([r[name] for r in rows]) for name in keys}
    assert column["t_s"] == pytest.approx(sim.t[every], rel=0, abs=0)
    assert column["ws1.y_m"] == pytest.approx(sim.x[every, w1.i_y], rel=0, abs=0)
    assert column["ws1.psi_rad"] == pytest.approx(sim.x[every, w1.i_psi], rel=0, abs=0)
    assert column["ws1.sum_Y_N"] == pytest.approx(sim.guiding_force_sum()[every, 0], rel=1e-12)
    h2 = sim.contact_history(1)
    assert column["ws2.N_left_N"] == pytest.approx(h2[every, OUT_N_L], rel=1e-12)
    assert column["ws2.Fx_right_N"] == pytest.approx(h2[every, OUT_FX_R], rel=1e-12)
    assert w2.name == "ws2"
    with pytest.raises(ValueError, match="every must be a positive integer"):
        run_rows(hunting, every=0)


def test_en14363_on_hunting_and_on_a_quiet_run(hunting):
    loud = hunting.en14363()
    assert loud.limit == pytest.approx(0.5 * (10e3 + 120e3 / 3.0))  # P0 = 2 x 60 kN
    assert loud.f0_hz == pytest.approx(hunting.classification.frequency_hz)
    quiet = simulate(hunting.model, 40.0, 6.0, Perturbation(0.003)).en14363()
    assert quiet.max_rms < 0.05 * loud.max_rms
    assert loud.exceeded and not quiet.exceeded


def test_single_lateral_irregularity():
    # a stable vehicle at rest on the track, excited only by one 5 mm full sine of 20 m:
    # the rails shift under the leading wheelset at once and under the trailing one 2a/V
    # later; the leading wheelset answers first; the motion then decays
    model = load("bogie6")
    speed = 40.0
    pert = Perturbation(0.0, irregularity_amplitude=0.005, irregularity_wavelength=20.0)
    sim = simulate(model, speed, 6.0, pert)
    y = sim.wheelset_lateral()
    shift = sim.rail_shift()
    lag = 2 * 1.25 / speed
    first = [float(sim.t[np.argmax(np.abs(y[:, k]) > 1e-4)]) for k in range(2)]
    assert first[0] < 0.03 and first[0] < first[1]  # the trailing one only through the frame
    start = [float(sim.t[np.argmax(shift[:, k] != 0.0)]) for k in range(2)]
    assert start[0] == pytest.approx(0.002) and start[1] == pytest.approx(lag, abs=0.002)
    passage = sim.t <= (20.0 + 2.5) / speed
    assert np.abs(y[passage]).max() > 1e-3
    assert np.all(shift[~passage] == 0.0)
    assert sim.classification.kind == "decaying"
    assert np.abs(y[-100:]).max() < 1e-5
    # relative to the rail the contact is what it would be on a straight track
    h = sim.contact_history(0)
    assert np.isfinite(h).all()
