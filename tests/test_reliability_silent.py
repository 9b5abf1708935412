"""Issue 14, class 1: never silently wrong.

Every result either means what it says or says that it failed: ``--v-max`` bounds every method's
search, a start at rest is an input error (it would report "no hunting" on an unstable bogie), a
run with a non-finite state is a failed run and JSON is strictly valid (no NaN), replacing a
whole section with ``--set`` is refused, and options that would do nothing are refused.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import railstab
from railstab.records import json_ready, to_json
from railstab.units import KMH


def strict_json(text: str):
    """json.loads that fails on NaN / Infinity (which Python's json accepts by default)."""
    def no_constant(name):
        raise AssertionError(f"not valid JSON: {name}")
    return json.loads(text, parse_constant=no_constant)


def one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error:"), err
    return lines[0]


# ------------------------------------------------------------------ v_max reaches every method

def test_v_max_bounds_the_linear_and_quasilinear_searches(cli):
    # bogie6's linear critical speed is 224.8 km/h (README table, seed paper Table 1): below
    # it, a search bounded at 150 km/h must find nothing, and say up to where it looked
    for method, extra in (("linear", []), ("quasilinear", ["--clearance", "6mm"])):
        code, out, err = cli("critical", "bogie6", "--method", method, "--v-max", "150km/h",
                             *extra, "--json")
        assert code == 0, err
        data = strict_json(out)
        assert data["critical_speed_ms"] is None, method
        assert data["settings"]["v_max_ms"] == pytest.approx(150 / KMH), method


@pytest.mark.parametrize("search", ["bisection", "ramp"])
def test_v_max_bounds_the_nonlinear_searches(cli, search):
    code, out, err = cli("critical", "bogie6", "--method", "nonlinear", "--search", search,
                         "--v-max", "150km/h", "--json")
    assert code == 0, err
    data = strict_json(out)
    speeds = [r["speed_ms"] for r in data["runs"]]
    assert speeds and max(speeds) <= 150 / KMH + 1e-9
    # below the linear critical speed of 224.8 km/h nothing hunts from the default start
    assert data["critical_speed_ms"] is None
    assert "41.67" in data["message"]


# ------------------------------------------------------------------ a start at rest

@pytest.mark.parametrize("args", [
    ["critical", "bogie6", "--method", "nonlinear", "--perturbation", "0mm"],
    ["critical", "bogie6", "--method", "nonlinear", "--perturbation", "-1mm"],
    ["bifurcation", "bogie6", "--perturbation", "0mm", "--speeds", "180,216"],
    ["simulate", "bogie6", "--speed", "216", "--perturbation", "0mm"],
])
def test_a_zero_or_negative_perturbation_is_an_input_error(cli, args):
    code, _, err = cli(*args)
    assert code == 2
    assert "--perturbation" in one_error_line(err)


def test_the_searches_refuse_a_start_at_rest():
    from railstab.analysis.nonlinear import Perturbation, bisection, ramp
    from railstab.analysis.nonlinear.diagram import bifurcation
    from railstab.numerics.executors import SerialExecutor

    bogie = railstab.load("bogie6")
    rest = Perturbation(amplitude=0.0)
    with pytest.raises(ValueError, match="perturbation: must be > 0"):
        bisection(bogie, perturbation=rest, executor=SerialExecutor())
    with pytest.raises(ValueError, match="perturbation: must be > 0"):
        ramp(bogie, perturbation=rest)
    with pytest.raises(ValueError, match="perturbation: must be > 0"):
        bifurcation(bogie, np.array([50.0, 60.0]), rest, executor=SerialExecutor())
    assert not Perturbation(amplitude=0.0, velocity=0.01).at_rest  # a moving start is a start


def test_a_zero_displacement_with_a_start_velocity_is_a_start(cli):
    code, out, err = cli("simulate", "bogie6", "--speed", "216", "--time", "2",
                         "--perturbation", "0mm", "--velocity", "0.05", "--json")
    assert code == 0, err
    assert strict_json(out)["perturbation"]["velocity_ms"] == 0.05


# ------------------------------------------------------------------ non-finite -> failed run

def test_a_run_that_blows_up_is_a_failed_run_and_its_json_is_valid(cli):
    code, out, err = cli("simulate", "bogie6", "--speed", "1e6m/s", "--time", "2", "--json")
    assert code == 0, err
    data = strict_json(out)  # no NaN anywhere
    assert data["converged"] is False
    assert data["status"] != "OK"
    assert "en14363" not in data or "exceeded" not in data["en14363"]
    assert "RuntimeWarning" not in err


def test_a_run_that_blows_up_says_so_in_the_text_output(cli):
    code, out, _ = cli("simulate", "bogie6", "--speed", "1e6m/s", "--time", "2")
    assert code == 0
    assert "FAILED RUN" in out


def test_the_one_json_writer_never_writes_nan():
    data = {"a": float("nan"), "b": [np.inf, -np.inf, 1.5], "c": np.float64("nan"),
            "d": np.array([1.0, np.nan]), "e": (1, 2), "f": 3 + 4j, "g": np.int64(7)}
    text = to_json(data)
    assert strict_json(text) == {"a": None, "b": [None, None, 1.5], "c": None,
                                 "d": [1.0, None], "e": [1, 2], "f": [3.0, 4.0], "g": 7}
    assert json_ready(float("inf")) is None


def test_the_simulation_record_says_converged():
    from railstab.analysis.nonlinear import simulate

    sim = simulate(railstab.load("bogie6"), 50.0, 1.0)
    assert sim.converged and sim.to_dict()["converged"] is True


# ------------------------------------------------------------------ --set of a whole section

@pytest.mark.parametrize("assignment", ["contact={}", "contact={friction: 0.2}", "springs=[]",
                                        "wheelsets=[]", "springs.primary_ws1={}"])
def test_replacing_a_section_is_refused(cli, assignment):
    code, _, err = cli("critical", "coach", "--set", assignment)
    assert code == 2
    line = one_error_line(err)
    assert "replacing it would reset" in line and assignment.split("=")[0] in line


def test_replacing_a_section_is_refused_by_the_api():
    with pytest.raises(ValueError, match="is a section"):
        railstab.load("bogie6", ["contact={}"])
    # a key inside the section is what a user means
    assert railstab.load("bogie6", ["contact.friction=0.2"]).params["contact"]["friction"] == 0.2


# ------------------------------------------------------------------ options that do nothing

@pytest.mark.parametrize(("args", "option"), [
    (["critical", "coach", "--clearance", "5mm"], "--clearance"),
    (["eigen", "coach", "--clearance", "5mm", "--speeds", "100,200"], "--clearance"),
    (["simulate", "coach", "--speed", "180", "--clearance", "5mm"], "--clearance"),
    (["sweep", "coach", "--param", "contact.friction=0.2:0.3:2", "--clearance", "5mm",
      "--executor", "serial"], "--clearance"),
    (["critical", "bogie6", "--method", "linear", "--amplitude", "3mm"], "--amplitude"),
    (["critical", "bogie6", "--method", "linear", "--plot", "x.png"], "--plot"),
    (["critical", "bogie6", "--method", "nonlinear", "--plot", "x.png"], "--plot"),
    (["critical", "bogie6", "--method", "linear", "--search", "ramp"], "--search"),
    (["critical", "bogie6", "--method", "quasilinear", "--amplitude", "3mm",
      "--perturbation", "5mm"], "--perturbation"),
    (["bifurcation", "bogie6", "--method", "quasilinear", "--speeds", "50:70:1"], "--speeds"),
    (["bifurcation", "bogie6", "--method", "quasilinear", "--time", "5s"], "--time"),
    (["bifurcation", "bogie6", "--method", "nonlinear", "--amplitudes", "1:3:1mm"],
     "--amplitudes"),
    (["bifurcation", "bogie6", "--method", "nonlinear", "--refine"], "--refine"),
    (["simulate", "bogie6", "--speed", "180", "--wavelength", "30m"], "--wavelength"),
    (["show", "bogie6", "-o", "b.yaml"], "-o/--output"),
    (["creep-curve", "--law", "she", "--bound", "elliptic"], "--bound"),
    (["creep-curve", "--max-spin", "3/m"], "--max-spin"),
    (["hertz", "--A", "0.8/m", "--B", "0.3/m", "--wheel-profile-radius", "-200mm"],
     "--wheel-profile-radius"),
    (["sweep", "bogie6", "--param", "contact.friction=0.2:0.3:2", "--executor", "serial",
      "--workers", "2"], "--workers"),
    (["report", "bogie6", "--no-nonlinear", "--budget", "10s"], "--budget"),
    (["sensitivity", "bogie6", "--top", "5", "--json", "--executor", "serial"], "--top"),
])
def test_an_option_that_would_do_nothing_is_refused(cli, tmp_path, monkeypatch, args, option):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(*args)
    assert code == 2
    assert one_error_line(err).startswith(f"railstab: error: {option}")
    assert not list(tmp_path.iterdir())  # nothing written


def test_a_third_column_in_a_profile_file_is_refused(cli, tmp_path):
    from railstab.geometry import load_profile

    rows = [(y, 0.0004 * y * y, 1.0) for y in np.linspace(-20.0, 20.0, 41)]
    path = tmp_path / "rail3.txt"
    path.write_text("\n".join(f"{a:.3f} {b:.4f} {c:.1f}" for a, b, c in rows))
    with pytest.raises(ValueError, match=r"rail3.txt: line 1: expected two columns .* got 3"):
        load_profile(str(path), "rail")
    code, _, err = cli("conicity", "S1002", str(path))
    assert code == 2 and "expected two columns" in one_error_line(err)
