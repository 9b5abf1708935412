"""One critical-speed result type (railstab.analysis.results): every method returns a
CriticalSpeedResult with the same common fields and one to_dict() shape, SI suffixes
throughout; NonlinearCriticalSpeed carries the hunting mode (the README promises ``mode`` for
every result). bogie6 (the seed paper's bogie, 6 mm clearance): cheap runs, wide tolerances.
"""

import json

import numpy as np
import pytest

from railstab.analysis.linear import critical_speed, hunting_mode_of
from railstab.analysis.linear.modes import eigen
from railstab.analysis.nonlinear import Perturbation, RunOptions, bisection, ramp
from railstab.analysis.quasilinear import (
    quasilinear_branch,
    quasilinear_critical_speed,
    quasilinear_point,
    refine_fold,
)
from railstab.analysis.results import CriticalSpeedResult
from railstab.numerics.executors import SerialExecutor
from railstab.units import KMH
from railstab.vehicle.load import load

COMMON = ["method", "definition", "critical_speed_ms", "critical_speed_kmh", "frequency_hz",
          "mode", "status", "converged", "message", "settings"]


@pytest.fixture(scope="module")
def results():
    model = load("bogie6")
    lin = critical_speed(model)
    v = lin.critical_speed_ms
    pert = Perturbation(0.008)
    opts = RunOptions(duration=20.0)
    branch = quasilinear_branch(model, np.array([0.5e-3, 3e-3, 6e-3, 8e-3]))
    return {"linear": lin,
            "bisection": bisection(model, 0.8 * v, 1.1 * v, pert, tol=1.0, options=opts,
                                   executor=SerialExecutor()),
            "ramp": ramp(model, 1.05 * v, 0.8 * v, pert, step=2.0, tol=1.0, options=opts),
            "quasilinear": quasilinear_critical_speed(model, 0.006),
            "fold": branch.fold(),
            "refined": refine_fold(model, branch, tolerance=0.02)}, model


@pytest.mark.parametrize("name", ["linear", "bisection", "ramp", "quasilinear", "fold",
                                  "refined"])
def test_one_shape(results, name):
    res, _ = results
    r = res[name]
    assert isinstance(r, CriticalSpeedResult)
    d = json.loads(json.dumps(r.to_dict(), default=str))
    assert list(d)[:len(COMMON)] == COMMON
    assert r.status == "found" and r.converged and r.critical_speed_ms is not None
    assert d["critical_speed_kmh"] == pytest.approx(KMH * d["critical_speed_ms"], rel=1e-12)
    assert d["frequency_hz"] > 0.0 and d["mode"]["frequency_hz"] > 0.0
    assert len(d["definition"].split()) >= 8  # a sentence, not a label
    # SI suffixes: no bare amplitude or fold_speed keys
    assert not {"amplitude", "fold_speed", "refined_ms", "quasilinear_fold_ms"} & set(d)


def test_each_result_meets_its_own_definition(results):
    """Each method's critical speed, checked against the definition it states, by an
    independent evaluation at speeds 0.2 % either side of it."""
    res, model = results
    assert len({r.definition for r in res.values()}) == len(res)
    assert {r.method for r in res.values()} == {"linear", "nonlinear", "quasilinear",
                                                "refined_fold"}
    # linear, "Hopf point": the largest real part of an oscillatory eigenvalue changes sign
    v = res["linear"].critical_speed_ms
    assert "Hopf point" in res["linear"].definition

    def growth(speed):
        lam = eigen(model, speed).eigenvalues
        return lam[lam.imag > 0.1].real.max()

    assert growth(0.998 * v) < 0.0 < growth(1.002 * v)
    # quasilinear at A = 6 mm: the cycle of that amplitude decays below and grows above
    v = res["quasilinear"].critical_speed_ms
    assert "amplitude" in res["quasilinear"].definition
    sigma = [quasilinear_point(model, f * v, 0.006).mode.eigenvalue.real for f in (0.998, 1.002)]
    assert sigma[0] < 0.0 < sigma[1]
    # nonlinear searches: every run below the bracket decays, every run above it hunts, and
    # the critical speed lies in it
    for name in ("bisection", "ramp"):
        d = res[name].to_dict()
        lo, hi = d["bracket_ms"]
        assert lo <= d["critical_speed_ms"] <= hi
        for run in d["runs"]:
            if run["speed_ms"] <= lo:
                assert not run["hunting"], (name, run)
            elif run["speed_ms"] >= hi:
                assert run["hunting"], (name, run)
    # the fold of a branch: the lowest speed of the branch
    fold = res["fold"]
    branch = quasilinear_branch(model, np.array(fold.settings["amplitudes_m"]))
    assert fold.critical_speed_ms == pytest.approx(np.nanmin(branch.speeds), rel=1e-12)


def test_method_extras(results):
    res, model = results
    nl = res["bisection"].to_dict()
    # the mode of a nonlinear result: the linear hunting mode at its critical speed
    expected = hunting_mode_of(list(eigen(model, nl["critical_speed_ms"]).modes))
    assert nl["mode"]["frequency_hz"] == pytest.approx(expected.frequency_hz, rel=1e-12)
    assert nl["search"] == "bisection" and nl["n_runs"] == len(nl["runs"])
    assert nl["linear_critical_speed_ms"] == nl["settings"]["linear_critical_speed_ms"]
    assert res["ramp"].to_dict()["search"] == "ramp"
    ql = res["quasilinear"].to_dict()
    assert ql["amplitude_m"] == 0.006 and ql["iterations"] >= 1
    fold = res["fold"]
    assert fold.amplitude_m in (0.5e-3, 3e-3, 6e-3, 8e-3)
    assert fold.settings["amplitudes_m"] == [0.5e-3, 3e-3, 6e-3, 8e-3]
    refined = res["refined"].to_dict()
    assert refined["fold_speed_ms"] == pytest.approx(fold.critical_speed_ms)
    lo, hi = refined["bracket_ms"]
    assert lo < refined["critical_speed_ms"] < hi
    assert refined["tolerance_ms"] == pytest.approx(0.5 * (hi - lo))


def test_no_critical_speed_gives_none_not_nan():
    model = load("bogie6")
    r = critical_speed(model, v_max=30.0)
    d = r.to_dict()
    assert d["critical_speed_ms"] is None and d["critical_speed_kmh"] is None
    assert d["frequency_hz"] is None and d["converged"]
    q = quasilinear_critical_speed(model, 0.006, v_max=30.0).to_dict()
    assert q["critical_speed_ms"] is None and q["frequency_hz"] is None and q["mode"] is None
