"""Figures of the quasilinear method: convergence history, bifurcation diagram, comparison (each
a matplotlib ``Figure``; save it with :func:`railstab.plots.figure.save_figure`)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from .figure import label_axes, subplots


def draw_branch(ax, branch, color: str = "C0", label: str = "quasilinear",
                guide: str = "0.6") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Draw a ``QuasilinearBranch`` on ``ax``, amplitude [mm] vs speed [km/h]: a thin
    ``guide`` line through every point found, the stable part solid, the unstable part dashed.
    Returns the speeds [km/h], amplitudes [mm] and the mask of points with a speed."""
    v = np.asarray(branch.speeds, dtype=float) * KMH
    a = np.asarray(branch.amplitudes, dtype=float) * 1e3
    ok = np.isfinite(v)
    stable = np.asarray(branch.stable, dtype=bool) & ok
    ax.plot(v[ok], a[ok], color=guide, lw=0.7, alpha=0.7)
    ax.plot(np.where(stable, v, np.nan), a, "-", color=color, lw=2.2,
            label=f"{label}, stable cycles")
    ax.plot(np.where(ok & ~stable, v, np.nan), a, "--", color=color, lw=1.5,
            label=f"{label}, unstable cycles")
    return v, a, ok


def finish_branch_axes(ax, linear_speed_ms: float | None = None, title: str = "",
                       legend_size: float = 8) -> None:
    """The linear critical speed (Hopf point) as a square on the speed axis, axis labels,
    grid, legend and title of a bifurcation diagram."""
    if linear_speed_ms is not None:
        ax.plot([linear_speed_ms * KMH], [0.0], "s", color="k", ms=7,
                label=f"linear (Hopf) {linear_speed_ms * KMH:.1f} km/h")
    ax.set_ylim(bottom=0.0)
    label_axes(ax, "speed [km/h]", "wheelset lateral amplitude [mm]", title, legend_size)


def plot_convergence(history: list[dict[str, Any]], title: str = "") -> Figure:
    """Convergence of the quasilinear iteration (the seed paper's figure 6): on the stability
    boundary the speed (at a fixed speed the real part of the eigenvalue), the frequency and
    the residual of the fixed point, per iteration."""
    it = [h["iteration"] for h in history]
    fig, axes = subplots(1, 3, figsize=(13, 3.8), dpi=130, layout="tight")
    speeds = [h["speed_ms"] * KMH for h in history]
    if len(set(speeds)) > 1:
        axes[0].plot(it, speeds, "o-")
        axes[0].set_ylabel("speed [km/h]")
    else:
        axes[0].plot(it, [h["eigenvalue"][0] for h in history], "o-")
        axes[0].set_ylabel("Re λ [1/s]")
    axes[1].plot(it, [h["frequency_hz"] for h in history], "o-")
    axes[1].set_ylabel("frequency [Hz]")
    axes[2].semilogy(it, [max(h["residual"], 1e-16) for h in history], "o-")
    axes[2].set_ylabel("residual of the fixed point [-]")
    for ax in axes:
        ax.set_xlabel("iteration")
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    return fig


def plot_branch(branch, title: str = "", linear_speed_ms: float | None = None,
                nonlinear: Any = None, clearance_m: float | None = None) -> Figure:
    """Bifurcation diagram: amplitude vs speed; stable (solid) and unstable (dashed) parts.

    ``nonlinear`` may be a nonlinear branch with ``speeds`` [m/s] and ``amplitudes`` [m]
    attributes (overlaid as markers).
    """
    fig, ax = subplots(figsize=(7.5, 5), dpi=130, layout="tight")
    draw_branch(ax, branch)
    if branch.fold_speed_ms is not None:
        ax.plot(branch.fold_speed_ms * KMH, branch.fold_amplitude_m * 1e3, "v", color="C3",
                ms=9, label=f"fold {branch.fold_speed_ms * KMH:.1f} km/h")
    if nonlinear is not None:
        ax.plot(np.asarray(nonlinear.speeds) * KMH, np.asarray(nonlinear.amplitudes) * 1e3,
                "o", color="C1", ms=5, label="nonlinear (time integration)")
    if clearance_m is not None:
        ax.axhline(clearance_m * 1e3, color="0.4", ls=":", lw=1, label="flange clearance")
    finish_branch_axes(ax, linear_speed_ms, title)
    return fig


def plot_comparison(rows: list[dict[str, Any]], title: str = "") -> Figure:
    """Critical speed vs clearance by the three methods (the seed's Tables 1 and 2)."""
    fig, ax = subplots(figsize=(7.5, 4.8), dpi=130, layout="tight")
    c = [r["clearance_mm"] for r in rows]
    for key, label, style in (("linear_kmh", "linear (Taylor)", "k--"),
                              ("nonlinear_kmh", "nonlinear (time integration)", "o-"),
                              ("quasilinear_kmh", "quasilinear, A = clearance", "s-"),
                              ("fold_kmh", "quasilinear, fold of the branch", "d-"),
                              ("refined_kmh", "quasilinear + short runs", "^:")):
        vals = [r.get(key) for r in rows]
        if any(v is not None for v in vals):
            ax.plot(c, [np.nan if v is None else v for v in vals], style, label=label)
    label_axes(ax, "flange clearance [mm]", "critical speed [km/h]", title)
    return fig
