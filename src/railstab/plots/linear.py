"""Figures of the linear method: root locus, damping ratio and frequency vs speed (a matplotlib
``Figure``; save it with :func:`railstab.plots.figure.save_figure`)."""

from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from .figure import subplots


def plot_eigen_sweep(sweep, title: str = "", max_frequency_hz: float = 30.0,
                     critical_speed_ms: float | None = None) -> Figure:
    """Root locus, damping ratio and frequency vs speed of an ``EigenSweep``."""
    fig, axes = subplots(1, 3, figsize=(15, 4.8), dpi=130)
    v_kmh = sweep.speeds * KMH
    zeta, freq = sweep.damping_ratio, sweep.frequency_hz
    show = [j for j in range(len(sweep.labels))
            if freq[:, j].max() <= max_frequency_hz and freq[:, j].max() > 0.05]
    cmap = matplotlib.colormaps["tab20"]
    for n, j in enumerate(show):
        color = cmap(n % 20)
        lam = sweep.eigenvalues[:, j]
        axes[0].plot(lam.real, lam.imag / (2 * np.pi), color=color, lw=1.2)
        axes[0].plot(lam.real[-1], lam.imag[-1] / (2 * np.pi), "o", color=color, ms=3)
        axes[1].plot(v_kmh, zeta[:, j], color=color, lw=1.2, label=sweep.labels[j])
        axes[2].plot(v_kmh, freq[:, j], color=color, lw=1.2)
    osc = [sweep.eigenvalues[:, j] for j in show]
    if osc:
        lam_all = np.concatenate(osc)
        lam_all = lam_all[lam_all.imag > 0.5]
        if lam_all.size:
            left = np.percentile(lam_all.real, 2)
            axes[0].set_xlim(min(left, -1.0) * 1.1, max(lam_all.real.max(), 1.0) * 1.3)
    axes[0].axvline(0.0, color="k", lw=0.8)
    axes[0].set_xlabel("Re λ [1/s]")
    axes[0].set_ylabel("Im λ / 2π [Hz]")
    axes[0].set_title("root locus (dot: highest speed)")
    axes[1].axhline(0.0, color="k", lw=0.8)
    axes[1].set_xlabel("speed [km/h]")
    axes[1].set_ylabel("damping ratio ζ [-]")
    axes[1].set_ylim(-0.1, 0.5)
    axes[1].set_title("damping ratio vs speed")
    axes[2].set_xlabel("speed [km/h]")
    axes[2].set_ylabel("frequency [Hz]")
    axes[2].set_title("frequency vs speed")
    if critical_speed_ms is not None:
        for ax in axes[1:]:
            ax.axvline(critical_speed_ms * KMH, color="r", ls="--", lw=1)
    for ax in axes:
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    if len(show) <= 24:
        handles, labels = axes[1].get_legend_handles_labels()
        fig.subplots_adjust(bottom=0.26)
        fig.legend(handles, labels, loc="lower center", ncol=6, fontsize=7, frameon=False)
    return fig
