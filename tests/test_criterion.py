"""The one hunting criterion (railstab.analysis.criterion): its thresholds on signals with a
known answer, and that every search runs and records the same one.

Closed forms: a sinusoid of amplitude a e^{σt} changes by e^{σ Δt} - 1 over the fitted span
Δt; the criterion fits the last 2 n_cycles half cycles, whose mid-times span
(n_cycles - 1/2) periods, so a change of ``rel_change`` is reached at
σ* = ln(1 + rel_change) / ((n_cycles - 1/2) T).
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from railstab.analysis.criterion import HUNTING_AMPLITUDE, HuntingCriterion
from railstab.analysis.nonlinear import (
    Perturbation,
    RunOptions,
    bifurcation,
    bisection,
    ramp,
    run_point,
    simulate,
)
from railstab.analysis.quasilinear import refine_fold
from railstab.analysis.quasilinear.branch import QuasilinearBranch
from railstab.numerics.executors import SerialExecutor
from railstab.vehicle.load import load

F = 4.0  # Hz
T = 1.0 / F


def signal(sigma: float, amplitude: float = 3e-3, duration: float = 8.0):
    t = np.arange(0.0, duration, 1e-3)
    return t, amplitude * np.exp(sigma * (t - duration)) * np.sin(2 * np.pi * F * t)


#: the defaults as docs/nonlinear.md ("The hunting criterion") states them
DOC_N_CYCLES, DOC_REL_CHANGE, DOC_FLOOR_M = 20, 0.02, 0.1e-3


def test_the_documented_defaults_are_the_code_defaults():
    """The settings table of docs/nonlinear.md, parsed, against HuntingCriterion()."""
    text = (Path(__file__).resolve().parents[1] / "docs" / "nonlinear.md").read_text()
    section = text[text.index("### The hunting criterion"):]
    table = dict(re.findall(r"^\| `(\w+)` \| ([^|]+) \|", section, re.M))
    c = HuntingCriterion()
    assert int(table["n_cycles"]) == c.n_cycles == DOC_N_CYCLES
    assert float(table["rel_change"]) == c.rel_change == DOC_REL_CHANGE
    assert "0.1 mm" in table["amplitude_floor"]
    assert float(re.search(r"= ([0-9.e-]+) m", table["amplitude_floor"]).group(1)) \
        == c.amplitude_floor == HUNTING_AMPLITUDE == pytest.approx(DOC_FLOOR_M, rel=1e-12)
    # "None: the last half of the run"
    assert "last half" in table["analysis_window"] and c.analysis_window is None
    assert c.window(30.0) == 15.0 and HuntingCriterion(analysis_window=4.0).window(30.0) == 4.0


@pytest.mark.parametrize(("factor", "kind"), [(-1.25, "decaying"), (-0.8, "limit_cycle"),
                                              (0.0, "limit_cycle"), (0.8, "limit_cycle"),
                                              (1.25, "diverging")])
def test_growth_rate_threshold(factor, kind):
    # σ* from the documented defaults, so the default criterion must behave as documented
    c = HuntingCriterion()
    sigma_star = math.log1p(DOC_REL_CHANGE) / ((DOC_N_CYCLES - 0.5) * T)
    t, x = signal(factor * sigma_star)
    r = c.classify(t, x)
    assert r.kind == kind
    assert c.hunts(r.kind) == (kind != "decaying")
    # the same signal judged by the old single-run setting (5 cycles, 5 %) is a limit cycle
    # in every case: it cannot tell these speeds apart
    assert HuntingCriterion(n_cycles=5, rel_change=0.05).classify(t, x).kind == "limit_cycle"


def test_amplitude_floor():
    c = HuntingCriterion()
    for amplitude, kind in ((0.9 * DOC_FLOOR_M, "decaying"), (1.1 * DOC_FLOOR_M, "limit_cycle")):
        t, x = signal(0.0, amplitude)
        assert c.classify(t, x).kind == kind


@pytest.mark.parametrize(("kwargs", "pattern"), [
    ({"amplitude_floor": 0.0}, "amplitude_floor must be > 0"),
    ({"n_cycles": 1}, "n_cycles must be an integer >= 2"),
    ({"n_cycles": 2.5}, "n_cycles must be an integer >= 2"),
    ({"rel_change": 1.5}, "rel_change"),
    ({"analysis_window": -1.0}, "analysis_window must be > 0"),
])
def test_bad_settings(kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        HuntingCriterion(**kwargs)


@pytest.fixture(scope="module")
def wheelset():
    return load("wheelset")


@pytest.mark.slow
def test_simulate_and_the_searches_use_and_record_one_criterion(wheelset):
    default = HuntingCriterion().to_dict()
    assert RunOptions().criterion == HuntingCriterion()
    sim = simulate(wheelset, 10.0, 1.0, Perturbation(0.001, shape="uniform"))
    assert sim.settings["criterion"] == default
    # a criterion passed in the options reaches every run: a floor above the motion
    strict = HuntingCriterion(amplitude_floor=0.05)
    opts = RunOptions(duration=2.0, criterion=strict, en14363=False)
    record, _ = run_point(wheelset, 10.0, Perturbation(0.001, shape="uniform"), opts)
    assert record["kind"] == "decaying"
    for result in (bisection(wheelset, 5.0, 20.0, Perturbation(0.001, shape="uniform"),
                             tol=2.0, options=opts, executor=SerialExecutor()),
                   ramp(wheelset, 20.0, 5.0, Perturbation(0.001, shape="uniform"), tol=2.0,
                        options=opts),
                   bifurcation(wheelset, [8.0, 12.0], Perturbation(0.001, shape="uniform"),
                               options=opts, executor=SerialExecutor())):
        assert result.settings["run"]["criterion"] == strict.to_dict()


def test_refine_fold_records_its_criterion(wheelset):
    amps = np.array([1e-3, 2e-3])
    nothing = np.full(2, np.nan)
    branch = QuasilinearBranch(amps, nothing, nothing, np.zeros(2, bool), np.zeros(2, bool), ())
    res = refine_fold(wheelset, branch)
    assert res.critical_speed_ms is None and not res.converged
    assert res.settings["criterion"] == HuntingCriterion().to_dict()
    assert res.to_dict()["settings"]["criterion"]["n_cycles"] == DOC_N_CYCLES
