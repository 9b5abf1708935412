"""Schema helpers of the element types: the fields of an element at one attachment point
between two bodies and its coordinate matrix."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..kinematics import BodyFrame, point_matrix
from ..schema import Field


def point_fields(direction: str) -> dict[str, Field]:
    """Schema of an element at one attachment point between two bodies, along one axis
    (``direction`` its default axis): name, between, at, direction, mirror."""
    return {
        "name": Field("str", required=True, doc="unique name in its section"),
        "between": Field("strs", required=True, doc="[body_a, body_b]; 'ground' is the track"),
        "at": Field("vector3", required=True, unit="m",
                    doc="attachment point [x, y, z] at rest [m]"),
        "direction": Field("str", default=direction, choices=("x", "y", "z"),
                           doc="axis of the relative motion u"),
        "mirror": Field("bool", default=False, doc="add the mirror image at -y"),
    }


_AXIS = {"x": 0, "y": 1, "z": 2}


def point_coordinates(item: dict[str, Any], frames: dict[str, BodyFrame], n_dof: int
                      ) -> list[tuple[str, np.ndarray]]:
    """(name, T (1, n_dof)) of a point element entry and of its mirror image (``mirror``):
    ``u = T q`` the relative displacement of body a against body b at the point, along the
    entry's ``direction``."""
    a, b = (frames[name] for name in item["between"])
    axis = _AXIS[item["direction"]]
    p = tuple(item["at"])
    points = [(item["name"], p)]
    if item.get("mirror"):
        points.append((f"{item['name']}_mirror", (p[0], -p[1], p[2])))
    return [(name, (point_matrix(a, pt, n_dof) - point_matrix(b, pt, n_dof))[axis:axis + 1])
            for name, pt in points]
