"""Per-wheel forces in track axes from the contact kernel's outputs: the guiding force Y and
the wheel load Q of each wheel, as EN 14363 assesses them.

The contact kernel (:func:`railstab.vehicle.wheel_rail.wheelset_contact_kernel`) gives per wheel
the normal force N and the creep forces in the contact plane; with the contact angle γ of the
wheel (left +, right −: σ = ±1) the force of the rail on the wheel in track axes is

    Y = -σ N sin γ + F_η cos γ      (lateral, + to the left)
    Q =    N cos γ + σ F_η sin γ    (vertical)

(the lateral components of N only where the model has gravitational stiffness).

References
----------
EN 14363:2016, §3 (Y, Q, ΣY = Y_left + Y_right, Y/Q); Iwnicki (ed.), *Handbook of Railway
Vehicle Dynamics*, CRC 2006, ch. 4 (contact forces in track axes).
"""

from __future__ import annotations

import numpy as np

from .wheel_rail import G_L, G_R, OUT_FY_L, OUT_FY_R, OUT_N_L, OUT_N_R, WheelRailContact


def wheel_forces(surface: WheelRailContact, y_relative: np.ndarray, out: np.ndarray,
                 gauge: np.ndarray | None = None, cross_level: np.ndarray | None = None,
                 wheel_loads: tuple[float, float] | None = None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(Y, Q, γ)``, each (n, 2) (left, right) [N, N, rad], of a wheelset at lateral
    displacements ``y_relative`` (n,) [m] relative to its rails, from the contact outputs
    ``out`` (n, N_OUT) of :meth:`WheelRailContact.forces` at the same states. On irregular
    track, the ``gauge`` deviation (n,) [m] (each wheel's γ at its own rail, y ∓ g/2) and the
    ``cross_level`` (n,) [m] with the static ``wheel_loads`` [N]: each wheel's share
    ``-Q_i c / (2 b0)`` of the tilted normal loads in Y (as the contact's lateral force)."""
    y_rel = np.atleast_1d(np.asarray(y_relative, dtype=float))
    out = np.atleast_2d(out)
    if gauge is None:
        rows = surface.rows(np.clip(y_rel, *surface.y_range))
        gam = np.stack((rows[:, G_L], rows[:, G_R]), axis=1)
    else:
        half = 0.5 * np.broadcast_to(np.asarray(gauge, dtype=float), y_rel.shape)
        left = surface.rows(np.clip(y_rel - half, *surface.y_range))
        right = surface.rows(np.clip(y_rel + half, *surface.y_range))
        gam = np.stack((left[:, G_L], right[:, G_R]), axis=1)
    normal = np.stack((out[:, OUT_N_L], out[:, OUT_N_R]), axis=1)
    lateral = np.stack((out[:, OUT_FY_L], out[:, OUT_FY_R]), axis=1)
    sigma = np.array([1.0, -1.0])
    g_on = 1.0 if surface.gravitational_stiffness else 0.0
    y = -sigma * normal * np.sin(gam) * g_on + lateral * np.cos(gam)
    q = normal * np.cos(gam) + sigma * lateral * np.sin(gam)
    if cross_level is not None and wheel_loads is not None:
        tilt = np.asarray(cross_level, dtype=float).reshape(-1, 1) / (2.0 * surface.half_spacing)
        y = y - np.asarray(wheel_loads, dtype=float) * tilt
    return y, q, gam


def add_flange_force(y: np.ndarray, sum_y: np.ndarray) -> np.ndarray:
    """Put the part of ΣY (n,) [N] that the contact's wheel forces ``y`` (n, 2) do not carry
    (a conical wheel's flange, a stop against the track) on the wheel it pushes: a force to
    the right (−) on the left wheel's flange, to the left (+) on the right wheel's."""
    y = np.array(y, dtype=float)
    extra = np.asarray(sum_y, dtype=float) - y.sum(axis=1)
    scale = np.maximum(1.0, np.abs(sum_y))
    big = np.abs(extra) > 1e-9 * scale
    y[big & (extra < 0), 0] += extra[big & (extra < 0)]
    y[big & (extra > 0), 1] += extra[big & (extra > 0)]
    return y
