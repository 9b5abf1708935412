"""CLI of the nonlinear method: simulate, critical --method nonlinear, bifurcation."""

import csv
import json
import re

import numpy as np
import pytest

from figcheck import assert_png_drawn, capture_figures, has_curve
from railstab.units import KMH


def test_simulate_writes_png_csv_and_json(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    png, table = tmp_path / "run.png", tmp_path / "run.csv"
    code, out, _ = cli("simulate", "bogie6", "--speed", "234km/h", "--time", "4",
                       "--perturbation", "8mm", "--shape", "uniform", "--plot", str(png),
                       "-o", str(table))
    assert code == 0
    assert "65 m/s = 234.0 km/h" in out and "limit_cycle" in out and "EN 14363" in out
    with table.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2001 and "ws2.sum_Y_N" in rows[0]
    t = np.array([float(r["t_s"]) for r in rows])
    y = np.array([[float(r[f"ws{k}.y_m"]) for k in (1, 2)] for r in rows])
    assert t[-1] == pytest.approx(4.0)
    assert y[0] == pytest.approx([0.008, 0.008])  # the uniform 8 mm start
    for r in rows[::100]:  # ΣY: the sum of the two wheels' lateral forces
        for k in (1, 2):
            assert float(r[f"ws{k}.sum_Y_N"]) == pytest.approx(
                float(r[f"ws{k}.Y_left_N"]) + float(r[f"ws{k}.Y_right_N"]), rel=1e-9, abs=1e-6)
    # the figure draws those displacements [mm] over time, with the ±6 mm flange clearance
    (fig,) = figures
    assert_png_drawn(png, fig)
    for k in range(2):
        assert has_curve(fig, t, y[:, k] * 1e3, rel=1e-6)
    flange = sorted(line.get_ydata()[0] for line in fig.axes[0].get_lines()
                    if line.get_linestyle() == ":")
    assert flange == pytest.approx([-6.0, 6.0])
    code, out, _ = cli("simulate", "bogie6", "--speed", "180", "--time", "5s",
                       "--perturbation", "0mm", "--irregularity", "5mm", "--wavelength", "15m",
                       "--json")
    assert code == 0
    data = json.loads(out)
    assert data["perturbation"]["irregularity_amplitude_m"] == pytest.approx(0.005)
    assert data["perturbation"]["irregularity_wavelength_m"] == pytest.approx(15.0)
    assert data["speed_ms"] == 50.0 and data["classification"]["kind"] == "decaying"
    assert "en14363" in data


@pytest.mark.parametrize("search", ["bisection", "ramp"])
@pytest.mark.slow
def test_critical_nonlinear_json(cli, search):
    code, out, err = cli("critical", "bogie6", "--method", "nonlinear", "--search", search,
                         "--clearance", "10mm", "--json")
    assert code == 0, err
    data = json.loads(out)
    for key in ("method", "critical_speed_ms", "critical_speed_kmh", "frequency_hz", "mode",
                "settings", "converged", "amplitude_m", "search", "tolerance_ms",
                "bracket_ms", "runs", "linear_critical_speed_ms"):
        assert key in data
    assert data["method"] == "nonlinear" and data["search"] == search
    assert data["critical_speed_kmh"] == pytest.approx(KMH * data["critical_speed_ms"])
    assert data["critical_speed_ms"] < data["linear_critical_speed_ms"]
    assert data["settings"]["perturbation"]["amplitude_m"] == pytest.approx(0.012)
    assert data["settings"]["flange_clearance_m"] == pytest.approx(0.010)
    assert len(data["runs"]) == data["n_runs"] >= 5


@pytest.mark.slow
def test_critical_nonlinear_text_and_perturbation(cli):
    code, out, _ = cli("critical", "bogie6", "--method", "nonlinear", "--clearance", "10mm",
                       "--perturbation", "5mm")
    assert code == 0
    assert "nonlinear critical speed (bisection)" in out and "start 5 mm" in out
    # README, bogie6 at C = 10 mm: the branch is subcritical, its fold (the lowest speed of
    # hunting, from a large start) at 193.6 km/h, the linear Hopf point at 224.8 km/h. A 5 mm
    # start hunts from a speed between the two, or just above the Hopf point: there the growth
    # rate rises from zero with V - V_Hopf, and a run of finite length needs a margin (2 %)
    kmh = float(re.search(r"([\d.]+) km/h", out).group(1))
    assert 193.6 - 1.0 <= kmh <= 224.8 * 1.02


def test_bifurcation_nonlinear_files(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    png, table = tmp_path / "b.png", tmp_path / "b.csv"
    code, out, err = cli("bifurcation", "bogie6", "--clearance", "10mm", "--speeds",
                         "50,58,66m/s", "--time", "10s", "--plot", str(png), "-o", str(table))
    assert code == 0, err
    assert "stable branches" in out and "lowest speed with a sustained cycle" in out
    with table.open() as fh:
        rows = list(csv.DictReader(fh))
    assert {r["direction"] for r in rows} == {"down", "up"}
    # README, bogie6 at C = 10 mm: nonlinear critical speed 193.6 km/h (53.8 m/s), linear
    # 224.8 km/h (62.4 m/s). Coming down from hunting the cycle survives to 58 m/s and is gone
    # at 50; going up from rest the equilibrium holds below the linear critical speed and hunts
    # above it, on the same cycle as the down chain (one attractor)
    kind = {(r["direction"], float(r["speed_ms"])): r["kind"] for r in rows}
    assert kind == {("down", 66.0): "limit_cycle", ("down", 58.0): "limit_cycle",
                    ("down", 50.0): "decaying", ("up", 50.0): "decaying",
                    ("up", 58.0): "decaying", ("up", 66.0): "limit_cycle"}
    amp = {(r["direction"], float(r["speed_ms"])): float(r["amplitude_mm"]) for r in rows}
    assert amp[("up", 66.0)] == pytest.approx(amp[("down", 66.0)], rel=1e-3)
    assert amp[("down", 66.0)] > 10.0  # beyond the flange clearance
    # the figure draws the down chain's settled amplitudes [mm] over speed [km/h]
    (fig,) = figures
    assert_png_drawn(png, fig)
    assert has_curve(fig, [180.0, 208.8, 237.6],
                     [0.0, amp[("down", 58.0)], amp[("down", 66.0)]], rel=1e-6)
    code, out, _ = cli("bifurcation", "bogie6", "--clearance", "10mm", "--speeds",
                       "180:220:20km/h", "--time", "10", "--json")
    data = json.loads(out)
    assert data["method"] == "nonlinear"
    assert [p["speed_kmh"] for p in data["points"] if p["direction"] == "up"] == \
        pytest.approx([180.0, 200.0, 220.0])
