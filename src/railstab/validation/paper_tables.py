"""Alonso & Giménez's Tables 1 and 2 on their own bogie (``alonso_gimenez``), and the data of
their figures 2, 3 and 6.

Table 1 of the paper compares the linear critical speed with time integration over the flange
clearance C (= the amplitude A of the hunting cycle); Table 2 compares their quasilinear ("new")
method with time integration. :func:`paper_tables` puts the paper's columns beside railstab's
on the built-in ``alonso_gimenez`` (whose parameters are a fit to Table 1, see
``docs/alonso_gimenez.md``):

- linear (Taylor) critical speed, and its error against the paper's 138 km/h;
- time integration: bisection from a start of C + 2 mm in the hunting mode's shape
  (:func:`~railstab.analysis.nonlinear.diagram.clearance_sweep`, the project's hunting
  criterion), and its error against the paper's Table 1;
- the paper's new method (Table 2) and its error against the paper's time integration;
- railstab's quasilinear method at A = C (the paper's rule), the fold of its branch, and the
  fold refined by short runs on the predicted cycles, each with its error against railstab's
  time integration.

References
----------
Alonso, A., Giménez, J. G. (seed paper): section 2 (the bogie), Tables 1 and 2, figures 2, 3
and 6.
Shen, Z. Y., Hedrick, J. K., Elkins, J. A. (1983). A comparison of alternative creep force
models for rail vehicle dynamic analysis. Proc. 8th IAVSD Symposium, 591-605.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import Executor
from typing import Any

import numpy as np

from .. import limits
from .._checks import positive
from ..analysis.linear import KMH, critical_speed
from ..analysis.nonlinear.diagram import clearance_sweep
from ..analysis.nonlinear.simulation import simulate
from ..analysis.quasilinear import (
    QuasilinearPoint,
    cycle_state,
    quasilinear_critical_speed,
    refine_fold,
)
from ..analysis.results import error_pct, kmh_or_none
from ..contact.curves import creep_curve
from ..vehicle.load import load, read_parameters
from ..vehicle.model import VehicleModel
from ..vehicle.wheel_rail import OUT_FX_L, OUT_N_L, OUT_XI_L
from ..vehicle.wheel_rail_taylor import equilibrium_inputs

#: the clearances of the paper's tables [m]
PAPER_CLEARANCES_M = (0.0005, 0.001, 0.002, 0.004, 0.006, 0.008, 0.010, 0.020)
#: Alonso & Giménez, Table 1: the linear critical speed [km/h] (the same at every clearance)
PAPER_LINEAR_KMH = 138.0
#: Alonso & Giménez, Tables 1 and 2: time integration [km/h] at PAPER_CLEARANCES_M
PAPER_TIME_INTEGRATION_KMH = (138.0, 136.5, 134.0, 129.5, 124.5, 120.0, 115.5, 93.5)
#: Alonso & Giménez, Table 2: their new (quasilinear) method [km/h]
PAPER_NEW_METHOD_KMH = (137.0, 136.0, 134.0, 129.8, 125.5, 120.8, 115.9, 95.0)
#: Alonso & Giménez, Table 2: the error of the new method against their time integration [%]
PAPER_NEW_METHOD_ERROR_PCT = (0.72, 0.37, 0.00, 0.23, 0.80, 0.67, 0.35, 1.60)

#: speed tolerance of the time-integration bisection [m/s] (±0.07 km/h: fine enough for the
#: 1 % comparison of the quasilinear columns)
NONLINEAR_TOL = 0.02
#: clearance [m] of figures 3 and 6 (the paper's figure 3 is at 10 mm)
FIGURE_CLEARANCE_M = 0.010
#: speed of the figure-3 run above the quasilinear critical speed at A = C [-]
FIGURE_SPEED_FACTOR = 1.02
#: length of the figure-3 run [cycles of the predicted mode]
FIGURE_CYCLES = 40.0


def _paper(clearance: float) -> int | None:
    for i, c in enumerate(PAPER_CLEARANCES_M):
        if abs(clearance - c) <= 1e-9:
            return i
    return None


def _with_clearance(model: Any, overrides: Iterable[str], clearance: float) -> VehicleModel:
    return load(model, list(overrides) + [f"contact.flange_clearance={float(clearance)!r}"])


def check_paper_model(model: Any, overrides: Iterable[str] = ()) -> None:
    """``ValueError`` unless ``model`` has conical wheels (whose flange clearance the tables
    replace)."""
    if read_parameters(model, list(overrides))["contact"]["profile"] != "conical":
        raise ValueError("paper tables: the model must have conical wheels with a flange "
                         "clearance (contact.profile = conical)")


def paper_tables(model: Any = "alonso_gimenez",
                 clearances: Iterable[float] = PAPER_CLEARANCES_M,
                 overrides: Iterable[str] = (), *, executor: Executor | None = None,
                 nonlinear: bool = True, nonlinear_tol: float = NONLINEAR_TOL,
                 refine: bool = True, progress: Callable[[str], None] | None = None
                 ) -> list[dict[str, Any]]:
    """Rows of Tables 1 and 2 (paper beside railstab) per clearance [m], speeds in km/h.

    Parameters
    ----------
    model : str, path or dict
        A model with conical wheels and a flange (default the built-in ``alonso_gimenez``).
    clearances : iterable of float
        Flange clearances [m] (default the paper's eight); the paper's columns are None at
        clearances that are not in its tables.
    overrides : iterable of str
        ``KEY=VALUE`` overrides (e.g. ``contact.law=fastsim``).
    executor : Executor, optional
        Where the time integrations run (default: the shared local pool).
    nonlinear : bool
        Run the time integrations (the errors against them are None otherwise).
    nonlinear_tol : float
        Speed tolerance of each bisection [m/s].
    refine : bool
        Refine the fold by short runs on the predicted cycles.
    progress : callable, optional
        Called with a message after each clearance.

    Returns
    -------
    list of dict
        Per clearance: ``clearance_mm``; ``paper_linear_kmh``, ``linear_kmh``,
        ``linear_vs_paper_pct``; ``paper_nonlinear_kmh``, ``nonlinear_kmh``,
        ``nonlinear_tolerance_kmh``, ``nonlinear_vs_paper_pct``; ``paper_new_method_kmh``,
        ``paper_new_method_error_pct``; ``quasilinear_kmh`` (A = C), ``fold_kmh`` (the
        automatic quasilinear critical speed: the fold of the branch), ``fold_amplitude_mm``,
        ``fold_kind``, ``refined_kmh`` with their ``*_error_pct`` against railstab's time
        integration; ``quasilinear_converged``, ``fold_converged``.
    """

    values = [float(c) for c in clearances]
    limits.check_count("clearances", len(values), limits.MAX_CLEARANCES, "clearances",
                       " (one bisection each)")
    for c in values:
        positive("clearance", c)
    overrides = list(overrides)
    check_paper_model(model, overrides)
    first = _with_clearance(model, overrides, values[0]) if values else None
    if first is not None and first.flange_clearance is None:
        raise ValueError("paper tables: the model has no flange clearance (conical wheels)")
    ti_rows: list[dict[str, Any] | None] = [None] * len(values)
    if nonlinear and values:
        sweep = clearance_sweep(first, np.array(values), executor=executor, tol=nonlinear_tol)
        ti_rows = list(sweep.rows())
    rows = []
    for c, ti in zip(values, ti_rows, strict=True):
        vehicle = _with_clearance(model, overrides, c)
        lin = critical_speed(vehicle).critical_speed_ms
        auto = quasilinear_critical_speed(vehicle)  # the fold of the branch (automatic)
        ql = auto.seed_rule
        if ql is None or ql.amplitude_m != c:
            ql = quasilinear_critical_speed(vehicle, c)  # the paper's rule A = C
        fold = auto.critical_speed_ms
        refined = (refine_fold(vehicle, auto.branch) if refine and fold is not None
                   and auto.branch is not None else None)
        v_ti = None if ti is None else ti["nonlinear_critical_speed_ms"]
        v_ql = ql.critical_speed_ms
        v_ref = None if refined is None else refined.critical_speed_ms
        k = _paper(c)
        paper_ti = None if k is None else PAPER_TIME_INTEGRATION_KMH[k]
        paper_lin = None if k is None else PAPER_LINEAR_KMH
        rows.append({
            "clearance_mm": c * 1e3,
            "paper_linear_kmh": paper_lin,
            "linear_kmh": kmh_or_none(lin),
            "linear_vs_paper_pct": error_pct(kmh_or_none(lin), paper_lin),
            "paper_nonlinear_kmh": paper_ti,
            "nonlinear_kmh": kmh_or_none(v_ti),
            "nonlinear_tolerance_kmh": None if ti is None else ti["tolerance_ms"] * KMH,
            "nonlinear_vs_paper_pct": error_pct(kmh_or_none(v_ti), paper_ti),
            "paper_new_method_kmh": None if k is None else PAPER_NEW_METHOD_KMH[k],
            "paper_new_method_error_pct": None if k is None else PAPER_NEW_METHOD_ERROR_PCT[k],
            "quasilinear_kmh": kmh_or_none(v_ql),
            "quasilinear_converged": ql.converged,
            "quasilinear_error_pct": error_pct(v_ql, v_ti),
            "fold_kmh": kmh_or_none(fold),
            "fold_amplitude_mm": (None if fold is None or auto.amplitude_m is None
                                  else auto.amplitude_m * 1e3),
            "fold_kind": auto.branch_kind,
            "fold_converged": auto.converged,
            "fold_error_pct": error_pct(fold, v_ti),
            "refined_kmh": kmh_or_none(v_ref),
            "refined_error_pct": error_pct(v_ref, v_ti),
            "nonlinear_runs": None if ti is None else ti["n_runs"],
        })
        if progress is not None:
            progress(f"clearance {c * 1e3:g} mm")
    return rows


# ------------------------------------------------------------------ data of the figures
def creep_curves(model: Any = "alonso_gimenez", overrides: Iterable[str] = (),
                 max_creepage: float = 0.006, n: int = 241) -> list[Any]:
    """Figure 2: the creep force of one wheel vs the longitudinal and the lateral creepage,
    linear (Kalker) vs the model's law, spin zero, at the centred equilibrium.

    The contact ellipse, the normal load N [N] and μ are those of the model's left wheel of
    its first wheelset; ``max_creepage`` [-] is the end of the sweep. Returns two
    :class:`~railstab.contact.curves.CreepCurve` (``longitudinal``, ``lateral``).
    """

    vehicle = load(model, list(overrides))
    ct = vehicle.contact
    u = equilibrium_inputs(ct, vehicle.wheelsets[0].wheel_loads[0], 0)
    normal, a, b = float(u[3]), float(u[4]), float(u[5])
    sweep = np.linspace(0.0, positive("max_creepage", max_creepage), int(n))
    laws = ["linear"] + ([ct.law] if ct.law != "linear" else [])
    return [creep_curve(laws, direction, sweep, normal, a, b, ct.friction, G=ct.shear_modulus)
            for direction in ("longitudinal", "lateral")]


def hunting_cycle_forces(model: Any = "alonso_gimenez", overrides: Iterable[str] = (),
                         clearance: float = FIGURE_CLEARANCE_M) -> dict[str, Any]:
    """Figure 3: the longitudinal creep force of one wheel vs its longitudinal creepage over
    one cycle of the hunting motion at ``clearance`` [m], linear (Kalker) vs nonlinear.

    The motion is a time integration at :data:`FIGURE_SPEED_FACTOR` times the quasilinear
    critical speed at A = C, started on the predicted cycle and run for
    :data:`FIGURE_CYCLES` cycles; its last period is taken. On that motion the contact's
    forces face gives ξ and F_x of the left wheel of the first wheelset with the model's law
    and with the linear law (the same geometry and ellipse).

    Returns a dict: ``speed_ms``, ``clearance_m``, ``amplitude_m`` (of the cycle),
    ``law``, ``xi`` [-], ``fx_nonlinear_n``, ``fx_linear_n`` [N], ``mu_n`` (μN [N]).
    """

    c = positive("clearance", clearance)
    vehicle = _with_clearance(model, overrides, c)
    linear = _with_clearance(model, list(overrides) + ["contact.law=linear"], c)
    ql = quasilinear_critical_speed(vehicle, c)
    if ql.critical_speed_ms is None or ql.point is None:
        raise ValueError(f"figure 3: no quasilinear critical speed at A = {c:.6g} m "
                         f"({ql.message})")
    v = FIGURE_SPEED_FACTOR * ql.critical_speed_ms
    freq = ql.point.mode.frequency_hz
    sim = simulate(vehicle, v, FIGURE_CYCLES / freq, x0=cycle_state(vehicle, ql.point, c))
    ws = vehicle.wheelsets[0]
    n = vehicle.n_dof
    t = sim.t
    period = 1.0 / (sim.classification.frequency_hz or freq)
    last = t >= t[-1] - period
    x = sim.x[last]
    args = (x[:, ws.i_y], x[:, ws.i_psi], x[:, n + ws.i_y], x[:, n + ws.i_psi], v,
            ws.wheel_loads)
    out = vehicle.contact.forces(*args)
    out_lin = linear.contact.forces(*args)
    return {"speed_ms": v, "clearance_m": c, "hunting": sim.hunting,
            "amplitude_m": float(np.abs(x[:, ws.i_y]).max()), "law": vehicle.contact.law,
            "xi": out[:, OUT_XI_L], "fx_nonlinear_n": out[:, OUT_FX_L],
            "fx_linear_n": out_lin[:, OUT_FX_L],
            "mu_n": vehicle.contact.friction * float(np.mean(out[:, OUT_N_L]))}


def convergence_point(model: Any = "alonso_gimenez", overrides: Iterable[str] = (),
                      clearance: float = FIGURE_CLEARANCE_M) -> QuasilinearPoint:
    """Figure 6: the quasilinear iteration on the stability boundary for A = C = ``clearance``
    [m], from the Taylor hunting mode at the linear critical speed (the point's ``history``:
    speed, frequency and residual per iteration)."""
    c = positive("clearance", clearance)
    vehicle = _with_clearance(model, overrides, c)
    ql = quasilinear_critical_speed(vehicle, c)
    if ql.critical_speed_ms is None or ql.point is None:
        raise ValueError(f"figure 6: no quasilinear critical speed at A = {c:.6g} m "
                         f"({ql.message})")
    return ql.point


def model_summary(model: Any = "alonso_gimenez", overrides: Iterable[str] = ()) -> str:
    """One line naming the model and whether its parameters are a fit (for table titles)."""
    params = read_parameters(model, list(overrides))
    return f"{params['name']}: {params.get('description', '')}"
