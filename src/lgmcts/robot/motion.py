"""The arm's waypoints for each action of a plan (what ``lgmcts export`` writes).

For one pick and place of an object, in the world frame (tcp = suction tip, pointing down):

==========  ===========================================================  ========  ======
waypoint    tool tip                                                     suction   motion
==========  ===========================================================  ========  ======
approach    above the grasp point at the travel height                   off       movej
grasp       on the object's top face at its grasp point (suction starts) on        movel
lift        back up to the travel height                                 on        movel
carry       above the target at the travel height, turned to its yaw     on        movel
place       the object's top face at the target (suction ends)           off       movel
release     ``RELEASE_M`` above the place pose (the cup lets go)         off       movel
retreat     back up to the travel height                                 off       movel
==========  ===========================================================  ========  ======

The travel height is ``approach_m`` above the lower of the pick and place top faces, and at
least :func:`~lgmcts.robot.reach.travel_clearance_height` (the carried object clears every
other object by ``TRAVEL_CLEARANCE_M``): within the verticals that
:meth:`~lgmcts.robot.reach.ArmReach.check` verified at both ends. The tool's yaw is the object's yaw at the pick and the
planned yaw at the place (the cup holds the object at a relative yaw of 0). Joint angles are
the closed-form IK solution on the arm's working branch (:class:`~lgmcts.robot.reach.ArmReach`)
nearest the previous waypoint; every movel is checked at ``LINE_SAMPLES`` points for a
branch-continuous solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lgmcts.errors import ExecutionError
from lgmcts.robot.kinematics import quat_wxyz
from lgmcts.robot.reach import MAX_JOINT_STEP_RAD, ArmReach, top_height, travel_clearance_height
from lgmcts.scene.model import Scene

WAYPOINT_NAMES = ("approach", "grasp", "lift", "carry", "place", "release", "retreat")
RELEASE_M = 0.01  # rise after switching the suction off (m)
LINE_SAMPLES = 20  # points checked along each straight tool line


@dataclass(frozen=True)
class Waypoint:
    """One arm waypoint.

    Attributes:
        name: one of ``WAYPOINT_NAMES``.
        joints: 6 joint angles (rad).
        tcp: tool-tip pose in the robot *base* frame, ``[x, y, z, qw, qx, qy, qz]`` (m, unit quaternion).
        suction: the suction state once this waypoint is reached.
        motion: ``"movej"`` (joint-space interpolation from the previous waypoint) or
            ``"movel"`` (straight tool line).
    """

    name: str
    joints: tuple[float, ...]
    tcp: tuple[float, ...]
    suction: bool
    motion: str


@dataclass(frozen=True)
class ActionMotion:
    """The waypoints of one plan action (``index`` 1-based, ``object`` id, ``purpose``)."""

    index: int
    object: int
    purpose: str
    waypoints: tuple[Waypoint, ...]


def plan_motions(scene: Scene, plan, reach: ArmReach) -> tuple[ActionMotion, ...]:
    """Waypoints of every action of ``plan`` from ``scene`` (planned poses, not simulated ones).

    Raises:
        ExecutionError: a waypoint or a straight line between two is out of the arm's reach
            (the message names the action, object and waypoint).
    """
    # deferred: physics imports the robot package (cycle) and MuJoCo
    from lgmcts.physics.grasp import suction_point
    from lgmcts.planner.plan import apply_action

    q = np.asarray(reach.robot.home_rad, dtype=float)
    out = []
    state = scene
    for k, a in enumerate(plan.actions, start=1):
        obj = state.obj(a.object)
        grasp_local = suction_point(obj.shape)
        frm = state.pose(a.object)
        gx, gy = (float(v) for v in frm.transform_points([grasp_local])[0])
        tx, ty = (float(v) for v in a.to_pose.transform_points([grasp_local])[0])
        z_pick = state.base_z(a.object) + obj.height
        z_place = top_height(state, a.object, a.on)
        # no higher than the verticals ArmReach.check verified at both ends
        travel = max(travel_clearance_height(state, a.object), min(z_pick, z_place) + reach.approach_m)
        y0, y1 = frm.yaw, a.to_pose.yaw
        spec = (("approach", gx, gy, travel, y0, False, "movej"), ("grasp", gx, gy, z_pick, y0, True, "movel"),
                ("lift", gx, gy, travel, y0, True, "movel"), ("carry", tx, ty, travel, y1, True, "movel"),
                ("place", tx, ty, z_place, y1, False, "movel"),
                ("release", tx, ty, z_place + RELEASE_M, y1, False, "movel"),
                ("retreat", tx, ty, travel, y1, False, "movel"))
        wps = []
        prev_xyz = None
        for name, x, y, z, yaw, suction, motion in spec:
            what = f"action {k} ({obj.describe()}), waypoint {name!r} at x {x:.3f} m, y {y:.3f} m, z {z:.3f} m"
            if motion == "movel" and prev_xyz is not None:
                q = _line(reach, prev_xyz, (x, y, z, yaw), q, what)
            else:
                sol = reach.joints(reach.tcp_in_base(x, y, z, yaw)[None], q)[0]
                if np.isnan(sol).any():
                    raise _unreachable(reach, what)
                q = sol
            t = reach.tcp_in_base(x, y, z, yaw)
            tcp = (*(float(v) for v in t[:3, 3]), *(float(v) for v in quat_wxyz(t[:3, :3])))
            wps.append(Waypoint(name, tuple(float(v) for v in q), tcp, suction, motion))
            prev_xyz = (x, y, z, yaw)
        out.append(ActionMotion(k, a.object, a.purpose, tuple(wps)))
        state = apply_action(state, a)
    return tuple(out)


def _line(reach: ArmReach, a, b, q0: np.ndarray, what: str) -> np.ndarray:
    """Joints at the end of the straight tool line from pose ``a`` to ``b`` ((x, y, z, yaw)),
    following the working branch from ``q0``. The tool turns the short way round unless that
    would take wrist 3 past its limit (then the long way)."""
    short = (b[3] - a[3] + math.pi) % (2 * math.pi) - math.pi
    flipped = False
    for dyaw in (short, short - math.copysign(2 * math.pi, short)):
        q = q0
        for f in np.linspace(0.0, 1.0, LINE_SAMPLES + 1)[1:]:
            x, y, z = (a[i] + f * (b[i] - a[i]) for i in range(3))
            sol = reach.joints(reach.tcp_in_base(x, y, z, a[3] + f * dyaw)[None], q)[0]
            if np.isnan(sol).any():
                raise _unreachable(reach, what)
            if np.abs(sol - q).max() > MAX_JOINT_STEP_RAD:
                flipped = True
                break
            q = sol
        else:
            return q
    assert flipped
    raise ExecutionError(f"the {reach.robot.name} would flip its joint branch on the straight line to {what}.",
                         remedy="Move the robot base (--robot-base) or re-plan with --robot so that "
                                "poses near singularities are avoided.")


def _unreachable(reach: ArmReach, what: str) -> ExecutionError:
    return ExecutionError(f"the {reach.robot.name} cannot reach {what} from its base at "
                          f"{[round(v, 3) for v in reach.base.as_list()]} (x, y, z m, yaw rad).",
                          remedy="Plan with `lgmcts plan --robot ur5e` (and the same --robot-base) so that every "
                                 "pose is reachable, or move the base.")
