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
