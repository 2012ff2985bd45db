"""The ``tower`` pattern: members stacked bottom to top in the goal's list order.

Prior: the first member (on the table) is uniform over the positions where every member's
bounding disc fits in the workspace (they all stand at its centre); every later member rests on the member below it
(:meth:`TowerPattern.support`), its density is a delta on the grid cell holding the
support's centre, and its yaw is the support's yaw. A member is :meth:`~TowerPattern.ready`
only when every member below it is placed.

Success: the first member is on the table (``on`` is None); every later member has ``on``
set to the member below and its centre within ``TOWER_TOL_M`` horizontally of that member's.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult, PatternSpec, PriorContext
from lgmcts.patterns.curve import DENSITY_CACHE_SIZE, frozen, member_centres
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

TOWER_TOL_M = 0.015  # m: horizontal offset of a member's centre from the one below

TOWER_PHRASES = (
    "tower", "a tower", "build a tower", "make a tower", "stack", "stack them", "stack them up",
    "stack the objects", "a stack", "in a stack", "pile", "pile them up", "a pile", "put them on top of each other",
    "on top of each other", "one on top of another", "stack one on another", "place each on top of the previous",
    "build a stack", "a vertical stack",
)


class TowerPattern(PatternSpec):
    """Members stacked in list order, the first on the table."""

    name = "tower"
    key_phrases = TOWER_PHRASES
    min_objects = 2
    ordered = True
    stacks = True

    def _level(self, goal: Goal, obj_id: int) -> int:
        return goal.objects.index(obj_id)

    def ready(self, goal: Goal, obj_id: int, placed_ids: tuple[int, ...], scene: Scene) -> bool:
        below = goal.objects[: self._level(goal, obj_id)]
        return all(b in placed_ids for b in below)

    def support(self, ctx: PriorContext) -> int | None:
        level = self._level(ctx.goal, ctx.obj_id)
        return None if level == 0 else ctx.goal.objects[level - 1]

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        below = self.support(ctx)
        if below is None:  # every member will stand at this centre: the widest must fit
            return _table_density(max(ctx.scene.obj(i).radius for i in ctx.goal.objects), grid)
        p = ctx.scene.pose(below)
        return _delta_density(p.x, p.y, grid)

    def yaw_hint(self, ctx: PriorContext) -> float | None:
        below = self.support(ctx)
        return None if below is None else float(ctx.scene.pose(below).yaw)

    def yaw(self, ctx: PriorContext, x: float, y: float, rng: np.random.Generator) -> float:
        hint = self.yaw_hint(ctx)
        return float(rng.uniform(-np.pi, np.pi)) if hint is None else hint

    def sample(self, ctx: PriorContext, rng: np.random.Generator) -> Pose2D:
        below = self.support(ctx)
        if below is not None:
            return ctx.scene.pose(below)
        ws, r = ctx.scene.workspace, max(ctx.scene.obj(i).radius for i in ctx.goal.objects)
        x = rng.uniform(ws.x[0] + r, max(ws.x[0] + r, ws.x[1] - r))
        y = rng.uniform(ws.y[0] + r, max(ws.y[0] + r, ws.y[1] - r))
        return Pose2D(float(x), float(y), self.yaw(ctx, x, y, rng))

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_tower(goal, scene)


@lru_cache(maxsize=64)
def _table_density(radius_m: float, grid: Grid) -> np.ndarray:
    """1 on cells whose every point keeps a disc of ``radius_m`` inside the workspace."""
    ws = grid.workspace
    m = radius_m + 0.5 * max(grid.dx, grid.dy)
    ok_x = (grid.xs >= ws.x[0] + m) & (grid.xs <= ws.x[1] - m)
    ok_y = (grid.ys >= ws.y[0] + m) & (grid.ys <= ws.y[1] - m)
    return frozen((ok_y[:, None] & ok_x[None, :]).astype(float))


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _delta_density(x: float, y: float, grid: Grid) -> np.ndarray:
    out = np.zeros(grid.shape)
    ws = grid.workspace
    if ws.contains_xy(x, y):
        i, j = grid.index_of(x, y)
        out[i, j] = 1.0
    return frozen(out)


def check_tower(goal: Goal, scene: Scene, tol_m: float = TOWER_TOL_M) -> CheckResult:
    """Each member rests on the one before it (``on`` set, centres within ``tol_m``); the first on the table."""
    pts = member_centres(goal, scene)
    ids = goal.objects
    offsets = [math.hypot(*(pts[k] - pts[k - 1])) for k in range(1, len(ids))]
    metrics = {"max_offset_m": max(offsets, default=0.0), "height": len(ids)}
    base = scene.obj(ids[0])
    if base.on is not None:
        return CheckResult(False, f"the bottom of the tower, object {ids[0]}, rests on object {base.on} "
                                  "instead of the table", metrics)
    for k in range(1, len(ids)):
        o = scene.obj(ids[k])
        if o.on != ids[k - 1]:
            where = "the table" if o.on is None else f"object {o.on}"
            return CheckResult(False, f"object {ids[k]} rests on {where}, not on object {ids[k - 1]} below it "
                                      "in the tower", metrics)
        if offsets[k - 1] > tol_m:
            return CheckResult(False, f"object {ids[k]} is {offsets[k - 1]:.4f} m off the centre of object "
                                      f"{ids[k - 1]} below it (tolerance {tol_m:.3f} m)", metrics)
    return CheckResult(True, "", metrics)
