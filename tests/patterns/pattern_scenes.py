"""Small scenes and a sequential sampler shared by the pattern tests."""

from __future__ import annotations

import math

import numpy as np

from lgmcts.goals import Goal
from lgmcts.patterns import PriorContext, get_pattern
from lgmcts.patterns.curve import sample_from_density
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
BLOCK = Box((0.04, 0.04, 0.04))
BIG_BLOCK = Box((0.05, 0.05, 0.05))
CAN = Cylinder(0.03, 0.08)
L_PRISM = Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02)), 0.02)
SHAPES = (BIG_BLOCK, CAN, L_PRISM, BLOCK, Box((0.06, 0.03, 0.04)))


def scene_at(points, shape=BLOCK, *, on=None, yaws=None, shapes=None) -> Scene:
    """Objects 0..n-1 at ``points`` (m); ``on[k]`` the support of object k (None: table)."""
    objs = []
    for k, (x, y) in enumerate(points):
        shp = shapes[k] if shapes is not None else shape
        yaw = 0.0 if yaws is None else yaws[k]
        objs.append(SceneObject(k, "block", "red", shp, Pose2D(float(x), float(y), yaw),
                                None if on is None else on[k]))
    return Scene(WS, tuple(objs))


def empty_table(n: int, shapes=(BIG_BLOCK,)) -> Scene:
    """``n`` objects parked at the workspace centre (the priors ignore the current poses)."""
    return scene_at([(0.5, 0.0)] * n, shapes=[shapes[k % len(shapes)] for k in range(n)])


def rot(points, angle_rad: float, about=(0.5, 0.0)):
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    p = np.asarray(points, dtype=float) - about
    return p @ np.array([[c, -s], [s, c]]).T + about


def place_sequentially(goal: Goal, scene: Scene, rng: np.random.Generator, *, via_grid: bool) -> Scene | None:
    """Place the goal's members one by one from the prior, as the planner would (no f_free).

    ``via_grid``: draw a cell from ``density`` and a point inside it, yaw from ``yaw``;
    otherwise use ``sample``. Returns None when a density is empty.
    """
    spec = get_pattern(goal.pattern)
    grid = Grid(scene.workspace)
    placed: list = []
    for oid in goal.objects:
        ctx = PriorContext(goal, oid, tuple(placed), scene)
        assert spec.ready(goal, oid, tuple(i for i, _ in placed), scene)
        if via_grid:
            xy = sample_from_density(spec.density(ctx, grid), grid, rng)
            if xy is None:
                return None
            hint = spec.yaw_hint(ctx)
            pose = Pose2D(xy[0], xy[1], hint if hint is not None else spec.yaw(ctx, xy[0], xy[1], rng))
        else:
            pose = spec.sample(ctx, rng)
        scene = scene.with_pose(oid, pose, spec.support(ctx))
        placed.append((oid, pose))
    return scene
