"""The ``keep`` pattern: objects that must not move ("don't move the cup", "leave X where it is").

A keep goal names objects the plan must leave alone: the planner never picks them up (not
as a goal move, not to relocate them out of the way, not to unstack them), and they are
not part of any other goal's moved objects (checked by goal validation). An instruction
whose only goals are keep goals is valid and needs no action.

Success needs the start scene: :func:`check_keep` compares each kept object's pose and
support in the finished arrangement with the start (``KEEP_TOL_M``, ``KEEP_YAW_TOL_RAD``;
physics settling moves resting objects by far less). :func:`~lgmcts.patterns.check_goals`
calls it when given ``start=``; without a start scene the pattern's own :meth:`check`
cannot see motion and reports ``ok`` with ``metrics["start_known"] = False``.

>>> from lgmcts.goals import Goal
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, "cup", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.5, 0.0)),))
>>> check_keep(Goal("keep", (0,)), s, s.with_pose(0, Pose2D(0.5, 0.1))).reason
'object 0 moved 0.1000 m (kept in place; at most 0.010 m)'
"""

from __future__ import annotations

import math

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult, PatternSpec, PriorContext
from lgmcts.patterns.registry import resolve_registry
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import wrap_angle

KEEP_TOL_M = 0.01  # m: a kept object's centre may end this far from where it started
KEEP_YAW_TOL_RAD = 0.1  # rad: ... and turn this much

KEEP_PHRASES = ("keep in place", "do not move", "leave where it is", "leave alone", "do not touch",
                "without moving", "without touching", "stay where it is")


class KeepPattern(PatternSpec):
    """Objects that stay where they are (see the module docstring)."""

    name = "keep"
    key_phrases = KEEP_PHRASES
    min_objects = 1
    immovable = True

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return CheckResult(True, "", {"start_known": False})

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        raise NotImplementedError("keep goals have no prior: their objects are never placed")


def check_keep(goal: Goal, start: Scene, scene: Scene, *, tol_m: float = KEEP_TOL_M,
               yaw_tol_rad: float = KEEP_YAW_TOL_RAD) -> CheckResult:
    """Every kept object is within ``tol_m``/``yaw_tol_rad`` of its start pose, on the same support."""
    worst = 0.0
    for oid in goal.objects:
        a, b = start.obj(oid), scene.obj(oid)
        d = math.hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y)
        worst = max(worst, d)
        if d > tol_m:
            return CheckResult(False, f"object {oid} moved {d:.4f} m (kept in place; at most {tol_m:.3f} m)",
                               {"max_shift_m": worst, "start_known": True})
        turn = abs(wrap_angle(b.pose.yaw - a.pose.yaw))
        if turn > yaw_tol_rad:
            return CheckResult(False, f"object {oid} turned {math.degrees(turn):.1f} deg (kept in place; at most "
                                      f"{math.degrees(yaw_tol_rad):.1f} deg)", {"max_shift_m": worst,
                                                                               "start_known": True})
        if a.on != b.on:
            return CheckResult(False, f"object {oid} rests on {b.on if b.on is not None else 'the table'} instead of "
                                      f"{a.on if a.on is not None else 'the table'} (kept in place)",
                               {"max_shift_m": worst, "start_known": True})
    return CheckResult(True, "", {"max_shift_m": worst, "start_known": True})


def immovable_ids(goals, registry=None) -> frozenset[int]:
    """Ids that goals of immovable patterns (``keep``) forbid the planner to pick up."""
    reg = resolve_registry(registry)
    return frozenset(o for g in goals.goals if g.pattern in reg and getattr(reg.get(g.pattern), "immovable", False)
                     for o in g.objects)
