"""Optimisation by differential evolution, held against a dense sweep of the same objective;
constraints, the written best design and the resume (railstab.studies.optimise)."""

import json

import numpy as np
import pytest

from railstab.analysis.linear import critical_speed
from railstab.studies.optimise import optimise
from railstab.studies.sweep import sweep
from railstab.vehicle.load import load

KX = "springs.primary_*.stiffness.x"
KY = "springs.primary_*.stiffness.y"


@pytest.fixture(scope="module")
def dense():
    return sweep("bogie6", {KX: np.linspace(2.0e6, 30.0e6, 29)}, "linear", executor="serial")


@pytest.mark.slow
def test_one_parameter_optimum_is_at_least_the_best_of_a_dense_sweep(dense, tmp_path):
    res = optimise("bogie6", {KX: (2.0e6, 30.0e6)}, "linear", executor="local", workers=2,
                   maxiter=20, popsize=8, output=tmp_path / "opt")
    grid_best = np.nanmax(dense.grid())
    k = int(np.nanargmax(dense.grid()))
    assert res.best_speed_ms >= grid_best * (1 - 1e-3)
    # ... and it lies next to the sweep's best point (the maximum is interior and single)
    step = dense.axes[0].values[1] - dense.axes[0].values[0]
    assert abs(res.best_x[KX] - dense.axes[0].values[k]) <= 1.5 * step
    assert 2.0e6 <= res.best_x[KX] <= 30.0e6
    # the best design written as a vehicle file gives the same critical speed
    best = load(str(tmp_path / "opt" / "best.yaml"))
    assert critical_speed(best).critical_speed_ms == pytest.approx(res.best_speed_ms,
                                                                   rel=1e-9)
    data = json.loads((tmp_path / "opt" / "result.json").read_text())
    assert data["best"]["critical_speed_ms"] == res.best_speed_ms
    history = (tmp_path / "opt" / "history.csv").read_text().splitlines()
    assert len(history) == 1 + len(res.history)
    # resume: DE repeats its path from the journal, nothing is recomputed
    again = optimise("bogie6", {KX: (2.0e6, 30.0e6)}, "linear", executor="serial",
                     maxiter=20, popsize=8, output=tmp_path / "opt", resume=True)
    assert (again.computed, again.reused) == (0, len(res.history))
    assert again.best_x == res.best_x


@pytest.mark.slow
def test_constraint_is_respected_and_binds(dense):
    k = int(np.nanargmax(dense.grid()))
    limit = float(0.6 * dense.axes[0].values[k])  # below the unconstrained optimum
    below = dense.axes[0].values <= limit
    assert np.all(np.diff(dense.grid()[below]) > 0)  # V rises with Kx up to the limit
    res = optimise("bogie6", {KX: (2.0e6, 30.0e6)}, "linear",
                   constraints=[f"{KX} <= {limit!r}"], executor="serial", maxiter=10,
                   popsize=6)
    assert all(r["values"][KX] <= limit * (1 + 1e-12) for r in res.history)
    assert limit * 0.97 <= res.best_x[KX] <= limit * (1 + 1e-12)  # it binds
    # two variables, a two-term constraint: no evaluated design violates it
    res2 = optimise("bogie6", {KX: (2.0e6, 30.0e6), KY: (1.0e6, 10.0e6)}, "linear",
                    constraints=[f"{KX} + 2*{KY} <= 2.0e7"], executor="serial", maxiter=3,
                    popsize=5)
    assert all(r["values"][KX] + 2 * r["values"][KY] <= 2.0e7 * (1 + 1e-12)
               for r in res2.history)
    assert res2.best_speed_ms == max(r["critical_speed_ms"] for r in res2.history)


@pytest.mark.parametrize("kwargs,match", [
    ({"bounds": {KX: (3e7, 2e6)}}, "reversed"),
    ({"bounds": {"springs.none.stiffness.x": (1.0, 2.0)}}, "unknown key"),
    ({"bounds": {KX: (-1.0, 2e6)}}, "must be >= 0"),
    ({"bounds": {KX: (2e6, 3e7)}, "constraints": [f"{KX} >= 5e7"]}, "no design"),
    ({"bounds": {KX: (2e6, 3e7)}, "constraints": ["contact.friction >= 0.9"]}, "violated"),
    ({"bounds": {KX: (2e6, 3e7)}, "objective": "best"}, "--objective"),
    ({"bounds": {}}, "at least one"),
])
def test_bad_input(kwargs, match):
    args = {"objective": "linear", **kwargs}
    bounds = args.pop("bounds")
    with pytest.raises(ValueError, match=match):
        optimise("bogie6", bounds, executor="serial", maxiter=1, **args)
