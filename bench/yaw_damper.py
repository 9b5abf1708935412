"""coach_yd: yaw dampers with blow-off and series stiffness in the three methods.

1. The critical speed of ``coach_yd`` by the linear method (Taylor, augmented Maxwell states),
   the nonlinear one (bisection of time integrations, tolerance 0.25 m/s, mode-shaped 5 mm
   start) and the quasilinear one (fold of the branch over 0.02 ... 8 mm; and the fold refined
   by short runs started on the predicted cycles), with the yaw dampers' peak force against
   the blow-off force in the quasilinear coefficients and in the nonlinear run; ``coach``
   (no yaw dampers) for reference.
2. The large-amplitude part of the branch, where the blow-off acts: the quasilinear folds of
   the small cycles (loss of stability, a jump onto flange hunting) and of the flange-bounded
   cycles, against the nonlinear stable branches (continuation in time up and down) and the
   nonlinear folds (continuation-bisection started on the cycle).
3. Critical speed vs the dampers' series stiffness (1 ... 20 MN/m) and vs the blow-off force
   (2 ... 15 kN) by the quasilinear method, a few nonlinear points overlaid (the question of
   Alonso, Giménez & Gómez, Veh. Syst. Dyn. 49, 2011).
4. Loops of the elements (exact cycle vs first harmonic).

Writes ``bench/results/yaw_damper.json`` and ``docs/figures/suspension_*.png``. About 100 s
on two cores.

``refine_fold`` and the continuation runs start on the predicted cycle with its damper states
(``railstab.analysis.quasilinear.cycle_state``: z from the dampers' first harmonic).
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

import railstab
from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear import simulate
from railstab.analysis.nonlinear.diagram import bifurcation
from railstab.analysis.nonlinear.runs import RunOptions, default_executor, default_perturbation
from railstab.analysis.nonlinear.search import bisection
from railstab.analysis.quasilinear import cycle_state, quasilinear_branch, refine_fold
from railstab.numerics.roots import bisect_bracket
from railstab.plots.figure import save_figure
from railstab.plots.suspension import (
    plot_branches,
    plot_damper_forces,
    plot_element_loops,
    plot_parameter_study,
)
from railstab.units import KMH
from railstab.validation.element_loop import element_loop
from railstab.vehicle.builtin import YAW_DAMPER
from railstab.vehicle.load import read_parameters

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
#: the quasilinear branch: fine near the Hopf point, 0.25 mm steps through flange contact
AMPLITUDES = np.r_[[0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5],
                   np.arange(2.0, 8.001, 0.25)] * 1e-3
#: the part needed for the fold near the Hopf point only
SMALL_AMPLITUDES = AMPLITUDES[AMPLITUDES <= 1.0e-3]
NL_TOL = 0.25
RUN = RunOptions()  # 30 s runs, last 15 s classified over 20 cycles (the searches' default)


def load(ks: float | None = None, fb: float | None = None, base: str = "coach_yd"):
    """coach_yd with the four yaw dampers' series stiffness [N/m] and blow-off force [N]."""
    sets = []
    for frame in ("frame1", "frame2"):
        if ks is not None:
            sets.append(f"dampers.yaw_damper_{frame}.series_stiffness={float(ks)!r}")
        if fb is not None:
            sets.append(f"dampers.yaw_damper_{frame}.blowoff_force={float(fb)!r}")
    return railstab.load(base, sets)


# ------------------------------------------------------------------ helpers
def converged_index(branch, amplitude: float) -> int:
    """Index of the largest branch amplitude <= ``amplitude`` [m] with a converged point and a
    speed (on the elastic table the branch is lost beyond the flange contact, 6.25 mm)."""
    ok = np.flatnonzero(branch.converged & np.isfinite(branch.speeds)
                        & (branch.amplitudes <= amplitude + 1e-12))
    return int(ok[-1])


def damper_forces(model, x: np.ndarray) -> np.ndarray:
    """Forces [N] of the Maxwell dampers over a run's states, (n_dampers, n_t)."""
    return np.array([model.element_forces(d, x, 1.0)[:, 0]
                     for d in model.elements_of("maxwell")])


def damper_entries(point) -> dict[str, Any]:
    """Peak force and blow-off status of the yaw dampers in a quasilinear point."""
    out = {}
    for name, entry in point.coefficients.items():
        if "peak_force" in entry:
            out[name] = {"amplitude_m": entry["amplitude_m"], "peak_force_n": entry["peak_force"],
                         "blowoff_active": entry["blowoff_active"]}
    return out


def _vertex(a: np.ndarray, v: np.ndarray, i: int) -> tuple[float, float]:
    """Extremum (A, V) of the parabola through the branch points i-1, i, i+1."""
    if i <= 0 or i >= a.size - 1 or not np.all(np.isfinite(v[i - 1:i + 2])):
        return float(a[i]), float(v[i])
    c = np.polyfit(a[i - 1:i + 2], v[i - 1:i + 2], 2)
    if c[0] == 0.0:
        return float(a[i]), float(v[i])
    av = -c[1] / (2 * c[0])
    if not a[i - 1] <= av <= a[i + 1]:
        return float(a[i]), float(v[i])
    return float(av), float(np.polyval(c, av))


def branch_folds(branch) -> dict[str, Any]:
    """Fold (lowest speed), the top of the first stable part (the small cycles' fold) and the
    lowest point after it (the flange-bounded cycles' fold) of a quasilinear branch.

    The lowest point, not the next local minimum: at low blow-off forces the falling part of
    the branch can wiggle by a few cm/s well before the flange (2 kN on the elastic coach:
    a 0.06 m/s dip at 2.5 mm, the flange-bounded fold at 5.75 mm)."""
    a, v = branch.amplitudes, branch.speeds
    i0 = branch.fold_index
    out: dict[str, Any] = {"fold_ms": branch.fold_speed_ms,
                           "fold_amplitude_m": branch.fold_amplitude_m,
                           "upper_fold_ms": None, "upper_fold_amplitude_m": None,
                           "flange_fold_ms": None, "flange_fold_amplitude_m": None}
    if i0 is None:
        return out
    i = i0
    while i + 1 < a.size and np.isfinite(v[i + 1]) and v[i + 1] >= v[i]:
        i += 1
    if i + 1 >= a.size or not np.isfinite(v[i + 1]):
        return out
    out["upper_fold_amplitude_m"], out["upper_fold_ms"] = _vertex(a, v, i)
    end = i + 1  # the branch after the upper fold, up to where it is lost (non-finite)
    while end < a.size and np.isfinite(v[end]):
        end += 1
    j = i + 1 + int(np.argmin(v[i + 1:end]))
    if j + 1 < end:  # a minimum with a rising side: the flange-bounded fold
        out["flange_fold_amplitude_m"], out["flange_fold_ms"] = _vertex(a, v, j)
    return out


def blowoff_mask(branch) -> list[bool]:
    """Per branch point: is the blow-off active in the first yaw damper's cycle?"""
    mask = []
    for r in branch.results:
        entry = {} if r.point is None else r.point.coefficients.get("yaw_damper_frame1", {})
        mask.append(bool(entry.get("blowoff_active", False)))
    return mask


def max_amplitude(sim) -> float:
    """Largest wheelset lateral amplitude [m] (half peak-to-peak) over the analysis window.

    Not ``sim.classification.amplitude``: that is the governing wheelset's, and a wheelset
    whose small motion still drifts governs as "diverging" (on the flange-bounded cycle the
    leading bogie hunts at 6 mm, the trailing one at 1-2 mm)."""
    y = sim.wheelset_lateral()[sim.analysis_start():]
    return float((0.5 * (y.max(axis=0) - y.min(axis=0))).max())


def continuation_fold(model, v_on: float, x_on: np.ndarray, v_off: float, on_branch,
                      tol: float = NL_TOL) -> dict[str, Any]:
    """Nonlinear fold of a stable branch by continuation-bisection: ``x_on`` is a state on the
    branch at ``v_on``; every run starts from the last state found on the branch (the one
    nearest the fold) and lasts RUN.duration; ``on_branch(sim)`` says whether it stayed."""
    runs = []

    def run(v: float, x0: np.ndarray):
        sim = simulate(model, v, RUN.duration, x0=x0, **RUN.simulate_kwargs())
        ok = bool(on_branch(sim))
        forces = damper_forces(model, sim.x[sim.analysis_start():])
        runs.append({"speed_ms": v, "on_branch": ok, "kind": sim.classification.kind,
                     "amplitude_m": max_amplitude(sim),
                     "peak_damper_force_n": float(np.abs(forces).max())})
        return ok, sim

    ok, sim = run(v_on, x_on)
    if not ok:
        return {"fold_ms": None, "message": f"not on the branch at {v_on:.4g} m/s", "runs": runs}
    x_on, best = sim.final_state, runs[-1]
    ok, _ = run(v_off, x_on)
    if ok:
        return {"fold_ms": None, "message": f"still on the branch at {v_off:.4g} m/s",
                "runs": runs}
    state = {"x_on": x_on, "best": best}

    def on(speeds: list[float]) -> list[bool]:
        flags = []
        for v in speeds:
            ok, sim = run(v, state["x_on"])
            if ok:  # the next run starts from the state nearest the fold
                state["x_on"], state["best"] = sim.final_state, runs[-1]
            flags.append(ok)
        return flags

    bracket = bisect_bracket(on, v_off, v_on, lambda lo, hi: hi - lo <= 2 * tol)
    v_on, v_off, best = bracket.true_end, bracket.false_end, state["best"]
    return {"fold_ms": 0.5 * (v_on + v_off), "tolerance_ms": 0.5 * abs(v_on - v_off),
            "bracket_ms": sorted([v_on, v_off]), "cycle_on_branch": best, "runs": runs}


def nl_flange_fold(model, branch, folds, threshold: float) -> dict[str, Any]:
    """Lowest speed of the nonlinear flange-bounded cycle: from the quasilinear cycle at 7.5 mm
    (or the largest converged one below) at 1.06 x the quasilinear flange fold, continued
    down."""
    k = converged_index(branch, 7.5e-3)
    point = branch.results[k].point
    v_q = folds["flange_fold_ms"]
    x0 = cycle_state(model, point, float(branch.amplitudes[k]))
    return continuation_fold(model, 1.06 * v_q, x0, 0.92 * v_q,
                             lambda s: max_amplitude(s) > threshold)


def nl_upper_fold(model, branch, folds, threshold: float) -> dict[str, Any]:
    """Highest speed of the nonlinear small (blow-off) cycle: from the quasilinear cycle at
    0.95 x the quasilinear upper fold, continued up."""
    v_q = folds["upper_fold_ms"]
    v0 = 0.95 * v_q
    a0 = branch.stable_amplitude_at(v0)
    i0 = branch.fold_index
    a, v = branch.amplitudes[i0:], branch.speeds[i0:]
    rising = np.flatnonzero(np.diff(v) < 0)
    top = rising[0] + 1 if rising.size else a.size
    a0 = float(np.interp(v0, v[:top], a[:top]))  # the stable small cycles only
    k = int(np.argmin(np.abs(branch.amplitudes - a0)))
    x0 = cycle_state(model, branch.results[k].point, a0)
    return continuation_fold(model, v0, x0, 1.06 * v_q,
                             lambda s: max_amplitude(s) < threshold)


def three_methods(model, executor) -> dict[str, Any]:
    lin = critical_speed(model)
    t0 = time.perf_counter()
    nl = bisection(model, tol=NL_TOL, executor=executor)
    t_nl = time.perf_counter() - t0
    t0 = time.perf_counter()
    branch = quasilinear_branch(model, AMPLITUDES)
    t_ql = time.perf_counter() - t0
    folds = branch_folds(branch)
    t0 = time.perf_counter()
    refined = refine_fold(model, branch)
    t_ref = time.perf_counter() - t0
    fold_point = branch.results[branch.fold_index].point
    out = {
        "model": model.name,
        "linear_ms": lin.critical_speed_ms, "linear_frequency_hz": lin.frequency_hz,
        "nonlinear_ms": nl.critical_speed_ms, "nonlinear_tolerance_ms": nl.tolerance_ms,
        "nonlinear_bracket_ms": list(nl.bracket_ms) if nl.bracket_ms else None,
        "nonlinear_frequency_hz": nl.frequency_hz, "nonlinear_runs": len(nl.runs),
        "nonlinear_wall_s": t_nl,
        "quasilinear_fold_ms": folds["fold_ms"], "quasilinear_fold_amplitude_m":
            folds["fold_amplitude_m"],
        "quasilinear_fold_frequency_hz": fold_point.mode.frequency_hz,
        "quasilinear_branch_wall_s": t_ql, "quasilinear_branch_points": int(AMPLITUDES.size),
        "quasilinear_converged": bool(branch.converged.all()),
        "refined_ms": refined.critical_speed_ms, "refined_tolerance_ms": refined.tolerance_ms,
        "refined_message": refined.message, "refined_runs": len(refined.runs),
        "refined_wall_s": t_ref,
        "quasilinear_vs_nonlinear_pct": None if not nl.critical_speed_ms else
            100 * (folds["fold_ms"] / nl.critical_speed_ms - 1),
        "refined_vs_nonlinear_pct": None if not (nl.critical_speed_ms and
                                                  refined.critical_speed_ms) else
            100 * (refined.critical_speed_ms / nl.critical_speed_ms - 1),
        "folds": folds,
        "dampers_at_fold": damper_entries(fold_point),
    }
    return out, branch, nl


def main() -> dict[str, Any]:
    t_start = time.perf_counter()
    executor = default_executor()
    data: dict[str, Any] = {"yaw_damper": dict(YAW_DAMPER), "nonlinear_tolerance_ms": NL_TOL,
                            "run": RUN.to_dict(), "amplitudes_m": AMPLITUDES.tolist()}
    # ---------------------------------------------------------------- 1. three methods
    yd = railstab.load("coach_yd")
    coach = railstab.load("coach")
    res_yd, branch_yd, nl_yd = three_methods(yd, executor)
    res_c, branch_c, _ = three_methods(coach, executor)
    data["coach_yd"], data["coach"] = res_yd, res_c
    # the nonlinear run at the lowest hunting speed of the bisection: damper forces there
    v_hunt = nl_yd.bracket_ms[1]
    sim_c = simulate(yd, v_hunt, RUN.duration, default_perturbation(yd), **RUN.simulate_kwargs())
    f_c = damper_forces(yd, sim_c.x)
    start = sim_c.analysis_start()
    res_yd["nonlinear_run_at_critical"] = {
        "speed_ms": v_hunt, "classification": sim_c.classification.to_dict(),
        "peak_damper_force_n": float(np.abs(f_c[:, start:]).max()),
        "peak_damper_force_start_n": float(np.abs(f_c).max()),
        "blowoff_active": bool(np.abs(f_c[:, start:]).max() > YAW_DAMPER["blowoff_force"])}
    # ---------------------------------------------------------------- 2. large cycles
    folds = res_yd["folds"]
    threshold = 0.5 * (folds["upper_fold_amplitude_m"] + folds["flange_fold_amplitude_m"])
    t0 = time.perf_counter()
    diagram = bifurcation(yd, np.arange(60.0, 121.0, 2.0),
                          options=RunOptions(duration=20.0, en14363=False),
                          executor=executor)
    t_bif = time.perf_counter() - t0
    t0 = time.perf_counter()
    nl_flange = nl_flange_fold(yd, branch_yd, folds, threshold)
    nl_upper = nl_upper_fold(yd, branch_yd, folds, threshold)
    t_folds = time.perf_counter() - t0
    data["large_cycles"] = {
        "threshold_amplitude_m": threshold,
        "quasilinear_upper_fold_ms": folds["upper_fold_ms"],
        "quasilinear_flange_fold_ms": folds["flange_fold_ms"],
        "nonlinear_upper_fold": nl_upper, "nonlinear_flange_fold": nl_flange,
        "bifurcation_points": [{k: p.get(k) for k in ("direction", "speed_ms", "kind",
                                                      "amplitude_m", "frequency_hz")}
                               for p in diagram.points],
        "bifurcation_wall_s": t_bif, "folds_wall_s": t_folds,
        "blowoff_on_branch": [{"amplitude_m": float(a), "speed_ms": None if not np.isfinite(v)
                               else float(v), "blowoff_active": b}
                              for a, v, b in zip(branch_yd.amplitudes, branch_yd.speeds,
                                                 blowoff_mask(branch_yd), strict=True)],
    }
    for name, fold in (("upper", nl_upper), ("flange", nl_flange)):
        q = folds[f"{name}_fold_ms"]
        if fold.get("fold_ms") and q:
            data["large_cycles"][f"{name}_quasilinear_vs_nonlinear_pct"] = \
                100 * (q / fold["fold_ms"] - 1)
    # a run on the flange-bounded cycle: damper forces there
    v_big = 0.5 * (folds["upper_fold_ms"] + folds["flange_fold_ms"]) + 2.0
    k = converged_index(branch_yd, 7.0e-3)
    sim_b = simulate(yd, v_big, RUN.duration,
                     x0=cycle_state(yd, branch_yd.results[k].point,
                                    float(branch_yd.amplitudes[k])),
                     **RUN.simulate_kwargs())
    f_b = damper_forces(yd, sim_b.x)
    data["large_cycles"]["flange_cycle_run"] = {
        "speed_ms": v_big, "classification": sim_b.classification.to_dict(),
        "peak_damper_force_n": float(np.abs(f_b[:, sim_b.analysis_start():]).max())}
    # ---------------------------------------------------------------- 3. sweeps
    t0 = time.perf_counter()
    ks_values = np.array([1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 15.0, 20.0]) * 1e6
    ks_rows = []
    for ks in ks_values:
        m = load(ks=ks)
        br = quasilinear_branch(m, SMALL_AMPLITUDES)
        ks_rows.append({"series_stiffness_n_per_m": float(ks),
                        "linear_ms": critical_speed(m).critical_speed_ms,
                        "quasilinear_fold_ms": br.fold_speed_ms,
                        "quasilinear_fold_amplitude_m": br.fold_amplitude_m})
    t_ks_ql = time.perf_counter() - t0
    t0 = time.perf_counter()
    for row in ks_rows:
        if row["series_stiffness_n_per_m"] in (1e6, 2e7):
            nl = bisection(load(ks=row["series_stiffness_n_per_m"]), tol=NL_TOL,
                           executor=executor)
            row["nonlinear_ms"] = nl.critical_speed_ms
            row["nonlinear_tolerance_ms"] = nl.tolerance_ms
        elif row["series_stiffness_n_per_m"] == YAW_DAMPER["series_stiffness"]:
            row["nonlinear_ms"] = res_yd["nonlinear_ms"]
            row["nonlinear_tolerance_ms"] = res_yd["nonlinear_tolerance_ms"]
    t_ks_nl = time.perf_counter() - t0
    t0 = time.perf_counter()
    fb_values = np.array([2.0, 2.5, 3.0, 4.0, 5.0, 7.5, 10.0, 15.0]) * 1e3
    fb_rows = []
    fb_branches = {}
    for fb in fb_values:
        m = load(fb=fb)
        br = quasilinear_branch(m, AMPLITUDES)
        fo = branch_folds(br)
        fb_branches[float(fb)] = br
        fb_rows.append({"blowoff_force_n": float(fb), "linear_ms": critical_speed(m)
                        .critical_speed_ms, **{f"quasilinear_{k}": v for k, v in fo.items()},
                        "blowoff_at_fold": damper_entries(
                            br.results[br.fold_index].point)["yaw_damper_frame1"]
                        ["blowoff_active"]})
    t_fb_ql = time.perf_counter() - t0
    t0 = time.perf_counter()
    for row in fb_rows:
        fb = row["blowoff_force_n"]
        if fb not in (2e3, 2.5e3, 5e3):
            continue
        m = load(fb=fb)
        br = fb_branches[fb]
        fo = branch_folds(br)
        if fb in (2e3, 5e3):
            nl = bisection(m, tol=NL_TOL, executor=executor)
            row["nonlinear_ms"] = nl.critical_speed_ms
            row["nonlinear_tolerance_ms"] = nl.tolerance_ms
        # the hysteresis is clear (small cycles below 4 mm, flange-bounded ones above 5.5 mm)
        # only for the low blow-off forces; at 4-5 kN both folds lie at the flange
        if fb < 3e3 and fo["flange_fold_ms"]:
            thr = 0.5 * (fo["upper_fold_amplitude_m"] + fo["flange_fold_amplitude_m"])
            row["nonlinear_flange_fold"] = nl_flange_fold(m, br, fo, thr)
            row["nonlinear_upper_fold"] = nl_upper_fold(m, br, fo, thr)
    fb3 = next(r for r in fb_rows if r["blowoff_force_n"] == YAW_DAMPER["blowoff_force"])
    fb3["nonlinear_ms"] = res_yd["nonlinear_ms"]
    fb3["nonlinear_tolerance_ms"] = res_yd["nonlinear_tolerance_ms"]
    fb3["nonlinear_flange_fold"] = nl_flange
    fb3["nonlinear_upper_fold"] = nl_upper
    t_fb_nl = time.perf_counter() - t0
    data["series_stiffness_sweep"] = ks_rows
    data["blowoff_sweep"] = fb_rows
    # ---------------------------------------------------------------- 4. loops
    f_hunt = res_yd["quasilinear_fold_frequency_hz"]
    f_big = float(branch_yd.results[k].point.mode.frequency_hz)
    fr_model = _friction_example()
    loops = [element_loop(yd, "yaw_damper_frame1", 0.2e-3, f_hunt),
             element_loop(yd, "yaw_damper_frame1", 1.5e-3, f_big),
             element_loop(yd, "yaw_damper_frame1", 3.0e-3, f_big),
             element_loop(load(ks=1e6), "yaw_damper_frame1", 3.0e-3, f_big),
             element_loop(yd, "bump_stop_frame1", 0.05, 1.0),
             element_loop(fr_model, "primary_friction_ws1", 2.0e-3, f_hunt)]
    data["loops"] = [lp.to_dict(samples=False) for lp in loops]
    # ---------------------------------------------------------------- figures
    FIGURES.mkdir(parents=True, exist_ok=True)
    save_figure(plot_element_loops(loops, title="Nonlinear elements over one cycle: exact vs "
                                                "first harmonic (panel 4: series stiffness "
                                                "1 MN/m)"), FIGURES / "suspension_loops.png")
    nl_up = [p for p in diagram.points if p["kind"] == "limit_cycle" and p["direction"] == "up"]
    nl_dn = [p for p in diagram.points if p["kind"] == "limit_cycle"
             and p["direction"] == "down"]
    save_figure(plot_branches(
                  {f"F_b = {YAW_DAMPER['blowoff_force'] * 1e-3:g} kN": branch_yd},
                  nonlinear={"(speed raised)": ([p["speed_ms"] for p in nl_up],
                                                [p["amplitude_m"] for p in nl_up]),
                             "(speed lowered)": ([p["speed_ms"] for p in nl_dn],
                                                 [p["amplitude_m"] for p in nl_dn])},
                  blowoff={f"F_b = {YAW_DAMPER['blowoff_force'] * 1e-3:g} kN":
                           np.array(blowoff_mask(branch_yd))},
                  linear_speed_ms=res_yd["linear_ms"],
                  title="coach_yd: limit-cycle branches (quasilinear) and stable cycles "
                        "(time integration)"), FIGURES / "suspension_coach_yd_branch.png")
    names = [d.name for d in yd.elements_of("maxwell")]
    save_figure(plot_damper_forces(
        [(f"at the lowest hunting speed of the bisection, {v_hunt * KMH:.1f} km/h "
          f"(5 mm mode-shaped start)", sim_c.t, dict(zip(names, f_c, strict=True))),
         (f"on the flange-bounded cycle at {v_big * KMH:.1f} km/h", sim_b.t,
          dict(zip(names, f_b, strict=True)))],
        blowoff_force=YAW_DAMPER["blowoff_force"], title="coach_yd: yaw-damper forces"),
        FIGURES / "suspension_coach_yd_damper_force.png")
    ks_mn = ks_values * 1e-6
    save_figure(plot_parameter_study(
        ks_mn, {"quasilinear fold": [r["quasilinear_fold_ms"] for r in ks_rows],
                "linear (Taylor, Maxwell states)": [r["linear_ms"] for r in ks_rows]},
        xlabel="yaw-damper series stiffness k_s [MN/m]",
        points={"nonlinear (bisection)": ([r["series_stiffness_n_per_m"] * 1e-6
                                           for r in ks_rows if "nonlinear_ms" in r],
                                          [r["nonlinear_ms"] for r in ks_rows
                                           if "nonlinear_ms" in r])},
        reference={"coach without yaw dampers (nonlinear)": res_c["nonlinear_ms"]},
        marker_x=YAW_DAMPER["series_stiffness"] * 1e-6,
        title="coach_yd: critical speed vs yaw-damper series stiffness"),
        FIGURES / "suspension_series_stiffness.png")
    fb_kn = fb_values * 1e-3
    nan = float("nan")
    save_figure(plot_parameter_study(
        fb_kn, {"quasilinear fold (lowest cycle)": [r["quasilinear_fold_ms"] for r in fb_rows],
                "quasilinear: small cycles lost (jump)": [r["quasilinear_upper_fold_ms"] or nan
                                                          for r in fb_rows],
                "quasilinear: flange-bounded cycles' fold": [r["quasilinear_flange_fold_ms"]
                                                             or nan for r in fb_rows]},
        xlabel="yaw-damper blow-off force F_b [kN]",
        points={"nonlinear critical speed (bisection)":
                ([r["blowoff_force_n"] * 1e-3 for r in fb_rows if "nonlinear_ms" in r],
                 [r["nonlinear_ms"] for r in fb_rows if "nonlinear_ms" in r]),
                "nonlinear flange-bounded fold (continuation)":
                ([r["blowoff_force_n"] * 1e-3 for r in fb_rows
                  if (r.get("nonlinear_flange_fold") or {}).get("fold_ms")],
                 [r["nonlinear_flange_fold"]["fold_ms"] for r in fb_rows
                  if (r.get("nonlinear_flange_fold") or {}).get("fold_ms")]),
                "nonlinear: small cycles lost (continuation)":
                ([r["blowoff_force_n"] * 1e-3 for r in fb_rows
                  if (r.get("nonlinear_upper_fold") or {}).get("fold_ms")],
                 [r["nonlinear_upper_fold"]["fold_ms"] for r in fb_rows
                  if (r.get("nonlinear_upper_fold") or {}).get("fold_ms")])},
        reference={"coach without yaw dampers (nonlinear)": res_c["nonlinear_ms"]},
        marker_x=YAW_DAMPER["blowoff_force"] * 1e-3,
        title="coach_yd: critical speeds vs blow-off force (up to 8 mm)"),
        FIGURES / "suspension_blowoff.png")
    data["wall_s"] = {"total": time.perf_counter() - t_start, "bifurcation": t_bif,
                      "nonlinear_folds": t_folds, "series_stiffness_quasilinear": t_ks_ql,
                      "series_stiffness_nonlinear": t_ks_nl, "blowoff_quasilinear": t_fb_ql,
                      "blowoff_nonlinear": t_fb_nl}
    _print(data)
    out = ROOT / "bench" / "results" / "yaw_damper.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=2, default=_json))
    return data


def _friction_example():
    raw = read_parameters("coach")
    raw["dampers"] = [{"name": "primary_friction_ws1", "kind": "friction",
                       "between": ["frame1", "ws1"], "at": [10.78, 1.0, 0.46],
                       "direction": "y", "friction_force": 1.0e3,
                       "regularisation_velocity": 5.0e-3}]
    return railstab.load(raw)


def _json(obj):
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(type(obj).__name__)


def _v(x, spec=".2f"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else \
        format(x, spec)


def _print(data: dict[str, Any]) -> None:
    print("model     linear   nonlinear (±tol)   QL fold (A)          refined        "
          "QL/NL-1   ref/NL-1")
    for key in ("coach_yd", "coach"):
        r = data[key]
        print(f"{key:<9} {_v(r['linear_ms']):>6}   {_v(r['nonlinear_ms'])} ± "
              f"{_v(r['nonlinear_tolerance_ms'])}    {_v(r['quasilinear_fold_ms'])} "
              f"({_v(r['quasilinear_fold_amplitude_m'] * 1e3, '.2f')} mm)   "
              f"{_v(r['refined_ms'])} ± {_v(r['refined_tolerance_ms'])}   "
              f"{_v(r['quasilinear_vs_nonlinear_pct'], '+.2f')} %  "
              f"{_v(r['refined_vs_nonlinear_pct'], '+.2f')} %")
    r = data["coach_yd"]
    print("yaw dampers at the QL fold:", r["dampers_at_fold"]["yaw_damper_frame1"])
    print("NL run at the critical speed:", {k: v for k, v in r["nonlinear_run_at_critical"]
                                            .items() if k != "classification"})
    lc = data["large_cycles"]
    print(f"large cycles: QL upper fold {_v(lc['quasilinear_upper_fold_ms'])}, NL "
          f"{_v(lc['nonlinear_upper_fold'].get('fold_ms'))}; QL flange fold "
          f"{_v(lc['quasilinear_flange_fold_ms'])}, NL "
          f"{_v(lc['nonlinear_flange_fold'].get('fold_ms'))}; flange cycle run "
          f"{lc['flange_cycle_run']['speed_ms']:.1f} m/s: peak damper force "
          f"{lc['flange_cycle_run']['peak_damper_force_n']:.0f} N")
    print("k_s [MN/m]  linear  QL fold  NL")
    for row in data["series_stiffness_sweep"]:
        print(f"{row['series_stiffness_n_per_m'] * 1e-6:9.1f}  {_v(row['linear_ms'])}  "
              f"{_v(row['quasilinear_fold_ms'])}  {_v(row.get('nonlinear_ms'))}")
    print("F_b [kN]  QL fold  NL  QL upper  NL upper  QL flange  NL flange  blow-off at fold")
    for row in data["blowoff_sweep"]:
        fl = (row.get("nonlinear_flange_fold") or {}).get("fold_ms")
        up = (row.get("nonlinear_upper_fold") or {}).get("fold_ms")
        print(f"{row['blowoff_force_n'] * 1e-3:7.1f}  {_v(row['quasilinear_fold_ms'])}  "
              f"{_v(row.get('nonlinear_ms'))}  {_v(row['quasilinear_upper_fold_ms'])}  "
              f"{_v(up)}  {_v(row['quasilinear_flange_fold_ms'])}  {_v(fl)}  "
              f"{row['blowoff_at_fold']}")
    print("wall [s]:", {k: round(v, 1) for k, v in data["wall_s"].items()})


if __name__ == "__main__":
    main()
