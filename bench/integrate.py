"""Benchmark: compiled DOPRI5 / RK4 vs scipy's solve_ivp on a 24-state linear chain.

The test system: 12 equal masses in a chain between two walls, joined by springs and dashpots
(x_i'' = [k (x_{i-1} - 2 x_i + x_{i+1}) + c (v_{i-1} - 2 v_i + v_{i+1})] / m_i), started from a
displaced first mass. It is linear, so its cost per step is close to the integrator's own
overhead plus a cheap right-hand side, which is what this measures.

Reports micro-seconds per accepted step and wall times (best of several runs, compile
excluded and reported separately), and the speed-up over solve_ivp (RK45: the same
Dormand-Prince pair, same tolerances) with a vectorised numpy right-hand side. Prints a table
and writes ``bench/results/integrate.json``.

Run: ``.venv/bin/python bench/integrate.py``
"""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numba
import numpy as np
from numba import njit
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from _timing import best_of  # bench/_timing.py
from railstab.numerics.integrate import integrate

N_MASS = 12
K, C = 4.0e4, 2.0  # [N/m], [N s/m]
T_END, DT_OUT = 10.0, 1e-3  # [s]
RTOL, ATOL = 1e-6, 1e-9
RK4_STEP = 2e-4  # [s]: stable (h w_max = 0.08) and accurate for w_max = 2 sqrt(k/m) ~ 400 rad/s
#: calls per timing (the best is kept)
REPEAT = 5


@njit(cache=True)
def chain_rhs(t, y, params, dydt):
    """State y = (x_0..x_11, v_0..v_11) [m, m/s]; params = (masses [kg], k [N/m], c [N s/m])."""
    m, k, c = params
    n = m.size
    for i in range(n):
        xl = y[i - 1] if i > 0 else 0.0
        xr = y[i + 1] if i < n - 1 else 0.0
        vl = y[n + i - 1] if i > 0 else 0.0
        vr = y[n + i + 1] if i < n - 1 else 0.0
        dydt[i] = y[n + i]
        dydt[n + i] = (k * (xl - 2.0 * y[i] + xr) + c * (vl - 2.0 * y[n + i] + vr)) / m[i]


def chain_numpy(masses):
    def f(t, y):
        n = masses.size
        x = np.concatenate(([0.0], y[:n], [0.0]))
        v = np.concatenate(([0.0], y[n:], [0.0]))
        a = (K * (x[:-2] - 2 * x[1:-1] + x[2:]) + C * (v[:-2] - 2 * v[1:-1] + v[2:])) / masses
        return np.concatenate((y[n:], a))

    return f


def main() -> None:
    masses = np.linspace(1.0, 2.0, N_MASS)
    params = (masses, K, C)
    y0 = np.zeros(2 * N_MASS)
    y0[0] = 1e-2

    def ours(method):
        kw = {"step": RK4_STEP} if method == "rk4" else {}
        return integrate(chain_rhs, params, y0, T_END, dt_out=DT_OUT, method=method, rtol=RTOL,
                         atol=ATOL, **kw)

    rows = {}
    for method in ("dopri5", "rk4"):
        t0 = time.perf_counter()
        ours(method)
        first = time.perf_counter() - t0
        wall, r = best_of(lambda m=method: ours(m), REPEAT)
        assert r.converged, r.message
        rows[method] = {"wall_s": wall, "first_call_s": first, "n_steps": r.n_steps,
                        "n_rhs": r.n_rhs, "n_rejected": r.n_rejected,
                        "us_per_step": 1e6 * wall / r.n_steps, "y_end": r.y[-1]}
    f_np = chain_numpy(masses)
    t_eval = DT_OUT * np.arange(round(T_END / DT_OUT) + 1)
    wall, sol = best_of(lambda: solve_ivp(f_np, (0.0, T_END), y0, method="RK45", rtol=RTOL,
                                          atol=ATOL, t_eval=t_eval), repeat=2)
    # accepted steps: the same run without t_eval returns every step point
    n_steps = int(solve_ivp(f_np, (0.0, T_END), y0, method="RK45", rtol=RTOL, atol=ATOL).t.size
                  - 1)
    rows["solve_ivp_RK45"] = {"wall_s": wall, "first_call_s": None, "n_steps": n_steps,
                              "n_rhs": int(sol.nfev), "n_rejected": None,
                              "us_per_step": 1e6 * wall / n_steps, "y_end": sol.y[:, -1]}
    n = N_MASS  # exact end state of the linear system: expm(A t_end) y0
    lap = -2.0 * np.eye(n) + np.eye(n, k=1) + np.eye(n, k=-1)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [K * lap / masses[:, None],
                                                   C * lap / masses[:, None]]])
    exact = expm(a * T_END) @ y0
    print(f"24-state mass-spring chain, t_end = {T_END} s, dt_out = {DT_OUT} s, "
          f"rtol = {RTOL}, atol = {ATOL}, RK4 step = {RK4_STEP} s")
    print(f"{'method':<16}{'steps':>9}{'rhs calls':>11}{'wall [ms]':>11}{'us/step':>9}"
          f"{'speed-up':>10}{'1st call [s]':>14}{'max|y_end - exact|':>20}")
    results = {}
    for name, r in rows.items():
        speedup = rows["solve_ivp_RK45"]["wall_s"] / r["wall_s"]
        dev = float(np.max(np.abs(r["y_end"] - exact)))
        first = f"{r['first_call_s']:.2f}" if r["first_call_s"] is not None else "-"
        print(f"{name:<16}{r['n_steps']:>9}{r['n_rhs']:>11}{1e3 * r['wall_s']:>11.2f}"
              f"{r['us_per_step']:>9.2f}{speedup:>10.1f}{first:>14}{dev:>20.2e}")
        results[name] = {k: v for k, v in r.items() if k != "y_end"} | {
            "speedup_vs_solve_ivp": speedup, "max_abs_error_y_end_vs_expm": dev}
    out = {
        "system": {"n_states": 2 * N_MASS, "k": K, "c": C, "t_end": T_END, "dt_out": DT_OUT,
                   "rtol": RTOL, "atol": ATOL, "rk4_step": RK4_STEP},
        "results": results,
        "machine": {"python": platform.python_version(), "numba": numba.__version__,
                    "numpy": np.__version__, "processor": platform.processor() or None},
        "notes": "wall times best of 5 (solve_ivp best of 2), compile excluded; first_call_s "
                 "includes compiling the kernels for this rhs (and numba's start-up)",
    }
    path = Path(__file__).resolve().parent / "results" / "integrate.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")
    print(f"written {path}")


if __name__ == "__main__":
    main()
