"""Plans: ordered pick-and-place actions, and the ``lgmcts.plan/1`` file format.

>>> from lgmcts.scene import Pose2D
>>> a = Action(5, Pose2D(0.4, 0.1, 0.0), Pose2D(0.55, -0.2, 1.57), None, "unstack")
>>> plan_from_dict(plan_to_dict(Plan("solved", (a,)))).actions[0] == a
True
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from lgmcts.jsonfile import read_json_file
from lgmcts.errors import PlanFileError
from lgmcts.outputs import write_atomic
from lgmcts.scene import limits
from lgmcts.scene.limits import MAX_PLAN_ACTIONS
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D, wrap_angle

PLAN_FORMAT = "lgmcts.plan/1"
FROM_POSE_TOL_M = 1e-3  # m: an action's "from" may differ this much from the object's position (plan checks, validate_plan)
FROM_YAW_TOL_RAD = 1e-2  # rad: ... and this much from its yaw
PURPOSES = ("goal", "relocate", "unstack")
STATUSES = ("solved", "unsolved", "infeasible")

Purpose = Literal["goal", "relocate", "unstack"]


@dataclass(frozen=True)
class Action:
    """Move ``object`` from ``from_pose`` to ``to_pose``, resting on ``on`` (None: table).

    ``purpose`` is ``goal`` (a goal placement), ``relocate`` (clearing a goal slot) or
    ``unstack`` (clearing an object that something rests on).
    """

    object: int
    from_pose: Pose2D
    to_pose: Pose2D
    on: int | None
    purpose: Purpose

    def to_dict(self) -> dict:
        return {"object": self.object, "from": self.from_pose.as_list(), "to": self.to_pose.as_list(),
                "on": self.on, "purpose": self.purpose}


@dataclass(frozen=True)
class Plan:
    """An ordered action sequence with its search status and statistics."""

    status: str
    actions: tuple[Action, ...] = ()
    stats: dict = field(default_factory=dict)


def apply_action(scene: Scene, action: Action) -> Scene:
    """The scene after ``action`` (geometric replay only: no checks)."""
    return scene.with_pose(action.object, action.to_pose, action.on)


def apply_plan(scene: Scene, plan: Plan) -> Scene:
    for a in plan.actions:
        scene = apply_action(scene, a)
    return scene


def plan_to_dict(plan: Plan) -> dict:
    return {"format": PLAN_FORMAT, "status": plan.status,
            "actions": [a.to_dict() for a in plan.actions], "stats": dict(plan.stats)}


def _shown(value, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _pose(value, where: str) -> Pose2D:
    """``[x, y, yaw]`` of JSON numbers, finite and within :mod:`lgmcts.scene.limits`."""
    ok = (isinstance(value, list) and len(value) == 3
          and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value))
    if not ok:
        raise PlanFileError(f"{where}: expected [x, y, yaw] of three finite numbers, got {_shown(value)}.",
                            remedy="Give poses as three JSON numbers in metres and radians.")
    x, y, yaw = (float(v) for v in value)
    if max(abs(x), abs(y)) > limits.MAX_ABS_COORD_M or abs(yaw) > limits.MAX_ABS_YAW_RAD:
        raise PlanFileError(f"{where}: {value} is out of range (|x|, |y| at most {limits.MAX_ABS_COORD_M:g} m, "
                            f"|yaw| at most {limits.MAX_ABS_YAW_RAD:g} rad).",
                            remedy="Give poses in metres and radians, on the table.")
    return Pose2D(x, y, yaw)


def plan_from_dict(raw, *, source: str | None = None, scene: Scene | None = None) -> Plan:
    """Build a :class:`Plan` from decoded JSON, optionally checking ids against ``scene``."""
    w = f"{source}: " if source else ""
    if not isinstance(raw, dict) or raw.get("format") != PLAN_FORMAT:
        got = raw.get("format") if isinstance(raw, dict) else type(raw).__name__
        raise PlanFileError(f"{w}not a {PLAN_FORMAT} document (format {_shown(got)}).",
                            remedy=f'Plan files start with {{"format": "{PLAN_FORMAT}", ...}}.')
    status = raw.get("status", "solved")
    if status not in STATUSES:
        raise PlanFileError(f"{w}field 'status' is {_shown(status)}.", remedy=f"Use one of {list(STATUSES)}.")
    items = raw.get("actions")
    if not isinstance(items, list):
        raise PlanFileError(f"{w}field 'actions' must be a list.", remedy="List the actions in execution order.")

    if len(items) > MAX_PLAN_ACTIONS:
        raise PlanFileError(f"{w}the plan has {len(items)} actions, more than the limit of {MAX_PLAN_ACTIONS}.",
                            remedy="Split the plan.")
    actions = []
    for k, item in enumerate(items, start=1):
        where = f"{w}action {k}"
        if not isinstance(item, dict):
            raise PlanFileError(f"{where}: expected an object, got {_shown(item)}.", remedy="See the plan format.")
        obj = item.get("object")
        if not isinstance(obj, int) or isinstance(obj, bool) or obj < 0:
            raise PlanFileError(f"{where}, field 'object': {_shown(obj)} is not an object id.",
                                remedy="Use a non-negative JSON integer id from the scene (0, not \"0\").")
        on = item.get("on")
        if on is not None and (not isinstance(on, int) or isinstance(on, bool)):
            raise PlanFileError(f"{where}, field 'on': {_shown(on)} is not an object id or null.",
                                remedy="Use a JSON integer id (0, not \"0\") or null.")
        purpose = item.get("purpose", "goal")
        if purpose not in PURPOSES:
            raise PlanFileError(f"{where}, field 'purpose': {_shown(purpose)}.", remedy=f"Use one of {list(PURPOSES)}.")
        if scene is not None:
            for field_name, oid in (("object", obj), ("on", on)):
                if oid is not None and not scene.has(oid):
                    raise PlanFileError(f"{where}, field '{field_name}': object {oid} is not in the scene.",
                                        remedy=f"Use one of the scene's ids {list(scene.ids)}.")
        from_pose = _pose(item["from"], f"{where}, field 'from'") if "from" in item else (
            scene.pose(obj) if scene is not None else _pose(None, f"{where}, field 'from'"))
        actions.append(Action(obj, from_pose, _pose(item.get("to"), f"{where}, field 'to'"), on, purpose))
    stats = raw.get("stats", {})
    return Plan(status, tuple(actions), dict(stats) if isinstance(stats, dict) else {})


def check_plan_fits_scene(scene: Scene, plan: Plan, *, source: str | None = None) -> None:
    """Replay ``plan`` on ``scene`` and check that every action picks its object where it is.

    The ``from`` pose of action k must match the object's pose after actions 1..k-1 within
    the validator's tolerances (``FROM_POSE_TOL_M``, ``FROM_YAW_TOL_RAD``): a plan made for
    another scene is refused before anything executes it.

    Raises:
        PlanFileError: at the first mismatch, with the action number and both poses.
    """
    w = f"{source}: " if source else ""
    for k, a in enumerate(plan.actions, start=1):
        if not scene.has(a.object):
            raise PlanFileError(f"{w}action {k}, field 'object': object {a.object} is not in the scene.",
                                remedy=f"Use one of the scene's ids {list(scene.ids)}.")
        obj = scene.obj(a.object)
        dist = math.hypot(a.from_pose.x - obj.pose.x, a.from_pose.y - obj.pose.y)
        dyaw = abs(wrap_angle(a.from_pose.yaw - obj.pose.yaw))
        if dist > FROM_POSE_TOL_M or dyaw > FROM_YAW_TOL_RAD:
            where = "in the scene" if k == 1 else f"after action {k - 1}"
            raise PlanFileError(
                f"{w}action {k}, field 'from': {obj.describe()} is at "
                f"[{obj.pose.x:.4f}, {obj.pose.y:.4f}, {obj.pose.yaw:.3f}] {where}, not at "
                f"[{a.from_pose.x:.4f}, {a.from_pose.y:.4f}, {a.from_pose.yaw:.3f}] ({dist * 1e3:.1f} mm, "
                f"{math.degrees(dyaw):.1f} deg away): the plan was made for another scene.",
                remedy="Execute the plan with the scene it was planned for, or plan again for this scene.")
        if a.on is not None and not scene.has(a.on):
            raise PlanFileError(f"{w}action {k}, field 'on': object {a.on} is not in the scene.",
                                remedy=f"Use one of the scene's ids {list(scene.ids)} or null.")
        scene = apply_action(scene, a)


def load_plan(path: str | Path, scene: Scene | None = None) -> Plan:
    raw = read_json_file(path, PlanFileError, "plan")
    return plan_from_dict(raw, source=str(path), scene=scene)


def save_plan(plan: Plan, path: str | Path) -> None:
    """Write ``plan`` as a ``lgmcts.plan/1`` file, atomically (see :mod:`lgmcts.outputs`)."""
    write_atomic(path, json.dumps(plan_to_dict(plan), indent=1, allow_nan=False) + "\n")
