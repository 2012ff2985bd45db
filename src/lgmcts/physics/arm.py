"""Arm mode: a UR5e (or another :class:`lgmcts.robot.Robot`) picks and places with its suction tool.

The arm is position-controlled, as industrial arms are: its joints follow the commanded
trajectory exactly (the commanded angles and speeds are imposed before every physics step,
gravity compensated), while objects are free bodies that the arm's capsules and tool push
when they touch. A move runs the sequence of :mod:`lgmcts.physics.gripper` (approach above
the object, descend until the cup touches, suction on, lift, carry at a safe height turning
to the planned yaw, lower until the object lands, release, retreat), but every straight-line
tool motion is a Cartesian path solved by closed-form IK on the arm's working branch at every
control step, time-parameterised so that no joint exceeds ``JOINT_SPEED_FRACTION`` of its
data-sheet speed limit and the tool no faster than the gripper's speeds.

Failures of their own (before the post-action checks):

* ``arm_collision``: an arm link or the tool rod touched an object or the table deeper than
  ``ARM_CONTACT_TOL_M`` (the suction cup touching objects is the gripper's business, as in
  gripper mode);
* ``unreachable``: a tool pose of the move has no IK solution within the joint limits, or
  the path would need a branch flip (a joint step over ``MAX_STEP_RAD`` in one control step).

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> from lgmcts.planner.plan import Action, Plan
>>> from lgmcts.physics import execute_plan
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.45, 0.0)),))
>>> p = Plan("solved", (Action(0, Pose2D(0.45, 0.0), Pose2D(0.55, 0.15, 0.5), None, "goal"),))
>>> execute_plan(s, p, mode="arm").success  # doctest: +SKIP
True
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from lgmcts.physics.base import MoveOutcome
from lgmcts.physics.gripper import (CARRY_CLEARANCE_M, HOVER_M, TRAVEL_SPEED_M_S, YAW_SPEED_RAD_S,
                                    GripperExecutor)
from lgmcts.physics.model import ARM, SimModel
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import ObjectState, owner_name
from lgmcts.robot.base import DEFAULT_BASE, BasePose, Robot
from lgmcts.robot.reach import ArmReach
from lgmcts.scene.pose import wrap_angle

JOINT_SPEED_FRACTION = 0.5  # of the data-sheet joint speed limits
ARM_CONTACT_TOL_M = 5e-4  # arm-object / arm-table overlap deeper than this is a collision (m)
WORK_Z_TOL_M = 1e-4  # the tool is at the working height within this (m)
MAX_STEP_RAD = 0.05  # largest joint change in one control step (a larger one is a branch flip)
CAMERA_AZIMUTH_DEG, CAMERA_ELEVATION_DEG, CAMERA_DISTANCE_M = 60.0, -35.0, 1.6  # pictures from the robot's right


class ArmFailure(Exception):
    """Raised inside a move; :meth:`ArmExecutor.move` turns it into a :class:`MoveOutcome`."""

    def __init__(self, code: str, reason: str):
        super().__init__(reason)
        self.code, self.reason = code, reason


class ArmSimulation(Simulation):
    """A :class:`Simulation` whose "gripper" is the arm's tool tip.

    ``q`` is the commanded configuration, imposed (with ``qd``) before every physics step.
    """

    def __init__(self, sm: SimModel, robot: Robot, base: BasePose, recorder=None) -> None:
        # deferred: robot.motion imports physics (cycle); only arm mode needs it
        from lgmcts.robot.model import ArmIndex, ArmNames

        names = ArmNames(joints=tuple(f"arm_j{i + 1}" for i in range(robot.n_joints)),
                         links=tuple(f"arm_link{i + 1}" for i in range(robot.n_joints)), tool="arm_tool",
                         cup="arm_cup", tcp_site="arm_tcp", base="arm_base")
        self.robot, self.base = robot, base
        self.arm = ArmIndex.of(sm.model, names)
        a, v = self.arm.qpos_adr, self.arm.qvel_adr  # hinge joints of one chain: contiguous addresses
        contiguous = bool((np.diff(a) == 1).all() and (np.diff(v) == 1).all())
        self._qpos = slice(int(a[0]), int(a[-1]) + 1) if contiguous else a
        self._qvel = slice(int(v[0]), int(v[-1]) + 1) if contiguous else v
        self.q = np.asarray(robot.home_rad, dtype=float).copy()
        self.qd = np.zeros(robot.n_joints)
        super().__init__(sm, recorder)
        self.data.qpos[self.arm.qpos_adr] = self.q
        mujoco.mj_forward(self.model, self.data)

    @property
    def camera_view(self) -> tuple:
        """``(lookat, azimuth_deg, elevation_deg, distance_m)`` of pictures: from the side, so that
        the arm (in front of the table) does not hide the table."""
        ws = self.sm.scene.workspace
        cx, cy = (ws.x[0] + ws.x[1]) / 2, (ws.y[0] + ws.y[1]) / 2
        lookat = ((cx + self.base.x) / 2, cy, 0.1)
        return lookat, CAMERA_AZIMUTH_DEG, CAMERA_ELEVATION_DEG, CAMERA_DISTANCE_M

    def command(self, q: np.ndarray, qd: np.ndarray) -> None:
        self.q, self.qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)

    def _impose(self) -> None:
        self.data.qpos[self._qpos] = self.q
        self.data.qvel[self._qvel] = self.qd

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self._impose()
            if self.recorder is None:
                mujoco.mj_step(self.model, self.data)
            else:
                super().step(1)
        self._impose()

    @property
    def gripper_pos(self) -> np.ndarray:
        return self.data.site_xpos[self.arm.tcp_site].copy()

    @property
    def tcp_yaw(self) -> float:
        x_axis = self.data.site_xmat[self.arm.tcp_site].reshape(3, 3)[:, 0]
        return math.atan2(float(x_axis[1]), float(x_axis[0]))

    def set_gripper(self, pos, yaw_rad: float) -> None:  # pragma: no cover - arm mode moves by joints
        raise NotImplementedError("the arm moves through ArmExecutor, not by teleporting its tool")

    def park_gripper(self) -> None:
        """Back to the home configuration (kinematically, for the end picture)."""
        self.command(np.asarray(self.robot.home_rad), np.zeros(self.robot.n_joints))
        self._impose()
        mujoco.mj_forward(self.model, self.data)


class ArmExecutor(GripperExecutor):
    """The arm with its suction tool; the pick-and-place sequence of :class:`GripperExecutor`.

    Args:
        rng: source of the optional placement noise.
        robot, base: the arm and its base pose (world frame).
    """

    mode = "arm"

    def __init__(self, rng: np.random.Generator, robot: Robot, base: BasePose = DEFAULT_BASE,
                 place_noise_m: float = 0.0) -> None:
        super().__init__(rng, place_noise_m=place_noise_m)
        self.robot, self.base = robot, base
        self.reach = ArmReach(robot, base)
        self._base_from_world = base.base_from_world()
        self._speed = np.asarray(robot.joint_speed_rad_s) * JOINT_SPEED_FRACTION
        self._yaw = None
        self._held: int | None = None

    # --- motion ----------------------------------------------------------------------
    def _path(self, sim: ArmSimulation, start, goal, yaw0: float, dyaw: float, n: int) -> np.ndarray:
        """Joint configurations ``(n, 6)`` along the straight tool line, branch-continuous from ``sim.q``."""
        f = np.arange(1, n + 1) / n
        pts = start[None, :] + f[:, None] * (goal - start)[None, :]
        yaw = yaw0 + f * dyaw
        c, sn = np.cos(yaw), np.sin(yaw)
        world = np.zeros((n, 4, 4))  # top-down tool poses, as lgmcts.robot.kinematics.top_down_tcp
        world[:, 0, 0], world[:, 0, 1], world[:, 1, 0], world[:, 1, 1] = c, sn, sn, -c
        world[:, 2, 2], world[:, 3, 3] = -1.0, 1.0
        world[:, :3, 3] = pts
        tcps = self._base_from_world @ world
        qs = self.reach.joints(tcps, sim.q)
        if np.isnan(qs).any():
            bad = pts[int(np.flatnonzero(np.isnan(qs).any(axis=1))[0])]
            raise ArmFailure("unreachable", f"the {self.robot.name} cannot reach the tool pose at x {bad[0]:.3f} m, "
                                            f"y {bad[1]:.3f} m, z {bad[2]:.3f} m.")
        prev = sim.q
        for k in range(n):  # 2 pi shifts relative to the previous step, not to the start
            qs[k] = prev + ((qs[k] - prev + math.pi) % (2 * math.pi) - math.pi)
            prev = qs[k]
        return qs

    def _go(self, sim: ArmSimulation, goal, yaw: float, speed: float, stop=None) -> bool:
        """Move the tool tip in a straight line to ``goal`` (3,) turning to ``yaw``; True if ``stop()`` fired."""
        start = sim.gripper_pos
        goal = np.asarray(goal, dtype=float)
        short = wrap_angle(yaw - self._yaw)
        # turn the short way round unless that would take wrist 3 past its limit; then the long way
        for dyaw in (short, short - math.copysign(2 * math.pi, short)):
            duration = max(float(np.linalg.norm(goal - start)) / speed, abs(dyaw) / YAW_SPEED_RAD_S)
            n = max(1, int(math.ceil(duration / sim.dt)))
            qs = self._path(sim, start, goal, self._yaw, dyaw, n)
            if self._within_limits(qs):
                break
        else:
            raise ArmFailure("unreachable", f"the {self.robot.name} cannot turn its tool to {math.degrees(yaw):.0f} deg "
                                            f"at x {goal[0]:.3f} m, y {goal[1]:.3f} m within its joint limits.")
        steps = np.abs(np.diff(np.vstack([sim.q, qs]), axis=0))
        slow = float(np.max(steps.max(axis=0) / (self._speed * sim.dt)))  # > 1: a joint would be too fast
        if slow > 1.0:
            n = int(math.ceil(n * slow))
            qs = self._path(sim, start, goal, self._yaw, dyaw, n)
            steps = np.abs(np.diff(np.vstack([sim.q, qs]), axis=0))
        if steps.max() > MAX_STEP_RAD:
            raise ArmFailure("unreachable", f"the {self.robot.name} would flip its joint branch on the way to "
                                            f"x {goal[0]:.3f} m, y {goal[1]:.3f} m, z {goal[2]:.3f} m (a singularity).")
        yaw0 = self._yaw
        prev = sim.q
        for k in range(n):
            self._yaw = yaw0 + (k + 1) / n * dyaw
            sim.command(qs[k], (qs[k] - prev) / sim.dt)
            prev = qs[k]
            sim.step(1)
            self._check_arm(sim)
            if stop is not None and stop():
                sim.command(sim.q, np.zeros_like(sim.q))
                return True
        sim.command(sim.q, np.zeros_like(sim.q))
        return False

    def _within_limits(self, qs: np.ndarray) -> bool:
        lo, hi = np.asarray(self.robot.joint_min_rad), np.asarray(self.robot.joint_max_rad)
        return bool(((qs >= lo - 1e-9) & (qs <= hi + 1e-9)).all())

    def _check_arm(self, sim: ArmSimulation) -> None:
        d = sim.data
        n = int(d.ncon)
        if n == 0:
            return
        own = sim.sm.geom_owner[np.asarray(d.contact.geom[:n])]
        rows = np.nonzero((own[:, 0] == ARM) ^ (own[:, 1] == ARM))[0]
        for r in rows:
            if -float(d.contact.dist[r]) <= ARM_CONTACT_TOL_M:
                continue
            other = int(own[r, 1] if own[r, 0] == ARM else own[r, 0])
            if other == self._held:  # the carried object is part of the tool
                continue
            g = int(d.contact.geom[r, 0] if own[r, 0] == ARM else d.contact.geom[r, 1])
            part = sim.model.geom(g).name.removeprefix("arm_").removesuffix("_g")
            raise ArmFailure("arm_collision", f"the {self.robot.name}'s {part} hit {owner_name(sim.sm.scene, other)} "
                                              f"at z {float(d.contact.pos[r, 2]):.3f} m.")

    # --- suction ---------------------------------------------------------------------
    def _attach(self, sim: Simulation, oid: int) -> None:
        super()._attach(sim, oid)
        self._held = oid

    def _release(self, sim: Simulation, oid: int) -> None:
        super()._release(sim, oid)
        self._held = None

    # --- the move --------------------------------------------------------------------
    def move(self, sim: ArmSimulation, action, states: dict[int, ObjectState]) -> MoveOutcome:
        if self._yaw is None:
            self._yaw = sim.tcp_yaw
        try:
            # The gripper travels no lower than it already is; the arm first comes down from its
            # home height to the working height (far poses are out of reach at the home height).
            work_z = max((s.top_z for s in states.values()), default=0.0) + HOVER_M + CARRY_CLEARANCE_M
            here = sim.gripper_pos
            if here[2] > work_z + WORK_Z_TOL_M:
                self._go(sim, [here[0], here[1], work_z], self._yaw, TRAVEL_SPEED_M_S)
            return super().move(sim, action, states)
        except ArmFailure as failure:
            for oid in sim.sm.ids:
                if sim.data.eq_active[sim.sm.weld[oid]]:
                    self._release(sim, oid)
            sim.command(sim.q, np.zeros_like(sim.q))
            return MoveOutcome(failure.code, failure.reason)
