"""The hydraulic dashpot with blow-off (``kind: dashpot``), the element type added in one file
(``src/railstab/vehicle/elements/dashpot.py``; docs/architecture.md, "Adding an element").

Sources: the bilinear law is ``c2 v + (c1 - c2) sat(v)`` with the unit saturation at
``v_b = F_b / c1``; the describing function of a saturation of amplitude V is
``(2/π) [asin r + r sqrt(1 - r²)]``, r = v_b / V (Gelb & Vander Velde 1968, ch. 2), held here
against an independent quadrature of (1/(π V)) ∫ g(V cos θ) cos θ dθ (scipy ``quad``, 1e-10).
A linear dashpot (no blow-off) at the attachment points of bogie6's secondary lateral damping,
with that damping removed from the spring, is the same vehicle: the three methods must give
bogie6's numbers to their own accuracy (the assembly Tᵀ C T of one element against the linear
suspension's: round-off, 1e-9 relative).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

import railstab
from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear import Perturbation, simulate
from railstab.analysis.quasilinear import quasilinear_critical_speed, quasilinear_point
from railstab.validation.element_loop import element_loop
from railstab.vehicle.elements.base import Cycle
from railstab.vehicle.elements.dashpot import Dashpot
from railstab.vehicle.load import read_parameters

C1, FB, C2 = 2.0e4, 600.0, 2.0e3  # N s/m, N, N s/m: blow-off at 3 cm/s


def _dashpot_bogie(blowoff: float | None = None) -> railstab.vehicle.model.VehicleModel:
    """bogie6 with the lateral damping of its secondary spring (10 kN s/m at ±1 m) as two
    dashpots at the same points."""
    raw = read_parameters("bogie6")
    secondary = next(s for s in raw["springs"] if s["name"] == "secondary")
    c_lat = secondary["damping"][1]
    secondary["damping"] = [0.0, 0.0, 0.0]
    entry = {"name": "secondary_lateral", "kind": "dashpot", "between": ["frame", "ground"],
             "at": secondary["at"], "direction": "y", "mirror": True, "damping": c_lat}
    if blowoff is not None:
        entry.update(blowoff_force=blowoff, damping_after=0.1 * c_lat)
    raw["dampers"] = [entry]
    return railstab.load(raw)


def _element(**kw):
    return Dashpot("d", np.array([[1.0]]), None, **{"damping": C1, "blowoff_force": FB,
                                                     "damping_after": C2, **kw})


@pytest.mark.parametrize("v_amp", [0.01, 0.03, 0.05, 0.2, 1.5])
def test_equivalent_damping_closed_form_against_quadrature(v_amp):
    d = _element()
    kinks = [0.5 * math.pi, 1.5 * math.pi]  # the law's kinks at v = ±v_b: cos θ = ±r
    if v_amp > FB / C1:
        a = math.acos(FB / C1 / v_amp)
        kinks += [a, math.pi - a, math.pi + a, 2 * math.pi - a]
    ref = quad(lambda th: float(d.law(v_amp * math.cos(th))) * math.cos(th), 0.0, 2 * math.pi,
               points=sorted(kinks), limit=200, epsabs=0, epsrel=1e-12)[0] / (math.pi * v_amp)
    assert d.equivalent_damping(v_amp) == pytest.approx(ref, rel=1e-10)
    omega = 2 * math.pi * 5.0
    face = d.first_harmonic(Cycle.harmonic([v_amp / omega], omega, 0.0))
    assert face.equivalent_damping[0, 0] == pytest.approx(ref, rel=1e-10)
    assert face.equivalent_stiffness[0, 0] == 0.0
    assert face.coefficients["blowoff_active"] is (v_amp > FB / C1)


def test_equivalent_damping_limits():
    d = _element()
    assert d.equivalent_damping(0.5 * FB / C1) == C1  # below the blow-off: the slope c1
    assert d.equivalent_damping(1e6) == pytest.approx(C2, rel=1e-4)  # far beyond: c2
    assert _element(blowoff_force=math.inf).equivalent_damping(10.0) == C1


def test_loop_energy_balance():
    # the ellipse dissipates what the exact cycle does: π c_eq ω A² = ∮ f du
    model = _dashpot_bogie(blowoff=FB)
    loop = element_loop(model, "secondary_lateral", 4e-3, 3.0, samples=20000)
    assert loop.kind == "dashpot" and loop.blowoff_force == FB and loop.blowoff_active
    assert loop.equivalent_dissipated_energy == pytest.approx(loop.dissipated_energy, rel=1e-6)


@pytest.mark.slow
def test_linear_dashpot_is_the_linear_damper_in_all_three_methods():
    base, dash = railstab.load("bogie6"), _dashpot_bogie()
    np.testing.assert_allclose(dash.linear_matrices(40.0)[1], base.linear_matrices(40.0)[1],
                               rtol=0, atol=1e-9 * np.abs(base.damping).max())
    # linear: the same critical speed
    v_base = critical_speed(base).critical_speed_ms
    assert critical_speed(dash).critical_speed_ms == pytest.approx(v_base, rel=1e-9)
    # nonlinear: the same run (to the integrator's tolerance)
    pert = Perturbation(0.005)
    a = simulate(base, 60.0, 1.0, pert, rtol=1e-9, atol=1e-12)
    b = simulate(dash, 60.0, 1.0, pert, rtol=1e-9, atol=1e-12)
    assert np.abs(a.x - b.x).max() < 1e-8
    # quasilinear: the same converged point (the dashpot's c_eq is c1 at any amplitude)
    pa, pb = quasilinear_point(base, 60.0, 0.004), quasilinear_point(dash, 60.0, 0.004)
    assert pb.converged and pb.mode.eigenvalue == pytest.approx(pa.mode.eigenvalue, rel=1e-8)
    assert pb.coefficients["secondary_lateral"]["equivalent_damping"] == 1.0e4


def test_blowoff_dashpot_in_all_three_methods():
    model = _dashpot_bogie(blowoff=300.0)  # 3 cm/s at 10 kN s/m, then 1 kN s/m
    base = railstab.load("bogie6")
    # linear: the Taylor face is the slope c1: the linear critical speed does not move
    v_lin = critical_speed(model).critical_speed_ms
    assert v_lin == pytest.approx(critical_speed(base).critical_speed_ms, rel=1e-9)
    # quasilinear: on the flange-bounded cycle (A = 6 mm) the dashpot blows off and damps
    # less than c1, so the critical speed at that amplitude lies below the linear dashpot's
    res = quasilinear_critical_speed(model, 0.006)
    ref = quasilinear_critical_speed(base, 0.006)
    entry = res.point.coefficients["secondary_lateral"]
    assert entry["blowoff_active"] and entry["equivalent_damping"] < 1.0e4
    assert res.critical_speed_ms < ref.critical_speed_ms
    # nonlinear: a run on the hunting cycle, whose dashpot force is capped near the blow-off
    sim = simulate(model, 70.0, 4.0, Perturbation(0.007))
    assert sim.status == "OK" and sim.hunting
    force = sim.element_forces("secondary_lateral")[sim.analysis_start():, 0]
    rate = np.abs(sim.x[sim.analysis_start():, model.n_dof:] @ model.element(
        "secondary_lateral").coordinates[0])
    assert np.abs(force).max() > 300.0
    assert np.abs(force).max() <= 300.0 + 1.0e3 * rate.max() + 1e-9


def test_bad_dashpot_entries():
    raw = read_parameters("bogie6")
    raw["dampers"] = [{"name": "d", "kind": "dashpot", "between": ["frame", "ground"],
                       "at": [0.0, 1.0, 0.45], "direction": "y", "damping": 1e4,
                       "blowoff_force": 500.0}]
    with pytest.raises(ValueError, match="dampers.d.damping_after"):
        railstab.load(raw)
    raw["dampers"][0].update(damping=None, damping_after=1e3)
    with pytest.raises(ValueError, match="dampers.d.damping"):
        railstab.load(raw)
