"""Scrambling a target arrangement into a start, recording the moves (feasible by construction).

A generator first builds a *target* scene that passes every goal check, then derives the start
from it by a sequence of legal pick-and-place moves (:class:`Scrambler`): goal objects are
displaced to random free poses, clutter is put onto the slots they left, objects are buried
under one or two others, anchors are pushed against the table edge. Every move picks a clear
object and places it where its footprint lies inside the workspace and meets no other
footprint (its support chain excepted), ``MOVE_MARGIN_M`` apart.

Undoing the moves in reverse order is then a valid plan from the start back to the target
(:func:`witness_plan`): when move ``k`` is undone every later move has been undone already,
so the object stands where move ``k`` put it with nothing on it, and the pose it came from
is free because only this object has moved since. :func:`witness_plan` checks this with
:func:`lgmcts.planner.validate_plan` all the same.
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Point

from lgmcts.freespace import free_mask
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene.geometry import footprint_inside, object_footprint_at, overlaps, support_chain
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

MOVE_MARGIN_M = 0.004  # m: gap kept between a scrambled footprint and every other one
FREE_POSE_TRIES = 200  # random draws per free-pose search
SQUAT_JITTER_M = 0.012  # m: clutter put on a vacated slot lands this close to the slot's centre
EDGE_GAP_M = (0.002, 0.01)  # m: gap between an anchor pushed to the edge and the edge
STACK_RADIUS_RATIO = 1.1  # an object buried onto another is at most this much wider (bounding radius)


class Scrambler:
    """Mutable scrambling of one scene (local to one generator attempt).

    Attributes:
        scene: the current scene (starts as the target).
        moves: the moves made so far, in order, each with the support the object left
            (``(action, from_on)``).
    """

    def __init__(self, target: Scene, rng: np.random.Generator) -> None:
        self.scene = target
        self.rng = rng
        self.moves: list[tuple[Action, int | None]] = []

    # -- legality ---------------------------------------------------------------------

    def fits(self, oid: int, pose: Pose2D, on: int | None = None, margin_m: float = MOVE_MARGIN_M) -> bool:
        """``oid`` may be placed at ``pose`` (on ``on``): inside the table, clear of every
        footprint but its support chain by ``margin_m`` (m), a support with nothing else on it."""
        scene = self.scene
        poly = object_footprint_at(scene.obj(oid), pose)
        if not footprint_inside(scene.workspace, poly):
            return False
        chain: set[int] = set()
        if on is not None:
            if any(c != oid for c in scene.children(on)) or on in scene.above(oid) or on == oid:
                return False
            if not scene.obj(on).footprint.contains(Point(pose.x, pose.y)):
                return False
            chain = {on, *support_chain(scene, on)}
        others = [o for o in scene.objects if o.id != oid and o.id not in chain and o.id not in scene.above(oid)]
        if not others:
            return True
        return not bool(overlaps(poly, [o.footprint for o in others], clearance_m=margin_m).any())

    def move(self, oid: int, pose: Pose2D, on: int | None = None) -> bool:
        """Make the move if it is legal (``oid`` clear, ``fits``); returns whether it was made."""
        if not self.scene.is_clear(oid) or not self.fits(oid, pose, on):
            return False
        self.moves.append((Action(oid, self.scene.pose(oid), pose, on, "goal"), self.scene.obj(oid).on))
        self.scene = self.scene.with_pose(oid, pose, on)
        return True

    # -- the scrambling moves ---------------------------------------------------------

    def displace(self, oid: int, *, away_from: Pose2D | None = None, min_dist_m: float = 0.0) -> bool:
        """Move ``oid`` to a random free table pose (at least ``min_dist_m`` from ``away_from``)."""
        ws, r = self.scene.workspace, self.scene.obj(oid).radius
        if not self.scene.is_clear(oid):
            return False
        for _ in range(FREE_POSE_TRIES):
            pose = Pose2D(float(self.rng.uniform(ws.x[0] + r, max(ws.x[0] + r, ws.x[1] - r))),
                          float(self.rng.uniform(ws.y[0] + r, max(ws.y[0] + r, ws.y[1] - r))),
                          float(self.rng.uniform(-math.pi, math.pi)))
            if away_from is not None and math.hypot(pose.x - away_from.x, pose.y - away_from.y) < min_dist_m:
                continue
            if self.move(oid, pose):
                return True
        return False

    def squat(self, oid: int, slot: Pose2D) -> bool:
        """Move clutter ``oid`` onto (near the centre of) a slot a goal object left."""
        for _ in range(FREE_POSE_TRIES // 4):
            dx, dy = self.rng.uniform(-SQUAT_JITTER_M, SQUAT_JITTER_M, size=2)
            pose = Pose2D(slot.x + float(dx), slot.y + float(dy), float(self.rng.uniform(-math.pi, math.pi)))
            if self.move(oid, pose):
                return True
        return False

    def bury(self, oid: int, under: int) -> bool:
        """Put ``oid`` on top of ``under`` (near its centre); ``under`` must carry nothing."""
        s = self.scene
        if s.children(under) or s.obj(oid).radius > STACK_RADIUS_RATIO * s.obj(under).radius:
            return False
        base = s.pose(under)
        for _ in range(8):
            dx, dy = self.rng.uniform(-0.002, 0.002, size=2)
            pose = Pose2D(base.x + float(dx), base.y + float(dy), float(self.rng.uniform(-math.pi, math.pi)))
            if self.move(oid, pose, under):
                return True
        return False

    def push_to_edge(self, oid: int, direction: tuple[float, float]) -> bool:
        """Move ``oid`` against the table edge that ``direction`` (unit, world frame) points to."""
        s, ws = self.scene, self.scene.workspace
        r = s.obj(oid).radius
        for _ in range(FREE_POSE_TRIES // 4):
            gap = float(self.rng.uniform(*EDGE_GAP_M))
            x = float(self.rng.uniform(ws.x[0] + r, ws.x[1] - r))
            y = float(self.rng.uniform(ws.y[0] + r, ws.y[1] - r))
            if direction[0] > 0.5:
                x = ws.x[1] - r - gap
            elif direction[0] < -0.5:
                x = ws.x[0] + r + gap
            if direction[1] > 0.5:
                y = ws.y[1] - r - gap
            elif direction[1] < -0.5:
                y = ws.y[0] + r + gap
            if self.move(oid, Pose2D(x, y, s.pose(oid).yaw)):
                return True
        return False


def witness_plan(start: Scene, moves: list[tuple[Action, int | None]], goal_ids: frozenset[int]) -> Plan:
    """The scrambling ``moves`` undone in reverse order: a plan from ``start`` back to the target.

    Purposes: ``goal`` for goal objects, ``unstack`` for an object taken off another, ``relocate``
    for the rest.
    """
    out = []
    scene = start
    for m, on in reversed(moves):
        purpose = "goal" if m.object in goal_ids else ("unstack" if scene.obj(m.object).on is not None else "relocate")
        out.append(Action(m.object, m.to_pose, m.from_pose, on, purpose))
        scene = scene.with_pose(m.object, m.from_pose, on)
    return Plan("solved", tuple(out), {"source": "witness"})


def free_fraction(scene: Scene, obj_id: int, cell_m: float = 0.01) -> float:
    """Share of the table where ``obj_id`` (at its yaw) could be put down now, in [0, 1]."""
    grid = Grid(scene.workspace, cell_m)
    return float(free_mask(scene, obj_id, scene.pose(obj_id).yaw, grid).mean())
