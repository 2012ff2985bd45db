"""Plans: ordered pick-and-place actions, and the ``lgmcts.plan/1`` file format.

>>> from lgmcts.scene import Pose2D
>>> a = Action(5, Pose2D(0.4, 0.1, 0.0), Pose2D(0.55, -0.2, 1.57), None, "unstack")
>>> plan_from_dict(plan_to_dict(Plan("solved", (a,)))).actions[0] == a
True
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from lgmcts.jsonfile import read_json_file
from lgmcts.errors import PlanFileError
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

PLAN_FORMAT = "lgmcts.plan/1"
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


def _pose(value, where: str) -> Pose2D:
    try:
        if len(value) != 3:
            raise ValueError
        return Pose2D.from_list(value)
    except (TypeError, ValueError):
        raise PlanFileError(f"{where}: expected [x, y, yaw], got {value!r}.",
                            remedy="Give poses as three numbers in metres and radians.") from None


def plan_from_dict(raw, *, source: str | None = None, scene: Scene | None = None) -> Plan:
    """Build a :class:`Plan` from decoded JSON, optionally checking ids against ``scene``."""
    w = f"{source}: " if source else ""
    if not isinstance(raw, dict) or raw.get("format") != PLAN_FORMAT:
        got = raw.get("format") if isinstance(raw, dict) else type(raw).__name__
        raise PlanFileError(f"{w}not a {PLAN_FORMAT} document (format {got!r}).",
                            remedy=f'Plan files start with {{"format": "{PLAN_FORMAT}", ...}}.')
    status = raw.get("status", "solved")
    if status not in STATUSES:
        raise PlanFileError(f"{w}field 'status' is {status!r}.", remedy=f"Use one of {list(STATUSES)}.")
    items = raw.get("actions")
    if not isinstance(items, list):
        raise PlanFileError(f"{w}field 'actions' must be a list.", remedy="List the actions in execution order.")
    actions = []
    for k, item in enumerate(items, start=1):
        where = f"{w}action {k}"
        if not isinstance(item, dict):
            raise PlanFileError(f"{where}: expected an object, got {item!r}.", remedy="See the plan format.")
        obj = item.get("object")
        if not isinstance(obj, int) or isinstance(obj, bool) or obj < 0:
            raise PlanFileError(f"{where}, field 'object': {obj!r} is not an object id.",
                                remedy="Use a non-negative integer id from the scene.")
        on = item.get("on")
        if on is not None and (not isinstance(on, int) or isinstance(on, bool)):
            raise PlanFileError(f"{where}, field 'on': {on!r} is not an object id or null.", remedy="Use an id or null.")
        purpose = item.get("purpose", "goal")
        if purpose not in PURPOSES:
            raise PlanFileError(f"{where}, field 'purpose': {purpose!r}.", remedy=f"Use one of {list(PURPOSES)}.")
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


def load_plan(path: str | Path, scene: Scene | None = None) -> Plan:
    raw = read_json_file(path, PlanFileError, "plan")
    return plan_from_dict(raw, source=str(path), scene=scene)


def save_plan(plan: Plan, path: str | Path) -> None:
    Path(path).write_text(json.dumps(plan_to_dict(plan), indent=1) + "\n", encoding="utf-8")
