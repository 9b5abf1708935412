"""CLI of the model commands: show, eigen, critical (linear)."""

import json

import pytest

import railstab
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


def test_eigen_writes_csv_and_png(cli, tmp_path):
    png, csv = tmp_path / "e.png", tmp_path / "e.csv"
    code, _, _ = cli("eigen", "wickens", "--speeds", "10:50:10m/s", "--plot", str(png),
                     "-o", str(csv))
    assert code == 0
    assert png.stat().st_size > 10_000
    header = csv.read_text().splitlines()[0]
    assert "speed_kmh" in header and "damping_ratio" in header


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
