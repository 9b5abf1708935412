"""Bad input gives a clear ValueError naming the argument; a diverging run is reported as such.

Limits used: RK4 is stable on the imaginary axis for h |λ| <= 2√2 ≈ 2.83 (Hairer & Wanner,
Solving ODEs II, IV.2); below rtol ≈ 1e-13 the step control of a double-precision RK method
meets round-off (Hairer, Nørsett & Wanner I, II.4).
"""

import numpy as np
import pytest

from railstab.analysis.criterion import HuntingCriterion
from railstab.analysis.nonlinear import Perturbation, RunOptions, check_step, simulate
from railstab.analysis.nonlinear.diagram import bifurcation, clearance_sweep
from railstab.analysis.nonlinear.search import bisection, ramp
from railstab.numerics.executors import SerialExecutor
from railstab.vehicle.load import load


@pytest.fixture(scope="module")
def bogie():
    return load("bogie6")


@pytest.mark.parametrize("kwargs,pattern", [
    ({"speed": 0.0}, "speed must be > 0"),
    ({"speed": -30.0}, "speed must be > 0"),
    ({"speed": float("nan")}, "speed must be finite"),
    ({"duration": 0.0}, "duration must be > 0"),
    ({"duration": -1.0}, "duration must be > 0"),
    ({"dt_out": 0.0}, "dt_out must be > 0"),
    ({"dt_out": 0.5}, "dt_out: 0.5 s leaves fewer than 10 samples"),
    ({"rtol": 0.0}, "rtol must be > 0"),
    ({"rtol": 1e-16}, r"rtol must lie in \[1e-13, 1\)"),
    ({"rtol": 2.0}, r"rtol must lie in \[1e-13, 1\)"),
    ({"atol": 1e-3}, "atol must be below the amplitude floor"),
    ({"criterion": HuntingCriterion(analysis_window=5.0)},
     "analysis_window must not exceed the duration"),
    ({"method": "euler"}, "method must be one of dopri5, rk4"),
    ({"method": "rk4"}, "step must be given"),
    ({"method": "rk4", "step": 0.05}, "exceeds the RK4 stability limit"),
    ({"perturbation": Perturbation(0.031)}, "exceeds the contact table"),
    ({"perturbation": Perturbation(0.02, irregularity_amplitude=0.012)},
     "exceeds the contact table"),
])
def test_bad_run_arguments(bogie, kwargs, pattern):
    args = {"speed": 50.0, "duration": 2.0} | kwargs
    speed, duration = args.pop("speed"), args.pop("duration")
    with pytest.raises(ValueError, match=pattern):
        simulate(bogie, speed, duration, **args)


def test_bad_initial_state(bogie):
    n = bogie.n_dof
    x0 = np.zeros(2 * n)
    x0[0] = 0.05
    with pytest.raises(ValueError, match="beyond the contact table"):
        simulate(bogie, 50.0, 1.0, x0=x0)
    with pytest.raises(ValueError, match="x0 must be 12 finite values"):
        simulate(bogie, 50.0, 1.0, x0=np.zeros(3))


@pytest.mark.parametrize("kwargs,pattern", [
    ({"amplitude": -0.001}, "perturbation amplitude must be >= 0"),
    ({"shape": "random"}, "perturbation shape must be mode or uniform"),
    ({"velocity": float("inf")}, "perturbation velocity must be finite"),
    ({"irregularity_wavelength": 0.0}, "irregularity wavelength must be > 0"),
])
def test_bad_perturbation(kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        Perturbation(**kwargs)


@pytest.mark.slow
def test_rk4_step_within_the_estimate_runs(bogie):
    limit = check_step(bogie, 50.0, 1e-6)
    assert 1e-4 < limit < 0.1
    ok = simulate(bogie, 50.0, 1.0, method="rk4", step=min(0.5 * limit, 0.002))
    ref = simulate(bogie, 50.0, 1.0, rtol=1e-9, atol=1e-12)
    assert ok.status == "OK"
    assert np.abs(ok.x - ref.x)[:, :bogie.n_dof].max() < 1e-6


def test_diverging_run_is_reported_never_nan():
    # Kalker's linear law and no flange: above the critical speed the motion grows without
    # bound and leaves the contact table
    model = load("bogie6", ["contact.law=linear", "contact.flange_clearance=1.0"])
    sim = simulate(model, 120.0, 10.0, Perturbation(0.005))
    assert sim.status == "DIVERGED"
    assert sim.classification.kind == "diverging" and sim.hunting
    assert "left the contact table" in sim.message
    assert np.all(np.isfinite(sim.x)) and sim.t[-1] < 10.0
    assert sim.to_dict()["classification"]["frequency_hz"] is None  # JSON: no NaN


@pytest.mark.parametrize("call,pattern", [
    (lambda m: bisection(m, 60.0, 40.0, tol=0.5), "v_max must exceed v_min"),
    (lambda m: bisection(m, 40.0, 60.0, tol=20.0), "tol must be below half the range"),
    (lambda m: bisection(m, -1.0, 60.0), "v_min must be > 0"),
    (lambda m: bisection(m, 40.0, 60.0, tol=0.0), "tol must be > 0"),
    (lambda m: ramp(m, 60.0, 40.0, step=-1.0), "step must be > 0"),
    (lambda m: bifurcation(m, [50.0]), "at least 2 distinct speeds"),
    (lambda m: bifurcation(m, [-5.0, 50.0]), "speeds must be > 0"),
    (lambda m: bifurcation(m, [40.0, 50.0], small_amplitude=0.5), "exceeds the contact table"),
    (lambda m: clearance_sweep(m, [0.0]), "clearance must be > 0"),
    (lambda m: RunOptions(duration=0.0), "duration must be > 0"),
])
def test_bad_search_arguments(bogie, call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call(bogie)


def test_clearance_sweep_needs_conical_wheels():
    with pytest.raises(ValueError, match="conical wheels"):
        clearance_sweep(load("coach"), [0.005], executor=SerialExecutor())


@pytest.mark.parametrize("args,pattern", [
    (["simulate", "bogie6", "--speed", "-5"], "--speed: must be > 0"),
    (["simulate", "bogie6", "--speed", "0km/h"], "--speed: must be > 0"),
    (["simulate", "bogie6", "--speed", "180", "--time", "0"], "--time: must be > 0"),
    (["simulate", "bogie6", "--speed", "180", "--time", "2", "--dt", "1s"], "dt_out"),
    (["simulate", "bogie6", "--speed", "180", "--perturbation", "50mm"],
     "exceeds the contact table"),
    (["simulate", "bogie6", "--speed", "180", "--shape", "zigzag"], "--shape"),
    (["simulate", "bogie6", "--speed", "fast"], "--speed: cannot read"),
    (["simulate", "bogie6", "--speed", "180", "--rtol", "1e-20"], "rtol must lie in"),
    (["critical", "bogie6", "--method", "nonlinear", "--search", "golden"], "--search"),
    (["bifurcation", "bogie6", "--method", "magic"], "--method"),
    (["bifurcation", "bogie6", "--speeds", "0:10:5"], "--speeds"),
])
def test_cli_bad_input_is_one_line_exit_2(cli, args, pattern):
    code, out, err = cli(*args)
    assert code == 2
    assert pattern in err
    assert len(err.strip().splitlines()) == 1
