"""A simple lower bound on the number of pick-and-place actions any plan needs.

:func:`plan_lower_bound` counts objects that certainly have to move:

* tower members that do not rest on the member below them (and a tower base that rests on
  something): each must be picked at least once;
* every object above one of those: it must come off before the object below can be picked;
* one action for each goal that the start does not meet and whose objects (and anchor) are
  disjoint from the above and from the other goals counted this way (greedy, in goal order):
  some object of it must move, and no action counted elsewhere moves it.

Each counted action moves a different object, so no valid plan is shorter.

>>> from lgmcts.goals import Goal, GoalSet
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.3 + 0.1 * i, 0.0)) for i in range(3)))
>>> plan_lower_bound(s, GoalSet((Goal("tower", (0, 1, 2)),)))
2
"""

from __future__ import annotations

from lgmcts.goals.model import GoalSet
from lgmcts.patterns import check_goals, get_pattern
from lgmcts.scene.model import Scene


def must_move(scene: Scene, goals: GoalSet) -> set[int]:
    """Objects every valid plan moves at least once (see module docstring)."""
    out: set[int] = set()
    for g in goals.goals:
        if not getattr(get_pattern(g.pattern), "stacks", False):
            continue
        if scene.obj(g.objects[0]).on is not None:
            out.add(g.objects[0])
        for below, above in zip(g.objects, g.objects[1:]):
            if scene.obj(above).on != below:
                out.add(above)
    for o in list(out):
        out.update(scene.above(o))
    return out


def plan_lower_bound(scene: Scene, goals: GoalSet) -> int:
    """Fewest actions any valid plan from ``scene`` meeting ``goals`` can have (a lower bound)."""
    forced = must_move(scene, goals)
    report = check_goals(goals, scene)
    used = set(forced)
    extra = 0
    for g, res in zip(goals.goals, report.results):
        if res.ok:
            continue
        involved = set(g.objects) | ({g.anchor} if g.anchor is not None else set())
        if involved & used:
            continue
        used |= involved
        extra += 1
    return len(forced) + extra
