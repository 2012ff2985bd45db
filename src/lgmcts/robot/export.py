"""Robot programs from plans: the ``lgmcts.robot-plan/1`` JSON document and URScript.

``lgmcts.robot-plan/1`` (schema: :func:`robot_plan_json_schema`, ``lgmcts schema robot-plan``)::

    {"format": "lgmcts.robot-plan/1", "robot": "ur5e", "base_pose": [x, y, z, yaw_rad],
     "tool_offset_m": 0.12, "home": [6 joint angles],
     "actions": [{"index": 1, "object": 3, "purpose": "goal", "waypoints": [
        {"name": "approach", "joints": [6 rad], "tcp": [x, y, z, qw, qx, qy, qz], "suction": false,
         "motion": "movej"}, ...]}]}

``base_pose`` is the robot base (DH frame 0) in the scene's world frame; ``tcp`` is the tool
tip in the *base* frame; waypoint names and their meaning: :mod:`lgmcts.robot.motion`.

URScript (:func:`urscript`): one ``movej`` / ``movel`` per waypoint with the joint targets
(``movel`` given joint positions moves the tool tip in a straight line to their forward
kinematics, so the program does not depend on how the controller's Base frame is oriented),
the TCP set to the suction tip, and the suction on ``SUCTION_DIGITAL_OUT`` (standard digital
output 0: high = vacuum on).

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> from lgmcts.planner.plan import Action, Plan
>>> from lgmcts.robot import UR5E
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.45, 0.0)),))
>>> doc = robot_plan(s, Plan("solved", (Action(0, Pose2D(0.45, 0.0), Pose2D(0.55, 0.1), None, "goal"),)), UR5E)
>>> [w["name"] for w in doc["actions"][0]["waypoints"]]
['approach', 'grasp', 'lift', 'carry', 'place', 'release', 'retreat']
>>> "movel(" in urscript(doc)
True
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from lgmcts.outputs import write_atomic
from lgmcts.robot.base import DEFAULT_BASE, BasePose, Robot
from lgmcts.robot.motion import WAYPOINT_NAMES, plan_motions
from lgmcts.robot.reach import ArmReach
from lgmcts.scene.model import Scene

ROBOT_PLAN_FORMAT = "lgmcts.robot-plan/1"
SUCTION_DIGITAL_OUT = 0  # standard digital output driving the vacuum valve (high = on)
SUCTION_SETTLE_S = 0.3  # wait after switching the suction
MOVEJ_SPEED_RAD_S, MOVEJ_ACCEL_RAD_S2 = 0.8, 1.2  # conservative first-run speeds (limits: 3.14 rad/s)
MOVEL_SPEED_M_S, MOVEL_ACCEL_M_S2 = 0.25, 0.8  # straight tool lines in free space
CONTACT_SPEED_M_S = 0.05  # the last line onto the object or the support (grasp, place)


class _WaypointSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: Literal[WAYPOINT_NAMES]  # type: ignore[valid-type]
    joints: list[float] = Field(min_length=6, max_length=6, description="joint angles (rad)")
    tcp: list[float] = Field(min_length=7, max_length=7,
                             description="tool tip in the base frame: x, y, z (m), unit quaternion w, x, y, z")
    suction: bool = Field(description="suction state once this waypoint is reached")
    motion: Literal["movej", "movel"] = Field(description="joint interpolation or straight tool line to here")


class _ActionSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")
    index: int = Field(ge=1)
    object: int
    purpose: str
    waypoints: list[_WaypointSpec]


class RobotPlanSpec(BaseModel):
    """The ``lgmcts.robot-plan/1`` document."""

    model_config = ConfigDict(extra="forbid")
    format: Literal["lgmcts.robot-plan/1"]
    robot: str
    base_pose: list[float] = Field(min_length=4, max_length=4,
                                   description="robot base in the world frame: x, y, z (m), yaw (rad)")
    tool_offset_m: float = Field(gt=0, description="flange to suction tip along the flange z axis (m)")
    home: list[float] = Field(min_length=6, max_length=6, description="start and end configuration (rad)")
    actions: list[_ActionSpec]


def robot_plan_json_schema() -> dict:
    """The JSON Schema of ``lgmcts.robot-plan/1`` (printed by ``lgmcts schema robot-plan``)."""
    schema = RobotPlanSpec.model_json_schema()
    schema["$id"] = "https://lgmcts.dev/schema/robot-plan-1.json"
    schema["title"] = ROBOT_PLAN_FORMAT
    return schema


def robot_plan(scene: Scene, plan, robot: Robot, base: BasePose = DEFAULT_BASE) -> dict:
    """The ``lgmcts.robot-plan/1`` document of ``plan`` from ``scene``.

    Raises:
        ExecutionError: a waypoint is out of reach (see :func:`lgmcts.robot.motion.plan_motions`).
    """
    motions = plan_motions(scene, plan, ArmReach(robot, base))
    return {"format": ROBOT_PLAN_FORMAT, "robot": robot.name, "base_pose": [round(v, 9) for v in base.as_list()],
            "tool_offset_m": robot.tool_offset_m, "home": [float(v) for v in robot.home_rad],
            "actions": [{"index": m.index, "object": m.object, "purpose": m.purpose,
                         "waypoints": [{"name": w.name, "joints": [round(v, 9) for v in w.joints],
                                        "tcp": [round(v, 9) for v in w.tcp], "suction": w.suction,
                                        "motion": w.motion} for w in m.waypoints]}
                        for m in motions]}


def _vec(v) -> str:
    return "[" + ", ".join(f"{x:.6f}" for x in v) + "]"


def urscript(doc: dict) -> str:
    """A URScript program (text) for a ``lgmcts.robot-plan/1`` document."""
    x, y, z, yaw = doc["base_pose"]
    lines = [
        f"# lgmcts robot program for a {doc['robot']} ({ROBOT_PLAN_FORMAT}, {len(doc['actions'])} action(s))",
        "# Base calibration assumed: the robot base (DH frame 0, z up along joint 1) is at",
        f"#   x {x:.4f} m, y {y:.4f} m, z {z:.4f} m, yaw {math.degrees(yaw):.2f} deg in the scene's table frame",
        "#   (table frame: the scene file's world frame, z = 0 on the table top). See docs/robot.md.",
        f"# Tool: suction tip {doc['tool_offset_m']:.4f} m along the flange z axis (set_tcp below).",
        f"# Suction: standard digital output {SUCTION_DIGITAL_OUT}, high = vacuum on.",
        "# Targets are joint angles (rad); movel moves the tool tip in a straight line to their pose.",
        "# Run at reduced speed first, with the emergency stop at hand.",
        "def lgmcts_program():",
        f"  set_tcp(p[0.0, 0.0, {doc['tool_offset_m']:.4f}, 0.0, 0.0, 0.0])",
        f"  set_standard_digital_out({SUCTION_DIGITAL_OUT}, False)",
        f"  movej({_vec(doc['home'])}, a={MOVEJ_ACCEL_RAD_S2}, v={MOVEJ_SPEED_RAD_S})  # home",
    ]
    for act in doc["actions"]:
        lines.append(f"  # action {act['index']}: object {act['object']} ({act['purpose']})")
        suction = False
        for w in act["waypoints"]:
            if w["motion"] == "movej":
                cmd = f"movej({_vec(w['joints'])}, a={MOVEJ_ACCEL_RAD_S2}, v={MOVEJ_SPEED_RAD_S})"
            else:
                v = CONTACT_SPEED_M_S if w["name"] in ("grasp", "place", "release") else MOVEL_SPEED_M_S
                cmd = f"movel({_vec(w['joints'])}, a={MOVEL_ACCEL_M_S2}, v={v})"
            lines.append(f"  {cmd}  # {w['name']}")
            if w["suction"] != suction:
                lines.append(f"  set_standard_digital_out({SUCTION_DIGITAL_OUT}, {'True' if w['suction'] else 'False'})"
                             f"  # suction {'on' if w['suction'] else 'off'}")
                lines.append(f"  sleep({SUCTION_SETTLE_S})")
                suction = w["suction"]
    lines += [f"  movej({_vec(doc['home'])}, a={MOVEJ_ACCEL_RAD_S2}, v={MOVEJ_SPEED_RAD_S})  # home",
              "end", "", "lgmcts_program()", ""]
    return "\n".join(lines)


def save_robot_plan(doc: dict, path: str | Path, fmt: str = "json") -> str:
    """Write ``doc`` as JSON (``fmt="json"``) or URScript (``"urscript"``) to ``path``, atomically."""
    text = json.dumps(doc, indent=1) + "\n" if fmt == "json" else urscript(doc)
    return str(write_atomic(path, text))
