"""Cheap necessary conditions checked before searching: a goal set that fails one is infeasible.

These say "impossible" only when it is, with one documented exception: a spatial goal whose
anchor no goal moves and whose region is empty where the anchor stands is reported
infeasible, although moving the anchor first would make room (the planner never moves an
anchor to make room; it moves obstacles only to clear collisions, as Algorithm 1 does).
Everything subtler is left to the search's dead-end detection.

* start: an overlap or an object outside the workspace that no goal moves stays forever;
* area: the footprints that must stand on the table at the end (everything except tower
  members above the base and objects already stacked that no goal moves) cannot cover
  more than the workspace;
* fit: a goal whose first member has an all-zero prior cannot fit in the workspace at all
  (the curve priors put zero mass on first positions from which the pattern cannot fit);
  a spatial goal whose anchor no goal moves has no room when its region is empty;
* stacking: an object cannot rest on two different objects, nor on a shape whose centre
  (where the tower prior puts the next member) is off its own footprint (an L, say).
"""

from __future__ import annotations

from shapely.geometry import Point

from lgmcts.goals.model import GoalSet
from lgmcts.patterns.base import PriorContext
from lgmcts.scene.grid import Grid
from lgmcts.scene.geometry import find_overlaps, objects_outside
from lgmcts.scene.model import Scene
from lgmcts.planner.targets import SUPPORT_TOL_M


def infeasibility(scene: Scene, goals: GoalSet, grid: Grid) -> str | None:
    """A sentence explaining why ``goals`` cannot be met in ``scene``, or None if no reason was found."""
    from lgmcts.patterns import get_pattern

    stacked: set[int] = set()
    wants_on: dict[int, int] = {}
    for g in goals.goals:
        spec = get_pattern(g.pattern)
        if getattr(spec, "stacks", False):
            for below, above in zip(g.objects, g.objects[1:]):
                if wants_on.setdefault(above, below) != below:
                    return (f"object {above} would have to rest on both object {wants_on[above]} and "
                            f"object {below}.")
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
    for k, g in enumerate(goals.goals, start=1):
        spec = get_pattern(g.pattern)
        if spec.immovable:
            continue  # keep goals place nothing
        if g.anchor is not None:
            if g.anchor in moved:
                continue  # the region depends on where another goal puts the anchor
            for o in g.objects:
                if not float(spec.density(PriorContext(g, o, (), scene), grid).sum()) > 0.0:
                    return (f"goal #{k} ({g.describe()}) has no room: no position for "
                            f"{scene.obj(o).describe()} {' and '.join(g.relation)} of "
                            f"{scene.obj(g.anchor).describe()} lies inside the workspace while the anchor "
                            "stands where it is (no goal moves it, and the planner moves anchors only to "
                            "clear collisions, never to make room).")
            continue
        ctx = PriorContext(g, g.objects[0], (), scene)
        if spec.support(ctx) is not None:
            continue
        if not float(spec.density(ctx, grid).sum()) > 0.0:
            return (f"goal #{k} ({g.describe()}) cannot fit in the workspace x {list(scene.workspace.x)}, "
                    f"y {list(scene.workspace.y)} with objects of these sizes.")
    return None
