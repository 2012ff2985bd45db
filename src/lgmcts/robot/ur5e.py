"""The Universal Robots UR5e as data.

Kinematics: the DH parameters Universal Robots publishes for the UR5e ("DH parameters for
calculations of kinematics and dynamics", universal-robots.com): d1 = 0.1625, a2 = -0.425,
a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 m; alpha = pi/2, 0, 0, pi/2, -pi/2, 0.

Limits from the UR5e data sheet: every joint +-360 deg; every joint 180 deg/s; tool speed
1 m/s; reach 850 mm; payload 5 kg.

Collision capsules follow the DH segments (the shoulder and elbow's lateral offsets, 138 mm
and 131 mm on the real arm, are collapsed onto the DH plane as the DH table does); their
radii are those of the joint housings and tubes, rounded up.

The suction tool: a 20 mm radius rod along the flange z axis ending in the suction tip
``TOOL_OFFSET_M`` = 0.12 m from the flange (set the real tool's length here, or pass
``--tool-offset`` where offered, before running an exported program).
"""

from __future__ import annotations

import math

from lgmcts.robot.base import DHTable, Robot
from lgmcts.robot.kinematics import ur_ik

UR5E_DH = DHTable(
    a_m=(0.0, -0.425, -0.3922, 0.0, 0.0, 0.0),
    d_m=(0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996),
    alpha_rad=(math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0),
)
JOINT_LIMIT_RAD = 2.0 * math.pi  # +-360 deg on every joint (data sheet)
JOINT_SPEED_RAD_S = math.pi  # 180 deg/s on every joint (data sheet)
TCP_SPEED_M_S = 1.0  # data sheet: typical tool speed 1 m/s
TOOL_OFFSET_M = 0.12  # flange to suction tip along the flange z axis
TOOL_RADIUS_M = 0.02
LINK_RADIUS_M = (0.075, 0.06, 0.05, 0.045, 0.045, 0.045)  # base column, upper arm, forearm, wrists 1-3
# Elbow up, tool pointing down over the middle of the default workspace (0.5 m ahead of the base, 0.3 m high).
HOME_RAD = (0.2699, -1.5612, -1.7543, -1.3968, 1.5708, -1.3009)

UR5E = Robot(
    name="ur5e",
    dh=UR5E_DH,
    joint_min_rad=(-JOINT_LIMIT_RAD,) * 6,
    joint_max_rad=(JOINT_LIMIT_RAD,) * 6,
    joint_speed_rad_s=(JOINT_SPEED_RAD_S,) * 6,
    tcp_speed_m_s=TCP_SPEED_M_S,
    link_radius_m=LINK_RADIUS_M,
    tool_offset_m=TOOL_OFFSET_M,
    tool_radius_m=TOOL_RADIUS_M,
    home_rad=HOME_RAD,
    ik=ur_ik,
)
