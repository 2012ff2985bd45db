"""Search states of the rearrangement domain and the exact geometric queries on them.

A :class:`PlanState` is a scene (poses and ``on`` support relations) plus, for each
requirement group (a goal), the members already at their goal pose in this branch, in the
order they were placed. Everything not yet placed is the remaining requirement list of the
paper. States are immutable and share their scene with the parent except for the moved
object; derived data (obstacle footprints, bounds) is computed once per state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np
import shapely
from shapely.geometry import Polygon

from lgmcts.scene.geometry import (CLEARANCE_TOL_M, CONTAINMENT_TOL, SURE_HIT_SLACK_M, inner_radius,
                                   overlaps)
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

Placed = tuple[tuple[tuple[int, Pose2D], ...], ...]  # per group: ((id, goal pose), ...) in placement order


@dataclass(frozen=True, eq=False)
class PlanState:
    """A node's state: the scene and, per requirement group, the placed members in order.

    Attributes:
        scene: the current scene (world frame, metres, radians).
        placed: ``placed[g]`` lists ``(id, pose)`` of group ``g``'s members at their goal pose,
            in placement order (the first two define a curve pattern's kappa).
        memo: per-state cache owned by the domain (groups that can be worked on, ...).
    """

    scene: Scene
    placed: Placed
    memo: dict = field(default_factory=dict, repr=False)

    def moved(self, obj_id: int, pose: Pose2D, on: int | None, placed: Placed) -> "PlanState":
        """The child state with ``obj_id`` at ``pose`` on ``on`` and ``placed`` as its placed members.

        The obstacle table and discs the parent has computed are reused with the moved object's
        row replaced (the other objects did not move), instead of being rebuilt from every object;
        the table (and so the moved footprint) only when the child's is first asked for.
        """
        scene = self.scene.with_pose(obj_id, pose, on)
        child = PlanState(scene, placed)
        k = scene.position_of(obj_id)
        o = scene.objects[k]
        parent = self.__dict__
        if "obstacle_table" in parent or "_table_from" in parent:
            child.__dict__["_table_from"] = (self, k)  # patched when first asked for: many states never are
        if "discs" in parent:
            centres, radii = parent["discs"]
            centres = centres.copy()
            centres[k] = (o.pose.x, o.pose.y)
            child.__dict__["discs"] = (centres, radii)
        if "inner_radii" in parent:  # shapes do not change
            child.__dict__["inner_radii"] = parent["inner_radii"]
        return child

    @cached_property
    def n_placed(self) -> int:
        return sum(len(p) for p in self.placed)

    @cached_property
    def placed_ids(self) -> tuple[frozenset[int], ...]:
        return tuple(frozenset(i for i, _ in p) for p in self.placed)

    @cached_property
    def key(self) -> tuple:
        """Exact identity: every pose and support, and the placed members of every group."""
        poses = tuple((o.id, o.pose.x, o.pose.y, o.pose.yaw, o.on) for o in self.scene.objects)
        return poses, tuple(tuple(i for i, _ in p) for p in self.placed)

    @cached_property
    def obstacle_table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(ids (n,), footprints (n,) object array, bounds (n, 4))`` of every object."""
        source = self.__dict__.pop("_table_from", None)
        if source is not None:  # the parent's table with the moved object's row replaced
            parent, k = source
            ids, polys, bounds = parent.obstacle_table
            fp = self.scene.objects[k].footprint
            polys, bounds = polys.copy(), bounds.copy()
            polys[k] = fp
            bounds[k] = shapely.bounds(fp)
            return ids, polys, bounds
        objs = self.scene.objects
        ids = np.array([o.id for o in objs], dtype=int)
        polys = np.array([o.footprint for o in objs], dtype=object)
        bounds = shapely.bounds(polys) if len(polys) else np.zeros((0, 4))
        return ids, polys, bounds

    @cached_property
    def discs(self) -> tuple[np.ndarray, np.ndarray]:
        """``(centres (n, 2), bounding radii (n,))`` of every object (m), scene order."""
        objs = self.scene.objects
        return (np.array([(o.pose.x, o.pose.y) for o in objs], dtype=float).reshape(-1, 2),
                np.array([o.radius for o in objs], dtype=float))

    @cached_property
    def inner_radii(self) -> tuple[float, ...]:
        """Radii (m) of the largest discs about each object's origin inside its footprint, scene order."""
        return tuple(inner_radius(o.shape) for o in self.scene.objects)


@lru_cache(maxsize=4096)
def _vertices(shape) -> np.ndarray:
    """Footprint vertices ``(k, 2)`` of ``shape`` in the object frame (m), read-only."""
    v = np.asarray(shape.footprint.exterior.coords)[:-1].copy()
    v.setflags(write=False)
    return v


def blockers(state: PlanState, obj_id: int, pose: Pose2D, *, ignore=(), clearance_m: float,
             ghosts: tuple[Polygon, ...] = ()) -> tuple[int, ...] | None:
    """Objects in the way of placing ``obj_id`` at ``pose``.

    Args:
        state: the current state.
        obj_id: the object to place (it and whatever rests on it never count).
        pose: the candidate pose (world frame).
        ignore: ids that may overlap (the support chain of a stacked placement).
        clearance_m: required gap (m) to every other footprint.
        ghosts: extra keep-out footprints (e.g. where another object is about to go); any of
            them being too close makes the pose unusable (returns None).

    Returns:
        None when the footprint leaves the workspace or meets a ghost; otherwise the ids (in
        scene order) of the objects that overlap it or come closer than ``clearance_m``.
    """
    scene = state.scene
    obj = scene.obj(obj_id)
    ws, t, r = scene.workspace, CONTAINMENT_TOL, obj.radius
    world = None
    if not (ws.x[0] <= pose.x - r and pose.x + r <= ws.x[1] and ws.y[0] <= pose.y - r and pose.y + r <= ws.y[1]):
        # the bounding disc leaves the table: the exact vertex bounds decide (inside the disc
        # every vertex is inside, rounding far below CONTAINMENT_TOL)
        world = _world_vertices(obj.shape, pose)
        lo, hi = world.min(axis=0), world.max(axis=0)
        if lo[0] < ws.x[0] - t or hi[0] > ws.x[1] + t or lo[1] < ws.y[0] - t or hi[1] > ws.y[1] + t:
            return None
    poly = None
    if ghosts and _near_bounds(pose, r + max(float(clearance_m), 0.0), ghosts):
        poly = shapely.polygons(_world_vertices(obj.shape, pose) if world is None else world)
        if overlaps(poly, ghosts, clearance_m=clearance_m).any():
            return None
    # bounding discs first: most candidates are nowhere near most objects
    centres, radii = state.discs
    d = np.hypot(centres[:, 0] - pose.x, centres[:, 1] - pose.y)
    near = np.flatnonzero(d < radii + r + clearance_m + CLEARANCE_TOL_M)
    if len(near):
        skip = {obj_id, *ignore}
        skip.update(scene.above(obj_id))
        objs = scene.objects
        near = [k for k in near.tolist() if objs[k].id not in skip]
    if len(near) == 0:
        return ()
    ids, polys, bounds = state.obstacle_table
    if clearance_m > CLEARANCE_TOL_M:
        # overlaps()'s clearance test on the few near objects, without its bounding-box filter
        # (a pair it would skip is farther apart than the clearance: the distance test fails too);
        # objects whose inner discs (inside both footprints) are already too close need no polygon
        limit = clearance_m - CLEARANCE_TOL_M
        sure_below = limit - SURE_HIT_SLACK_M + inner_radius(obj.shape)
        inner, dist = state.inner_radii, d.tolist()
        todo = [k for k in near if not dist[k] - inner[k] < sure_below]
        hit = set(near).difference(todo)
        if todo:
            if poly is None:
                poly = shapely.polygons(_world_vertices(obj.shape, pose) if world is None else world)
            close = shapely.distance(poly, polys[todo]) < limit
            hit.update(k for k, c in zip(todo, close.tolist()) if c)
        return tuple(int(ids[k]) for k in near if k in hit)
    if poly is None:
        poly = shapely.polygons(_world_vertices(obj.shape, pose) if world is None else world)
    near = np.array(near, dtype=int)
    hits = overlaps(poly, polys[near], clearance_m=clearance_m, bounds=bounds[near])
    return tuple(int(i) for i in ids[near][hits])


def _near_bounds(pose: Pose2D, reach_m: float, polys) -> bool:
    """Whether any of ``polys`` has its bounding box within ``reach_m`` of the centre's box: when
    none has, no footprint inside the bounding disc can meet them (overlaps() would skip them all)."""
    x, y = pose.x, pose.y
    for minx, miny, maxx, maxy in (p.bounds for p in polys):  # a ghost or two: no arrays
        if minx <= x + reach_m and maxx >= x - reach_m and miny <= y + reach_m and maxy >= y - reach_m:
            return True
    return False


def _world_vertices(shape, pose: Pose2D) -> np.ndarray:
    """Footprint vertices ``(k, 2)`` of ``shape`` at ``pose`` (world frame, m)."""
    c, s_ = math.cos(pose.yaw), math.sin(pose.yaw)
    v = _vertices(shape)
    world = np.empty_like(v)
    world[:, 0] = pose.x + c * v[:, 0] - s_ * v[:, 1]
    world[:, 1] = pose.y + s_ * v[:, 0] + c * v[:, 1]
    return world


def top_of_pile(scene: Scene, obj_id: int, exclude: int | None = None) -> tuple[int, ...]:
    """Objects above ``obj_id`` that can be picked now (nothing on them), scene order."""
    above = set(scene.above(obj_id))
    return tuple(o.id for o in scene.objects if o.id in above and o.id != exclude and scene.is_clear(o.id))
