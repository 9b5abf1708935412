"""Nonlinear critical-speed searches, bifurcation diagram and the clearance study on bogie6.

Expected behaviour (True 1999, Veh. Syst. Dyn. 31; Alonso & Giménez, the seed paper's Table 1):
with a flange clearance the limit cycles bounded by the flange coexist with the stable
equilibrium below the linear critical speed (a subcritical branch with a fold), so the
nonlinear critical speed lies below the linear one and falls as the clearance grows, while the
linear one does not depend on the clearance at all (the dead zone has no Taylor stiffness).
Bisection and ramp both locate the fold when the start reaches the flange-bounded cycle, each
within its stated tolerance.
"""

import numpy as np
import pytest

from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear import (
    Perturbation,
    RunOptions,
    bifurcation,
    bisection,
    clearance_sweep,
    default_executor,
    default_perturbation,
    ramp,
)
from railstab.numerics.executors import SerialExecutor
from railstab.vehicle.load import load


@pytest.fixture(scope="module")
def bogie10():
    return load("bogie6", ["contact.flange_clearance=0.010"])


@pytest.mark.slow
def test_bisection_and_ramp_agree_below_linear(bogie10):
    lin = critical_speed(bogie10).critical_speed_ms
    pert = default_perturbation(bogie10)
    assert pert.amplitude == pytest.approx(0.012)  # clearance + 2 mm
    bis = bisection(bogie10, 0.4 * lin, 1.2 * lin, pert, tol=0.2, executor=SerialExecutor(),
                    points_per_round=2)
    rmp = ramp(bogie10, 1.1 * lin, 0.4 * lin, pert, step=2.0, tol=0.2)
    for res in (bis, rmp):
        assert res.converged
        assert res.tolerance_ms <= 0.2
        lo, hi = res.bracket_ms
        assert hi - lo == pytest.approx(2 * res.tolerance_ms)
        assert res.critical_speed_ms < 0.95 * lin  # subcritical: well below the Hopf point
        assert res.amplitude_m > 0.010  # on the flange-bounded cycle
        assert any(r["hunting"] for r in res.runs) and any(not r["hunting"] for r in res.runs)
    assert abs(bis.critical_speed_ms - rmp.critical_speed_ms) <= (bis.tolerance_ms
                                                                  + rmp.tolerance_ms)
    # each run continues from the last one in a ramp
    assert [r["start"] for r in rmp.runs][:2] == ["perturbation", "continued"]


@pytest.mark.slow
def test_process_pool_gives_the_serial_result(bogie10):
    pert = Perturbation(0.012)
    opts = RunOptions(duration=20.0)
    serial = bisection(bogie10, 40.0, 70.0, pert, tol=0.5, options=opts,
                       executor=SerialExecutor(), points_per_round=2)
    pool = bisection(bogie10, 40.0, 70.0, pert, tol=0.5, options=opts,
                     executor=default_executor(), points_per_round=2)
    assert pool.critical_speed_ms == serial.critical_speed_ms
    assert [r["speed_ms"] for r in pool.runs] == [r["speed_ms"] for r in serial.runs]


def test_stable_in_range_and_hunting_at_v_min(bogie10):
    quiet = bisection(bogie10, 10.0, 30.0, Perturbation(0.012), tol=1.0,
                      executor=SerialExecutor())
    assert quiet.critical_speed_ms is None and quiet.converged
    assert quiet.status == "stable_in_range"
    loud = bisection(bogie10, 60.0, 80.0, Perturbation(0.012), tol=1.0,
                     executor=SerialExecutor())
    assert loud.critical_speed_ms is None and not loud.converged
    assert loud.status == "unstable_at_v_min"


def test_bifurcation_shows_coexisting_branches(bogie10):
    lin = critical_speed(bogie10).critical_speed_ms
    speeds = np.array([0.8, 0.9, 1.05]) * lin
    diagram = bifurcation(bogie10, speeds, Perturbation(0.012), executor=SerialExecutor(),
                          options=RunOptions(duration=20.0))
    down = {round(p["speed_ms"], 6): p for p in diagram.branch("down")}
    up = {round(p["speed_ms"], 6): p for p in diagram.branch("up")}
    v = round(0.9 * lin, 6)
    # at 0.9 V_lin: the cycle when the speed is lowered, the equilibrium when it is raised
    assert down[v]["kind"] == "limit_cycle" and up[v]["kind"] == "decaying"
    assert down[v]["amplitude_m"] > 0.010
    assert diagram.fold_speed_ms <= 0.9 * lin + 1e-9
    assert diagram.linear_critical_speed_ms == pytest.approx(lin)
    rows = diagram.rows()
    assert {"direction", "speed_ms", "kind", "amplitude_mm"} <= set(rows[0])
    assert diagram.to_dict()["fold_speed_ms"] == diagram.fold_speed_ms
    assert np.all(np.diff(diagram.speeds) >= 0) and diagram.amplitudes.size >= 2


def test_clearance_sweep_linear_flat_nonlinear_falling():
    model = load("bogie6")
    sweep = clearance_sweep(model, [0.002, 0.015], tol=0.5, executor=SerialExecutor(),
                            options=RunOptions(duration=20.0))
    small, large = sweep.rows()
    assert small["linear_critical_speed_ms"] == pytest.approx(
        large["linear_critical_speed_ms"], rel=1e-12)
    assert large["nonlinear_critical_speed_ms"] < 0.85 * small["nonlinear_critical_speed_ms"]
    assert small["nonlinear_critical_speed_ms"] == pytest.approx(
        small["linear_critical_speed_ms"], abs=0.5 + 0.01 * small["linear_critical_speed_ms"])
    assert large["perturbation_m"] == pytest.approx(0.017)


def test_hunting_mode_is_the_kinematic_mode():
    # Klingel (1883): kinematic hunting has y' = V ψ; the hunting mode of a vehicle stays near
    # it, and it is the mode that loses stability at the linear critical speed
    from railstab.analysis.linear import eigen
    from railstab.analysis.nonlinear import hunting_mode

    for name, speeds in (("coach", (28.9, 80.0)), ("bogie6", (30.0, 70.0))):
        model = load(name)
        for v in speeds:
            mode = hunting_mode(model, v)
            assert mode.kinematic_residual < 0.5
            assert mode.frequency_hz < 10.0
        lin = critical_speed(model)
        above = 1.02 * lin.critical_speed_ms
        unstable = max(eigen(model, above).modes, key=lambda m: m.eigenvalue.real)
        assert hunting_mode(model, above).eigenvalue == unstable.eigenvalue


def test_coach_mode_shaped_start_at_80_stays_on_the_table():
    # the flange-flank contact of S1002 / 60E1 1:40 begins near y = 6.2 mm (an independent
    # rigid-contact computation checked against Vollebregt's CONTACT) and the contact angle
    # falls again beyond 7.05 mm (the table): a flange-bounded cycle lies between the two
    from railstab.analysis.nonlinear import simulate

    sim = simulate(load("coach"), 80.0, 10.0)
    assert sim.status == "OK" and sim.classification.kind == "limit_cycle"
    assert 0.0060 < sim.classification.amplitude < 0.00705


@pytest.mark.slow
def test_coach_both_searches_and_branch():
    from railstab.analysis.nonlinear.diagram import bifurcation

    coach = load("coach")
    # on the elastic S1002/60E1 table the branch is supercritical: hunting starts at the Hopf
    # point of the Taylor-linearised model (Hopf bifurcation theory), well below (by more
    # than 10 %) the usual equivalent-conicity linearisation at 3 mm
    lin = critical_speed(coach).critical_speed_ms
    lin3 = critical_speed(load("coach", ["contact.linearisation=harmonic"])).critical_speed_ms
    bis = bisection(coach, tol=0.25)
    rmp = ramp(coach, tol=0.25)
    for res in (bis, rmp):
        assert res.converged
        assert abs(res.critical_speed_ms - lin) <= res.tolerance_ms + 0.01 * lin
        assert res.critical_speed_ms < 0.9 * lin3
        assert res.amplitude_m < 0.003
    assert abs(bis.critical_speed_ms - rmp.critical_speed_ms) <= (
        bis.tolerance_ms + rmp.tolerance_ms)
    step = 10.0
    diagram = bifurcation(coach, np.arange(50.0, 111.0, step))
    down = {p["speed_ms"]: p for p in diagram.branch("down")}
    up = {p["speed_ms"]: p for p in diagram.branch("up")}
    for v in (70.0, 80.0, 90.0, 100.0):  # one stable cycle: both chains on it
        assert down[v]["amplitude_m"] == pytest.approx(up[v]["amplitude_m"], rel=0.05)
    assert 0.0060 < down[90.0]["amplitude_m"] < 0.00705  # flange-bounded
    # supercritical: cycles from the Hopf point on, so at the first grid speed above it
    assert lin < diagram.fold_speed_ms <= lin + step


@pytest.mark.slow
def test_bogie6_clearance_table():
    model = load("bogie6")
    sweep = clearance_sweep(model, np.array([0.5, 2.0, 5.0, 8.0, 12.0, 20.0]) * 1e-3)
    rows = sweep.rows()
    lin = rows[0]["linear_critical_speed_ms"]
    assert all(r["linear_critical_speed_ms"] == pytest.approx(lin, rel=1e-12) for r in rows)
    v = np.array([r["nonlinear_critical_speed_ms"] for r in rows])
    tol = np.array([r["tolerance_ms"] for r in rows])
    assert np.all(np.diff(v) <= tol[1:] + tol[:-1])  # non-increasing within the tolerances
    assert v[0] == pytest.approx(lin, abs=tol[0] + 0.01 * lin)  # small clearance: the Hopf
    assert v[-1] < 0.75 * lin  # "falling markedly" (the seed paper's Table 1)
