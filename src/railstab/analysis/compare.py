"""The three methods side by side over flange clearances (the seed paper's Tables 1 and 2).

For each clearance C of a model with conical wheels and a flange: the linear (Taylor)
critical speed, the nonlinear one (bisection of time integrations started in the hunting
mode's shape at C + 2 mm), the quasilinear one at amplitude A = C (the paper's rule), the
automatic quasilinear critical speed (the fold of the branch, or its speed at the hunting
threshold where the branch is supercritical; :func:`quasilinear_critical_speed` without an
amplitude, which also gives the paper's rule in the same run) and that fold refined by short
time integrations started on the predicted cycles. Errors are relative to the nonlinear speed.

References
----------
Alonso, A., Giménez, J. G. (seed paper), Tables 1 and 2.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import Executor
from typing import Any

from .. import limits
from ..vehicle.load import load
from .linear import KMH, critical_speed
from .nonlinear.search import bisection
from .quasilinear import quasilinear_critical_speed, refine_fold
from .results import error_pct, kmh_or_none


def compare_methods(model: Any, clearances: Iterable[float], overrides: Iterable[str] = (), *,
                    executor: Executor | None = None, refine: bool = True,
                    nonlinear: bool = True, nonlinear_tol: float = 0.1,
                    progress: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """Rows of critical speeds [km/h] and errors [%] per clearance [m] (see module doc)."""
    values = [float(c) for c in clearances]
    limits.check_count("clearances", len(values), limits.MAX_CLEARANCES, "clearances",
                       " (one bisection each)")
    for c in values:  # every input checked before any work
        if not c > 0.0:
            raise ValueError(f"clearances: must be > 0, got {c!r}")
    rows = []
    for c in values:
        vehicle = load(model, list(overrides) + [f"contact.flange_clearance={float(c)!r}"])
        if vehicle.flange_clearance is None:
            raise ValueError("compare: the model has no flange clearance (conical wheels)")
        lin = critical_speed(vehicle).critical_speed_ms
        auto = quasilinear_critical_speed(vehicle)
        rule = auto.seed_rule
        if rule is None or rule.amplitude_m != c:
            rule = quasilinear_critical_speed(vehicle, c)
        fold = auto.critical_speed_ms
        refined = (refine_fold(vehicle, auto.branch) if refine and fold is not None
                   and auto.branch is not None else None)
        nl = bisection(vehicle, executor=executor, tol=nonlinear_tol) if nonlinear else None
        v_nl = None if nl is None else nl.critical_speed_ms
        v_ref = None if refined is None else refined.critical_speed_ms
        row = {
            "clearance_mm": c * 1e3,
            "linear_kmh": kmh_or_none(lin),
            "nonlinear_kmh": kmh_or_none(v_nl),
            "nonlinear_tolerance_kmh": None if nl is None else nl.tolerance_ms * KMH,
            "quasilinear_kmh": kmh_or_none(rule.critical_speed_ms),
            "quasilinear_converged": rule.converged,
            "fold_kmh": kmh_or_none(fold),
            "fold_amplitude_mm": None if fold is None else auto.amplitude_m * 1e3,
            "fold_kind": auto.branch_kind,
            "fold_converged": auto.converged,
            "quasilinear_points": auto.evaluations,
            "refined_kmh": kmh_or_none(v_ref),
            "linear_error_pct": error_pct(lin, v_nl),
            "quasilinear_error_pct": error_pct(rule.critical_speed_ms, v_nl),
            "fold_error_pct": error_pct(fold, v_nl),
            "refined_error_pct": error_pct(v_ref, v_nl),
            "nonlinear_runs": None if nl is None else len(nl.runs),
        }
        rows.append(row)
        if progress is not None:
            progress(f"clearance {c * 1e3:g} mm")
    return rows
