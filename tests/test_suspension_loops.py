"""Force-displacement loops of single elements: exact cycle vs first-harmonic face.

Sources: the complex stiffness of a linear Maxwell element, k* = k_s iωc/(k_s + iωc) (the
standard viscoelastic result, used for yaw dampers by Alonso, Giménez & Gómez, Veh. Syst. Dyn.
49, 2011); Coulomb friction's first harmonic 4 F_f/π, i.e. c_eq = 4 F_f/(π A ω) (Den Hartog
1931); the dead-zone describing function k [1 - (2/π)(asin r + r sqrt(1 - r²))], r = c/A
(Gelb & Vander Velde 1968, ch. 2); the bump-stop table of the Manchester coach (Iwnicki 1998).
The exact cycles come from ``element_loop`` (NumPy laws, periodic solution by shooting with
solve_ivp on the element's NumPy forces face), independent of the compiled periodic solution
behind the damper's ``first_harmonic``.
Tolerances: on smooth cycles both periodic solutions are accurate to ~1e-9, so their harmonics
agree to 1e-7; across the kink of the blow-off the face's fixed-step RK4 (512 steps per period)
is accurate to ~2e-5, and a rectangle rule over a cycle with kinks (blow-off, table
breakpoints) to O(h²).
"""

import math

import numpy as np
import pytest

import railstab
from railstab.analysis.quasilinear import equivalent_matrices
from railstab.validation.element_loop import element_loop, element_names
from railstab.vehicle.builtin import YAW_DAMPER
from railstab.vehicle.elements.base import Cycle
from railstab.vehicle.load import read_parameters


def _harmonics(loop):
    """In-phase and quadrature first harmonic of the sampled exact cycle: (k, c)."""
    f, th = loop.force, loop.theta
    omega = 2 * math.pi * loop.frequency
    return (2 * np.mean(f * np.sin(th)) / loop.amplitude,
            2 * np.mean(f * np.cos(th)) / (loop.amplitude * omega))


@pytest.fixture(scope="module")
def coach_yd():
    return railstab.load("coach_yd")


def test_element_names(coach_yd):
    names = element_names(coach_yd)
    assert names == ["bump_stop_frame1", "bump_stop_frame2", "yaw_damper_frame1",
                     "yaw_damper_frame1_mirror", "yaw_damper_frame2", "yaw_damper_frame2_mirror"]
    with pytest.raises(ValueError, match="no element 'nope'.*yaw_damper_frame1"):
        element_loop(coach_yd, "nope", 1e-3, 5.0)


@pytest.mark.parametrize("amp,freq", [(2e-4, 5.0), (5e-4, 8.0)])
def test_linear_range_loop_is_the_complex_stiffness_ellipse(coach_yd, amp, freq):
    # below the blow-off the damper is a linear Maxwell element: its cycle is exactly the
    # ellipse of k* = k_s iωc1/(k_s + iωc1)
    loop = element_loop(coach_yd, "yaw_damper_frame1", amp, freq)
    assert loop.blowoff_active is False
    ks, c1, w = YAW_DAMPER["series_stiffness"], YAW_DAMPER["damping"], 2 * math.pi * freq
    k_star = ks * 1j * w * c1 / (ks + 1j * w * c1)
    k, c = _harmonics(loop)
    assert k == pytest.approx(k_star.real, rel=1e-7)
    assert c == pytest.approx(k_star.imag / w, rel=1e-7)
    np.testing.assert_allclose(loop.force, loop.equivalent_force, rtol=0,
                               atol=1e-6 * loop.peak_force)


@pytest.mark.parametrize("amp,freq", [(2e-3, 5.0), (4e-3, 7.5),
                                      pytest.param(1e-2, 2.0, marks=pytest.mark.slow)])
def test_blowoff_loop_harmonics_equal_the_first_harmonic_face(coach_yd, amp, freq):
    # the face integrates the cycle by RK4 at PERIOD_STEPS = 512 per period: across the kink
    # of the blow-off its error is ~2e-5 (it falls as h² with more steps); hence 1e-4
    loop = element_loop(coach_yd, "yaw_damper_frame1", amp, freq, samples=5000)
    assert loop.blowoff_active is True
    k, c = _harmonics(loop)
    assert loop.equivalent_stiffness == pytest.approx(k, rel=1e-4)
    assert loop.equivalent_damping == pytest.approx(c, rel=1e-4)
    # energy balance: the ellipse dissipates what the exact cycle dissipates
    assert loop.equivalent_dissipated_energy == pytest.approx(loop.dissipated_energy, rel=1e-4)
    # the blow-off limits the force: at most F_b + c2 × (peak dashpot velocity ≤ A ω)
    fb, c2 = YAW_DAMPER["blowoff_force"], YAW_DAMPER["damping_after"]
    assert fb < loop.peak_force <= fb + c2 * amp * 2 * math.pi * freq
    # and it dissipates less than the linear element would (c_eq below the linear c_eq)
    ks, c1, w = YAW_DAMPER["series_stiffness"], YAW_DAMPER["damping"], 2 * math.pi * freq
    assert loop.equivalent_damping < (ks * 1j * w * c1 / (ks + 1j * w * c1)).imag / w


def test_first_harmonic_tends_to_taylor_as_amplitude_vanishes(coach_yd):
    # the Maxwell element's Taylor face (k_s, c1) as complex stiffness
    # k* = k_s iωc1/(k_s + iωc1), c1 = YAW_DAMPER["damping"]
    d = coach_yd.elements_of("maxwell")[0]
    ks, c1 = YAW_DAMPER["series_stiffness"], YAW_DAMPER["damping"]
    w = 2 * math.pi * 6.0
    k_star = ks * 1j * w * c1 / (ks + 1j * w * c1)
    assert d.taylor().complex_stiffness(w, 1.0)[0, 0] == pytest.approx(k_star, rel=1e-12)
    for amp in (1e-5, 1e-6):
        face = d.first_harmonic(Cycle.harmonic([amp], w, 1.0))
        assert face.equivalent_stiffness[0, 0] == pytest.approx(k_star.real, rel=1e-8)
        assert face.equivalent_damping[0, 0] == pytest.approx(k_star.imag / w, rel=1e-8)


@pytest.mark.parametrize("amp", [0.03, 0.045, 0.07])
def test_bump_stop_loop(coach_yd, amp):
    # a stop is elastic: its loop is a curve without area, its first harmonic a stiffness
    loop = element_loop(coach_yd, "bump_stop_frame1", amp, 1.0)
    k, c = _harmonics(loop)
    assert loop.equivalent_damping == 0.0
    assert abs(loop.dissipated_energy) < 1e-9 * loop.peak_force * amp
    assert loop.equivalent_stiffness == pytest.approx(k, rel=1e-4)
    assert abs(c) < 1e-9 * k
    # the Manchester stop (Iwnicki 1998) carries nothing inside its 25 mm clearance
    assert loop.force[np.abs(loop.displacement) < 0.025].max() == 0.0


def test_dead_zone_stop_loop_against_gelb():
    model = railstab.load("bogie6")  # conical wheels with a dead-zone flange at 6 mm
    stop = model.element("flange_ws1")
    c, k = stop.clearance, stop.stiffness
    for amp in (0.008, 0.012):
        loop = element_loop(model, stop.name, amp, 4.0, samples=4000)
        r = c / amp
        gelb = k * (1 - 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r)))
        assert _harmonics(loop)[0] == pytest.approx(gelb, rel=1e-5)
        assert loop.equivalent_stiffness == pytest.approx(gelb, rel=1e-12)


def test_friction_loop_against_den_hartog():
    raw = read_parameters("coach")
    raw["dampers"] = [{"name": "fr", "kind": "friction", "between": ["frame1", "ws1"],
                       "at": [10.78, 1.0, 0.46], "direction": "y", "friction_force": 1.5e3,
                       "regularisation_velocity": 1e-4}]
    model = railstab.load(raw)
    amp, freq = 3e-3, 5.0
    loop = element_loop(model, "fr", amp, freq, samples=20000)
    w = 2 * math.pi * freq
    assert loop.equivalent_stiffness == 0.0
    assert loop.equivalent_damping == pytest.approx(4 * 1.5e3 / (math.pi * amp * w), rel=1e-12)
    # the ideal Coulomb cycle is the rectangle: energy 4 F_f A = π c_eq ω A²
    coulomb = float(np.sum(loop.coulomb_force * loop.velocity) * (2 * math.pi / w) / 20000)
    assert coulomb == pytest.approx(4 * 1.5e3 * amp, rel=1e-3)
    assert loop.equivalent_dissipated_energy == pytest.approx(4 * 1.5e3 * amp, rel=1e-12)
    # the tanh regularisation loses a fraction ~ v_r/(A ω) = 1e-3 of it
    assert loop.dissipated_energy == pytest.approx(coulomb, rel=5e-3)
    assert loop.dissipated_energy < coulomb


@pytest.mark.slow
def test_quasilinear_bookkeeping_matches_the_loop(coach_yd):
    # the per-damper entry of the quasilinear coefficients (amplitude |t.Q|, the hunting ω)
    # equals the element loop at that amplitude and frequency
    from railstab.analysis.linear import eigen

    speed = 90.0
    mode = eigen(coach_yd, speed).hunting_mode()
    ws_y = [w.i_y for w in coach_yd.wheelsets]
    shape = mode.shape * (0.004 / np.abs(mode.shape[ws_y]).max())
    omega = abs(mode.eigenvalue.imag)
    _, _, coefficients = equivalent_matrices(coach_yd, speed, shape, omega)
    for d in coach_yd.elements_of("maxwell"):
        entry = coefficients[d.name]
        assert entry["amplitude_m"] == pytest.approx(abs(complex(d.coordinates[0] @ shape)),
                                                     rel=1e-12)
        loop = element_loop(coach_yd, d.name, entry["amplitude_m"], omega / (2 * math.pi))
        assert entry["equivalent_stiffness"] == pytest.approx(loop.equivalent_stiffness,
                                                              rel=1e-12)
        assert entry["peak_force"] == pytest.approx(loop.peak_force, rel=2e-3)
        assert entry["blowoff_active"] == loop.blowoff_active


def test_bad_loop_input(coach_yd):
    with pytest.raises(ValueError, match="amplitude"):
        element_loop(coach_yd, "yaw_damper_frame1", 0.0, 5.0)
    with pytest.raises(ValueError, match="frequency"):
        element_loop(coach_yd, "yaw_damper_frame1", 1e-3, -1.0)
    with pytest.raises(ValueError, match="samples"):
        element_loop(coach_yd, "yaw_damper_frame1", 1e-3, 5.0, samples=3)
