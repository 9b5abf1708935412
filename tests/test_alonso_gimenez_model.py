"""The built-in ``alonso_gimenez``: the bogie of Alonso & Giménez, section 2 (Wickens form).

Their equations have no spin term and no gravitational stiffness; the contact is the
longitudinal and lateral creep forces of each wheel. These tests hold railstab's switches
``contact.spin = false`` and ``contact.gravitational_stiffness = false`` to that: with both off
the Taylor matrices of one wheelset on the conical wheels are exactly Wickens' closed-form
creep terms (Wickens 1965; Wickens 2003, ch. 3), with f11, f22 from Hertz and Kalker's table;
gravity on adds only the closed-form gravitational stiffness; spin on changes the damping and
the yaw stiffness through the spin creepage. Plus the closed forms of the coupling and the
kinematic (Klingel) wavelength of the rigid bogie.

References
----------
Alonso, A., Giménez, J. G., section 2 (the bogie's equations), Table 1.
Wickens, A. H. (1965). The dynamic stability of railway vehicle wheelsets and bogies having
profiled wheels. Int. J. Solids Struct. 1, 319-341; Wickens (2003), Fundamentals of rail
vehicle dynamics, ch. 3 (wheelset) and ch. 4 (rigid bogie, Klingel wavelength).
Kalker, J. J. (1990). Three-dimensional elastic bodies in rolling contact, Table E.3.
"""

from __future__ import annotations

import numpy as np
import pytest

import railstab
from railstab.analysis.linear import critical_speed
from railstab.contact import hertz_from_curvatures, kalker_coefficients
from railstab.vehicle.builtin import ALONSO_GIMENEZ, builtin_parameters, wickens_couplings
from railstab.vehicle.wheel_rail import (
    OUT_FY,
    OUT_MZ,
    OUT_MZ_L,
    OUT_MZ_R,
    OUT_PHI_L,
    OUT_PHI_R,
)
from railstab.vehicle.wheel_rail_taylor import contact_jacobian

P = ALONSO_GIMENEZ
LAM, R0, B0, Q = P["conicity"], P["rolling_radius"], P["contact_half_distance"], P["wheel_load"]
V = 40.0  # [m/s]


def _model(law: str = "linear", spin: bool = False, gravity: bool = False):
    return railstab.load("alonso_gimenez", [
        f"contact.law={law}", f"contact.spin={str(spin).lower()}",
        f"contact.gravitational_stiffness={str(gravity).lower()}"])


def _wickens_terms() -> tuple[np.ndarray, np.ndarray]:
    """Wickens' creep stiffness and damping of a wheelset on cones, F = -K q - C q' on (y, ψ).

    f11, f22 [N] per wheel from the Hertz ellipse (rolling curvature cos δ / r0, rail head
    1/R, N = Q / cos δ) and Kalker's coefficients; K_yψ = -2 f22, K_ψy = 2 f11 λ b0 / r0,
    C_yy = 2 f22 / V, C_ψψ = 2 f11 b0² / V.
    """
    delta = np.arctan(LAM)
    h = hertz_from_curvatures(np.cos(delta) / R0, 0.0, 0.0, 1.0 / P["rail_head_radius"],
                              Q / np.cos(delta))
    k = kalker_coefficients(h.a, h.b, h.nu)
    f11, f22 = h.G * h.a * h.b * k.c11, h.G * h.a * h.b * k.c22
    K = np.array([[0.0, -2.0 * f22], [2.0 * f11 * LAM * B0 / R0, 0.0]])
    C = np.array([[2.0 * f22 / V, 0.0], [0.0, 2.0 * f11 * B0 ** 2 / V]])
    return K, C


def _taylor(model) -> tuple[np.ndarray, np.ndarray]:
    return contact_jacobian(model.contact, V, model.wheelsets[0].wheel_loads)


def _rel(a: np.ndarray, ref: np.ndarray) -> float:
    return float(np.abs(a - ref).max() / np.abs(ref).max())


@pytest.mark.slow
def test_both_switches_off_give_exactly_wickens_creep_terms():
    K, C = _taylor(_model("linear"))
    Kw, Cw = _wickens_terms()
    assert _rel(K, Kw) < 1e-9
    assert _rel(C, Cw) < 1e-9


def test_gravity_switch_adds_only_the_gravitational_stiffness():
    # knife-edge rails under cones: γ = δ ± λ y / b0, the lateral components of the normal
    # forces Σ -s Q tan γ give K_yy = 2 Q λ (1 + λ²) / b0 and nothing else (Wickens 2003, ch. 3)
    K0, C0 = _taylor(_model("linear"))
    K1, C1 = _taylor(_model("linear", gravity=True))
    expected = np.zeros((2, 2))
    expected[0, 0] = 2.0 * Q * LAM * (1.0 + LAM ** 2) / B0
    assert np.abs(K1 - K0 - expected).max() < 1e-9 * np.abs(K0).max()
    assert np.array_equal(C1, C0)


def test_spin_switch_adds_the_spin_terms():
    # spin on: the spin creepage ψ' cos γ / V and the spin moment (Kalker's C23, C33) couple
    # C_yψ, C_ψy and add K_ψψ; the switch must do that, so they must differ from Wickens'
    K0, C0 = _taylor(_model("linear"))
    K1, C1 = _taylor(_model("linear", spin=True))
    assert abs(C1[0, 1] - C0[0, 1]) > 1e-4 * abs(C0[1, 1])
    assert abs(C1[1, 0] - C0[1, 0]) > 1e-4 * abs(C0[1, 1])
    assert abs(K1[1, 1] - K0[1, 1]) > 1e-4 * abs(K0[1, 0])


def test_she_taylor_face_equals_wickens_at_the_tangent():
    # SHE is tangent to Kalker at zero creepage; the Taylor face takes the law's partials by a
    # central difference across SHE's |u| kink, whose relative error is about f h / (3 μ N)
    # with h = 1e-7 (~2e-5 here): a tolerance of 1e-4
    K, C = _taylor(_model("she"))
    Kw, Cw = _wickens_terms()
    assert _rel(K, Kw) < 1e-4
    assert _rel(C, Cw) < 1e-4


def test_forces_face_without_spin_and_with_gravity_exactly():
    rng = np.random.default_rng(1)
    n = 500
    y = rng.uniform(-0.02, 0.02, n)
    psi = rng.uniform(-0.004, 0.004, n)
    vy = rng.uniform(-0.3, 0.3, n)
    vpsi = rng.uniform(-0.08, 0.08, n)
    m0, m1 = _model("she"), _model("she", gravity=True)
    loads = m0.wheelsets[0].wheel_loads
    out0 = m0.contact.forces(y, psi, vy, vpsi, V, loads)
    out1 = m1.contact.forces(y, psi, vy, vpsi, V, loads)
    # spin off: the spin creepages and the spin moments are exactly zero
    assert np.all(out0[:, [OUT_PHI_L, OUT_PHI_R, OUT_MZ_L, OUT_MZ_R]] == 0.0)
    # gravity adds Σ -s N sin γ, N = Q / cos γ, to F_y and nothing to M_z
    grav = sum(-s * Q * np.tan(np.arctan(LAM) + s * LAM * y / B0) for s in (1.0, -1.0))
    assert np.abs(out1[:, OUT_FY] - out0[:, OUT_FY] - grav).max() < 1e-9 * np.abs(grav).max()
    assert np.allclose(out1[:, OUT_MZ], out0[:, OUT_MZ], rtol=0.0, atol=1e-9)


def test_couplings_are_wickens_shear_and_bending_stiffness():
    params = builtin_parameters("alonso_gimenez")
    cpl = params["couplings"][0]
    kx, ky, dk, s = P["primary_kx"], P["primary_ky"], P["primary_semi_spacing"], \
        P["semi_wheelbase"]
    assert cpl["shear_stiffness"] == pytest.approx(2 * dk**2 * kx * ky / (dk**2 * kx + s**2 * ky),
                                                   rel=1e-15)
    assert cpl["bending_stiffness"] == pytest.approx(2 * kx * dk**2, rel=1e-15)
    assert wickens_couplings(kx, ky, dk, s) == (cpl["shear_stiffness"],
                                                cpl["bending_stiffness"])
    assert params["contact"]["spin"] is False
    assert params["contact"]["gravitational_stiffness"] is False
    assert params["contact"]["law"] == "she"


def test_linear_critical_speed_is_tables_138_kmh():
    # Alonso & Giménez, Table 1: the linear critical speed is 138 km/h at every clearance;
    # the fit aims at it within ±0.5 % (issue 13)
    res = critical_speed(railstab.load("alonso_gimenez"))
    assert res.critical_speed_kmh == pytest.approx(138.0, rel=0.005)


def test_hunting_wavelength_is_near_the_rigid_bogie_klingel_wavelength():
    # the stiff Wickens bogie hunts nearly kinematically as a rigid bogie: Klingel's
    # wavelength 2π sqrt(r0 b0 (1 + s²/b0²) / λ) (Wickens 2003, ch. 4); the creep forces shorten
    # it by a few per cent at the critical speed (a tolerance of 5 %)
    s = P["semi_wheelbase"]
    klingel = 2.0 * np.pi * np.sqrt(R0 * B0 * (1.0 + s**2 / B0**2) / LAM)
    res = critical_speed(railstab.load("alonso_gimenez"))
    wavelength = res.critical_speed_ms / res.frequency_hz
    assert wavelength == pytest.approx(klingel, rel=0.05)


@pytest.mark.parametrize("law", ["fastsim", "linear"])
def test_the_laws_share_the_linear_critical_speed(law):
    # SHE and FASTSIM are both tangent to Kalker's linear theory at zero creepage (Kalker 1982:
    # FASTSIM's flexibilities are chosen so), so with spin off the Taylor model, hence the
    # linear critical speed, is the same for every law (0.1 %: the laws' numerical tangents)
    ref = critical_speed(railstab.load("alonso_gimenez")).critical_speed_ms
    res = critical_speed(railstab.load("alonso_gimenez", [f"contact.law={law}"]))
    assert res.critical_speed_ms == pytest.approx(ref, rel=1e-3)


def test_figure_2_curves_are_kalker_and_saturate_at_mu_n():
    # Alonso & Giménez, figure 2: the linear curve is Kalker's f11 ξ, f22 η (Kalker 1990);
    # SHE is tangent to it at zero and saturates at μN (Shen, Hedrick & Elkins 1983)
    from railstab.validation.paper_tables import creep_curves

    Kw, _ = _wickens_terms()
    f22 = -Kw[0, 1] / 2.0
    f11 = Kw[1, 0] * R0 / (2.0 * LAM * B0)
    lon, lat = creep_curves("alonso_gimenez")
    mu_n = lon.mu * lon.normal_load
    for curve, f, comp in ((lon, f11, "fx"), (lat, f22, "fy")):
        lin = -np.asarray(getattr(curve.forces["linear"], comp))
        she = -np.asarray(getattr(curve.forces["she"], comp))
        assert lin[1:] / curve.creepage[1:] == pytest.approx(f, rel=1e-6)
        assert she[1] / curve.creepage[1] == pytest.approx(f, rel=0.01)
        assert she.max() == pytest.approx(mu_n, rel=1e-9)
        assert np.all(she <= mu_n * (1 + 1e-12))


@pytest.mark.slow
def test_figure_6_iteration_converges_from_the_taylor_start():
    from railstab.validation.paper_tables import convergence_point

    point = convergence_point("alonso_gimenez")
    residuals = [h["residual"] for h in point.history]
    assert point.converged
    assert len(residuals) >= 2 and residuals[-1] < 1e-2 * residuals[0]
    assert point.history[-1]["speed_ms"] == pytest.approx(point.speed, rel=1e-3)


def test_figures_draw_their_data():
    from matplotlib.figure import Figure

    from figcheck import curves, has_curve
    from railstab.plots.alonso_gimenez import (
        plot_creep_force_curves,
        plot_iteration,
        plot_paper_tables,
    )
    from railstab.validation.paper_tables import convergence_point, creep_curves

    rows = [{"clearance_mm": c, "paper_nonlinear_kmh": p, "linear_kmh": 138.4,
             "nonlinear_kmh": None} for c, p in ((1.0, 136.5), (4.0, 129.5))]
    fig = plot_paper_tables(rows)
    assert isinstance(fig, Figure)
    assert has_curve(fig, [1.0, 4.0], [136.5, 129.5]) and has_curve(fig, [1.0, 4.0], [138.4] * 2)
    # Figure 2: −F/(μN) vs creepage [%]; the linear law grows without bound, the nonlinear
    # one saturates at Coulomb's μN
    two = creep_curves()
    fig = plot_creep_force_curves(two)
    assert len(fig.axes) == 2
    for ax, curve, comp in zip(fig.axes, two, ("fx", "fy"), strict=True):
        lines = [(line.get_xdata(), line.get_ydata()) for line in ax.get_lines()
                 if len(line.get_xdata()) == curve.creepage.size]
        mu_n = curve.mu * curve.normal_load
        for law, (x, y) in zip(curve.laws, lines, strict=True):
            assert x == pytest.approx(100 * curve.creepage, rel=1e-12)
            assert y == pytest.approx(-np.asarray(getattr(curve.forces[law], comp)) / mu_n,
                                      rel=1e-12, abs=1e-15)
        (_, linear), (_, nonlinear) = lines
        assert linear[-1] > 1.0 and np.all(nonlinear <= 1.0 + 1e-9)
    history = list(convergence_point().history)
    fig = plot_iteration(history)
    assert has_curve(fig, [h["iteration"] for h in history],
                     [h["frequency_hz"] for h in history])
    assert len(curves(fig)) >= 3


@pytest.mark.slow
def test_compare_alonso_gimenez_prints_the_papers_columns(cli):
    # one clearance (4 mm), no refinement: the paper's Table 1 and 2 values beside railstab's
    import json

    code, out, _ = cli("compare", "alonso_gimenez", "--clearances", "4mm", "--no-refine",
                       "--json")
    assert code == 0
    (row,) = json.loads(out)
    assert row["paper_nonlinear_kmh"] == 129.5  # Alonso & Giménez, Table 1
    assert row["paper_new_method_kmh"] == 129.8  # Alonso & Giménez, Table 2
    assert row["nonlinear_kmh"] == pytest.approx(129.5, rel=0.02)
    assert abs(row["quasilinear_error_pct"]) < 1.0


@pytest.mark.slow
def test_paper_command_writes_the_table_and_the_figures(cli, tmp_path):
    import csv

    table, figures = tmp_path / "t.csv", tmp_path / "figs"
    code, out, _ = cli("paper", "--clearances", "2mm", "--no-refine", "-o", str(table),
                       "--figures", str(figures))
    assert code == 0
    assert "Table 1" in out and "Table 2" in out
    (row,) = list(csv.DictReader(table.open()))
    assert float(row["paper_nonlinear_kmh"]) == 134.0  # Alonso & Giménez, Table 1
    assert float(row["paper_new_method_kmh"]) == 134.0  # Alonso & Giménez, Table 2
    assert sorted(p.name for p in figures.glob("*.png")) == sorted([
        "alonso_gimenez_tables.png", "alonso_gimenez_fig2_creep_curves.png",
        "alonso_gimenez_fig3_cycle_fx.png", "alonso_gimenez_fig6_convergence.png"])


def test_paper_command_refuses_a_model_without_cones(cli):
    code, _, err = cli("paper", "coach")
    assert code == 2
    assert "conical" in err
