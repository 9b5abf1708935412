"""DYTSI beside railstab on DYTSI's Cooperrider car: the nonlinear branch by DYTSI's protocol.

The protocol of the peer comparison (the same for both codes): a 30 s cycle at 120 m/s from a
5 mm lateral start of every wheelset, then a down-sweep from its final state, 10 s per speed
(120, 110, ..., 60 m/s, then 1 m/s steps); the amplitude of every wheelset (LL, LT, TL, TT:
leading/trailing bogie, leading/trailing wheelset) is half the peak-to-peak lateral
displacement over the last 2 s, the frequency that of LL (zero up-crossings over the last 2 s).
A wheelset hunts while its amplitude stays above the 0.1 mm hunting threshold.

railstab runs ``dtu_cooperrider`` (DYTSI's car, DYTSI's RSGEO table) with each wheelset spin
(``contact.wheelset_spin``): ``free`` (the default, the axle's moment balance at every
instant), ``dynamic`` (the spin perturbation a state, DYTSI's formulation) and ``fixed``
(Ω = V/r0, railstab before issue 19). DYTSI's own down-sweeps, as published and with its
gyroscopic wheelset moments corrected (``DYTSI_GYROFIX=1``), are read from ``DYTSI_RESULTS`` or
run when DYTSI is built (``DYTSI_BIN``, ``DYTSI_INPUT``, ``DYTSI_RUNNER``: see
:func:`dytsi_sweep`); without them its published numbers (:data:`DYTSI_PUBLISHED`) stand beside
railstab's.

Needs DYTSI's RSGEO table (LGPL-3.0, not shipped with railstab): ``--table PATH`` or
``RAILSTAB_REFERENCE``. Writes ``bench/results/dytsi_peer.json`` and
``docs/figures/validation_dytsi_branch.png``. A few minutes on two cores (railstab alone).

References
----------
Bigoni, D. (2011). *Curving dynamics in high speed trains*, MSc thesis, DTU (DYTSI).
Cooperrider, N. K. (1972). The hunting behavior of conventional railway trucks. *ASME J. Eng.
Ind.* 94, 752-762.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from dtu_cooperrider import table_path  # bench/dtu_cooperrider.py
from railstab.analysis.criterion import HUNTING_AMPLITUDE
from railstab.analysis.nonlinear import simulate
from railstab.vehicle.load import load

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"
FIGURES = ROOT / "docs" / "figures"
WHEELSETS = ("LL", "LT", "TL", "TT")
#: the down-sweep [m/s]
SPEEDS = (120.0, 110.0, 100.0, 90.0, 80.0, 70.0, 65.0, 60.0, *np.arange(59.0, 49.5, -1.0))
#: DYTSI on its straight-track case, as published with this protocol (rebuilt from its source,
#: commit 8c3d600 of daniele-bigoni/dytsi): speed [m/s] -> (LL, LT, TL, TT [mm], f [Hz]);
#: and with the rotor-correct gyroscopic moments (DYTSI_GYROFIX=1)
DYTSI_PUBLISHED = {120.0: (4.22, 4.09, 4.65, 4.62, 5.80), 100.0: (5.33, 4.98, 5.84, 5.56, 5.32),
                   80.0: (7.19, 6.43, 7.55, 6.98, 4.95), 60.0: (8.15, 7.55, 8.32, 7.73, 4.80)}
DYTSI_GYROFIX = {120.0: (4.07, 3.95, 4.70, 4.77, 5.78), 60.0: (8.14, 7.54, 8.45, 7.73, 4.77)}
#: end of hunting [m/s]: leading bogie, trailing bogie
DYTSI_END = {"published": (55.5, 53.0), "gyrofix": (58.5, 56.0)}


def cycle_measures(t: np.ndarray, y: np.ndarray, window: float = 2.0
                   ) -> tuple[list[float], float | None]:
    """Half peak-to-peak [m] of each column of ``y`` (n_t, k) over the last ``window`` [s] and
    the frequency [Hz] of column 0 from its zero up-crossings about the mean."""
    last = t >= t[-1] - window
    yy = y[last]
    amps = [0.5 * float(np.ptp(yy[:, k])) for k in range(yy.shape[1])]
    y0 = yy[:, 0] - yy[:, 0].mean()
    tt = t[last]
    up = np.flatnonzero((y0[:-1] < 0.0) & (y0[1:] >= 0.0))
    if up.size < 3:
        return amps, None
    # interpolated crossing instants
    cross = tt[up] - y0[up] * (tt[up + 1] - tt[up]) / (y0[up + 1] - y0[up])
    return amps, float((cross.size - 1) / (cross[-1] - cross[0]))


def railstab_sweep(table: Path, spin: str, extra: list[str] | None = None,
                   speeds: tuple[float, ...] = SPEEDS) -> dict[str, Any]:
    """railstab's down-sweep on the DTU car with one wheelset spin (see the module
    docstring)."""
    model = load("dtu_cooperrider", [f"contact.table_file={table}",
                                     f"contact.wheelset_spin={spin}", *(extra or [])])
    iy = [w.i_y for w in model.wheelsets]
    x0 = np.zeros(model.n_states)
    x0[iy] = 0.005
    if spin == "dynamic":
        from railstab.analysis.curving import relax_states

        x0 = relax_states(model, x0)
    t0 = time.perf_counter()
    rows = []
    dead = 0
    for k, v in enumerate(speeds):
        run = simulate(model, float(v), duration=30.0 if k == 0 else 10.0, x0=x0)
        amps, freq = cycle_measures(run.t, run.x[:, iy])
        hunting = [a > HUNTING_AMPLITUDE for a in amps]
        rows.append({"speed_ms": float(v), "amp_mm": dict(zip(WHEELSETS, [a * 1e3 for a in amps],
                                                              strict=True)),
                     "freq_hz": freq, "hunting": hunting, "status": run.status})
        print(f"  {spin:8s} {v:6.1f} m/s " + " ".join(f"{a * 1e3:5.2f}" for a in amps)
              + (f" @ {freq:.2f} Hz" if freq else ""), flush=True)
        x0 = run.x[-1]
        dead = dead + 1 if not any(hunting) else 0
        if dead >= 2:
            break
    return {"spin": spin, "extra": extra or [], "speeds": rows, "end_of_hunting": end_of(rows),
            "wall_s": time.perf_counter() - t0}


def end_of(rows: list[dict[str, Any]]) -> dict[str, float | None]:
    """The lowest speed at which the leading (LL, LT) and trailing (TL, TT) bogie still hunt."""
    out: dict[str, float | None] = {}
    for name, cols in (("leading_bogie_ms", (0, 1)), ("trailing_bogie_ms", (2, 3))):
        hunting = [r["speed_ms"] for r in rows if any(r["hunting"][c] for c in cols)]
        out[name] = min(hunting) if hunting else None
    return out


def dytsi_sweep(variant: str, env: dict[str, str]) -> dict[str, Any] | None:
    """DYTSI's own down-sweep (``variant`` ``published`` or ``gyrofix``): the JSON a previous
    run left in ``DYTSI_RESULTS`` (``straight_<variant>.json``), or a new run through
    ``DYTSI_RUNNER`` (a script taking ``--dytsi --input-dir --variant --env --cycle --start-set
    --speeds --seconds --workdir --json``, e.g. the project's runner described in
    docs/validation.md) when ``DYTSI_BIN`` and ``DYTSI_INPUT`` (DYTSI's ``input`` folder) are
    set; None when DYTSI is not there. A run takes about 25 min of CPU per variant."""
    saved = os.environ.get("DYTSI_RESULTS")
    if saved and (Path(saved) / f"straight_{variant}.json").is_file():
        return json.loads((Path(saved) / f"straight_{variant}.json").read_text())
    binary, runner = os.environ.get("DYTSI_BIN"), os.environ.get("DYTSI_RUNNER")
    inputs = os.environ.get("DYTSI_INPUT")
    if not (binary and runner and inputs and Path(binary).is_file()):
        return None
    out = RESULTS / f"dytsi_straight_{variant}.json"
    cmd = [sys.executable, runner, "--dytsi", binary, "--input-dir", inputs,
           "--variant", variant, "--cycle", "120:30", "--start-set",
           "LLWheelSetValues:Y=0.005", "--speeds", ",".join(f"{v:g}" for v in SPEEDS),
           "--seconds", "10", "--workdir", str(RESULTS / f"dytsi_{variant}"),
           "--json", str(out)]
    for k, v in env.items():
        cmd += ["--env", f"{k}={v}"]
    subprocess.run(cmd, check=True)
    return json.loads(out.read_text())


def dytsi_rows(res: dict[str, Any]) -> list[str]:
    """DYTSI's measured down-sweeps beside railstab's free spin (markdown), where they ran."""
    free = next((r for r in res["railstab"] if r["spin"] == "free"), None)
    lines = []
    for variant, run in res.get("dytsi", {}).items():
        if not run or free is None:
            continue
        lines.append(f"\nDYTSI {variant} (measured) vs railstab free, % per wheelset")
        ours = {r["speed_ms"]: r for r in free["speeds"]}
        for row in run["speeds"]:
            v = float(row["speed_ms"])
            if v not in ours or not any(ours[v]["hunting"]):
                continue
            diffs = [100.0 * (ours[v]["amp_mm"][w] / row["amp_mm"][w] - 1.0)
                     for w in WHEELSETS if row["amp_mm"].get(w)]
            lines.append(f"  {v:5.0f} m/s: " + " ".join(f"{d:+5.1f}" for d in diffs))
    return lines


def table_rows(res: dict[str, Any]) -> list[str]:
    """The comparison table (markdown): DYTSI as published and corrected beside railstab."""
    lines = ["| V [m/s] | DYTSI published | DYTSI gyro-corrected | "
             + " | ".join(f"railstab {r['spin']}" for r in res["railstab"]) + " |",
             "|---" * (3 + len(res["railstab"])) + "|"]
    for v in (120.0, 100.0, 80.0, 60.0):
        cells = []
        for ref in (DYTSI_PUBLISHED, DYTSI_GYROFIX):
            p = ref.get(v)
            cells.append("/".join(f"{a:.2f}" for a in p[:4]) + f" @ {p[4]:.2f}" if p else "")
        for r in res["railstab"]:
            row = next((x for x in r["speeds"] if x["speed_ms"] == v), None)
            if row is None or not any(row["hunting"]):
                cells.append("decays")
            else:
                f = f" @ {row['freq_hz']:.2f}" if row["freq_hz"] else ""
                cells.append("/".join(f"{row['amp_mm'][w]:.2f}" for w in WHEELSETS) + f)
        lines.append(f"| {v:.0f} | " + " | ".join(cells) + " |")
    ends = [f"{r['end_of_hunting']['leading_bogie_ms']} / "
            f"{r['end_of_hunting']['trailing_bogie_ms']}" for r in res["railstab"]]
    lines.append("| end of hunting, leading / trailing bogie | 55-56 / 53 | 58-59 / 56 | "
                 + " | ".join(ends) + " |")
    return lines


def plot(res: dict[str, Any], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True)
    for ax, cols, title in ((axes[0], ("LL", "LT"), "leading bogie"),
                            (axes[1], ("TL", "TT"), "trailing bogie")):
        # one colour per code and spin; the bogie's leading wheelset filled, trailing open
        for ref, label, color in ((DYTSI_PUBLISHED, "DYTSI published", "k"),
                                  (DYTSI_GYROFIX, "DYTSI gyro-corrected", "r")):
            for j, w in enumerate(cols):
                k = WHEELSETS.index(w)
                ax.plot(list(ref), [p[k] for p in ref.values()], "*", ms=11, color=color,
                        mfc=color if j == 0 else "none", ls="none",
                        label=f"{label}, {w}")
        for r, color, style in zip(res["railstab"], ("C0", "C2", "C4"), ("-", "--", ":"),
                                   strict=False):
            rows = r["speeds"]
            for j, w in enumerate(cols):
                ax.plot([x["speed_ms"] for x in rows], [x["amp_mm"][w] for x in rows],
                        marker="o", ms=3.5, lw=1.0, ls=style, color=color,
                        mfc=color if j == 0 else "none",
                        label=f"railstab, spin {r['spin']}, {w}")
        ax.set_title(f"{title} ({', '.join(cols)}; filled: {cols[0]}, open: {cols[1]})")
        ax.set_xlabel("speed [m/s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6.5, ncol=2)
    axes[0].set_ylabel("half peak-to-peak lateral displacement [mm]")
    fig.suptitle("DTU Cooperrider car: the nonlinear branch by DYTSI's protocol (down-sweep)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", help="DYTSI's RSGEO.dat")
    parser.add_argument("--spins", default="free,dynamic,fixed")
    parser.add_argument("--plot-only", help="redraw from this results JSON")
    args = parser.parse_args()
    if args.plot_only:
        res = json.loads(Path(args.plot_only).read_text())
    else:
        table = table_path(args.table)
        if not table.is_file():
            print(f"skipped: DYTSI's RSGEO table not found at {table} (--table PATH)")
            return
        res = {"railstab": [railstab_sweep(table, s) for s in args.spins.split(",")],
               "dytsi": {"published": dytsi_sweep("published", {}),
                         "gyrofix": dytsi_sweep("gyrofix", {"DYTSI_GYROFIX": "1"})}}
        RESULTS.mkdir(parents=True, exist_ok=True)
        (RESULTS / "dytsi_peer.json").write_text(json.dumps(res, indent=1))
    print("\n".join(table_rows(res) + dytsi_rows(res)))
    print(plot(res, FIGURES / "validation_dytsi_branch.png"))


if __name__ == "__main__":
    main()
