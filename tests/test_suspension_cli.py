"""CLI of the suspension elements (``element-loop``) and bad suspension input at the CLI.

Every bad input is one line on stderr naming the key or option, exit code 2 (README:
"Errors"). The numbers checked come from the closed form of a linear Maxwell element
(k* = k_s iωc/(k_s + iωc)) with the assumed ``YAW_DAMPER`` values, not from our output.
"""

import json
import math

import numpy as np
import pytest

from figcheck import assert_png_drawn, capture_figures
from railstab.vehicle.builtin import YAW_DAMPER

YD = "dampers.yaw_damper_frame1"


def _area(x, y):
    """Area enclosed by the closed polygon (x, y) (shoelace formula)."""
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_element_loop_text_and_json(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    png = tmp_path / "loop.png"
    code, out, err = cli("element-loop", "coach_yd", "--element", "yaw_damper_frame1",
                         "--amplitude", "0.2mm", "--frequency", "5Hz", "--plot", str(png))
    assert code == 0, err
    assert "yaw_damper_frame1 (maxwell)" in out and "blow-off not reached" in out
    (fig,) = figures
    assert_png_drawn(png, fig)
    # the drawn loop, force [kN] over displacement [mm], encloses the energy a linear Maxwell
    # element dissipates per cycle: π Im(k*) A² [J] (= mm kN), of amplitude 0.2 mm
    ks, c1, w = YAW_DAMPER["series_stiffness"], YAW_DAMPER["damping"], 10 * math.pi
    k_star = ks * 1j * w * c1 / (ks + 1j * w * c1)
    x, y = fig.axes[0].get_lines()[0].get_data()
    assert np.abs(x).max() == pytest.approx(0.2, rel=1e-3)
    assert _area(np.asarray(x), np.asarray(y)) == pytest.approx(
        math.pi * k_star.imag * 0.2e-3 ** 2, rel=1e-2)
    code, out, err = cli("element-loop", "coach_yd", "--element", "yaw_damper_frame1",
                         "--amplitude", "0.2mm", "--frequency", f"{10 * math.pi}rad/s",
                         "--json", "--samples", "64")
    assert code == 0, err
    data = json.loads(out)
    ks, c1, w = YAW_DAMPER["series_stiffness"], YAW_DAMPER["damping"], 10 * math.pi
    k_star = ks * 1j * w * c1 / (ks + 1j * w * c1)
    assert data["frequency_hz"] == pytest.approx(5.0, rel=1e-12)
    assert data["equivalent_stiffness_n_per_m"] == pytest.approx(k_star.real, rel=1e-7)
    assert data["equivalent_damping_ns_per_m"] == pytest.approx(k_star.imag / w, rel=1e-7)
    assert data["blowoff_active"] is False
    assert len(data["samples"]["force_n"]) == 64


def test_element_loop_of_a_stop_and_blowoff(cli):
    code, out, _ = cli("element-loop", "coach_yd", "--element", "bump_stop_frame1",
                       "--amplitude", "45mm", "--json", "--samples", "32")
    assert code == 0
    data = json.loads(out)
    assert data["kind"] == "table_stop" and data["blowoff_active"] is None
    assert data["equivalent_damping_ns_per_m"] == 0.0
    code, out, _ = cli("element-loop", "coach_yd", "--element", "yaw_damper_frame2_mirror",
                       "--amplitude", "3mm", "--frequency", "5")
    assert code == 0 and "blow-off ACTIVE" in out


@pytest.mark.parametrize("args,needle", [
    (["--element", "nope", "--amplitude", "1mm"], "no element 'nope'"),
    (["--element", "yaw_damper_frame1", "--amplitude", "0mm"], "--amplitude"),
    (["--element", "yaw_damper_frame1", "--amplitude", "1mm", "--frequency", "5rpm"],
     "--frequency: unknown unit 'rpm'"),
    (["--element", "yaw_damper_frame1", "--amplitude", "1mm", "--frequency", "-2Hz"],
     "--frequency"),
])
def test_element_loop_bad_input(cli, args, needle):
    code, out, err = cli("element-loop", "coach_yd", *args)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and needle in err


@pytest.mark.parametrize("sets,key", [
    ([f"{YD}.series_stiffness=-1"], f"{YD}.series_stiffness"),
    ([f"{YD}.series_stiffness=0"], f"{YD}.series_stiffness"),
    ([f"{YD}.velocity=[0, 0.1, 0.05]", f"{YD}.force=[0, 1000, 2000]"], f"{YD}.velocity"),
    ([f"{YD}.velocity=[0, 0.1, 0.2]", f"{YD}.force=[0, 3000, 2000]"], f"{YD}.force"),
    ([f"{YD}.blowoff_force=-5e3"], f"{YD}.blowoff_force"),
    ([f"{YD}.damping=0"], f"{YD}.damping"),
    (["stops.bump_stop_frame1.clearance=-0.01"], "stops.bump_stop_frame1.clearance"),
    ([f"{YD}.direction=w"], f"{YD}.direction"),
])
def test_bad_suspension_input_is_one_line_naming_the_key(cli, sets, key):
    args = ["critical", "coach_yd"]
    for s in sets:
        args += ["--set", s]
    code, out, err = cli(*args)
    assert code == 2 and out == ""
    assert err.startswith("railstab: error: ") and err.count("\n") == 1
    assert key in err


def test_the_yaml_example_of_the_docs_is_a_vehicle():
    import re
    from pathlib import Path

    import railstab
    from railstab.vehicle.load import read_parameters
    from railstab.vehicle.schema import load_yaml

    text = (Path(__file__).resolve().parents[1] / "docs" / "suspension.md").read_text()
    example = load_yaml(re.search(r"```yaml\n(.*?)```", text, re.S).group(1))
    raw = read_parameters("coach")
    raw["dampers"] = example["dampers"]
    raw["stops"] = raw["stops"] + example["stops"]
    model = railstab.load(raw)
    dampers = model.elements_of("maxwell") + model.elements_of("friction")
    assert [d.name for d in dampers] == [
        "yaw_damper_frame1", "yaw_damper_frame1_mirror", "yaw_damper_frame2",
        "yaw_damper_frame2_mirror", "primary_friction_ws1", "primary_friction_ws1_mirror"]
    assert model.n_states == 2 * model.n_dof + 4
    # the table damper is the bilinear one written as a table: the same law
    bilinear, table = dampers[0], dampers[2]
    for v in (0.01, 0.03, 0.2):
        assert table.dashpot_force(v) == pytest.approx(bilinear.dashpot_force(v), rel=1e-12)
    spring = model.elements_of("table_stop")[-1]
    assert spring.taylor().stiffness[0, 0] == pytest.approx(1e6)  # 5 kN over the first 5 mm
