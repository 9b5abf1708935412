"""CLI of the contact layer: ``hertz``, ``creep``, ``creep-curve`` and the contact ``demo``.

Reference values: the worked examples of Vollebregt's CONTACT program, examples/tractcurv
(Hertz) and examples/fastsim (FASTSIM, Kalker 1982).
"""

from __future__ import annotations

import csv
import json

import pytest


def test_hertz_tractcurv_json(cli):
    code, out, err = cli("hertz", "--A", "0.8/m", "--B", "0.2814", "--load", "106.7kN",
                         "--E", "209.92GPa", "--json")
    assert code == 0, err
    h = json.loads(out)["hertz"]
    assert h["a"] == pytest.approx(6.304e-3, rel=2e-3)
    assert h["b"] == pytest.approx(12.61e-3, rel=2e-3)
    assert h["delta"] == pytest.approx(76.51e-6, rel=2e-3)


def test_hertz_from_radii_table(cli):
    code, out, _ = cli("hertz", "--wheel-radius", "460mm", "--rail-radius", "300mm",
                       "--load", "80kN")
    assert code == 0
    assert "semi-axis a (rolling) [mm]" in out and "peak pressure p0 [MPa]" in out


@pytest.mark.parametrize(
    "args,needle",
    [
        (["hertz", "--A", "0.8"], "--A and --B"),
        (["hertz", "--A", "-0.8", "--B", "0.3"], "A "),
        (["hertz", "--A", "0.8", "--B", "0.3", "--load", "5 parsecs"], "--load"),
        (["hertz", "--A", "0.8", "--B", "0.3", "--rail-radius", "0.3"], "not both"),
        (["hertz", "--wheel-radius", "460mm", "--wheel-profile-radius", "-200mm",
          "--rail-radius", "300mm"], "convex"),
        (["creep", "--law", "she", "--a", "6mm", "--b", "5mm", "--mu", "0"], "mu"),
        (["creep", "--law", "she", "--nx", "10"], "unknown option 'nx'"),
        (["creep", "--law", "brush", "--a", "6mm", "--b", "5mm"], "law"),
        (["creep", "--a", "6mm"], "--a and --b"),
        (["creep-curve", "--points", "2"], "--points"),
    ],
)
def test_bad_input_is_one_line_exit_2(cli, args, needle):
    code, out, err = cli(*args)
    assert code == 2
    assert err.strip().count("\n") == 0
    assert needle in err


def test_creep_fastsim_example_json(cli):
    code, out, err = cli("creep", "--law", "fastsim", "--eta", "-0.000625", "--spin", "0.625/m",
                         "--load", "82kN", "--a", "8mm", "--b", "4mm", "--mu", "0.3",
                         "--G", "82GPa", "--bound", "elliptic", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["forces"]["options"]["bound"] == "elliptic"
    # CONTACT examples/fastsim, elliptic bound: -0.596; docs/contact.md claims 0.5 % on 24 × 24
    assert data["forces"]["fy"] / (0.3 * 82e3) == pytest.approx(-0.596, rel=0.01)


def test_creep_units_and_table(cli):
    code, out, _ = cli("creep", "--law", "polach", "--xi", "0.2%", "--wheel-radius", "460mm",
                       "--rail-radius", "300mm", "--k-s", "0.4", "--speed", "100km/h",
                       "--friction-a", "0.4", "--friction-b", "0.6")
    assert code == 0
    assert "Fx [N]" in out and "k_S=0.4" in out


def test_creep_curve_writes_png_and_csv(cli, tmp_path):
    png = tmp_path / "curve.png"
    code, out, err = cli("creep-curve", "--law", "she", "--direction", "lateral",
                         "--points", "11", "-o", str(png))
    assert code == 0, err
    assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"
    rows = list(csv.DictReader((tmp_path / "curve.csv").open()))
    assert len(rows) == 11
    assert float(rows[0]["she Fy [N]"]) > 0.0 > float(rows[-1]["she Fy [N]"])  # −F opposes η


@pytest.mark.slow
def test_demo_writes_contact_outputs(cli, tmp_path):
    code, out, err = cli("demo", "--output-dir", str(tmp_path))
    assert code == 0, err
    assert (tmp_path / "creep_curves.png").stat().st_size > 1000
    header = next(csv.reader((tmp_path / "creep_curves.csv").open()))
    for law in ("linear", "fastsim", "she", "polach"):
        assert f"{law} Fx [N]" in header
    assert "lateral creep force" in out
