"""Planar poses in the world frame.

World frame: metres and radians; the robot stands at small x looking along +x; +y is the
robot's left; z is up and the table top is z = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def wrap_angle(theta_rad: float) -> float:
    """Wrap an angle to [-pi, pi).

    >>> round(wrap_angle(3 * math.pi / 2), 6)
    -1.570796
    """
    return (theta_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True, slots=True)
class Pose2D:
    """``world_from_object`` as a planar transform: position (m) and yaw (rad) about +z.

    >>> Pose2D(0.5, 0.0, 0.0).transform_points([[0.1, 0.0]]).tolist()
    [[0.6, 0.0]]
    """

    x: float
    y: float
    yaw: float = 0.0

    @classmethod
    def from_list(cls, values) -> "Pose2D":
        x, y, yaw = (float(v) for v in values)
        return cls(x, y, yaw)

    def as_list(self) -> list[float]:
        return [self.x, self.y, self.yaw]

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x, self.y])

    def with_xy(self, x: float, y: float) -> "Pose2D":
        return Pose2D(float(x), float(y), self.yaw)

    def transform_points(self, points_object) -> np.ndarray:
        """Map points of shape (N, 2) from the object frame into the world frame."""
        pts = np.asarray(points_object, dtype=float).reshape(-1, 2)
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        rot = np.array([[c, -s], [s, c]])
        return pts @ rot.T + np.array([self.x, self.y])

    def distance_to(self, other: "Pose2D") -> float:
        """Planar distance between the two origins (m)."""
        return math.hypot(self.x - other.x, self.y - other.y)
