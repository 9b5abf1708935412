"""Tangential laws: reference case, linear limits, friction bound, symmetry, smoothness.

Sources named per test: CONTACT's FASTSIM example (Vollebregt, examples/fastsim.inp), Kalker
(1982, 1990), Shen, Hedrick & Elkins (1983), Polach (1999, 2005). Closed forms derived in the
docstrings are not our program output.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from railstab.contact import (
    LAW_IDS,
    creep_forces,
    creep_kernel,
    creep_kernel_vec,
    kalker_coefficients,
    law_options,
    linear_creep_forces,
)
from railstab.contact.laws import she_factor

G, NU = 82e9, 0.28
SATURATING = ("fastsim", "she", "polach")

# CONTACT examples/fastsim.inp: a = 8 mm, b = 4 mm, N = 82 kN, G = 82 GPa, nu = 0.28, mu = 0.3,
# xi = 0, eta = -0.000625, phi = 0.000625 1/mm. FASTSIM on a fine grid: Fy/(mu N) ~ -0.636
# (parabolic bound), ~ -0.596 (elliptic bound); the source states grid effects of 1-3 %.
FASTSIM_CASE = dict(xi=0.0, eta=-0.000625, phi=0.625, normal_load=82e3, a=8e-3, b=4e-3, mu=0.3)


@pytest.mark.parametrize("bound,ref,rel", [("parabolic", -0.636, 0.03), ("elliptic", -0.596, 0.01)])
@pytest.mark.parametrize("grid", [{}, {"nx": 100, "ny": 100}])
def test_fastsim_matches_contact_example(bound, ref, rel, grid):
    """Vollebregt's CONTACT, examples/fastsim: default and fine grid. Elliptic bound within 1 %
    (docs/contact.md: 0.1 % converged, 0.5 % on the default 24 × 24 grid); parabolic within the
    source's 3 % grid spread (docs/contact.md: 1.8 % converged, not explained, 2.7 % on 24 × 24)."""
    f = creep_forces("fastsim", G=G, nu=NU, bound=bound, **grid, **FASTSIM_CASE)
    assert f.fy / (0.3 * 82e3) == pytest.approx(ref, rel=rel)
    assert f.options["bound"] == bound
    assert abs(f.fx) < 1e-9 * 82e3  # no longitudinal creepage, symmetric in y


def test_exact_solution_lies_between_fastsim_bounds():
    """CONTACT's exact Fy/(μN) = −0.6074 for the same case lies between the two bounds."""
    fp = creep_forces("fastsim", G=G, nu=NU, bound="parabolic", **FASTSIM_CASE).fy / 24600
    fe = creep_forces("fastsim", G=G, nu=NU, bound="elliptic", **FASTSIM_CASE).fy / 24600
    assert fp < -0.6074 < fe


SMALL = [(1e-6, 0.0, 0.0), (0.0, 1e-6, 0.0), (0.0, 0.0, 1e-4), (0.0, 1e-6, 1e-4),
         (0.0, -1e-6, 3e-4)]
SHAPES = [(6e-3, 5e-3), (3e-3, 9e-3), (8e-3, 2e-3)]


@pytest.mark.parametrize("ab", SHAPES)
@pytest.mark.parametrize("state", SMALL)
@pytest.mark.parametrize("law", SATURATING)
def test_small_creepage_reduces_to_kalker(law, state, ab):
    """Fx, Fy → Kalker's linear theory (Kalker 1990) as creepage → 0.

    SHE and Polach: error O(creepage); FASTSIM: plus the grid error O(1/n²), < 0.3 % here.
    Polach needs pure or lateral+spin creepage for exactness (see the C_jj test).
    """
    a, b = ab
    lin = linear_creep_forces(*state, a, b, G=G, nu=NU)
    f = creep_forces(law, *state, 80e3, a, b, 0.3, G=G, nu=NU)
    tol = 3e-3 if law == "fastsim" else 1e-3
    # errors are relative to the size of the terms (η and φ parts of Fy may cancel)
    parts = [linear_creep_forces(*(v if i == j else 0.0 for j, v in enumerate(state)), a, b,
                                 G=G, nu=NU) for i in range(3)]
    scale = sum(math.hypot(p.fx, p.fy) for p in parts)
    assert f.fx == pytest.approx(lin.fx, abs=tol * scale)
    assert f.fy == pytest.approx(lin.fy, abs=tol * scale)
    if law != "fastsim":  # SHE scales Mz with the force; Polach: our scaled-linear Mz
        assert f.mz == pytest.approx(lin.mz, abs=tol * sum(abs(p.mz) for p in parts))


@pytest.mark.parametrize("ab", SHAPES)
def test_fastsim_mz_deviation_closed_form(ab):
    """FASTSIM's Mz at vanishing creepage is not Kalker's: the known deviation, in closed form.

    With p = −(s/L)(a(y) − x) for η and p_y = −φ(a(y)² − x²)/(2 L3), p_x = φ y (a(y) − x)/L3
    for φ, integrating x p_y − y p_x over the ellipse gives
    Mz(η) = π a³ b η / (4 L2), Mz(φ) = −8 a² b³ φ / (15 L3); divided by Kalker's
    G c³ C23 η and −G c⁴ C33 φ with L2 = 8a/(3 G C22), L3 = π a √(a/b)/(4 G C23):
    ratio(η) = (3π/32) √(a/b) C22/C23, ratio(φ) = 32 C23 (b/a)^(3/2) / (15π C33).
    """
    a, b = ab
    k = kalker_coefficients(a, b, NU)
    r_eta = 3 * math.pi / 32 * math.sqrt(a / b) * k.c22 / k.c23
    r_phi = 32 * k.c23 * (b / a) ** 1.5 / (15 * math.pi * k.c33)
    for state, ratio in (((0.0, 1e-6, 0.0), r_eta), ((0.0, 0.0, 1e-4), r_phi)):
        lin = linear_creep_forces(*state, a, b, G=G, nu=NU)
        f = creep_forces("fastsim", *state, 80e3, a, b, 0.3, G=G, nu=NU, nx=60, ny=60)
        assert f.mz / lin.mz == pytest.approx(ratio, rel=3e-3)
    assert not (0.97 < r_eta < 1.03)  # a real deviation, not a rounding


def test_polach_combined_creepage_uses_cjj():
    """Polach (1999): combined ξ, η share one coefficient C_jj = √((C11 ξ/s)² + (C22 η/s)²)."""
    a, b, xi, eta = 6e-3, 5e-3, 1e-6, 2e-6
    k = kalker_coefficients(a, b, NU)
    s = math.hypot(xi, eta)
    cjj = math.hypot(k.c11 * xi / s, k.c22 * eta / s)
    f = creep_forces("polach", xi, eta, 0.0, 80e3, a, b, 0.3, G=G, nu=NU)
    assert f.fx == pytest.approx(-G * a * b * cjj * xi, rel=1e-4)
    assert f.fy == pytest.approx(-G * a * b * cjj * eta, rel=1e-4)


def test_polach_reduction_factors_scale_initial_slope():
    """Polach (2005): dF/dε at 0 is (2Qμ/π)(k_A + k_S), i.e. Kalker × (k_A + k_S)/2."""
    lin = linear_creep_forces(0.0, 1e-7, 0.0, 6e-3, 5e-3, G=G, nu=NU)
    f = creep_forces("polach", 0.0, 1e-7, 0.0, 80e3, 6e-3, 5e-3, 0.3, G=G, nu=NU,
                     k_A=1.0, k_S=0.4)
    assert f.fy / lin.fy == pytest.approx(0.7, rel=1e-4)


def test_polach_saturation_and_falling_friction():
    """Large creepage: |F| → μ0 N; with falling friction (Polach 2005) → A μ0 N at high slip."""
    f = creep_forces("polach", 0.0, 0.5, 0.0, 80e3, 6e-3, 5e-3, 0.3, G=G, nu=NU)
    assert -f.fy / (0.3 * 80e3) == pytest.approx(1.0, abs=2e-3)
    f = creep_forces("polach", 0.0, 0.5, 0.0, 80e3, 6e-3, 5e-3, 0.3, G=G, nu=NU,
                     friction_A=0.4, friction_B=0.6, speed=100.0)  # w = 50 m/s: e^-30
    assert -f.fy / (0.4 * 0.3 * 80e3) == pytest.approx(1.0, abs=5e-3)


def test_polach_clamp_with_reduced_factors_and_opposing_spin():
    """k_A = 0.3, k_S = 0.1 with spin against η and a/b ≈ 10: the published formulas exceed
    μN here (spin term not reduced); our clamp puts the resultant on μN (docs/contact.md)."""
    f = creep_forces("polach", 0.0, 5.57e-3, -1.148, 80e3, 9.7e-3, 1e-3, 0.3, G=G, nu=NU,
                     k_A=0.3, k_S=0.1)
    assert math.hypot(f.fx, f.fy) == pytest.approx(0.3 * 80e3, rel=1e-12)


def test_she_cubic_values():
    """Shen et al. (1983): F′/μN = u − u²/3 + u³/27 below u = 3, 1 above."""
    for u in (0.1, 1.0, 2.0, 2.9):
        assert u * she_factor(u) == pytest.approx(u - u**2 / 3 + u**3 / 27, rel=1e-14)
    assert 5.0 * she_factor(5.0) == pytest.approx(1.0, rel=1e-14)


def test_she_is_c2_at_saturation():
    """At u = 3: value 1, and first and second derivatives continuous (both 0)."""
    def f(u):
        return u * she_factor(u)

    assert f(3.0) == pytest.approx(1.0, rel=1e-15)
    h = 1e-4
    for side in (-1.0, 1.0):
        u0 = 3.0 + side * 2 * h
        d1 = (f(u0 + h) - f(u0 - h)) / (2 * h)
        d2 = (f(u0 + h) - 2 * f(u0) + f(u0 - h)) / h**2
        assert abs(d1) < 1e-6 and abs(d2) < 3e-4  # f'(3±) = 0; f''(3±) = 0, f''' = 2/9
    # the same through the force: Fy along η around saturation is smooth
    a, b, N, mu = 6e-3, 5e-3, 80e3, 0.3
    k = kalker_coefficients(a, b, NU)
    eta_sat = 3.0 * mu * N / (G * a * b * k.c22)
    eta = eta_sat * (1.0 + np.array([-2e-3, -1e-3, 0.0, 1e-3, 2e-3]))
    fy = creep_forces("she", 0.0, eta, 0.0, N, a, b, mu, G=G, nu=NU).fy
    np.testing.assert_allclose(fy, -mu * N, rtol=1e-6)


finite_creep = st.floats(-0.05, 0.05, allow_nan=False)
states = st.tuples(
    finite_creep, finite_creep, st.floats(-5.0, 5.0),  # xi, eta [-], phi [1/m]
    st.floats(1e3, 2e5), st.floats(1e-3, 15e-3), st.floats(1e-3, 15e-3),  # N, a, b
    st.floats(0.05, 0.8),  # mu
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(states)
def test_force_never_exceeds_friction_bound(state):
    """|(Fx, Fy)| ≤ μN for the saturating laws (the linear theory is unbounded by design)."""
    xi, eta, phi, N, a, b, mu = state
    cases = [("she", {}), ("polach", {}), ("polach", {"k_A": 1.0, "k_S": 0.4}),
             ("polach", {"k_A": 0.3, "k_S": 0.1}),  # wet (Polach 2005): needs our clamp
             ("polach", {"friction_A": 0.4, "friction_B": 0.6, "speed": 50.0}),
             ("fastsim", {"nx": 12, "ny": 12}), ("fastsim", {"bound": "elliptic"})]
    for law, opts in cases:
        f = creep_forces(law, xi, eta, phi, N, a, b, mu, G=G, nu=NU, **opts)
        assert math.hypot(f.fx, f.fy) <= mu * N * (1.0 + 1e-12), (law, opts)


@settings(max_examples=60, deadline=None)
@given(states)
def test_mirror_symmetry(state):
    """(ξ, η, φ) → (−ξ, −η, −φ) reverses Fx, Fy and Mz, for every law."""
    xi, eta, phi, N, a, b, mu = state
    for law in LAW_IDS:
        f = creep_forces(law, xi, eta, phi, N, a, b, mu, G=G, nu=NU)
        m = creep_forces(law, -xi, -eta, -phi, N, a, b, mu, G=G, nu=NU)
        for p, q in ((f.fx, m.fx), (f.fy, m.fy), (f.mz, m.mz)):
            assert q == pytest.approx(-p, rel=1e-12, abs=1e-9)


def test_linear_law_is_kalker_formula():
    a, b, xi, eta, phi = 6e-3, 5e-3, 1e-3, -2e-3, 0.4
    k = kalker_coefficients(a, b, NU)
    c = math.sqrt(a * b)
    f = linear_creep_forces(xi, eta, phi, a, b, G=G, nu=NU)
    assert f.fx == pytest.approx(-G * c**2 * k.c11 * xi, rel=1e-14)
    assert f.fy == pytest.approx(-G * c**2 * k.c22 * eta - G * c**3 * k.c23 * phi, rel=1e-14)
    assert f.mz == pytest.approx(G * c**3 * k.c23 * eta - G * c**4 * k.c33 * phi, rel=1e-14)


def test_vectorised_broadcast_and_kernel_agree():
    eta = np.linspace(-0.01, 0.01, 7)
    mu = np.array([[0.2], [0.4]])
    f = creep_forces("she", 1e-3, eta, 0.2, 80e3, 6e-3, 5e-3, mu, G=G, nu=NU)
    assert f.fy.shape == (2, 7)
    k = kalker_coefficients(6e-3, 5e-3, NU)
    for law, lid in LAW_IDS.items():
        opts = law_options(law)
        g = creep_forces(law, 1e-3, eta, 0.2, 80e3, 6e-3, 5e-3, 0.3, G=G, nu=NU)
        ones = np.ones(7)
        out = creep_kernel_vec(lid, 1e-3 * ones, eta, 0.2 * ones, 80e3 * ones, 6e-3 * ones,
                               5e-3 * ones, 0.3 * ones, G * ones, k.c11 * ones, k.c22 * ones,
                               k.c23 * ones, k.c33 * ones, opts)
        np.testing.assert_allclose(out[:, 1], g.fy, rtol=1e-14)
        one = creep_kernel(lid, 1e-3, eta[2], 0.2, 80e3, 6e-3, 5e-3, 0.3, G,
                           k.c11, k.c22, k.c23, k.c33, opts)
        assert one == pytest.approx(tuple(out[2]), rel=1e-14)


def test_scalar_inputs_give_floats_and_json():
    f = creep_forces("polach", 1e-3, 0.0, 0.0, 80e3, 6e-3, 5e-3, 0.3)
    assert isinstance(f.fx, float)
    # the scalar is the element of the broadcast call, and the JSON holds the same forces
    arr = creep_forces("polach", np.array([1e-3, 2e-3]), 0.0, 0.0, 80e3, 6e-3, 5e-3, 0.3)
    assert f.fx == arr.fx[0]
    d = json.loads(json.dumps(f.to_dict()))
    assert d["law"] == "polach" and (d["fx"], d["fy"], d["mz"]) == (f.fx, f.fy, f.mz)
    # the default reduction factors are Polach's unreduced law, k_A = k_S = 1 (Polach 2005)
    assert d["options"]["k_S"] == 1.0
    assert creep_forces("polach", 1e-3, 0.0, 0.0, 80e3, 6e-3, 5e-3, 0.3, k_A=1.0,
                        k_S=1.0).fx == f.fx


@pytest.mark.parametrize("law", SATURATING)
def test_zero_load_zero_force(law):
    f = creep_forces(law, 1e-3, 1e-3, 0.1, 0.0, 6e-3, 5e-3, 0.3)
    assert (f.fx, f.fy, f.mz) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    "change,match",
    [
        ({"normal_load": -1.0}, "normal_load"), ({"a": 0.0}, "a must"), ({"b": -1e-3}, "b must"),
        ({"mu": 0.0}, "mu"), ({"nu": 0.5}, "nu"), ({"nu": 0.0}, "nu"), ({"G": -1.0}, "G must"),
        ({"xi": np.nan}, "xi"), ({"eta": np.inf}, "eta"), ({"phi": [0.0, np.nan]}, "phi"),
        ({"law": "pacejka"}, "law"), ({"nx": 1}, "nx"), ({"bound": "square"}, "bound"),
        ({"k_A": 0.3, "k_S": 0.4, "law": "polach"}, "k_S"), ({"k_A": 1.0}, "k_A"),
        ({"law": "she", "nx": 10}, "unknown option"), ({"eta": [1, 2, 3], "mu": [1, 2]}, "broad"),
    ],
)
def test_bad_input_names_argument(change, match):
    kwargs = dict(law="fastsim", xi=0.0, eta=1e-3, phi=0.0, normal_load=80e3, a=6e-3, b=5e-3,
                  mu=0.3)
    kwargs.update(change)
    with pytest.raises(ValueError, match=match):
        creep_forces(**kwargs)


def test_runs_without_jit(tmp_path):
    """NUMBA_DISABLE_JIT=1: the kernels run as plain Python and give the same numbers."""
    import os
    import subprocess
    import sys

    code = (
        "from railstab.contact import creep_forces, hertz_semi_axes_kernel\n"
        "for law in ('linear', 'she', 'polach', 'fastsim'):\n"
        "    grid = {'nx': 8, 'ny': 8} if law == 'fastsim' else {}\n"
        "    f = creep_forces(law, 1e-3, -2e-3, 0.3, 8e4, 6e-3, 5e-3, 0.3, **grid)\n"
        "    print(repr(f.fx), repr(f.fy), repr(f.mz))\n"
        "print(*map(repr, hertz_semi_axes_kernel(0.8, 0.2814, 1e5, 1.1e11)))\n"
    )
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True, cwd=tmp_path).stdout.split()
    from railstab.contact import hertz_semi_axes_kernel

    want = []
    for law in ("linear", "she", "polach", "fastsim"):
        f = creep_forces(law, 1e-3, -2e-3, 0.3, 8e4, 6e-3, 5e-3, 0.3,
                         **({"nx": 8, "ny": 8} if law == "fastsim" else {}))
        want += [f.fx, f.fy, f.mz]
    want += list(hertz_semi_axes_kernel(0.8, 0.2814, 1e5, 1.1e11))
    np.testing.assert_allclose([float(x) for x in out], want, rtol=1e-12)
