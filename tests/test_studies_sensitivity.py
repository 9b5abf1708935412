"""Sensitivities by central differences against the closed form of the restrained wheelset
(Wickens 2003, ch. 3; differentiated by its own finite difference), and the ranking machinery."""

import math

import pytest

from railstab.studies.keys import base_parameters
from railstab.studies.sensitivity import eligible_parameters, sensitivity
from railstab.vehicle.load import load
from railstab.vehicle.wheel_rail import A1_L, B1_L, C_L, G_L, REFERENCE_LOAD
from rowcompare import assert_rows_close

# ν -> 0 makes Kalker's C11 = C22 (Kalker 1990, Table E.3): the closed form's single f
OVERRIDES = ["contact.poisson_ratio=1.0e-9"]


def _creep_coefficient(model):
    el = model.contact
    row = el.data[el.data.shape[0] // 2]
    normal = model.wheelsets[0].wheel_loads[0] / math.cos(row[G_L])
    scale = (normal / REFERENCE_LOAD) ** (1 / 3)
    return el.shear_modulus * row[A1_L] * scale * row[B1_L] * scale * row[C_L]


def _closed_form(m, inertia, ky, kx, lam, b0, f, r0=0.46, d=1.0):
    """Vc of the elastically restrained wheelset (Wickens 2003, ch. 3; kψ = 2 kx d²):
    ω² = (ky b0² + kψ)/(m b0² + I),
    Vc² = 4 f² b0² ω² / [4 f² b0 λ/r0 − b0² (ky I − m kψ)²/(m b0² + I)²]."""
    kpsi = 2.0 * kx * d * d
    omega2 = (ky * b0**2 + kpsi) / (m * b0**2 + inertia)
    denom = 4 * f**2 * b0 * lam / r0 - b0**2 * (ky * inertia - m * kpsi) ** 2 / (
        m * b0**2 + inertia) ** 2
    return math.sqrt(4 * f**2 * b0**2 * omega2 / denom)


def _log_derivative(name, nominal, h=1e-6):
    up, down = dict(nominal), dict(nominal)
    up[name] *= 1 + h
    down[name] *= 1 - h
    return (_closed_form(**up) - _closed_form(**down)) / (2 * h * _closed_form(**nominal))


@pytest.fixture(scope="module")
def wheelset():
    return sensitivity("wheelset", "linear", overrides=OVERRIDES, step=0.01, executor="serial",
                       v_max=1000.0)


def test_restrained_wheelset_matches_the_closed_form(wheelset):
    model = load("wheelset", OVERRIDES)
    p = model.params
    nominal = {"m": p["wheelsets"][0]["mass"], "inertia": p["wheelsets"][0]["yaw_inertia"],
               "ky": 1.0e6, "kx": 2.5e6, "lam": 0.05, "b0": 0.75,
               "f": _creep_coefficient(model)}
    assert wheelset.nominal_speed_ms == pytest.approx(_closed_form(**nominal), rel=1e-6)
    s_f = _log_derivative("f", nominal)
    expected = {
        "wheelsets.ws.mass": _log_derivative("m", nominal),
        "wheelsets.ws.yaw_inertia": _log_derivative("inertia", nominal),
        "springs.lateral.stiffness.y": _log_derivative("ky", nominal),
        "springs.longitudinal.stiffness.x": _log_derivative("kx", nominal),
        "contact.conicity": _log_derivative("lam", nominal),
        "contact.contact_half_distance": _log_derivative("b0", nominal),
        # Hertz: a, b ∝ N^(1/3) E*^(-1/3) and G ∝ E, so f = G a b C11 ∝ Q^(2/3) E^(1/3)
        "wheelsets.ws.wheel_load": 2.0 / 3.0 * s_f,
        "contact.young_modulus": 1.0 / 3.0 * s_f,
        # the linear creep law has no friction limit
        "contact.friction": 0.0,
    }
    got = {e["key"]: e for e in wheelset.entries}
    for key, value in expected.items():
        # central difference with h = 1 %: truncation error O(h²) ~ 1e-3 on S ~ 1
        assert got[key]["status"] == "found"
        assert got[key]["sensitivity"] == pytest.approx(value, abs=2e-3), key
    # the ranking is by |S|
    ranked = [abs(r["sensitivity"]) for r in wheelset.rows()]
    assert ranked == sorted(ranked, reverse=True)


def test_eligible_parameters_skip_positions_and_group_identical_items():
    coach = base_parameters("coach")
    grouped = {p.key: p for p in eligible_parameters(coach)}
    single = {p.key for p in eligible_parameters(coach, group=False)}
    assert "springs.primary_ws*.stiffness.x" in grouped
    assert len(grouped["springs.primary_ws*.stiffness.x"].paths) == 4
    assert {f"springs.primary_ws{i}.stiffness.x" for i in range(1, 5)} <= single
    assert len(single) > 2 * len(grouped)
    for key in set(grouped) | single:
        parts = key.split(".")
        # no position: x, z of bodies and axles, attachment points, gauge, flange back
        assert not (parts[-1] in ("x", "y", "z") and parts[-2] not in ("stiffness", "damping"))
        assert ".at." not in key and not key.endswith(".at")
        for numerical in ("gauge", "flange_back", "table_", "gravity", "linearisation",
                          "derivative"):
            assert numerical not in key
    # zeros are left out (the coach's secondary has no longitudinal damping)
    assert "springs.secondary_frame*.damping.x" not in grouped


@pytest.mark.slow
def test_bogie6_ranking_on_the_pool_matches_serial():
    keys = ["springs.primary_*.stiffness.x", "springs.primary_*.stiffness.y",
            "contact.conicity"]
    pooled = sensitivity("bogie6", keys=keys, executor="local", workers=2)
    serial = sensitivity("bogie6", keys=keys, executor="serial")
    assert_rows_close([{"s": e["sensitivity"]} for e in pooled.entries],
                      [{"s": e["sensitivity"]} for e in serial.entries])
    with pytest.raises(ValueError, match="different values"):
        sensitivity("coach", keys=["springs.*.stiffness.x"], executor="serial")
    with pytest.raises(ValueError, match="relative step"):
        sensitivity("bogie6", step=0.7)


def test_every_element_type_contributes_its_parameters():
    # each nonlinear element type declares its numbers (issue 11: coach_yd's yaw-damper
    # parameters were skipped); values from the built-in's YAW_DAMPER table
    from railstab.vehicle.builtin import YAW_DAMPER

    yd = {p.key: p for p in eligible_parameters(base_parameters("coach_yd"))}
    for name in ("series_stiffness", "damping", "blowoff_force", "damping_after"):
        par = yd[f"dampers.yaw_damper_frame*.{name}"]
        assert par.nominal == YAW_DAMPER[name]
        assert par.paths == (f"dampers.yaw_damper_frame1.{name}",
                             f"dampers.yaw_damper_frame2.{name}")
    assert yd["stops.bump_stop_frame*.clearance"].kind == "free_play"
    assert yd["stops.bump_stop_frame*.force"].kind == "scale"
    # the contact's numbers, then the flange's (conical wheels), after every element section
    bogie = [p.key for p in eligible_parameters(base_parameters("bogie6"))]
    contact = [k for k in bogie if k.startswith("contact.")]
    assert contact[-2:] == ["contact.flange_clearance", "contact.flange_stiffness"]
    assert contact[0] == "contact.friction"
