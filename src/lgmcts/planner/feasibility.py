"""Cheap answers before searching: contradictions between goals, and necessary conditions.

Everything here is sound: a goal set is called contradictory or infeasible only when no
arrangement can meet it (the one argued rather than proven case is marked below). Everything
subtler is left to the search's dead-end detection. :func:`plan` first returns a zero-action
solution when the scene already meets the goals, so nothing here ever rejects such a scene.

Contradictions (:func:`contradiction`, raised as :class:`ContradictoryGoalsError`, a ``GoalError``
naming both goals; the CLI exits 2):

* (towers that put an object on two supports and spatial goals that contradict each other
  are already a ``GoalError`` of :func:`lgmcts.patterns.validate_goals`, which runs first);
* a circle whose members are all members of a line, with 4 or more members: the circle check
  wants them spread around the circle (largest angular gap 1.5 x 2 pi / n, at most 135 deg)
  at a radius of at least 4 cm, the line check wants every centre within 2 cm of one line.
  (Argued, and checked by a random search over 40,000 arrangements; not proven.)

Necessary conditions (:func:`infeasibility`, status ``infeasible``):

* start: an overlap or an object outside the workspace that no goal moves stays forever;
* area: the footprints that must stand on the table at the end (everything except tower
  members above the base and objects already stacked that no goal moves) cannot cover
  more than the workspace;
* no test of the priors: they are stricter than the success checks (an empty prior from
  the start proves nothing: a line of seven 8.5 cm boxes may already stand across the table,
  and an anchor with no room around it may be moved);
* stacking: a shape whose centre is off its own footprint (an L, say) cannot carry a tower
  member (the tower prior puts it on that centre).
"""

from __future__ import annotations

from shapely.geometry import Point

from lgmcts.errors import GoalError
from lgmcts.goals.model import GoalSet
from lgmcts.patterns import get_pattern
from lgmcts.patterns.base import PriorContext
from lgmcts.scene.grid import Grid
from lgmcts.scene.geometry import find_overlaps, objects_outside
from lgmcts.scene.model import Scene
from lgmcts.planner.target_model import SUPPORT_TOL_M


class ContradictoryGoalsError(GoalError):
    """Two goals cannot hold together (they share objects in incompatible ways); names both."""


def contradiction(goals: GoalSet) -> tuple[int, int, str] | None:
    """``(k1, k2, reason)`` for the first pair of goals (0-based) that cannot hold together, or None."""
    for k1, g1 in enumerate(goals.goals):
        for k2, g2 in enumerate(goals.goals):
            if g1.pattern == "circle" and g2.pattern == "line" and len(g1.objects) >= 4 and set(
                    g1.objects) <= set(g2.objects):
                return min(k1, k2), max(k1, k2), (f"objects {sorted(g1.objects)} cannot stand both in a line and "
                                                  "spread around a circle")
    return None


def check_contradictions(goals: GoalSet) -> None:
    """Raise :class:`ContradictoryGoalsError` naming both goals when two goals contradict each other."""
    found = contradiction(goals)
    if found is None:
        return
    k1, k2, why = found
    g1, g2 = goals.goals[k1], goals.goals[k2]
    raise ContradictoryGoalsError(
        f"goals #{k1 + 1} ({g1.describe()}) and #{k2 + 1} ({g2.describe()}) contradict each other: {why}.",
        remedy="Drop or change one of the two goals (or give them different objects).")


def infeasibility(scene: Scene, goals: GoalSet, grid: Grid) -> str | None:
    """A sentence explaining why ``goals`` cannot be met in ``scene``, or None if no reason was found."""
    stacked: set[int] = set()
    for g in goals.goals:
        spec = get_pattern(g.pattern)
        if getattr(spec, "stacks", False):
            for below, above in zip(g.objects, g.objects[1:]):
                stacked.add(above)
                if not scene.obj(below).shape.footprint.buffer(SUPPORT_TOL_M).contains(Point(0.0, 0.0)):
                    return (f"{scene.obj(below).describe()} cannot carry {scene.obj(above).describe()}: "
                            "a tower member rests on the centre of the one below, and this shape's centre "
                            "is not on its footprint.")
    moved = set(goals.moved_objects)
    for a, b, area in find_overlaps(scene):
        if a not in moved and b not in moved:
            return (f"the start scene is not a valid arrangement and no goal moves the objects involved: "
                    f"{scene.obj(a).describe()} overlaps {scene.obj(b).describe()} by {area * 1e6:.1f} mm^2 "
                    "(every success check needs a valid final arrangement).")
    for oid in objects_outside(scene):
        if oid not in moved:
            return (f"{scene.obj(oid).describe()} lies outside the workspace and no goal moves it (every "
                    "success check needs every footprint on the table).")
    table_area = 0.0
    for o in scene.objects:
        stays_stacked = o.on is not None and o.id not in moved
        if o.id not in stacked and not stays_stacked:
            table_area += o.shape.footprint.area
    if table_area > scene.workspace.area:
        return (f"the objects that must stand on the table cover {table_area:.3f} m^2, more than the "
                f"workspace's {scene.workspace.area:.3f} m^2.")
    return None



def prior_has_no_room(scene: Scene, goals: GoalSet, grid: Grid, fixed_ids: frozenset[int] = frozenset()) -> str | None:
    """Why the planner cannot even start a goal from ``scene``, or None.

    Not an infeasibility proof: the priors are stricter than the success checks (spacing rules,
    sectors), so a goal with an empty prior may still be achievable by other means; the planner
    just cannot build it. Checked: the first member of each unanchored planar goal has an
    all-zero prior; a spatial goal whose anchor may not be moved (``fixed_ids``) and that no
    goal moves has an empty region where the anchor stands.
    """
    moved = set(goals.moved_objects)
    for k, g in enumerate(goals.goals, start=1):
        spec = get_pattern(g.pattern)
        if spec.immovable:
            continue  # keep goals place nothing
        if g.anchor is not None:
            if g.anchor in moved or g.anchor not in fixed_ids:
                continue  # the planner may move the anchor to make room
            for o in g.objects:
                if not float(spec.density(PriorContext(g, o, (), scene), grid).sum()) > 0.0:
                    return (f"goal #{k} ({g.describe()}) has no room: no position for {scene.obj(o).describe()} "
                            f"{' and '.join(g.relation)} of {scene.obj(g.anchor).describe()} lies inside the "
                            "workspace, and the anchor must stay where it is.")
            continue
        ctx = PriorContext(g, g.objects[0], (), scene)
        if spec.support(ctx) is not None:
            continue
        if not float(spec.density(ctx, grid).sum()) > 0.0:
            return (f"goal #{k} ({g.describe()}) does not fit the planner's prior in the workspace x "
                    f"{list(scene.workspace.x)}, y {list(scene.workspace.y)} with objects of these sizes (its "
                    "spacing rule needs more room than the table has; the goal is not shown impossible).")
    return None
