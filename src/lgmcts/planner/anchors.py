"""Spatial goals with a choice of anchors ("behind one block"): which choices the planner tries.

A goal may list ``anchors`` (any one will do) instead of one ``anchor``. Choosing is a
planning question: :func:`anchor_resolutions` yields goal sets with one anchor per such goal,
most promising first, and :func:`lgmcts.planner.plan` plans each in turn until one is solved
(up to ``MAX_ANCHOR_TRIES``). Order per goal: candidates no goal moves first (an anchor that
stays put is easiest to plan around), then those with table room beyond them in the
relation's direction for the moved objects (their largest diameter plus
``ANCHOR_ROOM_MARGIN_M``), then by id; across goals, the product in that order.

>>> from lgmcts.goals import Goal, GoalSet
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.4, -0.38 + 0.3 * i)) for i in range(3)))
>>> [g.goals[0].anchor for g in anchor_resolutions(GoalSet((Goal("spatial", (2,), ("right",), None, (0, 1)),)), s)]
[1, 0]
"""

from __future__ import annotations

import itertools
from typing import Iterator

from lgmcts.goals.model import GoalSet
from lgmcts.scene.model import Scene

MAX_ANCHOR_TRIES = 8  # goal sets (anchor combinations) planned at most
ANCHOR_ROOM_MARGIN_M = 0.01  # m: slack beyond the moved objects' diameter wanted next to an anchor


def has_anchor_choices(goals: GoalSet) -> bool:
    return any(g.anchor is None and len(g.anchors) > 0 for g in goals.goals)


def _room_m(scene: Scene, obj_id: int, relation: tuple[str, ...]) -> float:
    p, ws = scene.pose(obj_id), scene.workspace
    beyond = {"left": ws.y[1] - p.y, "right": p.y - ws.y[0], "front": p.x - ws.x[0], "behind": ws.x[1] - p.x}
    return min(beyond[r] for r in relation if r in beyond) - scene.obj(obj_id).radius if relation else float("inf")


def ordered_anchors(goals: GoalSet, k: int, scene: Scene) -> tuple[int, ...]:
    """The candidate anchors of goal ``k``, most promising first (see module docstring)."""
    g = goals.goals[k]
    moved = set(goals.moved_objects)
    need = 2.0 * max((scene.obj(i).radius for i in g.objects), default=0.0) + ANCHOR_ROOM_MARGIN_M
    return tuple(sorted(g.anchor_choices, key=lambda a: (a in moved, _room_m(scene, a, g.relation) < need, a)))


def anchor_resolutions(goals: GoalSet, scene: Scene) -> Iterator[GoalSet]:
    """Goal sets with one anchor chosen for every goal that lists ``anchors``, best first."""
    per_goal = [ordered_anchors(goals, k, scene) if g.anchor is None and g.anchors else (None,)
                for k, g in enumerate(goals.goals)]
    for combo in itertools.islice(itertools.product(*per_goal), MAX_ANCHOR_TRIES):
        yield GoalSet(tuple(g if a is None else g.with_anchor(a) for g, a in zip(goals.goals, combo)))
