"""The arm in MuJoCo: bodies, hinge joints and capsules built with ``mujoco.MjSpec`` from a
:class:`~lgmcts.robot.base.Robot`'s DH table.

Body ``arm_link{i}`` (i = 1..6) sits at DH frame ``i-1`` and turns about its z axis with joint
``arm_j{i}``; its capsule covers the DH segment to frame ``i`` (``(a_i, 0, d_i)`` in the body
frame). ``arm_tool`` is the flange (DH frame 6) carrying the suction rod and cup; the site
``arm_tcp`` is the suction tip. Arm geoms touch objects and the table, not each other
(``ARM_CONTYPE``/``ARM_CONAFFINITY``, like the floating cup of :mod:`lgmcts.physics.model`).

>>> import mujoco
>>> from lgmcts.robot.ur5e import UR5E
>>> spec = mujoco.MjSpec()
>>> names = add_robot(spec, UR5E)
>>> m = spec.compile()
>>> m.njnt, len(names.joints)
(6, 6)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from lgmcts.robot.base import DEFAULT_BASE, BasePose, Robot

ARM_PREFIX = "arm_"
ARM_CONTYPE, ARM_CONAFFINITY = 2, 1  # touches objects (contype 1) and the table, not itself
ARM_GEOM_GROUP = 2  # drawn by default (MuJoCo shows groups 0-2), like the floating cup
CUP_RADIUS_M = 0.01  # suction cup at the tool tip
CUP_HEIGHT_M = 0.01
ARM_RGBA = (0.62, 0.66, 0.72, 1.0)
TOOL_RGBA = (0.2, 0.2, 0.22, 1.0)
PEDESTAL_M = 0.3  # a drawn (non-colliding) stand under the base, down to the floor
LINK_DENSITY_KG_M3 = 1500.0  # only matters for the contact forces the (kinematically driven) arm exerts


@dataclass(frozen=True)
class ArmNames:
    """Names in the spec: joints (6), link bodies (6), the tool body, its cup geom and tcp site."""

    joints: tuple[str, ...]
    links: tuple[str, ...]
    tool: str
    cup: str
    tcp_site: str
    base: str


def _quat_rx(angle: float) -> list[float]:
    return [math.cos(angle / 2.0), math.sin(angle / 2.0), 0.0, 0.0]


def add_robot(spec: mujoco.MjSpec, robot: Robot, base: BasePose = DEFAULT_BASE, *,
              contype: int = ARM_CONTYPE, conaffinity: int = ARM_CONAFFINITY) -> ArmNames:
    """Add ``robot`` at ``base`` (world frame) to ``spec``; returns the names used."""
    p = ARM_PREFIX
    root = spec.worldbody.add_body(name=f"{p}base", pos=[base.x, base.y, base.z],
                                   quat=[math.cos(base.yaw_rad / 2), 0.0, 0.0, math.sin(base.yaw_rad / 2)])
    root.add_geom(name=f"{p}pedestal", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.08, PEDESTAL_M / 2, 0.0],
                  pos=[0.0, 0.0, -PEDESTAL_M / 2], rgba=list(ARM_RGBA), contype=0, conaffinity=0, group=ARM_GEOM_GROUP)
    parent, pos, quat = root, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    joints, links = [], []
    dh = robot.dh
    common = dict(contype=contype, conaffinity=conaffinity, group=ARM_GEOM_GROUP, density=LINK_DENSITY_KG_M3)
    unit = 180.0 / math.pi if spec.compiler.degree else 1.0  # MjSpec angles are in degrees by default
    for i in range(robot.n_joints):
        body = parent.add_body(name=f"{p}link{i + 1}", pos=pos, quat=quat, gravcomp=1.0)
        body.add_joint(name=f"{p}j{i + 1}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0],
                       range=[robot.joint_min_rad[i] * unit, robot.joint_max_rad[i] * unit],
                       limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                       armature=0.1, damping=1.0)
        end = np.array([dh.a_m[i], 0.0, dh.d_m[i]])
        length = float(np.linalg.norm(end))
        r = robot.link_radius_m[i]
        if i == robot.n_joints - 1 and length > r:  # the last capsule ends flush with the flange
            end = end * (length - r) / length
        if length > 1e-9:
            body.add_geom(name=f"{p}link{i + 1}_g", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[r, 0.0, 0.0],
                          fromto=[0.0, 0.0, 0.0, *end.tolist()], rgba=list(ARM_RGBA), **common)
        joints.append(f"{p}j{i + 1}")
        links.append(f"{p}link{i + 1}")
        parent, pos, quat = body, [dh.a_m[i], 0.0, dh.d_m[i]], _quat_rx(dh.alpha_rad[i])
    tool = parent.add_body(name=f"{p}tool", pos=pos, quat=quat, gravcomp=1.0)
    rod_len = robot.tool_offset_m - CUP_HEIGHT_M
    tool.add_geom(name=f"{p}tool_rod", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[robot.tool_radius_m, rod_len / 2, 0.0],
                  pos=[0.0, 0.0, rod_len / 2], rgba=list(TOOL_RGBA), **common)
    tool.add_geom(name=f"{p}cup", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[CUP_RADIUS_M, CUP_HEIGHT_M / 2, 0.0],
                  pos=[0.0, 0.0, robot.tool_offset_m - CUP_HEIGHT_M / 2], rgba=list(TOOL_RGBA), **common)
    tool.add_site(name=f"{p}tcp", pos=[0.0, 0.0, robot.tool_offset_m], size=[0.004, 0.0, 0.0])
    return ArmNames(joints=tuple(joints), links=tuple(links), tool=f"{p}tool", cup=f"{p}cup",
                    tcp_site=f"{p}tcp", base=f"{p}base")


@dataclass(frozen=True)
class ArmIndex:
    """MuJoCo ids of a compiled arm: qpos/qvel addresses of the joints, geom ids, tool body, tcp site."""

    qpos_adr: np.ndarray
    qvel_adr: np.ndarray
    geoms: frozenset
    cup_geom: int
    tool_body: int
    tcp_site: int

    @classmethod
    def of(cls, model: mujoco.MjModel, names: ArmNames) -> "ArmIndex":
        jids = [model.joint(j).id for j in names.joints]
        bodies = {model.body(b).id for b in (*names.links, names.tool)}
        geoms = frozenset(g for g in range(model.ngeom) if int(model.geom_bodyid[g]) in bodies
                          and model.geom_contype[g] | model.geom_conaffinity[g])
        return cls(qpos_adr=np.array([model.jnt_qposadr[j] for j in jids]),
                   qvel_adr=np.array([model.jnt_dofadr[j] for j in jids]), geoms=geoms,
                   cup_geom=model.geom(names.cup).id, tool_body=model.body(names.tool).id,
                   tcp_site=model.site(names.tcp_site).id)
