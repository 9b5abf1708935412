"""Figures of Alonso & Giménez's comparison on their bogie (``alonso_gimenez``): the tables as
a figure, and their figures 2, 3 and 6 (each a matplotlib ``Figure``; save it with
:func:`railstab.plots.figure.save_figure`). The data come from
:mod:`railstab.validation.paper_tables`; nothing is computed here.

References
----------
Alonso, A., Giménez, J. G. (seed paper): Tables 1 and 2, figures 2, 3 and 6.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from .figure import label_axes, subplots
from .quasilinear import plot_convergence


def plot_paper_tables(rows: list[dict[str, Any]], title: str = "") -> Figure:
    """Critical speed [km/h] vs clearance [mm]: the paper's columns (open markers) beside
    railstab's (filled), as returned by :func:`railstab.validation.paper_tables.paper_tables`."""
    fig, ax = subplots(figsize=(8, 5), dpi=130, layout="tight")
    c = [r["clearance_mm"] for r in rows]
    for key, label, style in (
            ("paper_nonlinear_kmh", "paper: time integration (Table 1)", "ko--"),
            ("paper_new_method_kmh", "paper: new method (Table 2)", "ks:"),
            ("linear_kmh", "railstab: linear", "C7-"),
            ("nonlinear_kmh", "railstab: time integration", "C0o-"),
            ("quasilinear_kmh", "railstab: quasilinear, A = C", "C1s-"),
            ("fold_kmh", "railstab: quasilinear fold", "C2d-"),
            ("refined_kmh", "railstab: fold + short runs", "C3^-")):
        vals = [r.get(key) for r in rows]
        if any(v is not None for v in vals):
            kw = {"mfc": "none"} if key.startswith("paper") else {}
            ax.plot(c, [np.nan if v is None else v for v in vals], style, label=label, ms=6,
                    lw=1.2, **kw)
    label_axes(ax, "flange clearance C = amplitude A [mm]", "critical speed [km/h]",
               title or "Alonso & Giménez, Tables 1 and 2, and railstab")
    return fig


def plot_creep_force_curves(curves: list[Any], title: str = "") -> Figure:
    """Figure 2: creep force −F/(μN) vs creepage [%], linear vs nonlinear, spin zero; one
    panel per :class:`~railstab.contact.curves.CreepCurve` (longitudinal, lateral)."""
    fig, axes = subplots(1, len(curves), figsize=(5.2 * len(curves), 4.2), dpi=130,
                         layout="tight", squeeze=False)
    for ax, curve in zip(axes[0], curves, strict=True):
        mu_n = curve.mu * curve.normal_load
        comp, sym = ("fx", "ξ") if curve.direction == "longitudinal" else ("fy", "η")
        for law, style in zip(curve.laws, ("k--", "C0-", "C1-"), strict=False):
            name = "linear (Kalker)" if law == "linear" else f"nonlinear ({law.upper()})"
            ax.plot(100 * curve.creepage, -np.asarray(getattr(curve.forces[law], comp)) / mu_n,
                    style, label=name)
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
        ax.set_ylim(0.0, 1.6)
        label_axes(ax, f"{sym} [%]", f"−F{comp[1]}/(μN) [-]",
                   f"{curve.direction}, N = {curve.normal_load / 1e3:.1f} kN, μ = {curve.mu:g}")
    if title:
        fig.suptitle(title)
    return fig


def plot_cycle_forces(data: dict[str, Any], title: str = "") -> Figure:
    """Figure 3: longitudinal creep force vs longitudinal creepage over one hunting cycle,
    linear vs nonlinear (:func:`railstab.validation.paper_tables.hunting_cycle_forces`)."""
    fig, ax = subplots(figsize=(6.5, 5), dpi=130, layout="tight")
    xi = 100 * np.asarray(data["xi"])
    ax.plot(xi, np.asarray(data["fx_linear_n"]) / 1e3, "k--", label="linear (Kalker)")
    ax.plot(xi, np.asarray(data["fx_nonlinear_n"]) / 1e3, "C0-",
            label=f"nonlinear ({data['law'].upper()})")
    for s in (1.0, -1.0):
        ax.axhline(s * data["mu_n"] / 1e3, color="0.5", lw=0.8, ls=":")
    label_axes(ax, "longitudinal creepage ξ [%]", "longitudinal creep force Fx [kN]",
               title or (f"one hunting cycle, C = {data['clearance_m'] * 1e3:g} mm, "
                         f"{data['speed_ms'] * KMH:.1f} km/h, front wheelset, left wheel"))
    return fig


def plot_iteration(history: list[dict[str, Any]], title: str = "") -> Figure:
    """Figure 6: the convergence of the quasilinear iteration (a point's ``history``)."""
    return plot_convergence(history, title)
