"""Sweeps: executors agree with each other and with direct calls; failures are recorded; bad
input stops before any work (railstab.studies.sweep)."""

import os

import numpy as np
import pytest

from railstab.analysis.quasilinear import quasilinear_critical_speed
from railstab.studies.sweep import VOLATILE, sweep
from railstab.vehicle.load import load
from rowcompare import assert_rows_close

KX = np.array([3.0e6, 8.0e6, 20.0e6])
KY = np.array([1.5e6, 6.0e6])
GRID = {"springs.primary_*.stiffness.x": KX, "springs.primary_*.stiffness.y": KY}


def stable_rows(result):
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in result.rows()]


@pytest.fixture(scope="module")
def serial():
    return sweep("bogie6", GRID, "quasilinear", 0.005, executor="serial")


def test_serial_sweep_equals_direct_calls(serial):
    # an independent path to the same models: whole-vector overrides of each primary spring
    assert serial.shape == (3, 2)
    for row in serial.rows():
        kx, ky = row["springs.primary_*.stiffness.x"], row["springs.primary_*.stiffness.y"]
        model = load("bogie6", [f"springs.primary_ws1.stiffness=[{kx!r}, {ky!r}, 0.0]",
                                f"springs.primary_ws2.stiffness=[{kx!r}, {ky!r}, 0.0]"])
        direct = quasilinear_critical_speed(model, 0.005)
        assert row["status"] == "found"
        assert row["critical_speed_ms"] == direct.critical_speed_ms
        assert row["frequency_hz"] == direct.frequency_hz
    # the grid is the product, the last key fastest
    assert [r["springs.primary_*.stiffness.x"] for r in serial.rows()] == list(np.repeat(KX, 2))
    assert np.isfinite(serial.grid()).all()


def test_local_pool_gives_the_same_numbers(serial):
    pooled = sweep("bogie6", GRID, "quasilinear", 0.005, executor="local", workers=2)
    assert_rows_close(stable_rows(pooled), stable_rows(serial))
    assert pooled.fingerprint == serial.fingerprint
    assert all(p["pid"] != os.getpid() for p in pooled.points)  # computed in the workers
    assert pooled.executor.startswith("local pool")


def test_failing_point_is_recorded_and_the_sweep_goes_on(tmp_path):
    # a contact table narrower than the amplitude: that point raises, the others run
    out = tmp_path / "fail.csv"
    res = sweep("bogie6", {"contact.table_half_width": [0.002, 0.02, 0.03]}, "quasilinear",
                0.005, executor="serial", output=out)
    status = [r["status"] for r in res.rows()]
    assert status == ["error", "found", "found"]
    assert "exceeds the contact table" in res.rows()[0]["message"]
    assert res.rows()[0]["critical_speed_ms"] is None
    assert out.read_text().count("\n") == 4  # header + 3 rows
    assert out.with_suffix(".jsonl").read_text().count("\n") == 4  # header + 3 points


def test_non_converged_and_stable_points_say_so():
    res = sweep("wheelset", {"springs.lateral.stiffness.y": [1.0e6, 2.0e8]}, "linear",
                executor="serial", overrides=["contact.poisson_ratio=1e-9"], v_max=400.0)
    # Wickens (2003, ch. 3), the restrained wheelset's closed form: a very stiff lateral spring
    # makes the denominator of Vc² negative, so there is no Hopf point
    assert [r["status"] for r in res.rows()] == ["found", "stable_in_range"]


@pytest.mark.parametrize("grid,match", [
    ({"springs.nope.stiffness.x": [1.0, 2.0]}, "unknown key"),
    ({"contact.friction": []}, "empty"),
    ({"contact.friction": [0.2, -0.1]}, "must be > 0"),
    ({"contact.friction": [0.2, 0.2]}, "repeated"),
    ({}, "at least one"),
    ({"springs.primary_*.stiffness.x": [1e6], "springs.primary_ws1.stiffness.0": [2e6]},
     "already swept"),
])
def test_bad_input_fails_before_any_work(grid, match, tmp_path, monkeypatch):
    trace = tmp_path / "trace.log"
    monkeypatch.setenv("RAILSTAB_STUDY_TRACE", str(trace))
    with pytest.raises(ValueError, match=match):
        sweep("bogie6", grid, "quasilinear", 0.005, executor="serial")
    assert not trace.exists()


def test_bad_method_settings_and_executor_fail_before_any_work(tmp_path, monkeypatch):
    trace = tmp_path / "trace.log"
    monkeypatch.setenv("RAILSTAB_STUDY_TRACE", str(trace))
    grid = {"contact.friction": [0.2, 0.3]}
    with pytest.raises(ValueError, match="--method"):
        sweep("bogie6", grid, "magic")
    with pytest.raises(ValueError, match="amplitude"):
        sweep("bogie6", grid, "quasilinear", -1.0)
    with pytest.raises(ValueError, match="cannot reach the Dask scheduler"):
        sweep("bogie6", grid, "quasilinear", 0.005, executor="dask://127.0.0.1:1")
    with pytest.raises(ValueError, match="--executor"):
        sweep("bogie6", grid, "quasilinear", 0.005, executor="dask://nohost")
    with pytest.raises(ValueError, match="--resume: needs"):
        sweep("bogie6", grid, "quasilinear", 0.005, resume=True)
    assert not trace.exists()


def test_figures(serial, tmp_path):
    from xml.etree import ElementTree

    from matplotlib.collections import QuadMesh
    from matplotlib.figure import Figure

    from figcheck import assert_png_drawn, has_curve
    from railstab.plots.figure import save_figure
    from railstab.plots.studies import plot_sweep

    fig = plot_sweep(serial)
    assert isinstance(fig, Figure) and len(fig.axes) >= 2  # the map and its colour bar
    # the map: the critical speeds [km/h] of the grid, kx along x and ky along y in MN/m,
    # and a star on the highest
    (mesh,) = [c for c in fig.axes[0].collections if isinstance(c, QuadMesh)]
    speeds = np.array([[r["critical_speed_ms"] for r in serial.rows()]]).reshape(3, 2) * 3.6
    assert np.asarray(mesh.get_array()).reshape(2, 3) == pytest.approx(speeds.T, rel=1e-12)
    k = np.unravel_index(np.argmax(speeds), speeds.shape)
    assert any(
        line.get_marker() == "*" and line.get_xdata()[0] == pytest.approx(KX[k[0]] * 1e-6)
        and line.get_ydata()[0] == pytest.approx(KY[k[1]] * 1e-6)
        for line in fig.axes[0].get_lines())
    assert_png_drawn(save_figure(fig, tmp_path / "map.png"), fig)
    one = sweep("bogie6", {"contact.table_half_width": [0.002, 0.03]}, "quasilinear", 0.005,
                executor="serial")
    line = plot_sweep(one)
    # 1-D: the speed over the half-width in mm, the failed point left out of the line
    v = one.rows()[1]["critical_speed_ms"]
    assert has_curve(line, [2.0, 30.0], [np.nan, 3.6 * v])
    svg = ElementTree.parse(save_figure(line, tmp_path / "line.svg")).getroot()
    assert svg.tag == "{http://www.w3.org/2000/svg}svg"


def test_fold_and_nonlinear_sweeps_agree():
    # two routes to the nonlinear critical speed: the README's bogie6 table puts the
    # quasilinear fold within 1.8 % of time integration (−0.65 % at this 6 mm clearance; the
    # seed paper of Alonso & Giménez claims about 2 %); the bisection's own tolerance is
    # 0.5 m/s (0.8 %), so 2 % holds both
    grid = {"contact.friction": [0.3]}
    fold = sweep("bogie6", grid, "fold", executor="serial")
    nonlinear = sweep("bogie6", grid, "nonlinear", executor="serial", nonlinear_tol=0.5)
    assert fold.rows()[0]["status"] == nonlinear.rows()[0]["status"] == "found"
    v_fold = fold.rows()[0]["critical_speed_ms"]
    v_nl = nonlinear.rows()[0]["critical_speed_ms"]
    assert abs(v_fold - v_nl) / v_nl < 0.02
