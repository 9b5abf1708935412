"""CLI of the model commands: show, eigen, critical (linear)."""

import csv
import json
import math

import numpy as np
import pytest

import railstab
from figcheck import assert_png_drawn, capture_figures, has_curve
from railstab.analysis.linear.modes import eigen
from railstab.units import KMH


def test_show_yaml_round_trip(cli, tmp_path):
    code, out, _ = cli("show", "bogie6", "--yaml", "--clearance", "4mm")
    assert code == 0
    path = tmp_path / "b.yaml"
    path.write_text(out)
    model = railstab.load(path)
    assert model.flange_clearance == pytest.approx(0.004)


def test_critical_linear_json_keys(cli):
    code, out, _ = cli("critical", "bogie6", "--method", "linear", "--json")
    assert code == 0
    data = json.loads(out)
    for key in ("method", "critical_speed_ms", "critical_speed_kmh", "frequency_hz", "mode",
                "settings", "converged"):
        assert key in data
    assert data["method"] == "linear"
    assert data["critical_speed_kmh"] == pytest.approx(KMH * data["critical_speed_ms"])
    # README, bogie6 table: the linear critical speed is 224.8 km/h at every clearance
    assert data["critical_speed_kmh"] == pytest.approx(224.8, abs=0.05)
    # the definition, checked on the eigenvalues themselves: the largest real part of an
    # oscillatory eigenvalue changes sign there, at the reported frequency
    model = railstab.load("bogie6")
    v = data["critical_speed_ms"]

    def growth(speed):
        lam = eigen(model, speed).eigenvalues
        return lam[lam.imag > 0.1].real.max()

    assert growth(0.998 * v) < 0.0 < growth(1.002 * v)
    lam = eigen(model, v).eigenvalues
    top = lam[lam.imag > 0.1][np.argmax(lam[lam.imag > 0.1].real)]
    assert data["frequency_hz"] == pytest.approx(top.imag / (2 * math.pi), rel=1e-3)


def test_eigen_writes_csv_and_png(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    png, table = tmp_path / "e.png", tmp_path / "e.csv"
    code, _, err = cli("eigen", "wickens", "--speeds", "10:50:10m/s", "--plot", str(png),
                       "-o", str(table))
    assert code == 0, err
    rows = list(csv.DictReader(table.open()))
    speeds = sorted({float(r["speed_ms"]) for r in rows})
    assert speeds == pytest.approx([10.0, 20.0, 30.0, 40.0, 50.0])
    for r in rows:  # each row is one eigenvalue λ: ζ = -Re λ / |λ|, f = |Im λ| / 2π, 3.6 km/h
        lam = complex(float(r["real"]), float(r["imag"]))
        assert float(r["speed_kmh"]) == pytest.approx(3.6 * float(r["speed_ms"]), rel=1e-12)
        assert float(r["damping_ratio"]) == pytest.approx(-lam.real / abs(lam), rel=1e-9)
        assert float(r["frequency_hz"]) == pytest.approx(abs(lam.imag) / (2 * math.pi),
                                                         rel=1e-9)
    # the figure draws the damping ratio vs speed of the table's oscillatory modes up to 30 Hz
    # (plot_eigen_sweep's frequency range)
    (fig,) = figures
    assert_png_drawn(png, fig)
    drawn = 0
    for mode in sorted({r["mode"] for r in rows}):
        own = [r for r in rows if r["mode"] == mode]
        if 0.05 < max(float(r["frequency_hz"]) for r in own) <= 30.0:
            drawn += 1
            assert has_curve(fig, [float(r["speed_kmh"]) for r in own],
                             [float(r["damping_ratio"]) for r in own]), mode
    assert drawn >= 2


@pytest.mark.parametrize("args,needle", [
    (["critical", "bogie6", "--set", "bodies.frame.mass=-2"], "bodies.frame.mass"),
    (["critical", "bogie6", "--set", "bodies.frame.mas=2"], "bodies.frame.mas"),
    (["critical", "bogie6", "--set", "springs.primary_ws1.stiffness=[1, -1, 0]"],
     "springs.primary_ws1.stiffness[1]"),
    (["eigen", "bogie6", "--speeds", "0:10:1"], "--speeds"),
    (["critical", "coach", "--set", "contact.wheel=/no/such/file.prw"], "/no/such/file.prw"),
    (["critical", "no_such_model"], "no_such_model"),
    (["critical", "bogie6", "--clearance", "-3mm"], "--clearance"),
    (["critical", "bogie6", "--method", "magic"], "--method"),
])
def test_bad_input_one_line_exit_2(cli, args, needle):
    code, _, err = cli(*args)
    assert code == 2
    assert err.count("\n") == 1
    assert needle in err


@pytest.mark.parametrize(("method", "extra", "key"), [
    ("linear", [], "v_max_ms"),
    ("quasilinear", ["--clearance", "6mm"], "v_max_ms"),
    ("nonlinear", [], "v_max_ms"),
    ("nonlinear", ["--search", "ramp"], "v_start_ms"),
])
def test_v_max_reaches_every_method(cli, method, extra, key):
    # bogie6 hunts from 218.8 km/h (6 mm clearance; README table): below 150 km/h no method
    # may find a critical speed, and each says it searched up to 150 km/h
    code, out, _ = cli("critical", "bogie6", "--method", method, *extra, "--v-max", "150km/h",
                       "--json")
    assert code == 0
    data = json.loads(out)
    assert data["method"] == method and data["critical_speed_ms"] is None
    assert data["settings"][key] == pytest.approx(150.0 / KMH)


def test_set_takes_the_patterns_of_param(cli):
    def speed(*sets):
        args = [a for s in sets for a in ("--set", s)]
        code, out, _ = cli("critical", "bogie6", "--json", *args)
        assert code == 0
        return json.loads(out)["critical_speed_ms"]

    pattern = speed("springs.primary_*.stiffness.x=8e6")
    assert pattern == speed("springs.primary_ws1.stiffness.0=8e6",
                            "springs.primary_ws2.stiffness.0=8e6")
    assert pattern != speed()
    code, _, err = cli("critical", "bogie6", "--set", "springs.nope_*.stiffness.x=1")
    assert code == 2 and err.count("\n") == 1 and "springs.nope_*" in err
