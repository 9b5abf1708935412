"""``result.plot()`` on every result type: the Figure of the plotting function the CLI uses.

Each result is small: computed where that is cheap (the Wickens wheelset, a short run, a cone
on a rail crown, a harmonic oscillator, synthetic ΣY signals) and hand-made from the result
classes otherwise (the plots read nothing but the fields). The checks compare what is drawn
with the result's own arrays, and with closed forms where there is one.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

import railstab
from railstab.analysis.status import PointStatus, Status
from railstab.units import KMH


def _line(ax, label):
    """The line of ``ax`` with legend label ``label``."""
    return next(ln for ln in ax.lines if ln.get_label() == label)


@pytest.fixture(scope="module")
def wickens():
    return railstab.load("wickens")


# ------------------------------------------------------------------------------ linear

def test_linear_critical_speed_plot_is_its_root_locus(wickens):
    from railstab.analysis.linear import critical_speed

    result = critical_speed(wickens)
    speeds = np.linspace(60.0, 130.0, 15)
    fig = result.plot(wickens, speeds)
    assert isinstance(fig, Figure)
    locus, damping, freq = fig.axes[:3]
    assert locus.get_xlabel() == "Re λ [1/s]"
    assert damping.get_xlabel() == freq.get_xlabel() == "speed [km/h]"
    # every mode line runs over the speeds asked for, in km/h
    for ln in damping.lines[:-2]:
        np.testing.assert_allclose(ln.get_xdata(), speeds * KMH)
    # the dashed line is the critical speed, and the least damped mode's damping changes
    # sign there (Hopf point: zero damping), within the 5 m/s grid
    v_crit = result.critical_speed_ms * KMH
    assert damping.lines[-1].get_xdata()[0] == pytest.approx(v_crit)
    zeta = np.array([ln.get_ydata() for ln in damping.lines[:-2]])
    least = zeta[np.argmin(zeta.min(axis=1))]
    k = int(np.flatnonzero(np.diff(np.sign(least)))[0])
    assert speeds[k] * KMH <= v_crit <= speeds[k + 1] * KMH


# ------------------------------------------------------------------------------ nonlinear

def test_simulation_plot_draws_the_wheelset_histories(wickens):
    from railstab.analysis.criterion import ResponseClassification
    from railstab.analysis.nonlinear import Perturbation
    from railstab.analysis.nonlinear.simulation import Simulation

    # a prescribed 1 mm, 2 Hz sway of both wheelsets (no time integration: no JIT compile)
    t = np.linspace(0.0, 1.0, 101)
    x = np.zeros((t.size, wickens.n_states))
    for w in wickens.wheelsets:
        x[:, w.i_y] = 1e-3 * np.sin(2 * np.pi * 2.0 * t)
    sim = Simulation(wickens, 30.0, t, x, ResponseClassification("limit_cycle", 1e-3, 2.0,
                                                                 0.0, 2),
                     "OK", "", Perturbation(0.001, shape="uniform"), 0)
    fig = sim.plot(title="run")
    top, yaw, sum_y = fig.axes
    assert len(top.lines) >= len(wickens.wheelsets)
    np.testing.assert_array_equal(top.lines[0].get_xdata(), t)
    np.testing.assert_allclose(top.lines[1].get_ydata(), np.sin(2 * np.pi * 2.0 * t))
    np.testing.assert_allclose(yaw.lines[0].get_ydata(), 0.0)
    assert "108.0 km/h: limit_cycle" in top.get_title()
    assert (top.get_ylabel(), sum_y.get_ylabel(), sum_y.get_xlabel()) == (
        "lateral y [mm]", "ΣY [kN]", "time [s]")


def test_integration_result_plot_follows_the_closed_form():
    from railstab.numerics.integrate import integrate_reference

    # y'' = -ω² y from y(0) = 1: y = cos ωt, y' = -ω sin ωt
    omega = 2.0 * np.pi
    run = integrate_reference(lambda t, y: np.array([y[1], -omega ** 2 * y[0]]),
                              np.array([1.0, 0.0]), 2.0, 0.01)
    fig = run.plot(labels=["y", "dy/dt"])
    ax = fig.axes[0]
    t = _line(ax, "y").get_xdata()
    np.testing.assert_allclose(_line(ax, "y").get_ydata(), np.cos(omega * t), atol=1e-7)
    np.testing.assert_allclose(_line(ax, "dy/dt").get_ydata(), -omega * np.sin(omega * t),
                               atol=1e-6)
    assert ax.get_xlabel() == "time [s]"
    with pytest.raises(ValueError, match="states: index 5"):
        run.plot(states=[5])


def _runs(speeds, hunting, amplitude=0.004):
    return tuple({"speed_ms": v, "hunting": h, "kind": "limit_cycle" if h else "decaying",
                  "amplitude_m": amplitude if h else 1e-6} for v, h in zip(speeds, hunting,
                                                                          strict=True))


def test_nonlinear_and_refined_critical_speed_plots_show_the_runs_and_bracket():
    from railstab.analysis.nonlinear.search import NonlinearCriticalSpeed
    from railstab.analysis.quasilinear.refine import RefinedFold

    runs = _runs([40.0, 60.0, 50.0, 45.0], [False, True, True, False])
    nonlinear = NonlinearCriticalSpeed(critical_speed_ms=47.5, status=Status.FOUND, message="m",
                                       tolerance_ms=2.5, bracket_ms=(45.0, 50.0), runs=runs)
    refine_runs = tuple({"speed_ms": r["speed_ms"], "hunting": r["hunting"],
                         "start_amplitude_m": 0.003,
                         "classification": {"kind": r["kind"], "amplitude_m": r["amplitude_m"]}}
                        for r in runs)
    refined = RefinedFold(critical_speed_ms=47.5, status=Status.FOUND, message="m",
                          bracket_ms=(45.0, 50.0), runs=refine_runs)
    for result in (nonlinear, refined):
        ax = result.plot().axes[0]
        hunting = _line(ax, "hunting")
        np.testing.assert_allclose(hunting.get_xdata(), [50.0 * KMH, 60.0 * KMH])
        np.testing.assert_allclose(hunting.get_ydata(), [4.0, 4.0])
        np.testing.assert_allclose(_line(ax, "decaying").get_ydata(), [0.0, 0.0])
        crit = _line(ax, "critical speed 171.0 km/h")
        assert crit.get_xdata()[0] == pytest.approx(47.5 * KMH)
        assert ax.patches[0].get_label() == "final bracket"
        assert ax.get_xlabel() == "speed [km/h]"
    # on an axes of the caller's figure
    from railstab.plots.figure import subplots

    fig, axes = subplots(1, 2, figsize=(8, 3))
    assert nonlinear.plot(ax=axes[1]) is fig and axes[1].lines


def test_bifurcation_diagram_plot_draws_the_chains():
    from railstab.analysis.nonlinear import BifurcationDiagram

    points = tuple({"direction": d, "speed_ms": v, "kind": k, "amplitude_m": a,
                    "status": "OK", "hunting": k != "decaying"}
                   for d, v, k, a in (("down", 60.0, "limit_cycle", 0.006),
                                      ("down", 55.0, "limit_cycle", 0.005),
                                      ("down", 50.0, "decaying", 1e-5)))
    diagram = BifurcationDiagram("made-up", points, 58.0, {"flange_clearance_m": 0.006})
    ax = diagram.plot().axes[0]
    down = _line(ax, "speed lowered (down)")
    np.testing.assert_allclose(down.get_xdata(), [180.0, 198.0, 216.0])
    np.testing.assert_allclose(down.get_ydata(), [0.0, 5.0, 6.0])
    # the linear critical speed of the diagram is drawn by default
    assert _line(ax, "linear: 209 km/h").get_xdata()[0] == pytest.approx(58.0 * KMH)
    assert ax.get_ylabel() == "limit-cycle amplitude, wheelset lateral [mm]"


def test_clearance_sweep_plot_draws_both_methods():
    from railstab.analysis.nonlinear.diagram import ClearanceSweep

    rows = tuple({"clearance_mm": c, "linear_critical_speed_ms": 62.4,
                  "nonlinear_critical_speed_ms": v, "tolerance_ms": 0.25}
                 for c, v in ((1.0, 62.6), (10.0, 53.3)))
    ax = ClearanceSweep("made-up", rows).plot().axes[0]
    linear = _line(ax, "linear (Taylor)")
    np.testing.assert_allclose(linear.get_xdata(), [1.0, 10.0])
    np.testing.assert_allclose(linear.get_ydata(), [62.4 * KMH] * 2)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("flange clearance [mm]",
                                                  "critical speed [km/h]")


def test_en14363_plots_match_the_sine_rms():
    from railstab.analysis.nonlinear.en14363 import assess_running_stability
    from railstab.analysis.nonlinear.response import en14363_instability

    fs, speed = 200.0, 50.0
    t = np.arange(0.0, 10.0, 1.0 / fs)
    sy = np.column_stack([8e3 * np.sin(2 * np.pi * 5 * t), 2e3 * np.sin(2 * np.pi * 5 * t)])
    assessment = assess_running_stability(t, speed, sum_y=sy, static_wheelset_load=160e3)
    fig = assessment.plot()
    assert len(fig.axes) == len(assessment.results)
    ax = fig.axes[0]  # the ΣY sliding rms first
    # the rms of a sine of amplitude A is A / √2: 8 kN -> 5.657 kN (away from the record ends)
    rms = ax.lines[0].get_ydata()
    assert np.median(rms) == pytest.approx(8.0 / np.sqrt(2.0), rel=0.02)
    assert ax.get_ylabel() == "[kN]"
    one = assessment["sum_y_rms"].plot()
    np.testing.assert_allclose(one.axes[0].lines[0].get_ydata(), rms)
    assert one.axes[0].get_xlabel() == "distance [m] (window centre)"

    result = en14363_instability(t, sy, speed, 160e3)
    ax = result.plot().axes[0]
    np.testing.assert_array_equal(ax.lines[0].get_xdata(), result.window_start)
    assert np.median(ax.lines[0].get_ydata()) == pytest.approx(8.0 / np.sqrt(2.0), rel=0.02)
    # EN 14363: (ΣY)_rms,lim = (10 kN + P0/3) / 2, 31.67 kN at P0 = 160 kN
    assert ax.lines[-1].get_ydata()[0] == pytest.approx(0.5 * (10.0 + 160.0 / 3.0))
    assert ax.get_ylabel() == "ΣY sliding rms [kN]"


# ------------------------------------------------------------------------------ quasilinear

def _point(history, speed=60.0):
    from railstab.analysis.quasilinear.point import QuasilinearPoint

    return QuasilinearPoint(speed=speed, amplitude=0.003, mode=None, iterations=len(history),
                            status=PointStatus.CONVERGED, history=tuple(history),
                            reference_wheelset="w1",
                            stiffness=np.zeros((1, 1)), damping=np.zeros((1, 1)), motion=None)


def test_quasilinear_point_plot_is_its_convergence_history():
    history = [{"iteration": i, "eigenvalue": [0.0, 12.0], "speed_ms": 60.0 + 1.0 / (i + 1),
                "frequency_hz": 2.0 + 0.1 * i, "residual": 10.0 ** -i} for i in range(4)]
    fig = _point(history).plot()
    speed, freq, residual = fig.axes
    np.testing.assert_allclose(speed.lines[0].get_ydata(), [h["speed_ms"] * KMH
                                                            for h in history])
    np.testing.assert_allclose(residual.lines[0].get_ydata(), [1.0, 0.1, 0.01, 0.001])
    assert speed.get_ylabel() == "speed [km/h]" and freq.get_ylabel() == "frequency [Hz]"


def _branch():
    from railstab.analysis.quasilinear.branch import QuasilinearBranch

    amps = np.array([1e-3, 3e-3, 5e-3, 7e-3])
    speeds = np.array([60.0, 50.0, 55.0, 62.0])
    return QuasilinearBranch(amps, speeds, np.full(4, 2.0), np.ones(4, bool),
                             np.array([False, False, True, True]), results=())


def test_quasilinear_branch_and_critical_speed_plots_draw_the_branch():
    from railstab.analysis.quasilinear.critical import QuasilinearCriticalSpeed

    branch = _branch()
    for fig in (branch.plot(linear_speed_ms=60.0),
                QuasilinearCriticalSpeed(critical_speed_ms=50.0, status=Status.FOUND, message="m",
                                         branch=branch).plot(linear_speed_ms=60.0)):
        ax = fig.axes[0]
        np.testing.assert_allclose(ax.lines[0].get_xdata(), branch.speeds * KMH)
        np.testing.assert_allclose(ax.lines[0].get_ydata(), branch.amplitudes * 1e3)
        fold = _line(ax, "fold 180.0 km/h")
        np.testing.assert_allclose(fold.get_xydata(), [[180.0, 3.0]])
        assert (ax.get_xlabel(), ax.get_ylabel()) == ("speed [km/h]",
                                                      "wheelset lateral amplitude [mm]")
    # at one amplitude there is no branch: the point's convergence instead
    history = [{"iteration": 0, "eigenvalue": [0.0, 12.0], "speed_ms": 50.0,
                "frequency_hz": 2.0, "residual": 1e-9}]
    one = QuasilinearCriticalSpeed(critical_speed_ms=50.0, status=Status.FOUND, message="m",
                                   point=_point(history, 50.0))
    assert one.plot().axes[1].get_ylabel() == "frequency [Hz]"
    with pytest.raises(ValueError, match="point: None"):
        QuasilinearCriticalSpeed(critical_speed_ms=None, status=Status.NOT_CONVERGED,
                                 message="m").plot()


# ------------------------------------------------------------------------------ geometry

def test_conicity_plot_of_a_cone_is_its_slope():
    from railstab.geometry import ContactTable, equivalent_conicity

    # a cone of slope λ has Δr = 2λy, so tanγe = λ at every amplitude (Klingel)
    result = equivalent_conicity(ContactTable.conical(0.2, 0.46), [1e-3, 2e-3, 3e-3])
    ax = result.plot().axes[0]
    np.testing.assert_allclose(ax.lines[0].get_xdata(), [1.0, 2.0, 3.0])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 0.2, rtol=1e-6)
    assert ax.get_xlabel() == "amplitude ŷ [mm]"


def test_contact_points_plot_of_a_cone_without_roll():
    from railstab.geometry import TrackSetup, conical_wheel, contact_points, simple_rail

    lam = 0.05
    setup = TrackSetup(conical_wheel(lam), simple_rail(crown_radius=0.3), inclination=0.0,
                       r0=0.46)
    points = contact_points(setup, np.array([-1e-3, 0.0, 5e-4, 1e-3]), roll=False)
    fig = points.plot()
    dr = fig.axes[0]
    np.testing.assert_allclose(dr.lines[0].get_xdata(), points.y * 1e3)
    # without roll the contact stays put on the rails: Δr = 2λy (first-order kinematics)
    np.testing.assert_allclose(dr.lines[0].get_ydata(), 2 * lam * points.y * 1e3, rtol=1e-9,
                               atol=1e-12)
    assert fig.axes[2].get_ylabel() == "contact angle in track axes [°]"
    assert dr.get_xlabel() == "wheelset lateral displacement y [mm]"


# ------------------------------------------------------------------------------ curving, contact

def test_curving_plot_marks_each_wheelset():
    from railstab.analysis.curving import curving_equilibrium
    from railstab.track.curve import Curve

    result = curving_equilibrium(railstab.load("wheelset"), Curve.from_cant_height(3000.0,
                                                                                   0.0), 30.0)
    fig = result.plot()
    profile, plan = fig.axes[:2]
    (w,) = result.wheelsets
    marker = [ln for ln in profile.lines if ln.get_marker() == "o"][0]
    assert marker.get_xdata()[0] == pytest.approx(w.y * 1e3)
    assert profile.get_xlabel() == "wheelset lateral offset y [mm] (+ left)"
    assert plan.get_ylabel() == "lateral offset [mm]"


def test_creep_curve_plot():
    from railstab.contact.curves import creep_curve

    curve = creep_curve(["linear", "she"], "lateral", np.linspace(-0.01, 0.01, 21), 80e3,
                        6e-3, 5e-3, 0.3)
    ax = curve.plot().axes[0]
    np.testing.assert_allclose(ax.lines[0].get_xdata(), curve.creepage * 100.0)
    # the SHE law saturates at the Coulomb limit: |Fy| <= μN
    assert np.all(np.abs(_line(ax, "she").get_ydata()) <= 1.0 + 1e-12)
    assert ax.get_xlabel() == "lateral creepage η [%]"


# ------------------------------------------------------------------------------ track

def test_track_irregularity_plot_draws_the_record_and_its_target():
    from railstab.track import TrackIrregularity

    track = TrackIrregularity.from_spectrum("erri-low", 500.0, seed=3)
    fig = track.plot()
    record, psd = fig.axes
    np.testing.assert_array_equal(record.lines[0].get_xdata(), track.distance)
    np.testing.assert_allclose(record.lines[0].get_ydata(), track.alignment * 1e3)
    assert record.get_ylabel() == "alignment [mm]"
    assert _line(psd, "erri-low target")  # the spectrum it was drawn from, by default
    assert psd.get_ylabel() == "S(Ω) [m²/(rad/m)]"
    with pytest.raises(ValueError, match="twist"):
        track.plot(component="twist")


def test_random_response_plot_draws_each_wheelset_and_the_iterations():
    from railstab.analysis.quasilinear.random import RandomResponse

    response = RandomResponse(speed=50.0, spectrum="erri-low", band=(3.0, 150.0),
                              sigma_y=np.array([1.2e-3, 0.8e-3]),
                              sigma_sum_y=np.array([5e3, 3e3]), converged=True,
                              message="converged", iterations=3,
                              sigma_history=[1e-3, 1.15e-3, 1.2e-3])
    fig = response.plot()
    y, sum_y, history = fig.axes
    assert [p.get_height() for p in y.patches] == pytest.approx([1.2, 0.8])
    assert [p.get_height() for p in sum_y.patches] == pytest.approx([5.0, 3.0])
    np.testing.assert_allclose(history.lines[0].get_ydata(), [1.0, 1.15, 1.2])
    assert y.get_ylabel() == "rms lateral displacement σ_y [mm]"


def test_element_loop_plot_of_the_flange_stop():
    from railstab.validation.element_loop import element_loop

    # bogie6's flange: a dead zone of 6 mm, then 10 MN/m (its vehicle file)
    loop = element_loop(railstab.load("bogie6"), "flange_ws1", 0.010, 1.0)
    ax = loop.plot().axes[0]
    exact = _line(ax, loop.label)
    u, force = exact.get_xdata(), exact.get_ydata()
    np.testing.assert_allclose(u[:-1], loop.displacement * 1e3)
    # the drawn force is the dead-zone spring F = k sign(u) max(|u| - c, 0), in kN
    np.testing.assert_allclose(force, np.sign(u) * 1e7 * np.maximum(np.abs(u) - 6.0, 0.0)
                               * 1e-6, atol=1e-9)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("relative displacement u [mm]",
                                                  "element force [kN]")


# ------------------------------------------------------------------------------ studies

def test_sweep_plot_is_the_critical_speed_curve():
    from railstab.studies.sweep import sweep

    result = sweep("wickens", {"contact.conicity": [0.1, 0.2]}, "linear", executor="serial")
    ax = result.plot().axes[0]
    np.testing.assert_allclose(ax.lines[0].get_xdata(), [0.1, 0.2])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), result.grid() * KMH)
    assert ax.get_ylabel() == "critical speed [km/h]"


def _method():
    from railstab.studies.points import Method

    return Method("linear")


def test_chart_plot_is_speed_vs_conicity_or_radius():
    from railstab.studies.chart import ChartCase, ChartResult

    cases = (ChartCase(0, "S1002", "60E1"), ChartCase(1, "S1002", "60E1", inclination=0.05))
    points = {(0, "linear"): {"tan_gamma_e": 0.3, "critical_speed_kmh": 250.0,
                              "status": "ok"},
              (1, "linear"): {"tan_gamma_e": 0.1, "critical_speed_kmh": 400.0,
                              "status": "ok"}}
    ax = ChartResult("made-up", ("linear",), cases, points).plot().axes[0]
    np.testing.assert_allclose(_line(ax, "linear").get_xydata(), [[0.1, 400.0], [0.3, 250.0]])
    assert ax.get_ylabel() == "critical speed [km/h]"
    curves = (ChartCase(0, "S1002", "60E1", radius=1000.0),
              ChartCase(1, "S1002", "60E1", radius=3000.0))
    ax = ChartResult("made-up", ("linear",), curves, points).plot().axes[0]
    assert ax.get_xscale() == "log" and ax.get_xlabel().startswith("curve radius [m]")
    np.testing.assert_allclose(ax.lines[0].get_xdata(), [1000.0, 3000.0])


def test_sensitivity_plot_ranks_the_bars():
    from railstab.studies.sensitivity import SensitivityResult

    entries = ({"key": "a", "sensitivity": -0.2, "s_plus": -0.21, "s_minus": -0.19},
               {"key": "b", "sensitivity": 0.5, "s_plus": 0.5, "s_minus": 0.5})
    result = SensitivityResult("made-up", _method(), 0.01, {"critical_speed_ms": 50.0},
                               entries)
    ax = result.plot().axes[0]
    widths = [p.get_width() for p in ax.patches]
    assert widths == [-0.2, 0.5]  # the largest |S| on top (drawn last)
    assert [t.get_text() for t in ax.get_yticklabels()] == ["a", "b"]
    assert "[-]" in ax.get_xlabel()


def test_optimisation_plot_draws_the_best_so_far():
    from railstab.studies.optimise import Design, OptimisationResult

    key = "contact.conicity"
    history = tuple({"index": i, "values": {key: x}, "critical_speed_ms": v, "status": "ok",
                     "best_so_far_ms": b}
                    for i, (x, v, b) in enumerate(((0.1, 60.0, 60.0), (0.2, 50.0, 60.0),
                                                    (0.05, 70.0, 70.0))))
    design = Design(keys=(key,), paths=(("contact.conicity",),), lower=np.array([0.01]),
                    upper=np.array([0.3]))
    result = OptimisationResult("made-up", _method(), design, (), {key: 0.05},
                                {"critical_speed_ms": 70.0}, {"critical_speed_ms": 60.0},
                                history, ())
    fig = result.plot()
    best = _line(fig.axes[0], "best so far")
    np.testing.assert_allclose(best.get_ydata(), [216.0, 216.0, 252.0])
    assert fig.axes[0].get_ylabel() == "critical speed [km/h]"


# ------------------------------------------------------------------------------ laziness

def test_importing_railstab_does_not_import_matplotlib():
    code = ("import sys, railstab, railstab.analysis, railstab.studies, railstab.track\n"
            "railstab.load('wickens')\n"
            "print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
