"""Figures of the nonlinear suspension elements: force-displacement loops, parameter studies.

Drawing only: every array comes computed (``railstab.validation.element_loop.element_loop``
for the loops, the bench or the caller for the studies); each function returns a matplotlib
``Figure`` (save it with :func:`railstab.plots.figure.save_figure`). Displacements are drawn in
mm, forces in kN, speeds in km/h.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from .figure import label_axes, subplots
from .quasilinear import draw_branch, finish_branch_axes


def _closed(x: np.ndarray) -> np.ndarray:
    return np.append(x, x[:1])


def draw_loop(ax, loop, label_exact: str | None = None) -> None:
    """One element loop on ``ax``: exact cycle (solid) and first-harmonic equivalent (dashed).

    ``loop`` is an :class:`~railstab.validation.element_loop.ElementLoop`.
    """
    u = _closed(loop.displacement) * 1e3
    ax.plot(u, _closed(loop.force) * 1e-3, "-", color="C0", lw=2.0,
            label=label_exact or loop.label)
    for legend, force in loop.references.values():
        ax.plot(u, _closed(force) * 1e-3, ":", color="0.3", lw=1.2, label=legend)
    elastic = loop.equivalent_damping == 0.0
    eq = "k_eq u" if elastic else "k_eq u + c_eq u'"
    ax.plot(u, _closed(loop.equivalent_force) * 1e-3, "--", color="C3", lw=1.6,
            label=f"first harmonic {eq}")
    for legend, level in loop.levels.values():
        for sign in (1, -1):
            ax.axhline(sign * level * 1e-3, color="0.5", ls=":", lw=1,
                       label=legend if sign > 0 else None)
    text = [f"k_eq = {loop.equivalent_stiffness * 1e-6:.3g} MN/m"]
    if not elastic:
        text.append(f"c_eq = {loop.equivalent_damping * 1e-3:.3g} kN s/m")
        text.append(f"energy/cycle {loop.dissipated_energy:.3g} J "
                    f"(ellipse {loop.equivalent_dissipated_energy:.3g} J)")
    if loop.blowoff_active is not None:
        text.append("blow-off ACTIVE" if loop.blowoff_active else "blow-off not reached")
    ax.text(0.02, 0.98, "\n".join(text), transform=ax.transAxes, va="top", fontsize=7,
            bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.8"})
    ax.set_xlabel("relative displacement u [mm]")
    ax.set_ylabel("element force [kN]")
    ax.set_title(f"{loop.element}: A = {loop.amplitude * 1e3:.3g} mm, "
                 f"f = {loop.frequency:.3g} Hz", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")


def plot_element_loop(loop, title: str = "") -> Figure:
    """Force-displacement loop of one element over one cycle, exact vs first harmonic."""
    fig, ax = subplots(figsize=(6.5, 4.8), dpi=130, layout="tight")
    draw_loop(ax, loop)
    if title:
        fig.suptitle(title)
    return fig


def plot_element_loops(loops: Sequence[Any], title: str = "", ncols: int = 3) -> Figure:
    """Several element loops side by side (one panel each)."""
    n = len(loops)
    if n == 0:
        raise ValueError("loops: empty")
    ncols = max(1, min(ncols, n))
    nrows = -(-n // ncols)
    fig, axes = subplots(nrows, ncols, figsize=(4.6 * ncols, 3.9 * nrows), dpi=130,
                         layout="tight", squeeze=False)
    for ax, loop in zip(axes.flat, loops, strict=False):
        draw_loop(ax, loop)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title)
    return fig


def plot_parameter_study(x: np.ndarray, curves: Mapping[str, np.ndarray], *,
                         xlabel: str, points: Mapping[str, tuple[Sequence[float],
                                                                  Sequence[float]]]
                         | None = None,
                         reference: Mapping[str, float] | None = None,
                         title: str = "", marker_x: float | None = None) -> Figure:
    """Critical speeds [m/s] vs one parameter: lines for ``curves`` (label -> speeds at ``x``),
    markers for ``points`` (label -> (x values, speeds), e.g. nonlinear runs), horizontal lines
    for ``reference`` (label -> speed, e.g. the vehicle without the element); ``marker_x``
    marks the nominal value of the parameter."""
    fig, ax = subplots(figsize=(7.5, 4.8), dpi=130, layout="tight")
    styles = ("-", "--", "-.", ":")
    for k, (label, v) in enumerate(curves.items()):
        ax.plot(x, np.asarray(v, dtype=float) * KMH, styles[k % len(styles)], color=f"C{k}",
                lw=1.8, label=label)
    for k, (label, (px, pv)) in enumerate((points or {}).items()):
        ax.plot(px, np.asarray(pv, dtype=float) * KMH, "os^D"[k % 4], color=f"C{k + 4}",
                ms=7, mfc="none", mew=1.6, label=label)
    for label, v in (reference or {}).items():
        ax.axhline(v * KMH, color="0.4", ls=":", lw=1.2, label=label)
    if marker_x is not None:
        ax.axvline(marker_x, color="0.7", lw=0.8)
    label_axes(ax, xlabel, "critical speed [km/h]", title)
    return fig


def plot_damper_forces(panels: Sequence[tuple[str, np.ndarray, Mapping[str, np.ndarray]]],
                       *, blowoff_force: float | None = None, title: str = "") -> Figure:
    """Damper forces [N] against time [s], one panel per ``(title, t, {label: force})`` (e.g.
    nonlinear runs at the critical speed and on a large cycle), with the blow-off force."""
    if not panels:
        raise ValueError("panels: empty")
    fig, axes = subplots(len(panels), 1, figsize=(8.5, 3.2 * len(panels)), dpi=130,
                         layout="tight", squeeze=False)
    for ax, (name, t, forces) in zip(axes[:, 0], panels, strict=True):
        for label, f in forces.items():
            ax.plot(t, np.asarray(f) * 1e-3, lw=1.0, label=label)
        if blowoff_force is not None:
            for sign in (1, -1):
                ax.axhline(sign * blowoff_force * 1e-3, color="k", ls=":", lw=1,
                           label="blow-off force" if sign > 0 else None)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("damper force [kN]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=5, loc="upper right", framealpha=0.9)
        ax.set_title(name, fontsize=9)
    if title:
        fig.suptitle(title)
    return fig


def plot_branches(branches: Mapping[str, Any], *,
                  nonlinear: Mapping[str, tuple[Sequence[float], Sequence[float]]]
                  | None = None,
                  blowoff: Mapping[str, np.ndarray] | None = None,
                  linear_speed_ms: float | None = None, title: str = "") -> Figure:
    """Quasilinear limit-cycle branches (label -> ``QuasilinearBranch``), stable parts solid,
    unstable dashed, points where the blow-off is active (label -> boolean mask over the
    branch's amplitudes) marked; nonlinear stable cycles (label -> (speeds [m/s],
    amplitudes [m])) as markers."""
    fig, ax = subplots(figsize=(8.0, 5.2), dpi=130, layout="tight")
    for k, (label, br) in enumerate(branches.items()):
        v, a, ok = draw_branch(ax, br, color=f"C{k}", label=f"quasilinear {label}",
                               guide=f"C{k}")
        if blowoff is not None and label in blowoff:
            mask = np.asarray(blowoff[label], dtype=bool) & ok
            ax.plot(v[mask], a[mask], "x", color=f"C{k}", ms=5, label=f"{label}: blow-off active")
    for k, (label, (sv, sa)) in enumerate((nonlinear or {}).items()):
        ax.plot(np.asarray(sv) * KMH, np.asarray(sa) * 1e3, "os^D"[k % 4], color=f"C{k}",
                mfc="none", ms=6, label=f"nonlinear {label}")
    finish_branch_axes(ax, linear_speed_ms, title, legend_size=7)
    return fig
