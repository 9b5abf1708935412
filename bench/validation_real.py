"""Real-geometry validation matrix: linear, pure quasilinear and hybrid vs time integration.

Cases (:data:`CASES`): the coach (Manchester benchmark vehicle 1) and ``bogie6`` put on real
profiles, over the wheel (S1002 new, the ``worn_high_mileage`` wheel, and two wear states in
between: the wheel moved by 1/3 and 2/3 of the worn wheel's normal offsets,
``contact.wheel_worn`` + ``contact.wear``), the rail (60E1 at 1:40 and at 1:20), the gauge
(1432, 1435, 1437 mm), the friction coefficient (0.2, 0.3, 0.4) and the contact model (rigid
contact points on the raw table, ``table_smoothing = 0``, or the elastic Kik-Piotrowski patch).
Not a full factorial: every level of every factor appears, the main combinations
(wear x contact, rail x wear, gauge x friction) a few times each; see :data:`CASES`.

For each case:

- the linear (Taylor) critical speed;
- the pure quasilinear critical speed (automatic: :func:`quasilinear_critical_speed` without an
  amplitude), its branch kind, fold amplitude and wall time, and the whole branch (for the
  diagnosis);
- the hybrid: that fold refined by short runs (:func:`refine_fold`);
- the nonlinear reference: the lowest of a ramp-down (continuation in time down the stable
  branch of limit cycles, from an 8 mm mode-shaped start), a bisection of runs from the same
  8 mm start, and a bisection of 60 s runs from a 0.15 mm start (1.5 times the hunting
  threshold), all to 0.25 m/s: the lowest speed at which some start hunts. The small start is
  there for the supercritical branches of low-conicity pairs (S1002 on 1:20 rails), whose cycles
  grow slowly from the Hopf point: a large start decays towards the small cycle for longer than
  a run and is judged decaying. A small-start run hunts when it is judged hunting, leaves the
  table or ends above its start amplitude (it grew onto a larger cycle). The searches are
  bracketed around the quasilinear estimate (ramp from 1.2 times it, started 1.25 times higher
  while its first run does not hunt or leaves the table; bisections over 0.85-1.2 times it);
  every bracket end is a run that was checked to hunt or to decay, and a bracket that
  does not hold the change is widened, so the estimate only saves runs. The searches count a run
  that leaves the contact table (status ``DIVERGED``) as hunting; where the lowest "hunting"
  run of a search is one (the large start climbing the flange, not a cycle), that search is
  excluded from the reference and flagged ``left_table``; where a search still finds sustained
  cycles below the others' result, the reference is only bounded (``hunting_at_kmh``) and no
  error is given.

Prints the table, writes ``bench/results/validation_real.json`` and ``.csv`` and the figure
``docs/figures/validation_real_errors.png``.

Run: ``PYTHONPATH=src .venv/bin/python bench/validation_real.py [--cases 1,2,...]
[--workers N] [--executor local|serial|dask://HOST:PORT] [--nonlinear-from STEM]`` (about 40
min on 2 cores; with ``--nonlinear-from validation_real`` the saved references are reused and
only linear, quasilinear and hybrid are recomputed, a few minutes).
Needs ``worn_high_mileage.prw`` (``RAILSTAB_WORN_PROFILE`` or the reference folder).

References
----------
Iwnicki, S. (1998). Manchester benchmarks for rail vehicle simulation. *Veh. Syst. Dyn.* 30.
Polach, O. (2006). On non-linear methods of bogie stability assessment using computer
simulations. *Proc. IMechE Part F* 220, 13-27 (ramp and bisection on perturbed runs).
Piotrowski, J., Kik, W. (2008). A simplified model of wheel/rail contact mechanics for
non-Hertzian problems and its application in rail vehicle dynamic simulations. *Veh. Syst.
Dyn.* 46, 27-48.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from railstab.units import KMH

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
FIGURE = HERE.parent / "docs" / "figures" / "validation_real_errors.png"
#: the worn wheel (SIMPACK .prw); overridable by the environment
WORN = Path(os.environ.get("RAILSTAB_WORN_PROFILE",
                           "/work/shared/reference/profiles/worn_high_mileage.prw"))
#: the large start of both nonlinear searches [m] (beyond flange contact of S1002/60E1)
START_M = 0.008
#: the small start of the third search [m] (1.5 times the hunting threshold) and the length of
#: its runs [s]: where cycles grow slowly from the Hopf point (a supercritical branch on a
#: low-conicity pair), a large start decays towards the small cycle for longer than a run and
#: is judged decaying; a small start shows the growth
SMALL_START_M = 0.00015
SMALL_START_S = 60.0
#: the centre of the searches' brackets [m/s] when neither the linear nor the quasilinear
#: method has a critical speed in range (400 km/h)
NO_ESTIMATE_MS = 400.0 / KMH
#: starts of the ramp tried, each 1.25 times higher (from 1.2 times the quasilinear estimate)
RAMP_TRIES = 6
#: the three searches; the reference is the lowest speed at which any of them hunts
SEARCHES = ("ramp", "bisection", "small_start")
#: speed tolerance of the nonlinear searches [m/s]
NL_TOL = 0.25
#: lowest speed either search goes down to [m/s] (36 km/h)
V_FLOOR = 10.0

#: (vehicle, wheel, rail inclination, gauge [mm], mu, contact model); wheel: "new", "1/3",
#: "2/3" (wear states) or "worn"
CASES: tuple[tuple[str, str, str, float, float, str], ...] = (
    # coach: each wheel state rigid and elastic on 60E1 1:40, 1435 mm, mu 0.3
    ("coach", "new", "1:40", 1435.0, 0.3, "rigid"),
    ("coach", "new", "1:40", 1435.0, 0.3, "elastic"),
    ("coach", "1/3", "1:40", 1435.0, 0.3, "elastic"),
    ("coach", "2/3", "1:40", 1435.0, 0.3, "rigid"),
    ("coach", "worn", "1:40", 1435.0, 0.3, "rigid"),
    ("coach", "worn", "1:40", 1435.0, 0.3, "elastic"),
    # coach: the 1:20 rail, gauges and friction levels
    ("coach", "new", "1:20", 1435.0, 0.3, "rigid"),
    ("coach", "2/3", "1:20", 1432.0, 0.3, "elastic"),
    ("coach", "worn", "1:20", 1432.0, 0.4, "elastic"),
    ("coach", "new", "1:40", 1432.0, 0.2, "elastic"),
    ("coach", "1/3", "1:40", 1437.0, 0.2, "rigid"),
    ("coach", "new", "1:20", 1437.0, 0.4, "rigid"),
    # bogie6 on real profiles
    ("bogie6", "new", "1:40", 1435.0, 0.3, "rigid"),
    ("bogie6", "new", "1:40", 1435.0, 0.3, "elastic"),
    ("bogie6", "worn", "1:40", 1435.0, 0.2, "elastic"),
    ("bogie6", "1/3", "1:20", 1432.0, 0.4, "rigid"),
    ("bogie6", "2/3", "1:40", 1437.0, 0.3, "elastic"),
    ("bogie6", "worn", "1:40", 1432.0, 0.4, "rigid"),
    # cases 19-28: a second set, added after the method had been tuned on 1-18, as a check
    # out of that sample (other combinations of the same levels)
    ("coach", "1/3", "1:20", 1435.0, 0.3, "rigid"),
    ("coach", "new", "1:20", 1437.0, 0.2, "elastic"),
    ("coach", "worn", "1:40", 1437.0, 0.2, "rigid"),
    ("coach", "2/3", "1:40", 1432.0, 0.4, "elastic"),
    ("coach", "new", "1:40", 1437.0, 0.4, "rigid"),
    ("bogie6", "2/3", "1:40", 1432.0, 0.2, "rigid"),
    ("bogie6", "new", "1:20", 1435.0, 0.3, "elastic"),
    ("bogie6", "1/3", "1:40", 1437.0, 0.3, "elastic"),
    ("bogie6", "worn", "1:20", 1437.0, 0.3, "rigid"),
    ("coach", "worn", "1:20", 1435.0, 0.2, "rigid"),
)
#: the first set (the rest were added as a check out of sample)
FIRST_SET = 18
WEAR = {"new": 0.0, "1/3": 1.0 / 3.0, "2/3": 2.0 / 3.0}
INCLINATION = {"1:40": 1.0 / 40.0, "1:20": 1.0 / 20.0}


def case_label(case: tuple) -> str:
    vehicle, wheel, rail, gauge, mu, contact = case
    return f"{vehicle} {wheel} 60E1 {rail} {gauge:.0f} mu{mu:g} {contact}"


def overrides(case: tuple, worn: Path = WORN) -> list[str]:
    """The vehicle-file overrides of one case (``contact.*``)."""
    vehicle, wheel, rail, gauge, mu, contact = case
    out = ["contact.profile=real", "contact.rail=60E1",
           f"contact.inclination={INCLINATION[rail]!r}", f"contact.gauge={gauge * 1e-3!r}",
           f"contact.friction={mu!r}", f"contact.contact_model={contact}",
           "contact.table_smoothing=0.0"]
    if vehicle == "bogie6":  # its conical table is 30 mm wide; real tables 12 mm (default)
        out.append("contact.table_half_width=0.012")
    if wheel == "worn":
        out.append(f"contact.wheel={worn}")
    else:
        out.append("contact.wheel=S1002")
        if WEAR[wheel] > 0.0:
            out += [f"contact.wheel_worn={worn}", f"contact.wear={WEAR[wheel]!r}"]
    return out


def _err(v: float | None, ref: float | None) -> float | None:
    return None if v is None or ref is None else 100.0 * (v - ref) / ref


def _kmh(v: float | None) -> float | None:
    return None if v is None else v * KMH


def _brief(rec: dict[str, Any]) -> dict[str, Any]:
    return {k: rec.get(k) for k in ("speed_ms", "hunting", "kind", "status", "amplitude_m",
                                    "frequency_hz", "start")}


def _bisection(model, guess: float, pert, opts) -> tuple[Any, dict[str, Any]]:
    """A bisection of runs from ``pert`` around ``guess`` [m/s] (0.85-1.2 times it), its
    bracket widened until it holds the change (down to ``V_FLOOR``)."""
    from railstab.analysis.nonlinear import search
    from railstab.analysis.status import Status
    from railstab.numerics.executors import SerialExecutor

    t = time.perf_counter()
    lo, hi = 0.85 * guess, 1.2 * guess
    n_runs = 0
    for _ in range(6):
        b = search.bisection(model, v_min=lo, v_max=hi, perturbation=pert, tol=NL_TOL,
                             options=opts, executor=SerialExecutor(), points_per_round=1)
        n_runs += len(b.runs)
        if b.critical_speed_ms is not None:
            break
        if b.status is Status.UNSTABLE_AT_V_MIN:
            at_lo = [rec for rec in b.runs if rec["speed_ms"] == lo]
            if lo <= V_FLOOR or (at_lo and at_lo[0]["status"] != "OK"):
                break  # the start leaves the contact table there: not a hunting cycle
            lo, hi = max(V_FLOOR, 0.5 * lo), lo  # hunting at lo: look below it
        else:
            lo, hi = hi, 1.25 * hi
    return b, {"speed_ms": b.critical_speed_ms, "bracket_ms": b.bracket_ms, "runs": n_runs,
               "message": b.message, "converged": b.converged, "amplitude_m": b.amplitude_m,
               "wall_s": time.perf_counter() - t}


def _small_start(model, guess: float) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The bisection from the small start: a run hunts when it is judged hunting, leaves the
    contact table, or ends above its start amplitude (it grew through it: a run that grew
    onto a large cycle and still settles on it from above is judged "decaying" by the
    criterion, which reads the trend of its last half only)."""
    from railstab.analysis.nonlinear import Perturbation
    from railstab.analysis.nonlinear.runs import RunOptions, run_point

    pert = Perturbation(amplitude=SMALL_START_M, shape="mode")
    opts = RunOptions(duration=SMALL_START_S)
    runs: list[dict[str, Any]] = []
    t = time.perf_counter()

    def hunts(v: float) -> bool:
        rec, _ = run_point(model, v, pert, opts)
        rec["hunting"] = bool(rec["hunting"] or rec["status"] != "OK"
                              or (rec["amplitude_m"] or 0.0) > SMALL_START_M)
        runs.append(rec)
        return rec["hunting"]

    lo, hi = 0.85 * guess, 1.2 * guess
    message = ""
    for _ in range(4):
        if not hunts(hi):
            lo, hi = hi, 1.25 * hi
            continue
        if hunts(lo):
            if lo <= V_FLOOR:
                message = f"already hunting at {lo:.4g} m/s"
                break
            lo, hi = max(V_FLOOR, 0.5 * lo), lo
            continue
        break
    else:
        message = "no bracket found"
    bracket = None
    if not message:
        while hi - lo > 2.0 * NL_TOL:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if hunts(mid) else (mid, hi)
        bracket = [lo, hi]
        message = f"bisection: decaying at {lo:.4g} m/s, hunting at {hi:.4g} m/s"
    return runs, {"speed_ms": None if bracket is None else hi, "bracket_ms": bracket,
                  "runs": len(runs), "message": message, "converged": bracket is not None,
                  "amplitude_m": None, "start_m": SMALL_START_M, "duration_s": SMALL_START_S,
                  "wall_s": time.perf_counter() - t}


def _nonlinear(model, guess: float) -> dict[str, Any]:
    """Ramp-down and bisection from the large start, bisection from the small one; each
    widened until it brackets."""
    from railstab.analysis.nonlinear import Perturbation, search
    from railstab.analysis.nonlinear.runs import RunOptions

    pert = Perturbation(amplitude=START_M, shape="mode")
    opts = RunOptions()
    out: dict[str, Any] = {}
    t = time.perf_counter()
    v_start = 1.2 * guess
    for _ in range(RAMP_TRIES):
        r = search.ramp(model, v_start=v_start, v_stop=0.4 * guess, perturbation=pert,
                        tol=NL_TOL, step=0.03 * v_start, options=opts)
        first = r.runs[0] if r.runs else None
        left = first is not None and first["status"] != "OK"
        if not left and (r.critical_speed_ms is not None or "still hunting" in r.message):
            break
        # the first run did not hunt, or the large start left the contact table there (at a
        # low speed it climbs the flange instead of settling on a cycle): start higher
        v_start *= 1.25
    out["ramp"] = {"speed_ms": r.critical_speed_ms, "bracket_ms": r.bracket_ms,
                   "runs": len(r.runs), "message": r.message, "converged": r.converged,
                   "amplitude_m": r.amplitude_m, "wall_s": time.perf_counter() - t}
    b, out["bisection"] = _bisection(model, guess, pert, opts)
    small, out["small_start"] = _small_start(model, guess)
    for key, runs in (("ramp", r.runs), ("bisection", b.runs), ("small_start", small)):
        out[key]["run_records"] = [_brief(rec) for rec in runs]
        # a hunting verdict at the bracket's low end that rests on a run which left the
        # contact table (status DIVERGED: flange climb from the large start, not a cycle)
        low = [rec for rec in runs if rec["hunting"]]
        low = min(low, key=lambda rec: rec["speed_ms"]) if low else None
        out[key]["left_table"] = bool(low is not None and low["status"] != "OK")
        if out[key]["left_table"]:
            out[key]["speed_ms"] = None
    found = {key: out[key]["speed_ms"] for key in SEARCHES if out[key]["speed_ms"] is not None}
    out["reference_ms"] = min(found.values()) if found else None
    out["reference_search"] = (min(found, key=found.get) if found else None)
    # a search that found hunting below the other's result without bracketing it (still
    # hunting at its lowest speed): the reference is only bounded from above
    hunting = [rec["speed_ms"] for rec in (*r.runs, *b.runs, *small)
               if rec["hunting"] and rec["status"] == "OK"]
    low = min(hunting) if hunting else None
    out["lowest_hunting_ms"] = low
    if low is not None and (out["reference_ms"] is None or low < out["reference_ms"] - NL_TOL):
        out["reference_ms"] = out["reference_search"] = None
        out["reference_upper_bound_ms"] = low
    return out


def run_case(task: tuple[int, tuple, str, Any]) -> dict[str, Any]:
    """All methods on one case (in a worker); never raises."""
    from railstab.analysis.linear import critical_speed
    from railstab.analysis.quasilinear import quasilinear_critical_speed, refine_fold
    from railstab.numerics.executors import single_threaded_blas
    from railstab.vehicle.load import load

    single_threaded_blas()
    index, case, worn, nonlinear = task
    row: dict[str, Any] = {"case": index, "label": case_label(case),
                           "vehicle": case[0], "wheel": case[1], "rail": f"60E1 {case[2]}",
                           "gauge_mm": case[3], "mu": case[4], "contact": case[5],
                           "overrides": overrides(case, Path(worn)), "pid": os.getpid()}
    try:
        t = time.perf_counter()
        model = load(case[0], row["overrides"])
        row["load_s"] = time.perf_counter() - t
        t = time.perf_counter()
        lin = critical_speed(model)
        row["linear_s"] = time.perf_counter() - t
        row["linear_kmh"] = _kmh(lin.critical_speed_ms)
        t = time.perf_counter()
        q = quasilinear_critical_speed(model)
        row["quasilinear_s"] = time.perf_counter() - t
        row.update(quasilinear_kmh=_kmh(q.critical_speed_ms), branch_kind=q.branch_kind,
                   fold_amplitude_mm=None if q.amplitude_m is None else q.amplitude_m * 1e3,
                   quasilinear_converged=q.converged, quasilinear_message=q.message,
                   quasilinear_evaluations=q.evaluations,
                   seed_rule_kmh=None if q.seed_rule is None
                   else _kmh(q.seed_rule.critical_speed_ms))
        if q.branch is not None:
            row["branch"] = {"amplitude_mm": [a * 1e3 for a in q.branch.amplitudes],
                             "speed_kmh": [None if v is None or not np.isfinite(v) else v * KMH
                                           for v in q.branch.speeds]}
        t = time.perf_counter()
        h = refine_fold(model, q.branch) if q.branch is not None else None
        row["hybrid_s"] = time.perf_counter() - t
        row["hybrid_kmh"] = None if h is None else _kmh(h.critical_speed_ms)
        row["hybrid_message"] = None if h is None else h.message
        if nonlinear:
            # the searches' brackets are centred on an estimate; without one (no critical
            # speed by either method in range) on NO_ESTIMATE_MS, widened from there
            guess = q.critical_speed_ms or lin.critical_speed_ms or NO_ESTIMATE_MS
            t = time.perf_counter()
            if isinstance(nonlinear, dict):  # the reference of a saved run (--nonlinear-from)
                nl, row["nonlinear_reused"] = nonlinear["nonlinear"], True
                row["nonlinear_s"] = nonlinear.get("nonlinear_s")
            else:
                nl = _nonlinear(model, guess)
                row["nonlinear_s"] = time.perf_counter() - t
            row["ramp_kmh"] = _kmh(nl["ramp"]["speed_ms"])
            row["bisection_kmh"] = _kmh(nl["bisection"]["speed_ms"])
            row["reference_kmh"] = _kmh(nl["reference_ms"])
            row["reference_search"] = nl["reference_search"]
            row["hunting_at_kmh"] = _kmh(nl.get("reference_upper_bound_ms"))
            row["nonlinear"] = nl
            ref = row["reference_kmh"]
            for key in ("linear", "quasilinear", "hybrid"):
                row[f"{key}_error_pct"] = _err(row[f"{key}_kmh"], ref)
    except Exception as exc:  # noqa: BLE001  (recorded; the matrix goes on)
        row["error"] = f"{type(exc).__name__}: {exc}"
    return row


def _warm() -> None:
    """Compile the kernels once per worker (from numba's cache), so that the wall times of
    the cases do not include it."""
    from railstab.analysis.linear import critical_speed
    from railstab.analysis.quasilinear import quasilinear_critical_speed
    from railstab.vehicle.load import load

    m = load("coach")
    critical_speed(m)
    quasilinear_critical_speed(m)


def summary(rows: list[dict[str, Any]], sets: bool = True) -> dict[str, Any]:
    """Mean, worst and counts of the errors of each method (and, with ``sets``, the same for
    the first set, cases 1-18, and the check set, 19-28, alone)."""
    out: dict[str, Any] = {}
    if sets:
        first = [r for r in rows if r["case"] <= FIRST_SET]
        check = [r for r in rows if r["case"] > FIRST_SET]
        if first and check:
            out["first_set"] = summary(first, sets=False)
            out["check_set"] = summary(check, sets=False)
    for key in ("linear", "quasilinear", "hybrid"):
        e = np.array([abs(r[f"{key}_error_pct"]) for r in rows
                      if r.get(f"{key}_error_pct") is not None])
        if e.size:
            worst = max((r for r in rows if r.get(f"{key}_error_pct") is not None),
                        key=lambda r: abs(r[f"{key}_error_pct"]))
            out[key] = {"n": int(e.size), "mean_abs_pct": float(e.mean()),
                        "max_abs_pct": float(e.max()), "worst_case": worst["case"],
                        "within_2pct": int((e <= 2.0).sum())}
    t = [r["quasilinear_s"] for r in rows if r.get("quasilinear_s") is not None]
    if t:
        out["quasilinear_wall_s"] = {"mean": float(np.mean(t)), "max": float(np.max(t))}
    return out


def _small_kmh(r: dict[str, Any]) -> float | None:
    """The small-start bisection's critical speed of a row [km/h] (None when absent)."""
    small = (r.get("nonlinear") or {}).get("small_start") or {}
    return _kmh(small.get("speed_ms"))


def _f(x: float | None, fmt: str) -> str:
    return "—" if x is None else format(x, fmt)


def print_table(rows: list[dict[str, Any]]) -> None:
    print(f"{'#':>2} {'case':<38} {'lin':>6} {'QL':>6} {'kind':<5} {'A mm':>5} {'QL s':>5} "
          f"{'hyb':>6} {'ramp':>6} {'bis':>6} {'small':>6} {'ref':>6} {'e_lin':>6} {'e_QL':>6} "
          f"{'e_hyb':>6}")
    for r in rows:
        if "error" in r:
            print(f"{r['case']:>2} {r['label']:<38} ERROR {r['error']}")
            continue
        print(f"{r['case']:>2} {r['label']:<38} {_f(r.get('linear_kmh'), '6.1f')} "
              f"{_f(r.get('quasilinear_kmh'), '6.1f')} {(r.get('branch_kind') or '-')[:5]:<5} "
              f"{_f(r.get('fold_amplitude_mm'), '5.2f')} {_f(r.get('quasilinear_s'), '5.2f')} "
              f"{_f(r.get('hybrid_kmh'), '6.1f')} {_f(r.get('ramp_kmh'), '6.1f')} "
              f"{_f(r.get('bisection_kmh'), '6.1f')} {_f(_small_kmh(r), '6.1f')} "
              f"{_f(r.get('reference_kmh'), '6.1f')} {_f(r.get('linear_error_pct'), '+6.1f')} "
              f"{_f(r.get('quasilinear_error_pct'), '+6.2f')} "
              f"{_f(r.get('hybrid_error_pct'), '+6.2f')}", flush=True)


def markdown(rows: list[dict[str, Any]]) -> str:
    """The matrix as a Markdown table (docs/validation_real.md)."""
    def e(x: float | None) -> str:
        return "—" if x is None else f"{x:+.1f} %".replace("-", "−")

    out = ["| # | vehicle | wheel | rail | gauge | μ | contact | linear | pure QL (kind, A) | "
           "QL time | hybrid | ramp | bisection | small start | reference | linear err | QL err | "
           "hybrid err |",
           "|" + "---|" * 18]
    for r in rows:
        if "error" in r:
            out.append(f"| {r['case']} | {r['label']} | error: {r['error']} |")
            continue
        kind = (r.get("branch_kind") or "—")[:3] + "."
        amp = r.get("fold_amplitude_mm")
        ql = "—" if r.get("quasilinear_kmh") is None else (
            f"{r['quasilinear_kmh']:.1f} ({kind}, {amp:.2f} mm)")
        ref = _f(r.get("reference_kmh"), ".1f")
        errs = [e(r.get(f"{k}_error_pct")) for k in ("linear", "quasilinear", "hybrid")]
        if r.get("hunting_at_kmh") is not None:  # not bracketed: hunting down to this speed
            ref = f"< {r['hunting_at_kmh']:.1f}"
            errs = [e(r.get(f"{k}_error_pct")) if r.get(f"{k}_kmh") is None else
                    "> " + e(100.0 * (r[f"{k}_kmh"] / r["hunting_at_kmh"] - 1.0))
                    for k in ("linear", "quasilinear", "hybrid")]
        out.append(
            f"| {r['case']} | {r['vehicle']} | {r['wheel']} | {r['rail'].split()[-1]} | "
            f"{r['gauge_mm']:.0f} | {r['mu']:g} | {r['contact']} | "
            f"{_f(r.get('linear_kmh'), '.1f')} | {ql} | {_f(r.get('quasilinear_s'), '.2f')} s | "
            f"{_f(r.get('hybrid_kmh'), '.1f')} | {_f(r.get('ramp_kmh'), '.1f')} | "
            f"{_f(r.get('bisection_kmh'), '.1f')} | {_f(_small_kmh(r), '.1f')} | {ref} | "
            f"{' | '.join(errs)} |")
    return "\n".join(out)


def write_outputs(rows: list[dict[str, Any]], data: dict[str, Any], stem: str) -> None:
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{stem}.json").write_text(json.dumps(data, indent=2))
    cols = ["case", "label", "vehicle", "wheel", "rail", "gauge_mm", "mu", "contact",
            "linear_kmh", "quasilinear_kmh", "branch_kind", "fold_amplitude_mm",
            "quasilinear_s", "quasilinear_evaluations", "seed_rule_kmh", "hybrid_kmh",
            "ramp_kmh", "bisection_kmh", "small_start_kmh", "reference_kmh", "reference_search",
            "linear_error_pct", "quasilinear_error_pct", "hybrid_error_pct", "linear_s",
            "hybrid_s", "nonlinear_s", "error"]
    with open(RESULTS / f"{stem}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r | {"small_start_kmh": _small_kmh(r)})


def plot(rows: list[dict[str, Any]], path: Path = FIGURE) -> None:
    """Errors per case by method (bars), the ±2 % band shaded."""
    from railstab.plots.figure import subplots

    rows = [r for r in rows if "error" not in r]
    fig, ax = subplots(figsize=(10.0, 4.2))
    x = np.arange(len(rows))
    for k, (key, label) in enumerate((("linear", "linear"), ("quasilinear", "pure quasilinear"),
                                      ("hybrid", "hybrid (fold + short runs)"))):
        e = [r.get(f"{key}_error_pct") for r in rows]
        ax.bar(x + (k - 1) * 0.27, [np.nan if v is None else v for v in e], 0.27, label=label)
    ax.axhspan(-2.0, 2.0, color="0.85", zorder=0, label="±2 %")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xticks(x, [f"{r['case']}" for r in rows])
    ax.set_xlabel("case (docs/validation_real.md)")
    ax.set_ylabel("error vs nonlinear reference [%]")
    lim = max(5.0, min(40.0, max(abs(r.get("linear_error_pct") or 0.0) for r in rows) + 2.0))
    ax.set_ylim(-lim, lim)
    for xi, r in zip(x, rows, strict=True):
        if r.get("reference_kmh") is None:
            ax.text(xi, 0.5, "no bracketed\nreference", ha="center", va="bottom", fontsize=6,
                    rotation=90)
        e = r.get("linear_error_pct")
        if e is not None and abs(e) > lim:
            ax.text(xi - 0.27, np.sign(e) * lim * 0.97, f"{e:+.0f}", ha="center",
                    va="top" if e > 0 else "bottom", fontsize=6, color="w", rotation=90)
    ax.legend(fontsize=8, ncol=4, loc="lower left")
    ax.set_title("Real-geometry matrix: critical speed error by method")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> dict[str, Any]:
    from railstab.numerics.executors import process_pool, run_tasks, study_executor

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", help="comma-separated case numbers (default: all)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--executor", default="local", help="local | serial | dask://HOST:PORT")
    ap.add_argument("--no-nonlinear", action="store_true", help="linear, QL, hybrid only")
    ap.add_argument("--output", default="validation_real", help="stem in bench/results")
    ap.add_argument("--merge", action="store_true",
                    help="replace the --cases rows in the saved JSON/CSV (re-run a few cases)")
    ap.add_argument("--nonlinear-from", metavar="STEM",
                    help="take each case's nonlinear reference from a saved run (same case "
                         "and overrides) and recompute linear, QL and hybrid: the reference "
                         "does not depend on them (the QL estimate only centres its brackets)")
    ap.add_argument("--report", action="store_true",
                    help="print the Markdown table and redraw the figure from the saved JSON")
    args = ap.parse_args(argv)
    if args.report:
        data = json.loads((RESULTS / f"{args.output}.json").read_text())
        print(markdown(data["cases"]))
        print(json.dumps(data["summary"], indent=1))
        plot(data["cases"])
        return data
    if not WORN.is_file():
        sys.exit(f"worn profile not found: {WORN} (set RAILSTAB_WORN_PROFILE)")
    chosen = (list(range(1, len(CASES) + 1)) if not args.cases
              else [int(c) for c in args.cases.split(",")])
    saved: dict[int, Any] = {}
    if args.nonlinear_from:
        saved = {r["case"]: r for r in json.loads(
            (RESULTS / f"{args.nonlinear_from}.json").read_text())["cases"]
            if r.get("nonlinear") is not None and r["overrides"] == overrides(
                CASES[r["case"] - 1])}
    tasks = [(i, CASES[i - 1], str(WORN), saved.get(i, not args.no_nonlinear))
             for i in chosen]
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    _warm()
    if args.executor == "local":  # the workers inherit the compiled kernels
        pool = process_pool(args.workers, initializer=_warm)
        ctx = study_executor(pool)
    else:
        pool = None
        ctx = study_executor(args.executor, args.workers)
    with ctx as ex:
        def done(task, row):
            rows.append(row)
            print(f"case {row['case']:2d} done ({row.get('nonlinear_s', 0.0):.0f} s nonlinear)"
                  f"{' ERROR ' + row['error'] if 'error' in row else ''}", flush=True)

        run_tasks(ex, run_case, tasks, done)
    if pool is not None:
        pool.shutdown()
    if args.merge:
        old = json.loads((RESULTS / f"{args.output}.json").read_text())["cases"]
        new = {r["case"] for r in rows}
        rows += [r for r in old if r["case"] not in new]
    rows.sort(key=lambda r: r["case"])
    print_table(rows)
    s = summary(rows)
    for key, v in s.items():
        print(key, json.dumps(v))
    data = {"cases": rows, "summary": s, "wall_s": time.perf_counter() - t0,
            "start_m": START_M, "tol_ms": NL_TOL, "workers": args.workers,
            "executor": args.executor, "load_average": os.getloadavg()}
    write_outputs(rows, data, args.output)
    if not args.no_nonlinear and (args.merge or not args.cases):
        plot(rows)
    return data


if __name__ == "__main__":
    main()
