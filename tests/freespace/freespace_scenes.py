"""Catalogue of canonical scenes for the free-space tests (built in code, seeded)."""

from __future__ import annotations

import math

import numpy as np

from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace, footprint_inside

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
BLOCK = Box((0.05, 0.05, 0.05))
BAR = Box((0.10, 0.03, 0.04))
CUP = Cylinder(0.03, 0.06)
L_SHAPE = Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02)), 0.02)
BIG_L = Prism(((0.0, 0.0), (0.12, 0.0), (0.12, 0.02), (0.02, 0.02), (0.02, 0.12), (0.0, 0.12)), 0.03)
SHAPES = (BLOCK, BAR, CUP, L_SHAPE)


def obj(i, shape, x, y, yaw=0.0, on=None, name="thing", color="red") -> SceneObject:
    return SceneObject(i, name, color, shape, Pose2D(x, y, yaw), on)


def random_scene(n: int, seed: int, ws: Workspace = WS) -> Scene:
    """``n`` non-overlapping objects of mixed shapes at random poses (rejection sampling)."""
    rng = np.random.default_rng(seed)
    objs: list[SceneObject] = []
    while len(objs) < n:
        o = obj(len(objs), SHAPES[int(rng.integers(len(SHAPES)))], rng.uniform(*ws.x), rng.uniform(*ws.y),
                rng.uniform(-math.pi, math.pi))
        if not footprint_inside(ws, o.footprint):
            continue
        if any(o.footprint.intersection(q.footprint).area > 0.0 for q in objs):
            continue
        objs.append(o)
    return Scene(ws, tuple(objs))


def empty_scene() -> Scene:
    return Scene(WS, (obj(0, BLOCK, 0.5, 0.0),))


def stacked_scene() -> Scene:
    return Scene(WS, (
        obj(0, BLOCK, 0.45, 0.10), obj(1, CUP, 0.45, 0.10, on=0), obj(2, BLOCK, 0.45, 0.10, 0.4, on=1),
        obj(3, BAR, 0.60, -0.20, 0.3), obj(4, L_SHAPE, 0.40, -0.25, 1.0),
    ))


def nearly_full_scene() -> Scene:
    """A 4 x 8 lattice of blocks on a 0.4 x 0.8 table with one lattice site left empty (id 0 sits there)."""
    objs = []
    k = 1
    for a in range(4):
        for b in range(8):
            x, y = 0.35 + 0.1 * a, -0.35 + 0.1 * b
            if (a, b) == (2, 5):
                continue
            objs.append(obj(k, Box((0.085, 0.085, 0.05)), x, y))
            k += 1
    return Scene(WS, (obj(0, BLOCK, 0.55, 0.15),) + tuple(objs))


def full_scene() -> Scene:
    """The moved block (id 0) plus a slab covering the whole table except a 3 cm strip."""
    slab = Box((0.37, 0.8, 0.01))
    return Scene(WS, (obj(0, BLOCK, 0.485, 0.0, on=1), obj(1, slab, 0.485, 0.0)))


def border_scene() -> Scene:
    """Objects pressed against every edge of the table."""
    return Scene(WS, (
        obj(0, BAR, 0.5, 0.0, 0.7),
        obj(1, BLOCK, 0.325, -0.375), obj(2, BLOCK, 0.675, 0.375), obj(3, CUP, 0.5, 0.37),
        obj(4, L_SHAPE, 0.68, -0.38), obj(5, BAR, 0.315, 0.0, math.pi / 2),
    ))


def concave_scene() -> Scene:
    """A big L with a small block to place; the L's inner corner has room for it."""
    return Scene(WS, (obj(0, Box((0.03, 0.03, 0.03)), 0.6, 0.3), obj(1, BIG_L, 0.4, -0.1),
                      obj(2, L_SHAPE, 0.55, 0.1, 2.0)))


CATALOGUE = {
    "empty": empty_scene,
    "crowded": lambda: random_scene(30, 3),
    "sparse": lambda: random_scene(8, 11),
    "stacked": stacked_scene,
    "nearly_full": nearly_full_scene,
    "border": border_scene,
    "concave": concave_scene,
}
