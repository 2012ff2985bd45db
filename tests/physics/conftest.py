"""Scene and plan catalogue for the physics tests (seeded, hand-made plans).

Kitting shapes are small (1.8 cm tall, 3.6 to 5.8 cm across) as in the ELGR benchmark.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgmcts.planner.plan import Action, Plan
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace
from lgmcts.scene.geometry import collides_with, footprint_inside, object_footprint_at

KIT_H = 0.018


def star(r_out=0.026, r_in=0.012, n=5):
    pts = []
    for k in range(2 * n):
        r = r_out if k % 2 == 0 else r_in
        a = math.pi / 2 + k * math.pi / n
        pts.append((round(r * math.cos(a), 6), round(r * math.sin(a), 6)))
    return tuple(pts)


def regular(n, r):
    return tuple((round(r * math.cos(2 * math.pi * k / n), 6), round(r * math.sin(2 * math.pi * k / n), 6))
                 for k in range(n))


L_SHAPE = ((-0.02, -0.02), (0.02, -0.02), (0.02, -0.008), (-0.008, -0.008), (-0.008, 0.02), (-0.02, 0.02))
CROSS = ((-0.006, -0.02), (0.006, -0.02), (0.006, -0.006), (0.02, -0.006), (0.02, 0.006), (0.006, 0.006),
         (0.006, 0.02), (-0.006, 0.02), (-0.006, 0.006), (-0.02, 0.006), (-0.02, -0.006), (-0.006, -0.006))

KIT = (
    ("square", Box((0.04, 0.04, KIT_H))),
    ("round", Cylinder(0.02, KIT_H)),
    ("star", Prism(star(), KIT_H)),
    ("letter L", Prism(L_SHAPE, KIT_H)),
    ("cross", Prism(CROSS, KIT_H)),
    ("hexagon", Prism(regular(6, 0.022), KIT_H)),
    ("triangle", Prism(regular(3, 0.025), KIT_H)),
    ("block", Box((0.05, 0.03, 0.03))),
)
COLORS = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan", "brown", "white")
CLEARANCE_M = 0.01


def free_pose(scene: Scene, obj: SceneObject, rng, ignore=(), tries=500) -> Pose2D:
    """A random pose where ``obj`` fits on the table, CLEARANCE_M from every other footprint."""
    ws = scene.workspace
    for _ in range(tries):
        pose = Pose2D(float(rng.uniform(*ws.x)), float(rng.uniform(*ws.y)), float(rng.uniform(-math.pi, math.pi)))
        fp = object_footprint_at(obj, pose)
        if not footprint_inside(ws, fp.buffer(CLEARANCE_M)):
            continue
        if collides_with(scene, fp.buffer(CLEARANCE_M), ignore=(obj.id, *ignore)):
            continue
        return pose
    raise RuntimeError("no free pose")


def random_scene(seed: int, n: int = 6, n_stacked: int = 0) -> Scene:
    """``n`` kitting objects on the table; ``n_stacked`` more sit centred on some of them."""
    rng = np.random.default_rng(seed)
    scene = Scene(Workspace(), ())
    for i in range(n):
        name, shape = KIT[int(rng.integers(len(KIT)))]
        obj = SceneObject(i, name, COLORS[i % len(COLORS)], shape, Pose2D(0.0, 0.0))
        pose = free_pose(scene.with_objects((*scene.objects, obj)), obj, rng)
        scene = scene.with_objects((*scene.objects, obj.moved(pose)))
    supports = [o for o in scene.objects if o.name in ("square", "round", "hexagon", "block")][:n_stacked]
    for k, sup in enumerate(supports):
        name, shape = KIT[int(rng.integers(0, 3))]  # square, round or star on top
        obj = SceneObject(n + k, name, COLORS[(n + k) % len(COLORS)], shape,
                          Pose2D(sup.pose.x, sup.pose.y, float(rng.uniform(-math.pi, math.pi))), on=sup.id)
        scene = scene.with_objects((*scene.objects, obj))
    return scene


def random_plan(scene: Scene, seed: int, n_actions: int = 4, towers: int = 0) -> Plan:
    """Unstack every stacked object, then move random clear objects to free poses; ``towers``
    actions put a clear object centred on another clear table object."""
    rng = np.random.default_rng(seed + 1000)
    actions = []
    cur = scene
    for o in scene.objects:
        if o.on is not None:
            pose = free_pose(cur, o, rng)
            actions.append(Action(o.id, o.pose, pose, None, "unstack"))
            cur = cur.with_pose(o.id, pose, None)
    for _ in range(n_actions):
        clear = [o for o in cur.objects if cur.is_clear(o.id) and o.on is None]
        o = clear[int(rng.integers(len(clear)))]
        pose = free_pose(cur, o, rng)
        actions.append(Action(o.id, o.pose, pose, None, "relocate"))
        cur = cur.with_pose(o.id, pose, None)
    for _ in range(towers):
        bases = [o for o in cur.objects if o.on is None and cur.is_clear(o.id)
                 and o.name in ("square", "round", "hexagon", "block")]
        base = bases[int(rng.integers(len(bases)))]
        tops = [o for o in cur.objects if cur.is_clear(o.id) and o.id != base.id and o.name in ("square", "round")]
        top = tops[int(rng.integers(len(tops)))]
        pose = Pose2D(base.pose.x, base.pose.y, float(rng.uniform(-math.pi, math.pi)))
        actions.append(Action(top.id, top.pose, pose, base.id, "goal"))
        cur = cur.with_pose(top.id, pose, base.id)
    return Plan("solved", tuple(actions))


def make_obj(i, name, shape, x, y, yaw=0.0, on=None, color=None):
    return SceneObject(i, name, color or COLORS[i % len(COLORS)], shape, Pose2D(x, y, yaw), on)


@pytest.fixture
def catalogue():
    """(label, scene, plan) triples: plain, crowded, stacked and tower-building cases."""
    out = []
    for seed in range(3):
        s = random_scene(seed, n=6)
        out.append((f"plain-{seed}", s, random_plan(s, seed, n_actions=4)))
    s = random_scene(11, n=10)
    out.append(("crowded-11", s, random_plan(s, 11, n_actions=6)))
    for seed in (21, 22):
        s = random_scene(seed, n=6, n_stacked=2)
        out.append((f"stacked-{seed}", s, random_plan(s, seed, n_actions=2, towers=1)))
    return out
