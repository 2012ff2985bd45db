"""The ``structformer-v1`` suite: single-structure goal generation (paper V-B, Table I).

The StructFormer test set cannot be downloaded here, so its four families are regenerated
with the paper's test-set sizes, in index order: line (4,295), circle (3,416), tower (1,335)
and dinner (2,440), 11,486 tasks. Objects are household categories with real sizes
(:data:`lgmcts.bench.objects.HOUSEHOLD`) on a 0.8 x 1.0 m table (x 0.2..1.0, y -0.5..0.5).

* line / circle: ``STRUCTURE_SIZES`` objects of the non-utensil categories, plus distractors.
* tower: 2 to 4 stackable objects (plates, bowls, boxes), largest footprint at the bottom.
* dinner: a table setting as a composition of patterns: a tower of one or two plates and a
  bowl, the utensils (two or three of fork, knife, spoon) in a line beside it, the fork to
  the left of the bottom plate and the knife and spoon to its right (spatial goals).

The goal is given (methods receive ``goals``, no parser); ``instruction.txt`` describes it
in words for people. Success: every pattern check holds and the arrangement is
collision-free, objects resting on their support excepted.
"""

from __future__ import annotations

import math

import numpy as np

from lgmcts.bench.layout import Layout, footprint_at, place_pattern
from lgmcts.bench.objects import HOUSEHOLD, HOUSEHOLD_COLORS, UTENSILS, household_shape
from lgmcts.bench.suite import SuiteSpec, Task, task_rng
from lgmcts.bench.verify import GenerationRetry, generate_with_retries, verify_task
from lgmcts.errors import BenchmarkError
from lgmcts.goals import Goal, GoalSet
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.shapes import bounding_radius

SUITE_ID = "structformer-v1"
WORKSPACE = Workspace((0.2, 1.0), (-0.5, 0.5))
FAMILY_SIZES = (("line", 4295), ("circle", 3416), ("tower", 1335), ("dinner", 2440))
DEFAULT_SIZE = sum(n for _, n in FAMILY_SIZES)
STRUCTURE_CATEGORIES = ("plate", "bowl", "cup", "mug", "bottle", "can", "box")
STRUCTURE_SIZES = {"line": (3, 6), "circle": (3, 6), "tower": (2, 4)}  # inclusive
DISTRACTORS = (0, 3)  # inclusive
GAP_M = (0.01, 0.04)  # gap between bounding circles of structure neighbours (m)
UTENSIL_GAP_M = (0.01, 0.03)  # gap between plate and utensil, and between utensils (m)
LAYOUT_TRIES = 80


def family_of(index: int) -> str:
    if not 0 <= index < DEFAULT_SIZE:
        raise BenchmarkError(f"structformer-v1 has tasks 0..{DEFAULT_SIZE - 1}, not {index}.",
                             remedy=f"Use an index from 0 to {DEFAULT_SIZE - 1}.")
    for name, n in FAMILY_SIZES:
        if index < n:
            return name
        index -= n
    raise AssertionError("unreachable")


def _new_objects(names: list[str], rng: np.random.Generator) -> list[dict]:
    return [{"name": n, "color": str(HOUSEHOLD_COLORS[int(rng.integers(len(HOUSEHOLD_COLORS)))]),
             "shape": household_shape(n, rng)} for n in names]


def _structure(family: str, rng: np.random.Generator) -> tuple[list[dict], list[tuple]]:
    """Objects of the structure and the goal sketches ``(pattern, member idx, relation, anchor idx)``."""
    if family in ("line", "circle"):
        lo, hi = STRUCTURE_SIZES[family]
        names = [str(rng.choice(STRUCTURE_CATEGORIES)) for _ in range(int(rng.integers(lo, hi + 1)))]
        return _new_objects(names, rng), [(family, list(range(len(names))), (), None)]
    if family == "tower":
        lo, hi = STRUCTURE_SIZES["tower"]
        stackable = [k for k, v in HOUSEHOLD.items() if v.stackable]
        objs = _new_objects([str(rng.choice(stackable)) for _ in range(int(rng.integers(lo, hi + 1)))], rng)
        objs.sort(key=lambda o: -bounding_radius(o["shape"]))
        return objs, [("tower", list(range(len(objs))), (), None)]
    # dinner: plates and a bowl in a tower, utensils in a line beside it
    names = ["plate"] * (2 if rng.random() < 0.5 else 1) + ["bowl"]
    objs = _new_objects(names, rng)
    objs.sort(key=lambda o: -bounding_radius(o["shape"]))
    k = 3 if rng.random() < 0.5 else 2
    chosen = set(rng.choice(len(UTENSILS), size=k, replace=False).tolist())
    utensils = [u for j, u in enumerate(UTENSILS) if j in chosen]  # fork, knife, spoon order
    first = len(objs)
    objs += _new_objects(utensils, rng)
    idx = list(range(first, len(objs)))
    goals = [("tower", list(range(first)), (), None), ("line", idx, (), None)]
    for i, name in zip(idx, utensils):
        goals.append(("spatial", [i], ("left",) if name == "fork" else ("right",), 0))
    return objs, goals


def _dinner_targets(objs: list[dict], target: Layout, rng: np.random.Generator) -> bool:
    """Plates and bowl stacked at one spot; utensils side by side along y, long axis along x."""
    plate = objs[0]["shape"]
    r_plate = bounding_radius(plate)
    utensils = [k for k, o in enumerate(objs) if o["name"] in UTENSILS]
    for _ in range(LAYOUT_TRIES):
        p = target.random_free_pose(plate, rng)
        if p is None:
            return False
        poses, polys = {}, {}
        y_left, y_right = p.y + r_plate, p.y - r_plate
        for k in utensils:
            w = objs[k]["shape"].size[1]
            gap = float(rng.uniform(*UTENSIL_GAP_M))
            x = p.x + float(rng.uniform(-0.004, 0.004))
            if objs[k]["name"] == "fork":
                y, y_left = y_left + gap + w / 2, y_left + gap + w
            else:
                y, y_right = y_right - gap - w / 2, y_right - gap - w
            poses[k] = Pose2D(x, y, 0.0)
            polys[k] = footprint_at(objs[k]["shape"], poses[k])
        base_poly = footprint_at(plate, p)
        if all(target.fits(poly) for poly in polys.values()) and target.fits(base_poly):
            for k, o in enumerate(objs):
                if k not in utensils:
                    o["target"], o["target_on"] = Pose2D(p.x, p.y, p.yaw), (k - 1 if k > 0 else None)
            target.add(0, base_poly)
            for k in utensils:
                objs[k]["target"], objs[k]["target_on"] = poses[k], None
                target.add(k, polys[k])
            return True
    return False


def _build(index: int, attempt: int) -> Task:
    rng = task_rng(SUITE_ID, index, attempt)
    family = family_of(index)
    objs, sketches = _structure(family, rng)
    n_struct = len(objs)
    lo, hi = DISTRACTORS
    objs += _new_objects([str(rng.choice(list(HOUSEHOLD))) for _ in range(int(rng.integers(lo, hi + 1)))], rng)
    target, start = Layout(WORKSPACE), Layout(WORKSPACE)
    if family in ("line", "circle"):
        poses = place_pattern(family, [o["shape"] for o in objs[:n_struct]], list(range(n_struct)), target, rng,
                              gap_m=GAP_M, tries=LAYOUT_TRIES)
        if poses is None:
            raise GenerationRetry(f"no room for the {family}")
        for o, p in zip(objs, poses):
            o["target"], o["target_on"] = p, None
    elif family == "tower":
        p = target.random_free_pose(objs[0]["shape"], rng)
        if p is None:
            raise GenerationRetry("no room for the tower")
        target.add(0, footprint_at(objs[0]["shape"], p))
        for k in range(n_struct):
            objs[k]["target"] = Pose2D(p.x, p.y, float(rng.uniform(-math.pi, math.pi)) if k else p.yaw)
            objs[k]["target_on"] = k - 1 if k else None
    elif not _dinner_targets(objs[:n_struct], target, rng):
        raise GenerationRetry("no room for the table setting")
    for k, o in enumerate(objs):  # the start: everything on the table, nothing overlapping
        pose = start.random_free_pose(o["shape"], rng)
        if pose is None:
            raise GenerationRetry("no free start pose")
        o["start"] = pose
        start.add(k, footprint_at(o["shape"], pose))
    for k in range(n_struct, len(objs)):  # distractors stay unless in the way
        o = objs[k]
        poly = footprint_at(o["shape"], o["start"])
        if target.fits(poly):
            o["target"] = o["start"]
        else:
            o["target"] = target.random_free_pose(o["shape"], rng)
            if o["target"] is None:
                raise GenerationRetry("no free target pose for a distractor")
            poly = footprint_at(o["shape"], o["target"])
        o["target_on"] = None
        target.add(k, poly)

    ids = [int(i) for i in rng.permutation(len(objs))]
    order = sorted(range(len(objs)), key=lambda k: ids[k])

    def scene_of(key: str) -> Scene:
        out = []
        for k in order:
            o = objs[k]
            on = o.get("target_on") if key == "target" else None
            out.append(SceneObject(ids[k], o["name"], o["color"], o["shape"], o[key],
                                   ids[on] if on is not None else None))
        return Scene(WORKSPACE, tuple(out))

    goals = GoalSet(tuple(
        Goal(p, tuple(ids[i] for i in members) if p == "tower" else tuple(sorted(ids[i] for i in members)),
             rel, ids[anchor] if anchor is not None else None)
        for p, members, rel, anchor in sketches))
    start_scene = scene_of("start")
    task = Task(SUITE_ID, index, family, start_scene, goals, scene_of("target"), describe_goals(goals, start_scene),
                {"attempt": attempt, "crowded": False, "stacked": False, "n_objects": len(objs),
                 "anchor_choices": {}})
    verify_task(task)
    return task


def describe_goals(goals: GoalSet, scene: Scene) -> str:
    """Human description of a given goal, e.g. ``"Put the cup (id 3) and the bowl (id 5) in a line."``."""
    def names(ids) -> str:
        parts = [f"the {scene.obj(i).color} {scene.obj(i).name} (id {i})" for i in ids]
        return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]

    clauses = []
    for g in goals:
        if g.pattern == "tower":
            clauses.append(f"stack {names(g.objects)} into a tower, bottom to top")
        elif g.pattern == "spatial":
            clauses.append(f"put {names(g.objects)} to the {' and '.join(g.relation)} of "
                           f"{names((g.anchor,))}")
        else:
            clauses.append(f"put {names(g.objects)} in a {g.pattern}")
    text = "; ".join(clauses)
    return text[:1].upper() + text[1:] + "."


def generate(index: int) -> Task:
    """Task ``index`` of ``structformer-v1`` (deterministic; independent of every other index)."""
    return generate_with_retries(SUITE_ID, index, _build)


def split_of(name: str) -> list[int]:
    """``dev``: the first half of each family's indices; ``test``: the second half (the
    families are in index order, so plain halves would put no tower or dinner task in ``dev``)."""
    out, first = [], 0
    for _, n in FAMILY_SIZES:
        half = first + n // 2
        out += range(first, half) if name == "dev" else range(half, first + n)
        first += n
    return out


def suite_spec() -> SuiteSpec:
    return SuiteSpec(SUITE_ID, DEFAULT_SIZE, generate, family_of, tuple(n for n, _ in FAMILY_SIZES),
                     default_execute="none", parsed=False, split_of=split_of,
                     description=("StructFormer-style single-structure goal generation: line (4,295), circle "
                                  "(3,416), tower (1,335) and dinner (2,440) over household objects with real "
                                  "sizes on a 0.8 x 1.0 m table; the goal is given."))
