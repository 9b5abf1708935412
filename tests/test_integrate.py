"""DOPRI5 / RK4 integrators against closed forms, solve_ivp, convergence orders and failures.

Tolerances are justified next to each assertion: by the method's local error (tolerance or
step^order), by floating-point round-off, or by the independent reference's own accuracy.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from numba import njit

from railstab.numerics.integrate import integrate, integrate_reference, make_integrator


@njit(cache=True)
def oscillator(t, y, p, dydt):
    """x'' = -w^2 x, p = (w,)."""
    dydt[0] = y[1]
    dydt[1] = -p[0] * p[0] * y[0]


@njit(cache=True)
def van_der_pol(t, y, p, dydt):
    """x'' = mu (1 - x^2) x' - x, p = (mu,)."""
    dydt[0] = y[1]
    dydt[1] = p[0] * (1.0 - y[0] * y[0]) * y[1] - y[0]


@njit(cache=True)
def power_law(t, y, p, dydt):
    """y' = c t^(k-1) k: y = c t^k from y(0) = 0; with k = 0 (p[1] < 0) y' = y^2."""
    if p[1] < 0.0:
        dydt[0] = y[0] * y[0]
    else:
        dydt[0] = p[0] * p[1] * t ** (p[1] - 1.0)


def vdp_py(mu):
    return lambda t, y: np.array([y[1], mu * (1.0 - y[0] ** 2) * y[1] - y[0]])


@pytest.mark.slow
def test_harmonic_oscillator_closed_form():
    w = 2.0 * np.pi
    r = integrate(oscillator, (w,), np.array([1.0, 0.0]), 10.0, dt_out=0.01, rtol=1e-10,
                  atol=1e-12)
    assert r.converged and r.status == "OK" and r.t.size == 1001
    np.testing.assert_allclose(r.t, 0.01 * np.arange(1001), rtol=0, atol=1e-12)
    # ~700 steps each with local error <= tol (1e-10): global error well below 1e-7
    np.testing.assert_allclose(r.y[:, 0], np.cos(w * r.t), rtol=0, atol=1e-7)
    np.testing.assert_allclose(r.y[:, 1], -w * np.sin(w * r.t), rtol=0, atol=1e-7 * w)
    assert r.n_rhs == 6 * (r.n_steps + r.n_rejected) + 2  # FSAL: 6 per attempt + start
    d = json.loads(json.dumps(r.to_dict()))
    assert d["status"] == "OK" and d["n_samples"] == 1001


def test_rk4_is_its_stability_polynomial_on_a_linear_system():
    """On y' = A y, one RK4 step is exactly P(hA) = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24."""
    w, h = 3.0, 0.01
    r = integrate(oscillator, (w,), np.array([1.0, 0.5]), 2.0, dt_out=0.1, method="rk4", step=h)
    a = np.array([[0.0, 1.0], [-w * w, 0.0]]) * h
    p = np.eye(2) + a + a @ a / 2 + a @ a @ a / 6 + a @ a @ a @ a / 24
    y, expected = np.array([1.0, 0.5]), []
    for _ in range(r.t.size):
        expected.append(y)
        y = np.linalg.matrix_power(p, 10) @ y
    np.testing.assert_allclose(r.y, np.array(expected), rtol=0, atol=1e-12)  # round-off only
    assert r.n_steps == 200 and r.n_rhs == 800 and r.n_rejected == 0


@pytest.mark.slow
def test_dopri5_dense_output_is_exact_for_quartic_solutions():
    """The order-4 continuous extension reproduces y = t^4 exactly between step points."""
    r = integrate(power_law, (1.0, 4.0), np.array([0.0]), 3.0, dt_out=0.07, step=0.3,
                  h_max=0.3, rtol=1e3, atol=1e3)  # huge tolerances: fixed steps of 0.3
    assert r.converged and r.n_steps == 10
    np.testing.assert_allclose(r.y[:, 0], r.t**4, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("mu", [1.0, 5.0])
@pytest.mark.slow
def test_van_der_pol_against_solve_ivp(mu):
    y0, t_end = np.array([2.0, 0.0]), 15.0
    ours = integrate(van_der_pol, (mu,), y0, t_end, dt_out=0.05, rtol=1e-10, atol=1e-12)
    ref = integrate_reference(vdp_py(mu), y0, t_end, 0.05, rtol=1e-13, atol=1e-13)
    assert ours.converged and ref.converged
    np.testing.assert_allclose(ours.t, ref.t, rtol=0, atol=1e-12)
    # both local errors ~1e-10 relative; the fast relaxation phases (mu = 5) amplify a phase
    # error of ~1e-9 s by a slope of up to ~10: 1e-6 leaves a wide margin
    np.testing.assert_allclose(ours.y, ref.y, rtol=0, atol=1e-6)
    loose = integrate(van_der_pol, (mu,), y0, t_end, dt_out=0.05, rtol=1e-5, atol=1e-7)
    assert loose.n_steps < ours.n_steps  # error control really adapts the step


def test_dopri5_is_its_stability_polynomial_on_a_linear_system():
    """Fixed-step DOPRI5 on y' = A y is R(hA), R(z) = sum_{k<=5} z^k/k! + z^6/600
    (Hairer & Wanner, Solving ODEs II, IV.2, stability function of DOPRI5)."""
    w, h = 3.0, 0.05
    r = integrate(oscillator, (w,), np.array([1.0, 0.5]), 2.0, dt_out=0.1, step=h, h_max=h,
                  rtol=1e3, atol=1e3)  # huge tolerances: every step is h_max
    a = np.array([[0.0, 1.0], [-w * w, 0.0]]) * h
    powers = [np.linalg.matrix_power(a, k) for k in range(7)]
    p = sum(pk / math.factorial(k) for k, pk in enumerate(powers[:6])) + powers[6] / 600.0
    y, expected = np.array([1.0, 0.5]), []
    for _ in range(r.t.size):
        expected.append(y)
        y = p @ p @ y
    assert r.n_steps == 40 and r.n_rejected == 0
    np.testing.assert_allclose(r.y, np.array(expected), rtol=0, atol=1e-12)  # round-off only


def _fixed_step_dopri5_error(h):
    """Harmonic oscillator, closed form cos(3 t); fixed steps h (huge tolerances, h_max = h)."""
    r = integrate(oscillator, (3.0,), np.array([1.0, 0.0]), 4.0, dt_out=0.1, step=h, h_max=h,
                  rtol=1e3, atol=1e3)
    return float(np.max(np.abs(r.y[:, 0] - np.cos(3.0 * r.t))))


def _fixed_step_rk4_error(h):
    """Van der Pol (mu = 1) against DOP853 at 1e-13."""
    y0 = np.array([2.0, 0.0])
    r = integrate(van_der_pol, (1.0,), y0, 2.0, dt_out=0.1, method="rk4", step=h)
    ref = integrate_reference(vdp_py(1.0), y0, 2.0, 0.1, 1e-13, 1e-13)
    return float(np.max(np.abs(r.y - ref.y)))


@pytest.mark.parametrize(
    ("error", "order", "steps"),
    [(_fixed_step_dopri5_error, 5, (0.1, 0.05, 0.025, 0.0125)),
     (_fixed_step_rk4_error, 4, (0.05, 0.025, 0.0125))],
    ids=["dopri5", "rk4"],
)
def test_observed_order_of_convergence(error, order, steps):
    errors = np.array([error(h) for h in steps])
    observed = np.log2(errors[:-1] / errors[1:])
    # asymptotic regime: log2 of successive error ratios within 0.2 of the theoretical order
    assert np.all(np.abs(observed - order) < 0.2), observed


@pytest.mark.parametrize("method", ["dopri5", "rk4"])
def test_blow_up_is_reported_as_diverged_without_nan(method):
    """y' = y^2, y(0) = 1: y = 1 / (1 - t) leaves any bound just before t = 1."""
    bound = 1e6
    r = integrate(power_law, (1.0, -1.0), np.array([1.0]), 2.0, dt_out=0.01, method=method,
                  step=1e-4, rtol=1e-10, atol=1e-12, divergence_bound=bound)
    assert r.status == "DIVERGED" and not r.converged and "diverged" in r.message
    assert np.all(np.isfinite(r.y)) and np.all(np.isfinite(r.y_final))
    if method == "dopri5":  # adaptive: follows the singularity up to the bound
        assert r.t[-1] < 1.0 <= r.t[-1] + 0.01 and r.t_final < 1.0 - 1.0 / bound
        # the error control holds the relative error near rtol per step: 1e-7 over ~100 steps
        np.testing.assert_allclose(r.y[:, 0], 1.0 / (1.0 - r.t), rtol=1e-7)
    else:  # fixed step h: the numerical blow-up is displaced by O(h) from t = 1
        assert abs(r.t_final - 1.0) < 20 * 1e-4
        ok = r.t < 0.9  # resolved (h y <= 1e-3): global error ~ (h y)^4 relative, far below 1e-8
        np.testing.assert_allclose(r.y[ok, 0], 1.0 / (1.0 - r.t[ok]), rtol=1e-8)


@njit
def nan_after_half(t, y, p, dydt):
    dydt[0] = np.nan if t > p[0] else 1.0


@pytest.mark.parametrize("method", ["dopri5", "rk4"])
def test_non_finite_rhs_is_reported_as_diverged(method):
    r = integrate(nan_after_half, (0.5,), np.array([0.0]), 1.0, dt_out=0.1, method=method,
                  step=0.01)
    assert r.status == "DIVERGED" and np.all(np.isfinite(r.y))
    assert r.t[-1] <= 0.5 + 1e-12 and r.t_final <= 0.5 + 1e-12
    np.testing.assert_allclose(r.y[:, 0], r.t, atol=1e-12)  # y = t exactly before


def test_max_steps_stops_the_run():
    r = integrate(oscillator, (50.0,), np.array([1.0, 0.0]), 10.0, dt_out=0.1, rtol=1e-10,
                  max_steps=50)
    assert r.status == "MAX_STEPS" and "max_steps = 50" in r.message
    assert r.n_steps + r.n_rejected == 50 and r.t_final < 10.0


def test_kernels_are_memoised_per_rhs():
    assert make_integrator(oscillator) is make_integrator(oscillator)
    assert make_integrator(oscillator) is not make_integrator(van_der_pol)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"t_end": 0.0}, "t_end"),
        ({"t_end": -1.0}, "t_end"),
        ({"dt_out": 0.0}, "dt_out"),
        ({"dt_out": -0.1}, "dt_out"),
        ({"dt_out": 2.0}, "dt_out"),
        ({"rtol": 0.0}, "rtol"),
        ({"atol": -1e-9}, "atol"),
        ({"method": "euler"}, "method"),
        ({"method": "rk4"}, "step"),
        ({"method": "rk4", "step": 0.0}, "step"),
        ({"method": "rk4", "step": 0.5}, "step"),
        ({"y0": np.array([np.nan, 0.0])}, "y0"),
        ({"h_max": -1.0}, "h_max"),
        ({"max_steps": 0}, "max_steps"),
        ({"divergence_bound": 0.5, "y0": np.array([1.0, 0.0])}, "divergence_bound"),
    ],
)
def test_bad_arguments_name_the_argument_and_value(kwargs, name):
    args = {"y0": np.array([1.0, 0.0]), "t_end": 1.0, "dt_out": 0.1} | kwargs
    y0, t_end = args.pop("y0"), args.pop("t_end")
    with pytest.raises(ValueError, match=name):
        integrate(oscillator, (1.0,), y0, t_end, **args)


def test_plain_python_rhs_is_refused_when_jit_is_on():
    with pytest.raises(ValueError, match="rhs"):
        integrate(lambda t, y, p, d: None, (), np.zeros(1), 1.0, dt_out=0.1)


_NO_JIT_SCRIPT = """
import numpy as np
from railstab.numerics.integrate import integrate
def rhs(t, y, p, dydt):
    dydt[0] = y[1]
    dydt[1] = -y[0]
for m in ("dopri5", "rk4"):
    r = integrate(rhs, (), np.array([1.0, 0.0]), 3.0, dt_out=0.5, method=m, step=0.01,
                  rtol=1e-9, atol=1e-12)
    assert r.converged, r.message
    assert np.max(np.abs(r.y[:, 0] - np.cos(r.t))) < 1e-7, m
print("ok")
"""


def test_runs_with_jit_disabled():
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", _NO_JIT_SCRIPT], env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_per_component_divergence_bound_names_the_component():
    """x = cos(w t) stays within 1; x' = -w sin(w t) passes 1 at t = asin(1/w)/w (w = 2 pi)."""
    w = 2.0 * np.pi
    r = integrate(oscillator, (w,), np.array([1.0, 0.0]), 1.0, dt_out=1e-3,
                  divergence_bound=np.array([np.inf, 1.0]), atol=np.array([1e-9, 1e-8]),
                  h_max=0.01)
    assert r.status == "DIVERGED" and "component 1" in r.message
    assert r.t_final < np.arcsin(1.0 / w) / w <= r.t_final + 0.01  # stops within one step
    assert np.all(np.abs(r.y[:, 1]) <= 1.0)
