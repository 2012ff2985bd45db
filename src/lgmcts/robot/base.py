"""The ``Robot`` contract: an arm as data (Denavit-Hartenberg table, limits, link radii, tool)
plus an inverse-kinematics function, and the pose of its base in the world frame.

Frames (metres, radians):

* *world*: the scene frame of :mod:`lgmcts.scene` (table top at z = 0, robot at small x
  looking along +x);
* *base*: the arm's DH frame 0 (z up along the first joint axis), placed in the world by a
  :class:`BasePose` (x, y, z, yaw about world z);
* *flange*: DH frame 6; *tcp* (tool centre point): the suction tip, ``tool_offset_m`` along
  the flange z axis. A top-down grasp has the tcp z axis pointing down (world -z).

Another arm is added as a new :class:`Robot` value (its DH table and data-sheet limits) and an
``ik`` function with the signature of :func:`lgmcts.robot.kinematics.ur_ik`; see
:mod:`lgmcts.robot.ur5e` and :func:`lgmcts.robot.get_robot`.

>>> BasePose.parse("0.1,0,0.02,90").yaw_rad == math.pi / 2
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from lgmcts.errors import ExecutionError


@dataclass(frozen=True)
class DHTable:
    """Standard (distal) Denavit-Hartenberg parameters of a 6-joint arm.

    Frame ``i`` follows from frame ``i-1`` by ``Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``
    (theta_i the joint angle). Tuples of 6 numbers (m, m, rad).
    """

    a_m: tuple[float, ...]
    d_m: tuple[float, ...]
    alpha_rad: tuple[float, ...]


@dataclass(frozen=True, kw_only=True)
class Robot:
    """An arm: kinematics, limits, collision capsules and the suction tool.

    Attributes:
        name: registry name (``"ur5e"``).
        dh: the DH table.
        joint_min_rad, joint_max_rad: joint limits (6 each).
        joint_speed_rad_s: joint speed limits (6).
        tcp_speed_m_s: tool speed limit (m/s) used for Cartesian moves.
        link_radius_m: radius of the capsule of each DH link segment (6; segment ``i`` runs
            from the origin of frame ``i-1`` rotated by joint ``i`` to the origin of frame ``i``).
        tool_offset_m: flange to suction tip along the flange z axis (m).
        tool_radius_m: radius of the suction tool's cylinder (m).
        home_rad: the configuration the arm starts in and returns to.
        ik: ``ik(robot, flange_in_base (N, 4, 4), branch=None) -> (N, S, 6)`` every closed-form
            solution (NaN rows where none exists), angles in (-pi, pi]; with ``branch`` only
            that solution index needs to be computed.
    """

    name: str
    dh: DHTable
    joint_min_rad: tuple[float, ...]
    joint_max_rad: tuple[float, ...]
    joint_speed_rad_s: tuple[float, ...]
    tcp_speed_m_s: float
    link_radius_m: tuple[float, ...]
    tool_offset_m: float
    tool_radius_m: float
    home_rad: tuple[float, ...]
    ik: Callable[..., np.ndarray]

    @property
    def n_joints(self) -> int:
        return len(self.dh.a_m)


@dataclass(frozen=True)
class BasePose:
    """Pose of the robot base (DH frame 0) in the world frame: position (m) and yaw (rad)."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    yaw_rad: float = 0.0

    @classmethod
    def parse(cls, text: str) -> "BasePose":
        """From ``"x,y,z,yaw"`` (metres, yaw in degrees), as the CLI's ``--robot-base`` takes it."""
        parts = [p.strip() for p in str(text).split(",")]
        try:
            vals = [float(p) for p in parts]
        except ValueError:
            vals = []
        if len(vals) != 4 or not all(math.isfinite(v) for v in vals):
            raise ExecutionError(f"cannot read the robot base pose {text!r}.",
                                 remedy="Give four numbers x,y,z,yaw: metres and degrees, e.g. 0,0,0,0.")
        return cls(vals[0], vals[1], vals[2], math.radians(vals[3]))

    def as_list(self) -> list[float]:
        """``[x, y, z, yaw_rad]``."""
        return [self.x, self.y, self.z, self.yaw_rad]

    def world_from_base(self) -> np.ndarray:
        """Homogeneous transform (4, 4) mapping base-frame points to the world frame."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        t = np.eye(4)
        t[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        t[:3, 3] = (self.x, self.y, self.z)
        return t

    def base_from_world(self) -> np.ndarray:
        """Inverse of :meth:`world_from_base`."""
        t = self.world_from_base()
        inv = np.eye(4)
        inv[:3, :3] = t[:3, :3].T
        inv[:3, 3] = -t[:3, :3].T @ t[:3, 3]
        return inv


DEFAULT_BASE = BasePose(0.0, 0.0, 0.0, 0.0)  # at the world origin, table-top height, looking along +x
