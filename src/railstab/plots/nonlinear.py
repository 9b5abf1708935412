"""Figures of the nonlinear method: time histories, bifurcation diagram, critical speed vs
clearance. Drawing only: every number comes from the result objects of
``railstab.analysis.nonlinear*``. Each function returns a matplotlib ``Figure``
(save it with :func:`railstab.plots.figure.save_figure`)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from .figure import subplots


def plot_simulation(sim, title: str = "", sum_y: np.ndarray | None = None) -> Figure:
    """Wheelset lateral displacement [mm], yaw [mrad] and ΣY [kN] vs time of a ``Simulation``.

    ``sum_y`` (n_t, n_wheelsets) [N] defaults to ``sim.guiding_force_sum()``.
    """
    names = [w.name for w in sim.model.wheelsets]
    y, psi = sim.wheelset_lateral(), sim.wheelset_yaw()
    sy = sim.guiding_force_sum() if sum_y is None else sum_y
    fig, axes = subplots(3, 1, figsize=(9, 7.5), dpi=110, layout="tight", sharex=True)
    for k, name in enumerate(names):
        axes[0].plot(sim.t, y[:, k] * 1e3, lw=0.9, label=name)
        axes[1].plot(sim.t, psi[:, k] * 1e3, lw=0.9)
        axes[2].plot(sim.t, sy[:, k] * 1e-3, lw=0.9)
    clearance = sim.model.flange_clearance
    if clearance:
        for s in (-1, 1):
            axes[0].axhline(s * clearance * 1e3, color="k", ls=":", lw=0.8)
    axes[0].set_ylabel("lateral y [mm]")
    axes[1].set_ylabel("yaw ψ [mrad]")
    axes[2].set_ylabel("ΣY [kN]")
    axes[2].set_xlabel("time [s]")
    axes[0].legend(fontsize=8, ncol=min(len(names), 4), loc="upper right")
    c = sim.classification
    axes[0].set_title(f"{sim.speed:.4g} m/s = {sim.speed * KMH:.1f} km/h: {c.kind}, "
                      f"amplitude {c.amplitude * 1e3:.3g} mm" + (
                          f", {c.frequency_hz:.3g} Hz" if np.isfinite(c.frequency_hz) else ""),
                      fontsize=10)
    for ax in axes:
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    return fig


def plot_bifurcation(diagram, title: str = "",
                     critical: dict[str, float | None] | None = None,
                     en14363: bool = True) -> Figure:
    """Limit-cycle amplitude [mm] vs speed [km/h] of a ``BifurcationDiagram``.

    Filled markers: the ``down`` chain, open markers: the ``up`` chain; decaying runs at zero,
    runs still growing at their end as triangles, runs that left the contact table as crosses.
    ``critical`` maps labels to speeds [m/s] drawn as vertical lines. ``en14363``: the EN 14363
    ratio rms(ΣY)/limit of the ``down`` chain on a second axis (where the records have it).
    """
    fig, ax = subplots(figsize=(8, 4.8), dpi=110, layout="tight")
    style = {"down": dict(marker="o", color="C0", mfc="C0", label="speed lowered (down)"),
             "up": dict(marker="s", color="C1", mfc="none", label="speed raised (up)")}
    for d in ("down", "up"):
        pts = sorted(diagram.branch(d), key=lambda p: p["speed_ms"])
        if not pts:
            continue
        v = np.array([p["speed_ms"] for p in pts]) * KMH
        a = np.array([(p["amplitude_m"] or 0.0) if p["kind"] != "decaying" else 0.0
                      for p in pts]) * 1e3
        left = np.array([p["status"] != "OK" for p in pts])
        growing = np.array([p["kind"] == "diverging" and p["status"] == "OK" for p in pts])
        settled = ~left & ~growing
        st = style[d]
        ax.plot(v[settled], a[settled], ls="-", lw=0.8, ms=6 if d == "down" else 8, **st)
        if growing.any():
            ax.plot(v[growing], a[growing], "^", color=st["color"], mfc="none", ms=8,
                    label=f"still growing at the end ({d})")
        if left.any():
            ax.plot(v[left], a[left], "x", color=st["color"], ms=8,
                    label=f"left the contact table ({d})")
    clearance = diagram.settings.get("flange_clearance_m")
    if clearance:
        ax.axhline(clearance * 1e3, color="k", ls=":", lw=0.8, label="flange clearance")
    for k, (label, v) in enumerate((critical or {}).items()):
        if v is not None:
            ax.axvline(v * KMH, color=f"C{k + 2}", ls="--", lw=1.0,
                       label=f"{label}: {v * KMH:.0f} km/h")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("limit-cycle amplitude, wheelset lateral [mm]")
    ax.set_ylim(bottom=-0.3)
    ax.grid(alpha=0.3)
    ratio = [(p["speed_ms"] * KMH, p["en14363_ratio"]) for p in diagram.branch("down")
             if p.get("en14363_ratio") is not None]
    if en14363 and ratio:
        ratio.sort()
        ax2 = ax.twinx()
        ax2.plot(*zip(*ratio, strict=True), color="0.5", lw=1.0, ls="-.",
                 label="EN 14363 rms(ΣY)/limit (down)")
        ax2.axhline(1.0, color="0.5", lw=0.6, ls=":")
        ax2.set_ylabel("EN 14363 rms(ΣY) / limit [-]", color="0.4")
        ax2.set_ylim(0.0, max(1.5, 1.1 * max(r for _, r in ratio)))
        ax2.legend(fontsize=8, loc="lower right")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(title or f"{diagram.model}: stable branches by continuation in time",
                 fontsize=10)
    return fig


def plot_clearance_sweep(rows: list[dict[str, Any]], title: str = "",
                         extra: dict[str, list[dict[str, Any]]] | None = None) -> Figure:
    """Critical speed [km/h] vs flange clearance [mm]: linear and nonlinear (rows of a
    ``ClearanceSweep``); ``extra`` adds more nonlinear series by label (e.g. another start)."""
    fig, ax = subplots(figsize=(7.5, 4.5), dpi=110, layout="tight")
    c = np.array([r["clearance_mm"] for r in rows])
    lin = np.array([r["linear_critical_speed_ms"] or np.nan for r in rows]) * KMH
    ax.plot(c, lin, "k--", lw=1.2, label="linear (Taylor)")
    series = {"nonlinear, mode-shaped start": rows} | dict(extra or {})
    for k, (label, rr) in enumerate(series.items()):
        cc = np.array([r["clearance_mm"] for r in rr])
        v = np.array([r["nonlinear_critical_speed_ms"] or np.nan for r in rr]) * KMH
        tol = np.array([r["tolerance_ms"] for r in rr]) * KMH
        ax.errorbar(cc, v, yerr=tol, fmt="o-" if k == 0 else "s--", color=f"C{k}",
                    ms=5 if k == 0 else 8, mfc=None if k == 0 else "none", capsize=3,
                    label=label)
    ax.set_xlabel("flange clearance [mm]")
    ax.set_ylabel("critical speed [km/h]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title(title or "critical speed vs flange clearance", fontsize=10)
    return fig


def _run_amplitude(run: dict[str, Any]) -> float:
    """A run record's end amplitude [m]: ``amplitude_m`` of a search run, or that of its
    ``classification`` (a refinement run); 0 for a decaying run or one without."""
    amp = run.get("amplitude_m", (run.get("classification") or {}).get("amplitude_m"))
    kind = run.get("kind", (run.get("classification") or {}).get("kind"))
    return 0.0 if amp is None or kind == "decaying" else float(amp)


def plot_search(result, title: str = "", ax=None) -> Figure:
    """The runs of a critical-speed search by time integration: the end amplitude [mm] of each
    run vs its speed [km/h], hunting runs filled and decaying ones open, the final bracket
    shaded and the critical speed as a vertical line.

    ``result`` is a :class:`~railstab.analysis.nonlinear.search.NonlinearCriticalSpeed` or a
    :class:`~railstab.analysis.quasilinear.refine.RefinedFold` (``runs``, ``bracket_ms``,
    ``critical_speed_ms``); ``ax`` an existing axes to draw on (default: a new figure).
    """
    if ax is None:
        fig, ax = subplots(figsize=(7.5, 4.5), dpi=110, layout="tight")
    else:
        fig = ax.figure
    runs = sorted(result.runs, key=lambda r: r["speed_ms"])
    v = np.array([r["speed_ms"] for r in runs], dtype=float) * KMH
    a = np.array([_run_amplitude(r) for r in runs], dtype=float) * 1e3
    hunting = np.array([bool(r["hunting"]) for r in runs], dtype=bool)
    ax.plot(v[hunting], a[hunting], "o", color="C3", ms=6, ls="none", label="hunting")
    ax.plot(v[~hunting], a[~hunting], "o", color="C0", mfc="none", ms=6, ls="none",
            label="decaying")
    if result.bracket_ms is not None:
        lo, hi = result.bracket_ms
        ax.axvspan(lo * KMH, hi * KMH, color="0.85", label="final bracket")
    if result.critical_speed_ms is not None:
        ax.axvline(result.critical_speed_ms * KMH, color="k", ls="--", lw=1.0,
                   label=f"critical speed {result.critical_speed_ms * KMH:.1f} km/h")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("end amplitude, wheelset lateral [mm]")
    ax.set_ylim(bottom=-0.3)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(title or f"{result.method}: {len(runs)} runs, {result.message}", fontsize=10)
    return fig


def plot_en14363(result, title: str = "") -> Figure:
    """Sliding rms of the band-passed ΣY [kN] of every wheelset vs the start of its window
    [m] (an :class:`~railstab.analysis.nonlinear.response.EN14363Result`), with the limit."""
    fig, ax = subplots(figsize=(8.5, 3.8), dpi=110, layout="tight")
    for k in range(result.rms.shape[1]):
        ax.plot(result.window_start, result.rms[:, k] * 1e-3, lw=0.9, label=f"wheelset {k}")
    ax.axhline(result.limit * 1e-3, color="r", ls="--", lw=1.0,
               label=f"limit {result.limit * 1e-3:.3g} kN")
    lo, hi = result.band_hz
    ax.set_xlabel("start of the 100 m window [m]")
    ax.set_ylabel("ΣY sliding rms [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(title or f"EN 14363 ΣY rms, band {lo:.3g}-{hi:.3g} Hz: max/limit "
                 f"{result.ratio:.3f}", fontsize=10)
    return fig


def plot_integration(result, states=None, labels=None, title: str = "", ax=None) -> Figure:
    """States vs time [s] of an :class:`~railstab.numerics.integrate.IntegrationResult`.

    ``states`` the columns of ``result.y`` to draw (default: all, at most 12); ``labels``
    their names (default ``x[i]``); the states are drawn in their own SI units.
    ``ax`` an existing axes to draw on (default: a new figure).
    """
    y = np.asarray(result.y)
    cols = list(range(min(y.shape[1], 12))) if states is None else [int(i) for i in states]
    for i in cols:
        if not 0 <= i < y.shape[1]:
            raise ValueError(f"states: index {i} is outside the {y.shape[1]} states")
    names = [f"x[{i}]" for i in cols] if labels is None else list(labels)
    if len(names) != len(cols):
        raise ValueError(f"labels: {len(names)} given for {len(cols)} states")
    if ax is None:
        fig, ax = subplots(figsize=(8.5, 4.2), dpi=110, layout="tight")
    else:
        fig = ax.figure
    for i, name in zip(cols, names, strict=True):
        ax.plot(result.t, y[:, i], lw=0.9, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("state [SI units: m, rad, m/s, rad/s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=min(len(cols), 4) or 1, loc="upper right")
    ax.set_title(title or f"{result.method}: {result.status}, {result.n_steps} steps",
                 fontsize=10)
    return fig
