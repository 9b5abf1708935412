"""Figures of the geometry layer: wheel/rail contact geometry and equivalent conicity.

Drawing only: every number comes from :func:`railstab.geometry.figures.figure_data`; the figure
is returned (save it with :func:`railstab.plots.figure.save_figure`).
"""

from __future__ import annotations

from typing import Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.gridspec import GridSpec

from .figure import subplots

__all__ = ["plot_geometry_report"]

_LEFT, _RIGHT = "tab:blue", "tab:red"
_MM = 1e3


def _flange_lines(ax, data: dict[str, Any], scale: float = _MM) -> None:
    for side, color in (("left", _LEFT), ("right", _RIGHT)):
        y = data["flange_contact"].get(side)
        if y is not None:
            ax.axvline(y * scale, color=color, ls=":", lw=1.0)


def _two_point_marks(ax, data: dict[str, Any], values_l, values_r, scale_y: float) -> None:
    y = data["y"] * _MM
    for mask, vals, color in ((data["two_point_left"], values_l, _LEFT),
                              (data["two_point_right"], values_r, _RIGHT)):
        if np.any(mask):
            ax.plot(y[mask], vals[mask] * scale_y, "o", ms=3.5, mfc="none", mec=color, mew=0.9)


def _zoom(ax, data: dict[str, Any], side: str) -> None:
    sign = 1.0 if side == "left" else -1.0
    gp = data["gauge_points"][side]
    ry, rz = data["rails"][side]
    bottom = -30.0
    # the searched part of the rail, closed by vertical sides down to the bottom of the view
    poly_y = np.concatenate([[ry[0]], ry, [ry[-1]]]) * _MM
    poly_z = np.concatenate([[bottom / _MM], rz, [bottom / _MM]]) * _MM
    ax.fill(poly_y, poly_z, color="0.85", lw=0)
    ax.plot(poly_y, poly_z, color="0.25", lw=1.2)
    cmap = matplotlib.colormaps["viridis"]
    shots = data["snapshots"][side]
    for k, shot in enumerate(shots):
        color = cmap(0.9 * k / max(1, len(shots) - 1))
        wy, wz = shot["wheel"]
        if k == 0:
            ax.fill_between(wy * _MM, wz * _MM, 40.0, color="tab:blue", alpha=0.08, lw=0)
        ax.plot(wy * _MM, wz * _MM, color=color, lw=1.1,
                label=f"y = {shot['y'] * _MM:+.2f} mm")
        for j, (py, pz) in enumerate(shot["points"]):
            ax.plot(py * _MM, pz * _MM, "o" if j == 0 else "s", color=color, ms=5.5,
                    mec="k", mew=0.6, zorder=5)
    lo, hi = gp * _MM - sign * 22.0, gp * _MM + sign * 58.0
    ax.set_xlim(max(lo, hi), min(lo, hi))  # seen in the running direction: +y on the left
    ax.set_ylim(bottom, 30.0)
    ax.set_aspect("equal")
    ax.axvline(gp * _MM, color="0.5", lw=0.6, ls="--")
    ax.axhline(-14.0, color="0.5", lw=0.6, ls="--")
    ax.annotate("gauge point\n(14 mm below top)", (gp * _MM, -14.0), xytext=(34 * sign, -30),
                textcoords="offset points", fontsize=7, color="0.3",
                ha="left" if side == "left" else "right",
                bbox={"fc": "white", "ec": "none", "alpha": 0.75, "pad": 1.0},
                arrowprops={"arrowstyle": "-", "color": "0.5", "lw": 0.6})
    ax.set_title(f"{side} wheel on its rail (seen in the running direction)", fontsize=9.5)
    ax.set_xlabel("lateral position y in track axes [mm]")
    ax.set_ylabel("height z above the top of rail [mm]")
    ax.legend(fontsize=7, loc="upper center", ncol=3, title="wheelset displaced by",
              title_fontsize=7, framealpha=0.9)


def _y_panel(ax, data: dict[str, Any], marks: tuple, ylabel: str, title: str) -> None:
    """Finish a panel over the wheelset displacement y: two-point rings on ``marks`` (left
    values, right values, scale), the flange-contact lines, labels and legend."""
    _two_point_marks(ax, data, *marks)
    _flange_lines(ax, data)
    ax.set_xlabel("wheelset lateral displacement y [mm]")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9.5)
    ax.legend(fontsize=8)


def plot_geometry_report(data: dict[str, Any], title: str = "") -> Figure:
    """Draw the contact-geometry report.

    Panels: both wheels on their rails with the contact points at several lateral
    displacements; contact position on the wheel; Δr(y); contact angles; wheelset roll and
    vertical position; tanγe(ŷ) when conicity results are given
    (or, for a contact table alone, the Hertz curvature sums A and B); a summary of the inputs.
    Two-point contacts are ringed, the onset of flange contact marked by dotted lines.

    Parameters
    ----------
    data : dict
        From :func:`railstab.geometry.figures.figure_data` (SI units; drawn in mm / mrad).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, _ = subplots(0, 0, figsize=(16.5, 13.0), dpi=110, layout="constrained")
    gs = GridSpec(3, 3, figure=fig, height_ratios=[1.15, 1.0, 1.0])
    y = data["y"] * _MM

    _zoom(fig.add_subplot(gs[0, 0]), data, "left")
    _zoom(fig.add_subplot(gs[0, 1]), data, "right")

    ax = fig.add_subplot(gs[0, 2])
    ax.plot(y, data["s_left"] * _MM, color=_LEFT, label="left wheel")
    ax.plot(y, data["s_right"] * _MM, color=_RIGHT, label="right wheel")
    _y_panel(ax, data, (data["s_left"], data["s_right"], _MM),
             "contact on the wheel: S from taping line [mm]\n(negative towards the flange)",
             "contact position on the wheel (jumps = contact jumps)")

    ax = fig.add_subplot(gs[1, 0])
    ax.plot(y, data["delta_r"] * _MM, color="k", lw=1.3, label="Δr = r_left − r_right")
    ax.plot(y, (data["r_left"] - data["r_left"][len(y) // 2]) * _MM, color=_LEFT, lw=0.8,
            alpha=0.7, label="r_left − r_left(0)")
    ax.plot(y, (data["r_right"] - data["r_right"][len(y) // 2]) * _MM, color=_RIGHT, lw=0.8,
            alpha=0.7, label="r_right − r_right(0)")
    _y_panel(ax, data, (data["delta_r"], data["delta_r"], _MM),
             "rolling radius difference [mm]", "rolling radius difference Δr(y)")

    ax = fig.add_subplot(gs[1, 1])
    ax.plot(y, np.degrees(data["gamma_left"]), color=_LEFT, label="γ left")
    ax.plot(y, np.degrees(data["gamma_right"]), color=_RIGHT, label="γ right")
    _y_panel(ax, data, (np.degrees(data["gamma_left"]), np.degrees(data["gamma_right"]), 1.0),
             "contact angle in track axes [°]",
             "contact angles (positive: normal force towards the track centre)")

    ax = fig.add_subplot(gs[1, 2])
    ax.plot(y, data["roll"] * 1e3, color="k", label="roll φ")
    ax.set_xlabel("wheelset lateral displacement y [mm]")
    ax.set_ylabel("wheelset roll φ [mrad] (positive lifts the left wheel)")
    ax2 = ax.twinx()
    ax2.plot(y, data["z"] * _MM, color="tab:green", ls="--", label="z − z(0)")
    ax2.set_ylabel("wheelset centre height z − z(0) [mm]", color="tab:green")
    _flange_lines(ax, data)
    ax.set_title("wheelset roll and vertical position", fontsize=9.5)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")

    ax = fig.add_subplot(gs[2, 0:2])
    styles = {"en15302": ("k", "-", "o"), "harmonic": ("tab:purple", "--", "s")}
    for c in data["conicity"]:
        color, ls, marker = styles.get(c["method"], ("0.4", "-", "^"))
        ax.plot(c["amplitude"] * _MM, c["tan_gamma_e"], color=color, ls=ls, marker=marker,
                ms=4, label=f"tanγe, {c['method']}")
    if data["conicity"]:
        fc = [abs(v) for v in data["flange_contact"].values() if v is not None]
        if fc:
            ax.axvline(min(fc) * _MM, color="0.4", ls=":", lw=1.0)
            ax.text(min(fc) * _MM, ax.get_ylim()[1], " flange contact", va="top",
                    fontsize=8, color="0.3")
        ax.set_xlabel("amplitude of the lateral motion ŷ [mm]")
        ax.set_ylabel("equivalent conicity tanγe [-]")
        ax.set_title("equivalent conicity vs amplitude", fontsize=9.5)
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    else:  # a contact table alone: the Hertz curvature sums instead
        for side, color in (("left", _LEFT), ("right", _RIGHT)):
            ax.plot(y, data[f"a_{side}"], color=color, ls="--", lw=1.0, label=f"A {side}")
            ax.plot(y, data[f"b_{side}"], color=color, lw=1.3, label=f"B {side}")
        _flange_lines(ax, data)
        ax.set_yscale("log")
        ax.set_xlabel("wheelset lateral displacement y [mm]")
        ax.set_ylabel("curvature sum [1/m]")
        ax.set_title("Hertz curvature sums A = ½(1/R_wx + 1/R_rx), B = ½(1/R_wy + 1/R_ry)",
                     fontsize=9.5)
        ax.legend(fontsize=8, ncol=2)

    ax = fig.add_subplot(gs[2, 2])
    ax.axis("off")
    rows = data["summary"]
    table = ax.table(cellText=[[k, v] for k, v in rows], colLabels=["input / result", ""],
                     loc="center", cellLoc="left", colWidths=[0.5, 0.5])
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.25)
    ax.set_title("summary", fontsize=9.5)

    for a in fig.axes:
        if a not in (ax,) and a.get_label() != "<colorbar>":
            a.grid(True, alpha=0.3)
    fig.suptitle(title or "wheel-rail contact geometry", fontsize=12)
    return fig


def plot_contact_points(points, title: str = "") -> Figure:
    """Three panels of a :class:`~railstab.geometry.contact_search.ContactPoints` over the
    wheelset's lateral displacement y [mm]: the rolling radius difference Δr [mm]; the contact
    position on each wheel, S from the taping line [mm]; the contact angle of each wheel [°].
    Second contact points (two-point contact) are drawn as rings."""
    fig, axes = subplots(1, 3, figsize=(15, 4.2), dpi=110, layout="constrained")
    y = points.y * _MM
    axes[0].plot(y, points.delta_r * _MM, color="k", lw=1.3, label="Δr = r_left − r_right")
    for side, color in (("left", _LEFT), ("right", _RIGHT)):
        c = getattr(points, side)
        axes[1].plot(y, c.s[:, 0] * _MM, color=color, label=f"{side} wheel")
        axes[2].plot(y, np.degrees(c.gamma[:, 0]), color=color, label=f"γ {side}")
        two = c.npoints >= 2
        if np.any(two):
            axes[1].plot(y[two], c.s[two, 1] * _MM, "o", ms=3.5, mfc="none", mec=color,
                         label=f"{side}: second point")
            axes[2].plot(y[two], np.degrees(c.gamma[two, 1]), "o", ms=3.5, mfc="none",
                         mec=color)
    for ax, ylabel, sub in (
            (axes[0], "rolling radius difference Δr [mm]", "rolling radius difference"),
            (axes[1], "contact on the wheel: S from taping line [mm]", "contact position"),
            (axes[2], "contact angle in track axes [°]", "contact angles")):
        ax.set_xlabel("wheelset lateral displacement y [mm]")
        ax.set_ylabel(ylabel)
        ax.set_title(sub, fontsize=9.5)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title or "wheel-rail contact points"
                 + ("" if points.with_roll else " (roll neglected)"), fontsize=11)
    return fig
