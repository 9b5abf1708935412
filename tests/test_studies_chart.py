"""The stability chart (critical speed vs equivalent conicity): API, CLI, bad input.

The chart composes the analyses: each of its numbers must be what the analysis itself gives on
the same vehicle (the linear critical speed, the automatic quasilinear one, EN 15302's tanγe at
3 mm on the model's contact table), and the cases must be the product that was asked for.
"""

import csv
import json

import pytest

from figcheck import assert_png_drawn, capture_figures, has_curve
from railstab.analysis.linear import KMH, critical_speed
from railstab.analysis.quasilinear import quasilinear_critical_speed
from railstab.geometry import equivalent_conicity
from railstab.studies.chart import chart_cases, parse_rail, stability_chart
from railstab.vehicle.load import load

#: bogie6 on real profiles (cheap: 6 DOF); the rail inclination is the chart's variable
BASE = ["contact.table_half_width=0.012", "contact.contact_model=rigid"]


def _direct(rail_inclination):
    model = load("bogie6", BASE + ["contact.profile=real", "contact.wheel=S1002",
                                   "contact.rail=60E1",
                                   f"contact.inclination={rail_inclination!r}"])
    return (critical_speed(model).critical_speed_ms * KMH,
            quasilinear_critical_speed(model).critical_speed_ms * KMH,
            float(equivalent_conicity(model.contact.table, 0.003).tan_gamma_e[0]))


def test_chart_api_equals_the_analyses():
    result = stability_chart("bogie6", ["S1002"], ["60E1@1:40", "60E1@1:20"],
                             methods=["quasilinear", "linear"], overrides=BASE,
                             executor="serial")
    assert result.methods == ("linear", "quasilinear")  # drawing order, whatever was given
    rows = result.rows()
    assert [r["inclination"] for r in rows] == [1.0 / 40.0, 1.0 / 20.0]
    for row in rows:
        lin, ql, tan_gamma = _direct(row["inclination"])
        assert row["linear_status"] == row["quasilinear_status"] == "found"
        assert row["linear_kmh"] == pytest.approx(lin, rel=1e-9)
        assert row["quasilinear_kmh"] == pytest.approx(ql, rel=1e-9)
        assert row["tan_gamma_e"] == pytest.approx(tan_gamma, rel=1e-12)
        assert row["quasilinear_branch_kind"] in ("subcritical", "supercritical")
    # the 1:20 cant turns the rail crown towards the wheel flange: a different contact
    # geometry, so the two cases must not collapse to one
    assert rows[0]["tan_gamma_e"] != pytest.approx(rows[1]["tan_gamma_e"], rel=1e-3)


def test_chart_cli_writes_csv_json_and_figure(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    out, fig = tmp_path / "chart.csv", tmp_path / "chart.png"
    args = ["stability-chart", "bogie6", "--wheels", "S1002", "--rails", "60E1@1:40,60E1@1:20",
            "--methods", "linear,quasilinear", "--executor", "serial"]
    args += sum((["--set", s] for s in BASE), [])
    code, text, err = cli(*args, "-o", str(out), "--plot", str(fig))
    assert code == 0, err
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 2
    lin, ql, tan_gamma = _direct(1.0 / 20.0)
    assert float(rows[1]["linear_kmh"]) == pytest.approx(lin, rel=1e-9)
    assert float(rows[1]["quasilinear_kmh"]) == pytest.approx(ql, rel=1e-9)
    assert float(rows[1]["tan_gamma_e"]) == pytest.approx(tan_gamma, rel=1e-12)
    # the chart draws each method's critical speeds [km/h] over the cases' tanγe
    (drawn,) = figures
    assert_png_drawn(fig, drawn)
    order = sorted(rows, key=lambda r: float(r["tan_gamma_e"]))
    for method in ("linear", "quasilinear"):
        assert has_curve(drawn, [float(r["tan_gamma_e"]) for r in order],
                         [float(r[f"{method}_kmh"]) for r in order]), method
    assert "1:20" in text
    code, text, err = cli(*args, "--json")
    assert code == 0, err
    data = json.loads(text)
    assert data["study"] == "stability-chart" and len(data["rows"]) == 2
    assert data["rows"][0]["linear_kmh"] == pytest.approx(float(rows[0]["linear_kmh"]))


def test_cases_are_the_product_with_wear_states(reference_dir):
    worn = str(reference_dir / "profiles" / "worn_high_mileage.prw")
    cases = chart_cases(["S1002", worn], ["60E1", "60E1@1:20"], [1.432, 1.437],
                        [0.0, 0.5, 1.0])
    # wear 0 (new), 0.5 (interpolated), 1 (the worn wheel) x 2 rails x 2 gauges
    assert len(cases) == 12
    states = {(c.wheel, c.worn, c.wear) for c in cases}
    assert states == {("S1002", None, 0.0), ("S1002", worn, 0.5), (worn, None, 0.0)}
    mid = next(c for c in cases if c.worn)
    assert f"contact.wheel_worn={worn}" in mid.overrides()
    assert "contact.wear=0.5" in mid.overrides()
    assert {c.gauge for c in cases} == {1.432, 1.437}


def test_parse_rail():
    assert parse_rail("60E1") == ("60E1", None)
    assert parse_rail("60E1@1:40") == ("60E1", 0.025)
    assert parse_rail(" 60E1 @ 0.05 ") == ("60E1", 0.05)


def _error_line(err):
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("railstab: error: ")
    return lines[0]


@pytest.mark.parametrize("extra,match", [
    (["--rails", "60E1@1:0"], "inclination"),
    (["--rails", "60E1@abc"], "inclination"),
    (["--rails", "nope.prr"], "--rails"),
    (["--wheels", "nope.prw"], "--wheels"),
    (["--wheels", "S1002,"], "--wheels"),
    (["--wear", "0,0.5"], "--wear"),
    (["--wear", "0,1.5", "--wheels", "S1002,S1002"], "--wear"),
    (["--gauges", "1435"], "--gauges"),
    (["--gauges", "1435m"], "--gauges"),
    (["--methods", "linear,eigen"], "--methods"),
    (["--methods", "linear,linear"], "--methods"),
    (["-o", "chart.txt"], "-o/--output"),
    (["--plot", "chart.pdf"], "--plot"),
    (["--executor", "serial", "--workers", "2"], "--workers"),
])
def test_bad_input_is_one_line_and_exit_2(cli, extra, match, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = {"--wheels": "S1002", "--rails": "60E1"}
    rest = []
    i = 0
    while i < len(extra):
        if extra[i] in args:
            args[extra[i]] = extra[i + 1]
        else:
            rest += extra[i:i + 2]
        i += 2
    code, _, err = cli("stability-chart", "bogie6", *sum(([k, v] for k, v in args.items()), []),
                       *rest)
    assert code == 2
    assert match in _error_line(err)
    assert not list(tmp_path.iterdir())  # nothing written
