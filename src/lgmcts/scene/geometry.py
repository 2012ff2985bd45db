"""Exact footprint geometry: footprints at poses, the overlap test, workspace containment.

The one test for "these footprints collide" is :func:`overlaps` (vectorised over shapely
arrays): without a clearance two footprints *overlap* when their intersection area exceeds
``OVERLAP_AREA_TOL`` (touching edges are allowed); with ``clearance_m > 0`` they collide
when they come closer than the clearance (by more than ``CLEARANCE_TOL_M``). The one way to
place a shape is :func:`footprint_at`. On scenes, an object may overlap the objects in its
own support chain (it rests on them); any other overlap is a collision (:func:`find_overlaps`).

>>> from lgmcts.scene.pose import Pose2D
>>> from lgmcts.scene.shapes import Box
>>> a = footprint_at(Box((0.04, 0.04, 0.04)), Pose2D(0.5, 0.0, 0.0))
>>> others = [footprint_at(Box((0.04, 0.04, 0.04)), Pose2D(0.5 + dx, 0.0, 0.0)) for dx in (0.03, 0.04, 0.045)]
>>> overlaps(a, others).tolist()  # overlapping, touching, 5 mm apart
[True, False, False]
>>> overlaps(a, others, clearance_m=0.01).tolist()
[True, True, True]
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, Sequence

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from lgmcts.scene.shapes import Shape, footprint_vertices

if TYPE_CHECKING:  # geometry sits below the scene model (the model's footprints use footprint_at)
    from lgmcts.scene.model import Scene, SceneObject, Workspace

OVERLAP_AREA_TOL = 1e-8  # m^2 (0.01 mm^2): intersection areas below this count as touching
CLEARANCE_TOL_M = 1e-9  # m: with a clearance, distances this much below it still count as clear
CONTAINMENT_TOL = 1e-6  # m: footprints may poke this far outside the workspace (rounding)
SURE_HIT_SLACK_M = 1e-9  # m: inner discs this much closer than a clearance surely collide (rounding margin)


def footprint_at(shape: Shape, pose) -> Polygon:
    """World-frame footprint of ``shape`` at ``pose`` (a :class:`~lgmcts.scene.pose.Pose2D`).

    >>> from lgmcts.scene.pose import Pose2D
    >>> from lgmcts.scene.shapes import Box
    >>> [round(v, 6) for v in footprint_at(Box((0.04, 0.02, 0.03)), Pose2D(0.5, 0.1, 0.0)).bounds]
    [0.48, 0.09, 0.52, 0.11]
    """
    return shapely.polygons(pose.transform_points(footprint_vertices(shape)))


def overlapping(a, b, *, clearance_m: float = 0.0) -> np.ndarray:
    """Elementwise :func:`overlaps` of two broadcastable arrays of polygons (bool array).

    >>> from shapely.geometry import box
    >>> overlapping([box(0, 0, 1, 1)], [box(0.5, 0, 1.5, 1)]).tolist()
    [True]
    """
    a, b = np.asarray(a, dtype=object), np.asarray(b, dtype=object)
    if clearance_m > CLEARANCE_TOL_M:  # footprints overlapping by any area are at distance 0
        return np.asarray(shapely.distance(a, b) < clearance_m - CLEARANCE_TOL_M, dtype=bool)
    return np.asarray(shapely.area(shapely.intersection(a, b)) > OVERLAP_AREA_TOL, dtype=bool)


def overlaps(poly: Polygon, polys: Sequence[Polygon] | np.ndarray, *, clearance_m: float = 0.0,
             bounds: np.ndarray | None = None) -> np.ndarray:
    """Which of ``polys`` collide with ``poly``: a bool array of shape ``(len(polys),)``.

    Without a clearance (``clearance_m == 0``) a polygon collides when its intersection with
    ``poly`` has an area above ``OVERLAP_AREA_TOL`` (m^2): touching is not overlapping. With
    ``clearance_m > 0`` (m) it also collides when it comes closer than ``clearance_m``
    (distances up to ``CLEARANCE_TOL_M`` below the clearance still count as clear). A larger
    clearance never frees a polygon. Polygons whose bounding boxes are farther apart than the
    clearance are skipped without exact geometry; ``bounds`` (``(len(polys), 4)``, as
    ``shapely.bounds(polys)``) may be passed when the caller already has them.

    >>> from shapely.geometry import box
    >>> unit = box(0, 0, 1, 1)
    >>> overlaps(unit, [box(0.5, 0.5, 2, 2), box(1, 0, 2, 1), box(1.1, 0, 2, 1)]).tolist()
    [True, False, False]
    >>> overlaps(unit, [box(1.1, 0, 2, 1)], clearance_m=0.2).tolist()
    [True]
    """
    polys = np.asarray(polys, dtype=object).reshape(-1)
    out = np.zeros(len(polys), dtype=bool)
    if len(polys) == 0:
        return out
    c = max(float(clearance_m), 0.0)
    minx, miny, maxx, maxy = poly.bounds
    b = shapely.bounds(polys) if bounds is None else bounds
    near = np.flatnonzero((b[:, 0] <= maxx + c) & (b[:, 2] >= minx - c) & (b[:, 1] <= maxy + c) & (b[:, 3] >= miny - c))
    if len(near) and not c > CLEARANCE_TOL_M:  # the area test only where the footprints meet at all
        near = near[shapely.intersects(poly, polys[near])]
    if len(near):
        out[near] = overlapping(poly, polys[near], clearance_m=c)
    return out


@lru_cache(maxsize=4096)
def inner_radius(shape: Shape) -> float:
    """Radius (m) of the largest disc about the object's origin inside its footprint (0 when the
    origin is not inside it, e.g. an L). Two footprints whose such discs (at their poses) come
    closer than ``clearance_m - CLEARANCE_TOL_M - SURE_HIT_SLACK_M`` surely collide with that
    clearance: the exact test needs no polygon for them.

    >>> from lgmcts.scene.shapes import Box
    >>> round(inner_radius(Box((0.04, 0.06, 0.03))), 6)
    0.02
    """
    fp, origin = shape.footprint, Point(0.0, 0.0)
    return float(fp.exterior.distance(origin)) if fp.contains(origin) else 0.0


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
    """Colliding pairs ``(id_a, id_b, area_m2)`` with ``id_a < id_b``, sorted (the :func:`overlaps` test).

    Pairs where one object rests on the other (directly or through a stack) are exempt.
    """
    objs = scene.objects
    if len(objs) < 2:
        return []
    polys = np.array([o.footprint for o in objs], dtype=object)
    left, right = shapely.STRtree(polys).query(polys, predicate="intersects")
    keep = left < right
    left, right = left[keep], right[keep]
    hit = overlapping(polys[left], polys[right])
    left, right = left[hit], right[hit]
    areas = shapely.area(shapely.intersection(polys[left], polys[right]))
    out = []
    for i, j, area in zip(left, right, areas):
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
    """Ids (scene order) of objects whose footprint :func:`overlaps` ``footprint`` (ignoring ``ignore``)."""
    objs = [o for o in scene.objects if o.id not in ignore]
    hits = overlaps(footprint, [o.footprint for o in objs])
    return [o.id for o, h in zip(objs, hits) if h]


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
