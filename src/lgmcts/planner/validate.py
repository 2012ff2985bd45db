"""Plan validation: a geometric replay of a plan, independent of the search that made it.

For each action in order (numbered from 1), :func:`validate_plan` checks that

* the moved object exists and its ``from`` pose is where the object is (``FROM_POSE_TOL_M``,
  ``FROM_YAW_TOL_RAD``);
* nothing rests on the moved object when it is picked;
* an ``on`` target exists, is not the object itself, has nothing else on it, and the placed
  centre lies over the target's footprint;
* the placed footprint lies inside the workspace and overlaps no footprint except those of
  its support chain (:func:`lgmcts.scene.geometry.overlaps`: touching is allowed);

and finally that the arrangement passes every success check of the goals. No action may
pick up an object that a ``keep`` goal holds in place. The first
violation is reported with its action number.

>>> from lgmcts.planner.plan import FROM_POSE_TOL_M, FROM_YAW_TOL_RAD, Plan  # the tolerances: also importable from here
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.4, 0.0)),))
>>> validate_plan(s, None, Plan("solved", ())).ok
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point

from lgmcts.goals.model import GoalSet
from lgmcts.patterns import check_goals
from lgmcts.planner.plan import FROM_POSE_TOL_M, FROM_YAW_TOL_RAD, Plan  # the tolerances: also importable from here
from lgmcts.scene.geometry import (
    arrangement_problems,
    footprint_inside,
    object_footprint_at,
    overlap_area,
    overlaps,
    support_chain,
)
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import wrap_angle

SUPPORT_CONTAIN_TOL_M = 1e-6  # m: a stacked centre may lie this far outside the support's footprint


@dataclass(frozen=True)
class ValidationReport:
    """Verdict of :func:`validate_plan`.

    Attributes:
        ok: the plan is valid.
        action_index: 1-based number of the first offending action; None when the plan is
            valid or the violation is in the final arrangement.
        message: empty when ok; otherwise the first violation, with ids and numbers.
    """

    ok: bool
    action_index: int | None = None
    message: str = ""

    def describe(self) -> str:
        if self.ok:
            return "OK"
        where = f"action {self.action_index}" if self.action_index is not None else "final arrangement"
        return f"{where}: {self.message}"


def _fail(k: int | None, msg: str) -> ValidationReport:
    return ValidationReport(False, k, msg)


def validate_plan(scene: Scene, goals: GoalSet | None, plan: Plan) -> ValidationReport:
    """Replay ``plan`` on ``scene`` and report the first violation (see module docstring).

    Args:
        scene: the start scene.
        goals: the goals the final arrangement must satisfy, or None to check geometry only.
        plan: the actions, in execution order.

    Returns:
        A :class:`ValidationReport`.
    """
    ws = scene.workspace
    start = scene
    kept = set(goals.kept_objects) if goals is not None else set()
    for k, a in enumerate(plan.actions, start=1):
        if a.object in kept:
            return _fail(k, f"object {a.object} is picked up although a keep goal holds it in place")
        if not scene.has(a.object):
            return _fail(k, f"object {a.object} is not in the scene")
        obj = scene.obj(a.object)
        label = obj.describe()
        dist = math.hypot(a.from_pose.x - obj.pose.x, a.from_pose.y - obj.pose.y)
        dyaw = abs(wrap_angle(a.from_pose.yaw - obj.pose.yaw))
        if dist > FROM_POSE_TOL_M or dyaw > FROM_YAW_TOL_RAD:
            return _fail(k, f"{label} is at {_fmt(obj.pose.as_list())}, not at the action's 'from' "
                            f"{_fmt(a.from_pose.as_list())} ({dist * 1e3:.1f} mm, {math.degrees(dyaw):.1f} deg away)")
        on_top = scene.children(a.object)
        if on_top:
            names = ", ".join(scene.obj(i).describe() for i in on_top)
            return _fail(k, f"{label} is picked while {names} rests on it")
        footprint = object_footprint_at(obj, a.to_pose)
        chain: tuple[int, ...] = ()
        if a.on is not None:
            if not scene.has(a.on):
                return _fail(k, f"{label} is placed on object {a.on}, which is not in the scene")
            if a.on == a.object:
                return _fail(k, f"{label} is placed on itself")
            others = [i for i in scene.children(a.on) if i != a.object]
            if others:
                names = ", ".join(scene.obj(i).describe() for i in others)
                return _fail(k, f"{label} is placed on {scene.obj(a.on).describe()}, which has {names} on it")
            support = scene.obj(a.on)
            if not support.footprint.buffer(SUPPORT_CONTAIN_TOL_M).contains(Point(a.to_pose.x, a.to_pose.y)):
                return _fail(k, f"{label} is placed on {support.describe()} but its centre "
                                f"{_fmt([a.to_pose.x, a.to_pose.y])} is not over that object")
            chain = (a.on, *support_chain(scene, a.on))
        if not footprint_inside(ws, footprint):
            return _fail(k, f"{label} placed at {_fmt(a.to_pose.as_list())} leaves the workspace "
                            f"x {list(ws.x)}, y {list(ws.y)}")
        others = [o for o in scene.objects if o.id != a.object and o.id not in chain]
        hits = np.flatnonzero(overlaps(footprint, [o.footprint for o in others]))
        if len(hits):
            hit = others[int(hits[0])]
            return _fail(k, f"{label} placed at {_fmt(a.to_pose.as_list())} overlaps "
                            f"{hit.describe()} by {overlap_area(footprint, hit.footprint) * 1e6:.1f} mm^2")
        scene = scene.with_pose(a.object, a.to_pose, a.on)
        # the moved object's footprint is the one just checked (footprint_at of its shape at its
        # pose, as SceneObject.footprint computes it): later actions and the final check reuse it
        scene.obj(a.object).__dict__["footprint"] = footprint
    if goals is not None and len(goals):
        report = check_goals(goals, scene, start=start)  # the goals' checks (keep: against the start) and the arrangement's physical validity
        if not report.ok:
            return _fail(None, _first_problem(goals, report))
        return ValidationReport(True)
    problems = arrangement_problems(scene)
    if problems:
        return _fail(None, problems[0])
    return ValidationReport(True)


def _first_problem(goals: GoalSet, report) -> str:
    for g, res in zip(goals.goals, report.results):
        if not res.ok:
            return f"goal '{g.describe()}' is not met: {res.reason}"
    if report.problems:
        return str(report.problems[0])
    return "the goals are not met"


def _fmt(values) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in values) + "]"
