"""elgr-v1 drafting, step 2: the ground-truth arrangement and the start, with stacks that stand.

The ground truth is built by direct geometric construction: lines, circles and rectangles
spaced by bounding circles (never overlapping), spatial objects in a sector within
``SPATIAL_JITTER_RAD`` of the direction; anchors that no goal moves keep their start pose.
The start: non-goal objects on goal slots of the ground truth (crowded starts) and a
non-goal object resting on a goal object (with ``DOUBLE_STACK_RATE`` a second one on top of
it), its centre of mass over the contact region (:func:`lgmcts.bench.layout.stack_stands`).
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Point

from lgmcts.bench.elgr_refs import Draft, GoalDraft
from lgmcts.bench.layout import Layout, centred_on, footprint_at, place_pattern, stack_stands
from lgmcts.bench.verify import GenerationRetry
from lgmcts.goals.model import RELATION_DIRECTIONS
from lgmcts.scene import Pose2D, Workspace
from lgmcts.scene.shapes import bounding_radius

WORKSPACE = Workspace((0.3, 0.7), (-0.4, 0.4))
DOUBLE_STACK_RATE = 0.3  # of stacked starts: a second object on top of the first
SPACING_GAP_M = (0.006, 0.03)  # gap between bounding circles of pattern neighbours (m)
SPATIAL_GAP_M = (0.006, 0.035)  # gap between bounding circles of object and anchor (m)
SPATIAL_JITTER_RAD = math.radians(15.0)  # ground-truth spatial direction jitter
STACK_OFFSET_M = 0.003  # largest offset (m) of a stacked object's centroid from its support's centroid
STACK_STABILITY_MARGIN_M = 0.004  # centre of mass at least this far inside the contact region
STACK_RADIUS_RATIO = 1.25  # a stacked object's bounding radius at most this times its support's
LAYOUT_TRIES = 60


def _place_group(objs: list[Draft], g: GoalDraft, target: Layout, rng: np.random.Generator) -> None:
    poses = place_pattern(g.pattern, [objs[i].shape for i in g.members], list(g.members), target, rng,
                          gap_m=SPACING_GAP_M, tries=LAYOUT_TRIES)
    if poses is None:
        raise GenerationRetry(f"no room for the {g.pattern} of {len(g.members)} objects")
    for i, p in zip(g.members, poses):
        objs[i].target = p


def _place_spatial(objs: list[Draft], g: GoalDraft, target: Layout, rng: np.random.Generator) -> None:
    anchor = objs[g.anchor]
    d = np.sum([RELATION_DIRECTIONS[r] for r in g.relation], axis=0)
    base = math.atan2(d[1], d[0])
    for i in g.members:
        o = objs[i]
        for _ in range(LAYOUT_TRIES):
            phi = base + float(rng.uniform(-SPATIAL_JITTER_RAD, SPATIAL_JITTER_RAD))
            dist = bounding_radius(anchor.shape) + bounding_radius(o.shape) + float(rng.uniform(*SPATIAL_GAP_M))
            pose = Pose2D(anchor.target.x + dist * math.cos(phi), anchor.target.y + dist * math.sin(phi),
                          float(rng.uniform(-math.pi, math.pi)))
            poly = footprint_at(o.shape, pose)
            if target.fits(poly):
                o.target = pose
                target.add(i, poly)
                break
        else:
            raise GenerationRetry("no room next to the spatial anchor")


def lay_out(objs: list[Draft], goals: list[GoalDraft], rng: np.random.Generator, crowded: bool, stacked: bool):
    """Ground-truth targets and the start poses. Returns the realised (crowded, stacked)."""
    target, start = Layout(WORKSPACE), Layout(WORKSPACE)
    goal_objs = sorted({i for g in goals for i in g.members})
    # Anchors no goal moves stand still: the same pose in start and target.
    for k, o in enumerate(objs):
        if o.role == "anchor":
            pose = start.random_free_pose(o.shape, rng, margin_m=0.06)
            if pose is None:
                raise GenerationRetry("no room for a fixed anchor")
            o.start = o.target = pose
            start.add(k, footprint_at(o.shape, pose))
            target.add(k, footprint_at(o.shape, pose))
    for g in goals:
        if g.pattern != "spatial":
            _place_group(objs, g, target, rng)
    for g in goals:
        if g.pattern == "spatial":
            _place_spatial(objs, g, target, rng)

    extras = [k for k, o in enumerate(objs) if o.movable_extra]
    rng.shuffle(extras)
    stackers: list[int] = extras[:2 if rng.random() < DOUBLE_STACK_RATE else 1] if stacked else []
    rest = [k for k in extras if k not in stackers]
    crowders = rest[:int(rng.integers(1, 4))] if crowded else []
    realised_crowded = False
    for k in crowders:  # non-goal objects on ground-truth goal slots
        o = objs[k]
        for _ in range(LAYOUT_TRIES):
            slot = objs[goal_objs[int(rng.integers(len(goal_objs)))]].target
            pose = Pose2D(slot.x + float(rng.uniform(-0.01, 0.01)), slot.y + float(rng.uniform(-0.01, 0.01)),
                          float(rng.uniform(-math.pi, math.pi)))
            poly = footprint_at(o.shape, pose)
            if start.fits(poly):
                o.start = pose
                start.add(k, poly)
                realised_crowded = True
                break
    for k in goal_objs + [k for k in rest if objs[k].start is None] + stackers:
        o = objs[k]
        if o.start is not None:
            continue
        pose = start.random_free_pose(o.shape, rng)
        if pose is None:
            raise GenerationRetry("no free start pose")
        o.start = pose
        start.add(k, footprint_at(o.shape, pose))

    realised_stacked = False
    support_candidates = [k for k in goal_objs if objs[k].role in ("member", "moved")]
    below: int | None = None
    for n, k in enumerate(stackers):
        o = objs[k]
        del start.polys[k]
        bases = [below] if n > 0 and below is not None else list(rng.permutation(support_candidates))
        placed = False
        for b in bases:
            base = objs[int(b)]
            if bounding_radius(o.shape) > STACK_RADIUS_RATIO * bounding_radius(base.shape):
                continue
            chain = _chain(objs, int(b))
            for _ in range(10):
                pose = centred_on(o.shape, start.polys[int(b)], rng, offset_m=STACK_OFFSET_M)
                poly = footprint_at(o.shape, pose)
                if (start.fits(poly, ignore=tuple(chain)) and start.polys[int(b)].contains(Point(pose.x, pose.y))
                        and stack_stands([start.polys[j] for j in reversed(chain)] + [poly],
                                                   margin_m=STACK_STABILITY_MARGIN_M)):
                    o.start, o.start_on = pose, int(b)
                    start.add(k, poly)
                    placed, below, realised_stacked = True, k, True
                    break
            if placed:
                break
        if not placed:  # back on the table
            pose = start.random_free_pose(o.shape, rng)
            if pose is None:
                raise GenerationRetry("no free start pose")
            o.start = pose
            start.add(k, footprint_at(o.shape, pose))
            break

    # Non-goal objects keep their start pose in the target unless they are in the way.
    for k, o in enumerate(objs):
        if not o.movable_extra:
            continue
        poly = footprint_at(o.shape, o.start)
        if o.start_on is None and target.fits(poly):
            o.target = o.start
            target.add(k, poly)
    for k, o in enumerate(objs):
        if o.movable_extra and o.target is None:
            pose = target.random_free_pose(o.shape, rng)
            if pose is None:
                raise GenerationRetry("no free target pose for a displaced object")
            o.target = pose
            target.add(k, footprint_at(o.shape, pose))
    return realised_crowded, realised_stacked


def _chain(objs: list[Draft], k: int) -> list[int]:
    out = [k]
    while objs[out[-1]].start_on is not None:
        out.append(objs[out[-1]].start_on)
    return out
