"""Exact footprint geometry on scenes: overlaps and workspace containment.

Two footprints *overlap* when their intersection area exceeds ``OVERLAP_AREA_TOL``;
touching edges are allowed. An object may overlap the objects in its own support chain
(it rests on them); any other overlap is a collision.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon

from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.shapes import footprint_at

OVERLAP_AREA_TOL = 1e-8  # m^2 (0.01 mm^2): intersection areas below this count as touching
CONTAINMENT_TOL = 1e-6  # m: footprints may poke this far outside the workspace (rounding)


def support_chain(scene: Scene, obj_id: int) -> tuple[int, ...]:
    """Ids below ``obj_id`` (its support, the support's support, ...), nearest first."""
    out: list[int] = []
    o = scene.obj(obj_id)
    while o.on is not None and o.on not in out and scene.has(o.on):
        out.append(o.on)
        o = scene.obj(o.on)
    return tuple(out)


def stacked_together(scene: Scene, a: int, b: int) -> bool:
    """True when one of the two rests (directly or not) on the other."""
    return b in support_chain(scene, a) or a in support_chain(scene, b)


def overlap_area(a: Polygon, b: Polygon) -> float:
    """Intersection area (m^2) of two footprints."""
    return float(shapely.area(shapely.intersection(a, b)))


def find_overlaps(scene: Scene) -> list[tuple[int, int, float]]:
    """Colliding pairs ``(id_a, id_b, area_m2)`` with ``id_a < id_b``, sorted.

    Pairs where one object rests on the other (directly or through a stack) are exempt.
    """
    objs = scene.objects
    if len(objs) < 2:
        return []
    polys = np.array([o.footprint for o in objs], dtype=object)
    tree = shapely.STRtree(polys)
    left, right = tree.query(polys, predicate="intersects")
    keep = left < right
    left, right = left[keep], right[keep]
    if len(left) == 0:
        return []
    areas = shapely.area(shapely.intersection(polys[left], polys[right]))
    out = []
    for i, j, area in zip(left, right, areas):
        if area <= OVERLAP_AREA_TOL:
            continue
        a, b = objs[i].id, objs[j].id
        if stacked_together(scene, a, b):
            continue
        out.append((min(a, b), max(a, b), float(area)))
    return sorted(out)


def footprint_inside(workspace: Workspace, footprint: Polygon) -> bool:
    """True when the footprint lies inside the workspace (within ``CONTAINMENT_TOL``)."""
    minx, miny, maxx, maxy = footprint.bounds
    t = CONTAINMENT_TOL
    return (
        minx >= workspace.x[0] - t
        and maxx <= workspace.x[1] + t
        and miny >= workspace.y[0] - t
        and maxy <= workspace.y[1] + t
    )


def objects_outside(scene: Scene) -> list[int]:
    """Ids whose footprint leaves the workspace."""
    return [o.id for o in scene.objects if not footprint_inside(scene.workspace, o.footprint)]


def collides_with(scene: Scene, footprint: Polygon, ignore: tuple[int, ...] = ()) -> list[int]:
    """Ids of objects whose footprint overlaps ``footprint`` (ignoring ``ignore``)."""
    hits = []
    for o in scene.objects:
        if o.id in ignore:
            continue
        if footprint.intersects(o.footprint) and overlap_area(footprint, o.footprint) > OVERLAP_AREA_TOL:
            hits.append(o.id)
    return hits


def arrangement_problems(scene: Scene) -> list[str]:
    """Human-readable reasons the arrangement is not physically valid (empty: valid).

    Checks that every footprint is inside the workspace and no two footprints overlap
    except an object and its support chain.
    """
    problems = []
    for oid in objects_outside(scene):
        problems.append(f"{scene.obj(oid).describe()} is outside the workspace")
    for a, b, area in find_overlaps(scene):
        problems.append(
            f"{scene.obj(a).describe()} overlaps {scene.obj(b).describe()} by {area * 1e6:.1f} mm^2"
        )
    return problems


def object_footprint_at(obj: SceneObject, pose) -> Polygon:
    """Footprint of ``obj`` if it stood at ``pose`` (world frame)."""
    return footprint_at(obj.shape, pose)
