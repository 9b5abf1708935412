"""dtu_cooperrider: railstab's three methods on DYTSI's Cooperrider car, against the peer.

1. Linear critical speed and frequency (Taylor face at y = 0 on DYTSI's RSGEO table) and its
   sensitivity to what the lateral model leaves out (docs/validation.md).
2. Nonlinear critical speed: ramp down from a large cycle at 120 m/s, and bisection on runs
   started in the hunting mode's shape (tolerance 0.25 m/s).
3. The nonlinear branch from 120 m/s down to the fold by continuation in time (20 s per
   speed, each run started from the last state): the peak lateral displacement of each
   wheelset over the last 6 s and the frequency of the leading wheelset.
4. The quasilinear critical speed (automatic: the fold of the branch) and the branch A(V)
   (public API of ``railstab.analysis.quasilinear``).

Needs DYTSI's RSGEO table (LGPL-3.0, not shipped with railstab): ``--table PATH`` or the
environment variable ``RAILSTAB_REFERENCE`` (the shared reference folder, ``dytsi/RSGEO_1o40.dat``
in it). Writes ``bench/results/dtu_cooperrider.json`` and
``docs/figures/validation_dtu_cooperrider.png``. About 15 min on two free cores.

``--plot-only JSON`` redraws the figure from a results file. Without the table the script says
so and exits 0 (``make bench`` runs every bench).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from railstab.analysis.linear import critical_speed
from railstab.analysis.nonlinear import bisection, ramp, simulate
from railstab.analysis.quasilinear import quasilinear_branch, quasilinear_critical_speed
from railstab.vehicle.load import load

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
RESULTS = ROOT / "bench" / "results"
#: DYTSI's run of its straight-track case (issue 15): Hopf point [m/s], frequency [Hz]
DYTSI_HOPF_MS, DYTSI_HOPF_HZ = 107.4, 4.7
#: the quasilinear branch: 0.25 mm steps on the tread, 0.1 mm through flange contact
AMPLITUDES = np.concatenate([np.arange(0.1e-3, 7.0e-3, 0.25e-3),
                             np.arange(7.0e-3, 9.51e-3, 0.1e-3)])
#: what the lateral model leaves out, as parameter changes of the same size (see the docs)
SENSITIVITIES = {
    "physical G = E/(2(1+nu)) = 8.27e10 Pa": ["contact.shear_modulus=8.268e10"],
    "N = Q / cos(gamma) instead of the table's N(y)": ["contact.table_normal_load=false"],
    "spin moment applied (railstab's default)": ["contact.spin_moment=true"],
    "lateral creepage / cos(gamma) (railstab's default)": ["contact.lateral_creepage=secant"],
    "gravity on the body roll (proxy: k5 x 0.781)": [
        "springs.secondary_vertical_*.stiffness.z=260307.3"],
    "derivative half-width 0.025 mm (default 0.1 mm)": ["contact.derivative_half_width=2.5e-5"],
}


def table_path(arg: str | None) -> Path:
    """DYTSI's RSGEO table: ``arg``, or ``dytsi/RSGEO_1o40.dat`` in ``RAILSTAB_REFERENCE`` (the
    shared reference folder beside the project by default)."""
    if arg:
        return Path(arg)
    ref = os.environ.get("RAILSTAB_REFERENCE") or str(ROOT.parent / "shared" / "reference")
    return Path(ref) / "dytsi" / "RSGEO_1o40.dat"


def nonlinear_branch(model, speeds: np.ndarray, duration: float = 20.0) -> list[dict[str, Any]]:
    """Continuation in time down ``speeds`` (descending) from a mode-shaped 5 mm start."""
    rows: list[dict[str, Any]] = []
    x0 = None
    iy = [w.i_y for w in model.wheelsets]
    for v in speeds:
        run = simulate(model, float(v), duration=duration, x0=x0)
        t, x = run.t, run.x
        last = t >= t[-1] - 6.0
        y = x[last, iy[0]]
        up = np.flatnonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))
        freq = ((up.size - 1) / (t[last][up[-1]] - t[last][up[0]]) if up.size > 2 else None)
        rows.append({"speed_ms": float(v), "hunting": bool(run.hunting),
                     "amplitudes_m": [float(np.max(np.abs(x[last, i]))) for i in iy],
                     "frequency_hz": freq})
        print(f"  {v:6.1f} m/s hunting={run.hunting} "
              f"{[round(a * 1e3, 2) for a in rows[-1]['amplitudes_m']]} mm", flush=True)
        if not run.hunting:
            break
        x0 = run.x[-1]
    return rows


def compute(table: Path) -> dict[str, Any]:
    sets = [f"contact.table_file={table}"]
    model = load("dtu_cooperrider", sets)
    out: dict[str, Any] = {"table": str(table)}
    t0 = time.perf_counter()
    lin = critical_speed(model, v_min=30.0, v_max=250.0)
    out["linear"] = {"critical_speed_ms": lin.critical_speed_ms,
                     "frequency_hz": lin.frequency_hz}
    out["sensitivity"] = {}
    for name, extra in SENSITIVITIES.items():
        r = critical_speed(load("dtu_cooperrider", sets + extra), v_min=30.0, v_max=250.0)
        out["sensitivity"][name] = {"critical_speed_ms": r.critical_speed_ms,
                                    "frequency_hz": r.frequency_hz}
    print("linear", out["linear"], f"{time.perf_counter() - t0:.0f} s", flush=True)
    r = ramp(model, v_start=120.0, tol=0.25)
    b = bisection(model, tol=0.25)
    out["nonlinear"] = {"ramp_ms": r.critical_speed_ms, "bisection_ms": b.critical_speed_ms,
                        "bisection_frequency_hz": b.frequency_hz}
    print("nonlinear", out["nonlinear"], flush=True)
    speeds = np.concatenate([np.arange(120.0, 75.0, -5.0), np.arange(74.0, 40.0, -1.0)])
    out["nonlinear_branch"] = nonlinear_branch(model, speeds)
    auto = quasilinear_critical_speed(model)  # automatic: the fold of the branch
    qb = quasilinear_branch(model, AMPLITUDES)
    out["quasilinear"] = {
        "critical_speed_ms": auto.critical_speed_ms, "frequency_hz": auto.frequency_hz,
        "message": auto.message,
        "fold_ms": qb.fold_speed_ms,
        "branch": [{"amplitude_m": float(a), "speed_ms": res.critical_speed_ms,
                    "frequency_hz": res.frequency_hz, "converged": res.converged}
                   for a, res in zip(AMPLITUDES, qb.results, strict=True)],
    }
    print("quasilinear fold", qb.fold_speed_ms, flush=True)
    out["wall_s"] = time.perf_counter() - t0
    return out


def plot(res: dict[str, Any], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    nb = [p for p in res["nonlinear_branch"] if p["hunting"]]
    v = np.array([p["speed_ms"] for p in nb])
    amps = np.array([p["amplitudes_m"] for p in nb]) * 1e3
    for k, marker in enumerate("os^v"):
        ax.plot(v, amps[:, k], marker=marker, ms=3.5, lw=1.0,
                label=f"nonlinear, ws{k + 1} (continuation in time)")
    f_hunt = float(np.median([p["frequency_hz"] for p in nb if p["frequency_hz"]]))
    ql = [p for p in res["quasilinear"]["branch"] if p["speed_ms"] is not None]
    same = [p for p in ql if abs(p["frequency_hz"] / f_hunt - 1.0) < 0.3]
    other = [p for p in ql if abs(p["frequency_hz"] / f_hunt - 1.0) >= 0.3]
    ax.plot([p["speed_ms"] for p in same], [p["amplitude_m"] * 1e3 for p in same], "k.-",
            lw=1.8, label="quasilinear branch A(V), hunting mode")
    if other:
        ax.plot([p["speed_ms"] for p in other], [p["amplitude_m"] * 1e3 for p in other], "x",
                color="0.45", ms=4, label="quasilinear, another mode (≈ 10 Hz)")
    ax.plot([DYTSI_HOPF_MS], [0.0], "r*", ms=14, clip_on=False,
            label=f"DYTSI Hopf point {DYTSI_HOPF_MS} m/s ({DYTSI_HOPF_HZ} Hz)")
    lin = res["linear"]["critical_speed_ms"]
    ax.plot([lin], [0.0], "bD", ms=7, clip_on=False,
            label=f"railstab linear {lin:.1f} m/s")
    ax.axvline(res["nonlinear"]["bisection_ms"], color="0.5", ls=":", lw=1.0)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("wheelset lateral amplitude [mm]")
    ax.set_title("DTU Cooperrider car (DYTSI's model and RSGEO table): railstab's branches")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="center right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", help="DYTSI's RSGEO.dat")
    parser.add_argument("--plot-only", help="redraw the figure from this results JSON")
    args = parser.parse_args()
    if args.plot_only:
        res = json.loads(Path(args.plot_only).read_text())
    else:
        table = table_path(args.table)
        if not table.is_file():  # third-party data, not shipped: skip as the tests do
            print(f"skipped: DYTSI's RSGEO table not found at {table} (--table PATH)")
            return
        res = compute(table)
        RESULTS.mkdir(parents=True, exist_ok=True)
        (RESULTS / "dtu_cooperrider.json").write_text(json.dumps(res, indent=1))
    print(plot(res, FIGURES / "validation_dtu_cooperrider.png"))


if __name__ == "__main__":
    main()
