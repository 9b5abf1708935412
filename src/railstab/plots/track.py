"""Figures of track irregularities and of the EN 14363 running-stability assessment. Drawing
only: every number comes from :class:`railstab.track.TrackIrregularity`,
:class:`railstab.track.Spectrum` and
:class:`railstab.analysis.nonlinear.en14363.StabilityAssessment`. Each function returns a
matplotlib ``Figure`` (save it with :func:`railstab.plots.figure.save_figure`)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from .figure import subplots


def plot_irregularity(track, spectrum=None, component: str = "alignment",
                      title: str = "") -> Figure:
    """``component`` [mm] vs distance, and beside it its Welch PSD against the target
    spectrum over the realisation's band (when ``spectrum`` is given)."""
    x = track.component(component)
    fig, (ax0, ax1) = subplots(1, 2, figsize=(12, 4.2), dpi=110, layout="tight",
                               gridspec_kw={"width_ratios": [1.6, 1.0]})
    ax0.plot(track.distance, x * 1e3, lw=0.6)
    ax0.set_xlabel("distance [m]")
    ax0.set_ylabel(f"{component.replace('_', '-')} [mm]")
    ax0.grid(alpha=0.3)
    omega, psd = track.psd(component)
    keep = omega > 0.0
    band = track.source.get("band_m")
    if band:
        keep &= (omega >= 2 * math.pi / band[1] / 1.5) & (omega <= 2 * math.pi / band[0] * 1.5)
    ax1.loglog(omega[keep], psd[keep], lw=0.8, label="realisation (Welch)")
    if spectrum is not None and band:
        w = np.geomspace(2 * math.pi / band[1], 2 * math.pi / band[0], 200)
        ax1.loglog(w, spectrum.density(component, w), "k--", lw=1.0,
                   label=f"{spectrum.name} target")
        for lam in band:
            ax1.axvline(2 * math.pi / lam, color="grey", ls=":", lw=0.8)
        target = spectrum.density(component, w)
        if np.any(target > 0.0):
            ax1.set_ylim(bottom=float(target[target > 0.0].min()) / 30.0)
    ax1.set_xlabel("wavenumber Ω [rad/m]")
    ax1.set_ylabel("S(Ω) [m²/(rad/m)]")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=8)
    src = track.source
    fig.suptitle(title or (f"{src.get('spectrum', src.get('file', 'track'))}: {component}, "
                           f"{track.length:.6g} m, seed {src.get('seed', '-')}"), fontsize=10)
    return fig


def plot_stability_assessment(assessment, title: str = "") -> Figure:
    """Each criterion's values vs distance with its limit line: the ΣY sliding rms first."""
    results = sorted(assessment.results, key=lambda r: r.criterion != "sum_y_rms")
    fig, axes = subplots(len(results), 1, figsize=(9, 2.6 * len(results)), dpi=110,
                         layout="tight", squeeze=False)
    for ax, r in zip(axes[:, 0], results, strict=True):
        draw_criterion(ax, r)
    axes[-1, 0].set_xlabel("distance [m] (window centre)")
    fig.suptitle(title or f"running stability at {assessment.speed * KMH:.1f} km/h: "
                 + ("pass" if assessment.passed else "FAIL"), fontsize=10)
    return fig


def draw_criterion(ax, r) -> None:
    """One EN 14363 criterion (a ``CriterionResult``) on ``ax``: its values vs distance per
    channel (at the window centres of the 100 m rms), its limit line, verdict in the title."""
    scale, unit = (1e-3, "kN") if r.unit == "N" else (1.0, r.unit.replace("s2", "s²"))
    x = r.distance + (50.0 if r.criterion.endswith("_rms") else 0.0)
    for j, ch in enumerate(r.channels):
        ax.plot(x, r.values[:, j] * scale, lw=0.9, label=ch)
    ax.axhline(r.limit * scale, color="r", ls="--", lw=1.0,
               label=f"limit {r.limit * scale:.4g} {unit}")
    verdict = "pass" if r.passed else "FAIL"
    ax.set_title(f"{r.title}: max/limit {r.ratio:.3f} ({verdict})"
                 + (f", f0 = {r.f0_hz:.3g} Hz" if r.f0_hz else ""), fontsize=9)
    ax.set_ylabel(f"[{unit}]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=4, loc="upper right")


def plot_criterion(r, title: str = "", ax=None) -> Figure:
    """One EN 14363 criterion (a ``CriterionResult``) vs distance with its limit (``ax`` an
    existing axes to draw on, default a new figure)."""
    if ax is None:
        fig, ax = subplots(figsize=(9, 3.2), dpi=110, layout="tight")
    else:
        fig = ax.figure
    draw_criterion(ax, r)
    ax.set_xlabel("distance [m] (window centre)")
    if title:
        ax.set_title(title, fontsize=9)
    return fig


def plot_random_response(response, title: str = "") -> Figure:
    """Three panels of a :class:`~railstab.analysis.quasilinear.random.RandomResponse`: the rms
    lateral displacement of each wheelset relative to its rails [mm], the rms of its ΣY [kN],
    and the σ of the statistical linearisation per iteration [mm] (its convergence)."""
    fig, axes = subplots(1, 3, figsize=(13, 3.8), dpi=110, layout="tight")
    k = np.arange(np.size(response.sigma_y))
    names = [f"wheelset {i}" for i in k]
    axes[0].bar(k, np.asarray(response.sigma_y) * 1e3, color="C0")
    axes[0].set_ylabel("rms lateral displacement σ_y [mm]")
    axes[1].bar(k, np.asarray(response.sigma_sum_y) * 1e-3, color="C1")
    axes[1].set_ylabel("rms ΣY [kN]")
    for ax in axes[:2]:
        ax.set_xticks(k, names, fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    hist = np.asarray(response.sigma_history, dtype=float) * 1e3
    axes[2].plot(np.arange(1, hist.size + 1), hist, "o-")
    axes[2].set_xlabel("iteration")
    axes[2].set_ylabel("σ of the linearisation [mm]")
    axes[2].grid(alpha=0.3)
    lo, hi = response.band
    fig.suptitle(title or f"{response.spectrum} ({lo:g}-{hi:g} m) at {response.speed * KMH:.1f} "
                 f"km/h: {response.message}", fontsize=10)
    return fig
