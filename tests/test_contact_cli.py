"""CLI of the contact layer: ``hertz``, ``creep``, ``creep-curve`` and the contact ``demo``.

Reference values: the worked examples of Vollebregt's CONTACT program, examples/tractcurv
(Hertz) and examples/fastsim (FASTSIM, Kalker 1982).
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from figcheck import assert_png_drawn, capture_figures, curves


def test_hertz_tractcurv_json(cli):
    code, out, err = cli("hertz", "--A", "0.8/m", "--B", "0.2814", "--load", "106.7kN",
                         "--E", "209.92GPa", "--json")
    assert code == 0, err
    h = json.loads(out)["hertz"]
    assert h["a"] == pytest.approx(6.304e-3, rel=2e-3)
    assert h["b"] == pytest.approx(12.61e-3, rel=2e-3)
    assert h["delta"] == pytest.approx(76.51e-6, rel=2e-3)


def _table(out):
    """The rows of a two-column rich table: {label: value}."""
    cells = [line.split("│")[1:3] for line in out.splitlines() if line.count("│") == 3]
    return {k.strip(): v.strip() for k, v in cells}


def test_hertz_from_radii_table(cli):
    code, out, _ = cli("hertz", "--wheel-radius", "460mm", "--rail-radius", "300mm",
                       "--load", "80kN")
    assert code == 0
    t = _table(out)
    # cylinder on cylinder: A = 1/(2 R_wheel), B = 1/(2 R_rail); Hertz: p0 = 3 N / (2π a b)
    A, B = (float(x) for x in t["curvatures A, B [1/m]"].split(","))
    assert A == pytest.approx(1 / (2 * 0.46), rel=1e-4)
    assert B == pytest.approx(1 / (2 * 0.30), rel=1e-4)
    a, b = float(t["semi-axis a (rolling) [mm]"]), float(t["semi-axis b (lateral) [mm]"])
    assert a > b  # A < B: the ellipse is longer in the rolling direction
    assert float(t["a/b [-]"]) == pytest.approx(a / b, rel=1e-3)
    assert float(t["peak pressure p0 [MPa]"]) == pytest.approx(
        3 * 80e3 / (2 * math.pi * a * b * 1e-6) * 1e-6, rel=1e-3)


def test_creep_units_and_table(cli):
    code, out, _ = cli("creep", "--law", "polach", "--xi", "0.2%", "--wheel-radius", "460mm",
                       "--rail-radius", "300mm", "--k-s", "0.4", "--speed", "100km/h",
                       "--friction-a", "0.4", "--friction-b", "0.6")
    assert code == 0
    assert "Fx [N]" in out and "k_S=0.4" in out
    assert f"speed={100 / 3.6!r}" in " ".join(out.split())  # 100 km/h in m/s
    t = _table(out)
    assert t["ξ, η [-]; φ [1/m]"] == "0.002, 0; 0"
    fx = float(t["Fx [N]"])
    # pure longitudinal creepage: the force opposes ξ, no lateral force, within μ N
    assert fx < 0.0 and float(t["Fy [N]"]) == 0.0
    assert float(t["|F| / (μN) [-]"]) == pytest.approx(abs(fx) / (0.3 * 80e3), abs=1e-4)
    assert abs(fx) < 0.3 * 80e3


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


def test_creep_curve_writes_png_and_csv(cli, tmp_path, monkeypatch):
    figures = capture_figures(monkeypatch)
    png = tmp_path / "curve.png"
    code, out, err = cli("creep-curve", "--law", "she", "--direction", "lateral",
                         "--points", "11", "-o", str(png))
    assert code == 0, err
    rows = list(csv.DictReader((tmp_path / "curve.csv").open()))
    assert len(rows) == 11
    eta = np.array([float(r["creepage [-] or [1/m]"]) for r in rows])
    fy = np.array([float(r["she Fy [N]"]) for r in rows])
    # the default sweep ±1 %, the default μ N = 0.3 × 80 kN (--help): −F opposes η, the
    # curve is odd in η, zero at η = 0 and bounded by Coulomb's μ N, which it reaches at 1 %
    assert eta == pytest.approx(np.linspace(-0.01, 0.01, 11), abs=1e-15)
    assert fy[0] > 0.0 > fy[-1]
    assert fy == pytest.approx(-fy[::-1], rel=1e-12, abs=1e-9) and fy[5] == pytest.approx(0.0)
    assert np.abs(fy).max() <= 0.3 * 80e3 * (1 + 1e-12)
    assert abs(fy[0]) == pytest.approx(0.3 * 80e3, rel=1e-6)
    # the figure draws those forces as −Fy / (μ N)
    (fig,) = figures
    assert_png_drawn(png, fig)
    assert any(y == pytest.approx(-fy / (0.3 * 80e3), rel=1e-12, abs=1e-15)
               for _, y in curves(fig) if y.size == 11)


@pytest.mark.slow
def test_demo_writes_contact_outputs(cli, tmp_path):
    from railstab.cli.demo import DEMO_CONTACT

    code, out, err = cli("demo", "--output-dir", str(tmp_path))
    assert code == 0, err
    assert "lateral creep force" in out
    with (tmp_path / "creep_curves.csv").open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["direction"] == "longitudinal"]
    xi = np.array([float(r["creepage [-] or [1/m]"]) for r in rows])
    force = {law: np.array([float(r[f"{law} Fx [N]"]) for r in rows])
             for law in ("linear", "fastsim", "she", "polach")}
    mu_n = DEMO_CONTACT["mu"] * DEMO_CONTACT["normal_load"]
    small = int(np.argmin(np.where(xi != 0.0, np.abs(xi), np.inf)))
    top = int(np.argmax(np.abs(xi)))
    for law, f in force.items():
        # the sweep runs from -ξmax to +ξmax: every law is odd in the creepage
        np.testing.assert_allclose(f + f[::-1], 0.0, atol=1e-9 * mu_n)
        if law == "linear":
            continue
        assert np.all(np.abs(f) <= mu_n * (1.0 + 1e-9))  # Coulomb: never beyond μN
    for law in ("fastsim", "she"):
        # Kalker's linear theory is their small-creepage limit (Kalker 1982; Shen, Hedrick &
        # Elkins 1983) and at ξ = 1 % the contact is saturated near μN
        assert force[law][small] == pytest.approx(force["linear"][small], rel=0.03)
        assert abs(force[law][top]) >= 0.85 * mu_n
