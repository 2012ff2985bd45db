"""Seeded random scenes and goals for the planner tests and benchmarks (a catalogue).

``random_case(seed)`` returns ``(scene, goals, tags)``: 4-12 objects (boxes, cylinders,
L-shaped prisms) on the default table or a crowded smaller one, some stacked, and goals from
line / circle / rectangle / tower / spatial, alone or in pairs (possibly sharing objects).
"""

from __future__ import annotations

import math

import numpy as np

from lgmcts.goals import Goal, GoalSet
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace
from lgmcts.scene.geometry import footprint_inside

COLORS = ("red", "green", "blue", "yellow", "purple", "orange")
WIDE = Workspace((0.3, 0.7), (-0.4, 0.4))
CROWDED = Workspace((0.3, 0.6), (-0.2, 0.2))


def random_shape(rng: np.random.Generator):
    kind = rng.integers(3)
    if kind == 0:
        sx, sy = rng.uniform(0.03, 0.06, 2)
        return "block", Box((float(sx), float(sy), float(rng.uniform(0.02, 0.05))))
    if kind == 1:
        return "bowl", Cylinder(float(rng.uniform(0.015, 0.03)), float(rng.uniform(0.02, 0.04)))
    a = float(rng.uniform(0.02, 0.03))
    b = a / 2
    poly = ((-a, -a), (a, -a), (a, -b), (-b, -b), (-b, a), (-a, a))
    return "letter L", Prism(poly, 0.02)


def random_scene(rng: np.random.Generator, n: int, *, workspace: Workspace = WIDE, stacked: int = 0,
                 max_tries: int = 4000) -> Scene:
    objs: list[SceneObject] = []
    tries = 0
    while len(objs) < n - stacked and tries < max_tries:
        tries += 1
        name, shape = random_shape(rng)
        pose = Pose2D(float(rng.uniform(*workspace.x)), float(rng.uniform(*workspace.y)),
                      float(rng.uniform(-math.pi, math.pi)))
        cand = SceneObject(len(objs), name, COLORS[len(objs) % len(COLORS)], shape, pose)
        fp = cand.footprint
        if not footprint_inside(workspace, fp):
            continue
        if any(fp.distance(o.footprint) < 0.004 for o in objs):
            continue
        objs.append(cand)
    for k in range(stacked):  # a small cube on a clear object, overhanging nothing else
        for _ in range(200):
            base = objs[int(rng.integers(len(objs)))]
            if base.id in {o.on for o in objs if o.on is not None} or (base.on is not None and k % 2 == 0):
                continue
            cube = SceneObject(len(objs), "cube", COLORS[len(objs) % len(COLORS)], Box((0.03, 0.03, 0.02)),
                               base.pose, base.id)
            below = {base.id, base.on}
            if footprint_inside(workspace, cube.footprint) and base.footprint.contains(
                    cube.footprint.centroid) and all(
                    o.id in below or cube.footprint.intersection(o.footprint).area <= 1e-9 for o in objs):
                objs.append(cube)
                break
    return Scene(workspace, tuple(objs))


def random_goal(rng: np.random.Generator, scene: Scene, pattern: str, pool: list[int]) -> Goal | None:
    sizes = {"line": (2, 5), "circle": (3, 5), "rectangle": (4, 5), "tower": (2, 3), "spatial": (1, 1)}
    lo, hi = sizes[pattern]
    k = int(rng.integers(lo, hi + 1))
    need = k + (1 if pattern == "spatial" else 0)
    if len(pool) < need:
        return None
    pick = [int(i) for i in rng.choice(pool, size=need, replace=False)]
    if pattern == "spatial":
        rel = [("left",), ("right",), ("front",), ("behind",), ("left", "front"), ("right", "behind")][
            int(rng.integers(6))]
        return Goal("spatial", (pick[0],), rel, pick[1])
    return Goal(pattern, tuple(pick))


def random_case(seed: int) -> tuple[Scene, GoalSet, str]:
    rng = np.random.default_rng(seed)
    crowded = seed % 5 == 0
    n = int(rng.integers(4, 13))
    stacked = int(rng.integers(0, 3)) if seed % 3 == 0 else 0
    scene = random_scene(rng, n, workspace=CROWDED if crowded else WIDE, stacked=stacked)
    patterns = ["line", "circle", "rectangle", "tower", "spatial"]
    first = patterns[seed % 5]
    ids = list(scene.ids)
    goals = []
    g = random_goal(rng, scene, first, ids)
    if g is not None:
        goals.append(g)
    if seed % 2 == 1:
        second = patterns[int(rng.integers(5))]
        used = set(goals[0].objects) if goals else set()
        # share objects with the first goal sometimes (multi-pattern), but never a tower with anything
        pool = ids if (seed % 4 == 1 and first != "tower" and second != "tower") else [i for i in ids if i not in used]
        if second == "spatial" and goals:
            pool = [i for i in ids if i not in (goals[0].anchor,)]
        g2 = random_goal(rng, scene, second, pool)
        if g2 is not None and g2 not in goals:
            goals.append(g2)
    if not goals:
        goals.append(Goal("line", tuple(ids[:2])))
    tag = f"seed{seed}-n{len(scene.objects)}{'-crowded' if crowded else ''}{'-stacked' if stacked else ''}-" + "+".join(
        g.pattern for g in goals)
    return scene, GoalSet(tuple(goals)), tag
