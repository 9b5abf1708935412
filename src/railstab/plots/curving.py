"""Figure of the quasi-static curving equilibrium: the wheelsets on the rolling-radius
difference of their profiles, and the vehicle's plan view on the curve."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..units import KMH
from ..vehicle.wheel_rail import R_L, R_R
from .figure import label_axes, subplots

_MM = 1e3


def plot_curving(result, title: str = "") -> Figure:
    """Two panels of a :class:`railstab.analysis.curving.CurvingResult`: (left) the rolling
    radius difference r_L - r_R of the contact table vs the wheelset's lateral offset, each
    wheelset marked where it runs (flange contact in red); (right) the plan view: every
    wheelset's and body's lateral offset from the track centre line [mm] at its longitudinal
    position, with each wheelset's angle of attack drawn as a short line."""
    model = result.model
    surface = model.contact
    lo, hi = surface.y_range
    fig, (ax, plan) = subplots(1, 2, figsize=(11.0, 4.2), layout="constrained")
    ys = np.linspace(lo, hi, 801)
    rows = surface.rows(ys)
    ax.plot(ys * _MM, (rows[:, R_L] - rows[:, R_R]) * _MM, color="0.4", lw=1.0,
            label="profiles: $r_L - r_R$")
    for w in result.wheelsets:
        dr = float(np.interp(w.y, ys, rows[:, R_L] - rows[:, R_R]))
        flange = any(w.flange_contact)
        ax.plot([w.y * _MM], [dr * _MM], "o", color="tab:red" if flange else "tab:blue",
                ms=7)
        ax.annotate(w.name, (w.y * _MM, dr * _MM), textcoords="offset points", xytext=(5, 5),
                    fontsize=8)
    label_axes(ax, "wheelset lateral offset y [mm] (+ left)", "rolling radius difference [mm]",
               "wheelsets on their profiles (red: flange contact)")
    xs = {w.name: w.x for w in model.wheelsets}
    for w in result.wheelsets:
        x = xs[w.name]
        half = 0.4
        plan.plot([x - half, x + half], [(w.y - 3 * half * w.yaw) * _MM,
                                         (w.y + 3 * half * w.yaw) * _MM],
                  color="tab:blue", lw=2)
        plan.plot([x], [w.y * _MM], "o", color="tab:blue", ms=4)
    for body in model.params["bodies"]:
        offsets = result.bodies.get(body["name"], {})
        if "y_m" in offsets:
            plan.plot([body["x"]], [offsets["y_m"] * _MM], "s", color="tab:green", ms=6)
            plan.annotate(body["name"], (body["x"], offsets["y_m"] * _MM),
                          textcoords="offset points", xytext=(4, -10), fontsize=8)
    plan.axhline(0.0, color="0.5", lw=0.8, label="track centre line")
    plan.plot([], [], color="tab:blue", lw=2, label="wheelset (its yaw x 3)")
    plan.plot([], [], "s", color="tab:green", label="body")
    label_axes(plan, "longitudinal position x [m] (+ forward)", "lateral offset [mm]",
               "plan view (relative to the track under each body)")
    curve = result.curve
    fig.suptitle(title or f"{model.name}: R = {curve.radius:.6g} m, cant "
                 f"{curve.cant_height * _MM:.0f} mm, {result.speed * KMH:.1f} km/h, cant "
                 f"deficiency {result.cant_deficiency * _MM:.0f} mm")
    return fig
