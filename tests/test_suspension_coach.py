"""coach_yd: the three methods with yaw dampers (blow-off, series stiffness). Slow (~1 min).

Sources and tolerances:
- the quasilinear (first-harmonic) method is within about 2 % of time integration (the seed
  paper of Alonso & Giménez; for yaw dampers with series stiffness and blow-off
  Alonso, Giménez & Gómez, Veh. Syst. Dyn. 49, 2011): held here for the fold of the branch
  (the critical speed) and for the fold of the flange-bounded cycles, where the blow-off acts;
- the fold of the small cycles (where the blow-off sets in and the stable small cycle is lost)
  is held to 3 %: observed on the elastic coach -2.3 % at the nominal 3 kN (-2.5 % for the
  branch's grid point that this test takes), -2.0 and -0.3 % at 2.5 and 2 kN
  (docs/suspension.md: the clipped damper force's higher harmonics and the trailing bogie's
  own cycle, which the one-mode first harmonic leaves out, matter most there); the
  flange-bounded fold at 3 kN is observed at +1.9 % (grid point), close to the 2 %;
- at a supercritical Hopf point the cycle grows from zero amplitude (Seydel 2010, ch. 2 and 7),
  so the damper force at the critical speed tends to zero: the blow-off cannot act there; it
  acts on the large cycles (its force F_b is reached at a few mm);
- yaw dampers restrain the bogie's yaw relative to the car body and raise the critical speed
  (Wickens 2003, ch. 8; Alonso, Giménez & Gómez 2011): coach_yd above coach by all methods.
The nonlinear speeds are brackets of half-width <= 0.25 m/s; the comparisons allow for them.

These hold the yaw-damper results of docs/suspension.md, which were measured with every
wheelset's spin held at V/r0 (``contact.wheelset_spin: fixed``, before issue 19), so the models
here keep that spin. On free-rolling wheelsets (the default now) coach_yd's quasilinear branch
folds at 79.4 m/s, below the nonlinear 83.3-83.7 m/s (-4.7 %): an open point of issue 19, not
yet diagnosed.
"""

import numpy as np
import pytest

import railstab
from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear import simulate
from railstab.analysis.nonlinear.runs import RunOptions, default_executor, default_perturbation
from railstab.analysis.nonlinear.search import bisection
from railstab.analysis.quasilinear import cycle_state, quasilinear_branch
from railstab.vehicle.builtin import YAW_DAMPER

pytestmark = pytest.mark.slow

SMALL = np.array([0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0]) * 1e-3
LARGE = np.r_[SMALL, np.r_[1.5, np.arange(2.0, 8.001, 0.25)] * 1e-3]
RUN = RunOptions()
FB = YAW_DAMPER["blowoff_force"]


def _forces(model, x):
    """Damper forces (n_dampers, n_t) [N] over states x."""
    return np.array([model.element_forces(d, x, 1.0)[:, 0]
                     for d in model.elements_of("maxwell")])


def _amplitude(sim):
    """Largest wheelset half peak-to-peak over the analysis window [m]."""
    y = sim.wheelset_lateral()[sim.analysis_start():]
    return float((0.5 * (y.max(axis=0) - y.min(axis=0))).max())


def _fold(model, v_on, x_on, v_off, on_branch, tol=0.25):
    """Continuation-bisection on a stable branch: every run starts from the last state found
    on it; returns (bracket, peak damper force on the branch's last run)."""
    def run(v, x0):
        sim = simulate(model, v, RUN.duration, x0=x0, **RUN.simulate_kwargs())
        return on_branch(_amplitude(sim)), sim

    ok, sim = run(v_on, x_on)
    assert ok, f"not on the branch at {v_on:.4g} m/s"
    x_on = sim.final_state
    peak = float(np.abs(_forces(model, sim.x[sim.analysis_start():])).max())
    assert not run(v_off, x_on)[0], f"still on the branch at {v_off:.4g} m/s"
    while abs(v_on - v_off) > 2 * tol:
        mid = 0.5 * (v_on + v_off)
        ok, sim = run(mid, x_on)
        if ok:
            v_on, x_on = mid, sim.final_state
        else:
            v_off = mid
    return sorted((v_on, v_off)), peak


def _extrema(branch):
    """Index of the top of the small-cycle branch and of the next minimum (flange fold)."""
    v = branch.speeds
    i = branch.fold_index
    while v[i + 1] >= v[i]:
        i += 1
    j = i + 1
    while v[j + 1] <= v[j]:
        j += 1
    return i, j


@pytest.fixture(scope="module")
def results():
    executor = default_executor()
    out = {}
    for name in ("coach_yd", "coach"):
        model = railstab.load(name, ["contact.wheelset_spin=fixed"])
        out[name] = {"model": model, "linear": critical_speed(model).critical_speed_ms,
                     "nonlinear": bisection(model, tol=0.25, executor=executor),
                     "branch": quasilinear_branch(model, LARGE if name == "coach_yd"
                                                  else SMALL)}
    return out


def test_quasilinear_fold_within_two_percent_of_nonlinear(results):
    for name, r in results.items():
        nl = r["nonlinear"]
        assert nl.converged and nl.tolerance_ms <= 0.25
        lo, hi = nl.bracket_ms
        fold = r["branch"].fold_speed_ms
        assert 0.98 * lo < fold < 1.02 * hi, (name, fold, nl.bracket_ms)


def test_yaw_dampers_raise_the_critical_speed(results):
    yd, c = results["coach_yd"], results["coach"]
    assert yd["linear"] > 1.1 * c["linear"]
    assert yd["nonlinear"].bracket_ms[0] > 1.1 * c["nonlinear"].bracket_ms[1]
    assert yd["branch"].fold_speed_ms > 1.1 * c["branch"].fold_speed_ms


def test_no_blowoff_at_the_critical_speed(results):
    # supercritical Hopf point: the cycle, and with it the damper force, starts from zero
    r = results["coach_yd"]
    model, branch = r["model"], r["branch"]
    fold = branch.results[branch.fold_index].point
    for d in model.elements_of("maxwell"):
        assert fold.coefficients[d.name]["blowoff_active"] is False
        assert fold.coefficients[d.name]["peak_force"] < 0.2 * FB
    # the nonlinear run at the lowest hunting speed of the bisection (its 5 mm start does
    # blow off; the cycle it settles on does not)
    v = r["nonlinear"].bracket_ms[1]
    sim = simulate(model, v, RUN.duration, default_perturbation(model), **RUN.simulate_kwargs())
    f = np.abs(_forces(model, sim.x))
    assert sim.hunting
    assert f.max() > FB  # the start
    assert f[:, sim.analysis_start():].max() < 0.5 * FB  # the cycle


def test_blowoff_folds_of_the_large_cycles(results):
    r = results["coach_yd"]
    model, branch = r["model"], r["branch"]
    i, j = _extrema(branch)
    a, v = branch.amplitudes, branch.speeds
    v_top, v_flange = v[i], v[j]
    # the quasilinear coefficients say the blow-off acts from the top of the small cycles on
    for k in range(i, j + 1):
        assert branch.results[k].point.coefficients["yaw_damper_frame1"]["blowoff_active"]
    threshold = 0.5 * (a[i] + a[j])
    # nonlinear fold of the flange-bounded cycle: from the quasilinear cycle at 7.5 mm
    k = int(np.argmin(np.abs(a - 7.5e-3)))
    bracket, peak = _fold(model, 1.06 * v_flange, cycle_state(model, branch.results[k].point,
                                                               a[k]),
                          0.92 * v_flange, lambda amp: amp > threshold)
    assert peak > FB  # the blow-off acts on the flange-bounded cycle
    assert 0.98 * bracket[0] < v_flange < 1.02 * bracket[1]
    # nonlinear fold of the small cycles, from the stable quasilinear cycle at 0.95 v_top
    v0 = 0.95 * v_top
    stable = slice(branch.fold_index, i + 1)
    a0 = float(np.interp(v0, v[stable], a[stable]))
    k = int(np.argmin(np.abs(a - a0)))
    bracket, _ = _fold(model, v0, cycle_state(model, branch.results[k].point, a0),
                       1.06 * v_top, lambda amp: amp < threshold)
    assert 0.97 * bracket[0] < v_top < 1.03 * bracket[1]
    # hysteresis: the flange-bounded cycles outlive the small ones downwards
    assert v_flange < v_top
