"""CLI ``conicity`` and ``contact-table``: output, files, one-line errors with exit code 2.

Reference value: tanγe(3 mm) ≈ 0.18 for S1002 / 60E1 1:40 (EN 15302 method; an independent
rigid-contact computation checked against Vollebregt's CONTACT) (±0.02, as in
tests/test_geometry_conicity.py).
"""

from __future__ import annotations

import json

import pytest

from figcheck import assert_png_drawn, capture_figures, has_curve
from railstab.cli.geometry import parse_inclination
from railstab.geometry import (
    ContactTable,
    TrackSetup,
    equivalent_conicity,
    make_contact_table,
    rail_60e1,
    s1002,
)
from railstab.geometry.tables import COL_DELTA_R


def test_conicity_json(cli):
    code, out, err = cli("conicity", "S1002", "60E1", "--amplitude", "1:6:1mm", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["amplitude_mm"] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert d["tan_gamma_e"][2] == pytest.approx(0.18, abs=0.02)
    assert d["flange_contact_m"]["left"] > 0.0 > d["flange_contact_m"]["right"]
    assert d["setup"]["gauge"] == pytest.approx(1.435)


def test_conicity_table_text_and_harmonic(cli):
    code, out, _ = cli("conicity", "conical:0.1", "60E1", "--amplitude", "1,2mm",
                       "--method", "harmonic", "--inclination", "0", "--no-roll")
    assert code == 0
    assert "tanγe" in out and "flange contact (contact angle >= 45°), left wheel" in out
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert [float(r[1]) for r in rows] == pytest.approx([0.1, 0.1], abs=1e-4)


@pytest.mark.slow
def test_contact_table_csv_and_plot(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    csv_path, png = tmp_path / "t.csv", tmp_path / "t.png"
    code, out, err = cli("contact-table", "S1002", "UIC60", "-o", str(csv_path),
                         "--y-max", "8mm", "--step", "0.1mm", "--plot", str(png))
    assert code == 0, err
    table = ContactTable.from_csv(csv_path)
    assert table.n == 161 and table.dy == pytest.approx(1e-4)
    assert table.meta["wheel_left"] == "S1002"
    # the figure draws the CSV's rolling-radius difference [mm] over y [mm]
    (fig,) = figures
    assert_png_drawn(png, fig)
    assert has_curve(fig, table.y * 1e3, table.data[:, COL_DELTA_R] * 1e3, rel=1e-6)


def test_elastic_option(cli, tmp_path):
    """``--elastic LOAD``: the Kik–Piotrowski table at that wheel load, the same API numbers."""
    code, out, err = cli("conicity", "S1002", "60E1", "--amplitude", "1,3mm", "--json",
                         "--elastic", "55kN")
    assert code == 0, err
    d = json.loads(out)
    assert d["contact_model"] == "elastic" and d["wheel_load_N"] == pytest.approx(55e3)
    table = make_contact_table(TrackSetup(s1002(), rail_60e1()), y_max=0.01,
                               contact_model="elastic", wheel_load=55e3)
    ref = equivalent_conicity(table, [1e-3, 3e-3]).tan_gamma_e
    assert d["tan_gamma_e"] == pytest.approx(list(ref), rel=1e-9)
    csv_path = tmp_path / "e.csv"
    code, out, err = cli("contact-table", "S1002", "60E1", "-o", str(csv_path), "--elastic",
                         "55000N", "--y-max", "2mm")
    assert code == 0, err
    assert "contact table (elastic)" in out
    assert ContactTable.from_csv(csv_path).meta["penetration_ratio"] == 0.55


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--elastic", "-3kN"], "--elastic"),
        (["--elastic", "heavy"], "--elastic"),
        (["--gauge", "wide"], "--gauge"),
        (["--inclination", "1:0"], "--inclination"),
        (["--gauge", "1400mm"], "does not fit"),
        (["--amplitude", "1:9:1mm", "--y-max", "6mm"], "amplitude = 7 mm"),
        (["--method", "klingel"], "--method"),
    ],
)
def test_conicity_bad_input_one_line_exit_2(cli, args, needle):
    code, _, err = cli("conicity", "S1002", "60E1", *args)
    assert code == 2
    assert err.strip().count("\n") == 0
    assert needle in err


def test_bad_profile_file_one_line(cli, tmp_path):
    bad = tmp_path / "wheel.dat"
    bad.write_text("0 0\n1 1\nnan 2\n")
    code, _, err = cli("conicity", str(bad), "60E1")
    assert code == 2 and err.strip().count("\n") == 0
    assert "wheel.dat" in err
    code, _, err = cli("contact-table", "nofile.prw", "60E1", "-o", str(tmp_path / "x.csv"))
    assert code == 2 and "nofile.prw" in err


def test_parse_inclination():
    assert parse_inclination("--i", "1:40") == pytest.approx(0.0249948, rel=1e-6)
    assert parse_inclination("--i", "0") == 0.0
    assert parse_inclination("--i", "2.5deg") == pytest.approx(0.0436332, rel=1e-6)
