"""Benchmark tasks seen through the camera: ``lgmcts bench run --perceive clean|realistic``.

:func:`perceive_task` renders the task's true start scene from the default D455-like camera
(without noise for ``clean``, with seeded sensor noise for ``realistic``), perceives it with
:func:`lgmcts.perception.perceive` (no masks, no labels: names and colours come from the
images alone) and returns the task with that scene: the method parses and plans on what the
camera saw. Perceived objects take the id of the true object whose footprint centre and top
are nearest (within ``MATCH_RADIUS_M``; Hungarian matching), as a robot's object tracker would keep
them, so that the true simulated end can be judged against the ground-truth goals; objects
with no true counterpart get fresh ids, and true objects that were not perceived are absent
from the planner's scene (but still in the simulation).

The plan is made in the perceived object frames. :func:`plan_in_true_frames` turns it into
the motion a robot would make: each object is moved by the rigid motion that takes its
perceived pose to the planned pose, i.e. its true target is
``to_pose * perceived_pose^-1 * true_pose``. Perception errors thus show up where they would
on a robot: in the placement, and in the success judged on the true end state.

Before the method plans, the robot looks under every stack (:func:`perceive_task`): objects
seen on top of another, or resting on something hidden (``PerceptionResult.hidden_under``), are
moved aside and the table is seen again; those moves (true frames) run before the plan and
count in its actions.

When the method cannot use the first look (the parse fails: the instruction names what the
camera did not see; or the perceived start is not a valid arrangement), the robot looks a
second time (:func:`look_again`, called by :func:`lgmcts.bench.methods.evaluate`): the
:func:`doubtful_objects` (unnamed, tall enough to stand on a hidden object, overlapping
another, or fitted poorly: IoU below ``POOR_FIT_IOU``, often two touching objects of one colour
seen as one) are moved aside (``relocate`` moves in the prelude) and the table is seen again.

A plan on a perceived scene keeps a wider clearance and a margin inside each goal's
tolerance (:mod:`lgmcts.perception.margins`, applied by :mod:`lgmcts.bench.methods`).

``labelled`` is ``realistic`` with the names of a (simulated) object detector: each perceived
object that matches a true one takes its true name, as a labels file would give it; geometry,
colours and supports are still perceived. It separates the cost of naming from the rest.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from lgmcts.errors import BenchmarkError
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D, wrap_angle

PERCEIVE_MODES = ("none", "clean", "realistic", "labelled")
MATCH_RADIUS_M = 0.03
MAX_LOOKS = 2  # times the table is seen again after moving objects aside to look under them
ASIDE_MARGIN_M = 0.02  # an object moved aside keeps this clear of every perceived object
UNNAMED = "object"  # the name perception gives what it cannot name
STACK_HEIGHT_RATIO = 1.8  # an object this many times as tall as the flattest may stand on a hidden one
POOR_FIT_IOU = 0.76  # a fit below this IoU with its region is doubtful (dev: merged pairs 0.69-0.75, whole objects >= 0.77)
SECOND_LOOK_SEED = 50  # noise seeds of a second look start this far from the first look's
NEAR_CAMERA_DRAWS = 8  # free spots drawn for an object whose name is in doubt; the nearest the camera is taken


def _compose(a: Pose2D, b: Pose2D) -> Pose2D:
    """``a * b`` (apply ``b``, then ``a``)."""
    x, y = a.transform_points([[b.x, b.y]])[0]
    return Pose2D(float(x), float(y), wrap_angle(a.yaw + b.yaw))


def _inverse(a: Pose2D) -> Pose2D:
    c, s = math.cos(a.yaw), math.sin(a.yaw)
    return Pose2D(-(c * a.x + s * a.y), -(-s * a.x + c * a.y), wrap_angle(-a.yaw))


def match_ids(perceived: Scene, truth: Scene) -> dict[int, int]:
    """Perceived id -> true id, by footprint centres and top heights (Hungarian on the centre
    distance plus the difference of the tops, within ``MATCH_RADIUS_M``): the objects of a
    stack share a centre, and the one seen on top is the true one on top."""
    p, t = perceived.objects, truth.objects
    if not p or not t:
        return {}
    cp = [(o.footprint.centroid, perceived.base_z(o.id) + o.height) for o in p]
    ct = [(o.footprint.centroid, truth.base_z(o.id) + o.height) for o in t]
    cost = np.array([[math.hypot(a.x - b.x, a.y - b.y) + abs(za - zb) for b, zb in ct] for a, za in cp])
    rows, cols = linear_sum_assignment(cost)
    return {p[r].id: t[c].id for r, c in zip(rows, cols) if cost[r, c] <= MATCH_RADIUS_M}


def _new_ids(perceived: Scene, truth: Scene) -> dict[int, int]:
    """Perceived id -> id in the relabelled scene (:func:`relabel`)."""
    ids = match_ids(perceived, truth)
    fresh = max([o.id for o in truth.objects] + [-1]) + 1
    for o in perceived.objects:
        if o.id not in ids:
            ids[o.id] = fresh
            fresh += 1
    return ids


def relabel(perceived: Scene, truth: Scene) -> Scene:
    """The perceived scene with matched objects under their true ids (others get fresh ids)."""
    ids = _new_ids(perceived, truth)
    objs = [replace(o, id=ids[o.id], on=ids[o.on] if o.on is not None else None) for o in perceived.objects]
    return perceived.with_objects(objs)


def _perceive(scene: Scene, mode: str, *, seed: int):
    """(perceived scene with true ids, ids of objects with something hidden under them, ids of
    objects whose fit explains less than ``POOR_FIT_IOU`` of their region)."""
    # deferred: perception renders with MuJoCo (~0.8 s to import); only --perceive runs need it
    from lgmcts.perception.noise import apply_noise
    from lgmcts.perception.perceive import perceive_frame
    from lgmcts.perception.render import render_frame

    if mode not in PERCEIVE_MODES or mode == "none":
        raise BenchmarkError(f"unknown perception mode {mode!r}.", remedy="Use clean, realistic or labelled.")
    frame = apply_noise(render_frame(scene), "none" if mode == "clean" else "realistic", seed=seed)
    res = perceive_frame(frame, workspace=scene.workspace)
    ids = match_ids(res.scene, scene)
    seen = relabel(res.scene, scene)
    if mode == "labelled":  # names from a (simulated) object detector: the true name of each found object
        seen = seen.with_objects(replace(o, name=scene.obj(o.id).name) if scene.has(o.id) else o
                                 for o in seen.objects)
    new = _new_ids(res.scene, scene)
    poor = tuple(sorted(new[p.object_id] for p in res.objects if p.iou < POOR_FIT_IOU and p.object_id in new))
    doubts = () if mode == "labelled" else \
        tuple(sorted((new[p.object_id], p.alternatives) for p in res.objects if p.alternatives and p.object_id in new))
    return seen, tuple(ids[i] for i in res.hidden_under if i in ids), poor, doubts


def perceive_scene(scene: Scene, mode: str, *, seed: int = 0) -> Scene:
    """What the default camera perceives of ``scene`` (ids matched to the true ones)."""
    return _perceive(scene, mode, seed=seed)[0]


def mentions(instruction: str, name: str) -> bool:
    """Whether ``instruction`` names objects called ``name``, in the singular or the plural
    (the catalogue's plurals), as a whole word.

    >>> mentions("Put all stars in a line.", "star"), mentions("Put the flower left of it.", "star")
    (True, False)
    """
    from lgmcts.scene.catalogue import HOUSEHOLD, KITTING  # deferred: the catalogue with the names it serves

    plural = KITTING.get(name) or (HOUSEHOLD[name].plural if name in HOUSEHOLD else name + "s")
    words = "|".join(re.escape(w) for w in (name, plural))
    return re.search(rf"\b(?:{words})\b", instruction, flags=re.IGNORECASE) is not None


def names_in_doubt(look: "Look", instruction: str) -> tuple[int, ...]:
    """Ids of the objects whose names the camera could not settle (``Look.name_doubts``: a star
    that fits a flower within the noise of its view) where the doubt matters: the instruction
    names the perceived name or one of the alternatives. The robot should look again at them
    (:func:`look_again`) before trusting the parse: a star taken for a flower may leave a
    pattern short of a member, or put it in the wrong group without a word of complaint."""
    seen = look.task.scene
    return tuple(sorted(i for i, alternatives in look.name_doubts if seen.has(i) and any(
        mentions(instruction, n) for n in (seen.obj(i).name, *alternatives))))


@dataclass(frozen=True)
class Look:
    """What the robot saw before planning.

    Attributes:
        task: the task with the perceived start scene (the one after ``prelude``).
        truth: the true scene that was perceived (the task's start with ``prelude`` applied).
        prelude: moves made to look under objects (true frames), to run before the plan.
        poor_fits: ids of objects in the last look whose outline fits their region poorly
            (IoU below ``POOR_FIT_IOU``: often two touching objects seen as one).
        name_doubts: ``(id, alternatives)`` of the objects in the last look whose names the
            view could not settle (:attr:`lgmcts.perception.PerceivedObject.alternatives`).
    """

    task: object
    truth: Scene
    prelude: tuple = ()
    poor_fits: tuple = ()
    name_doubts: tuple = ()


def _top_m(scene: Scene, obj_id: int) -> float:
    return scene.base_z(obj_id) + scene.obj(obj_id).height


def _under_something(seen: Scene, obj_id: int) -> bool:
    """Something seen higher overlaps the object's footprint (it may rest on it)."""
    fp, top = seen.obj(obj_id).footprint, _top_m(seen, obj_id)
    return bool(seen.above(obj_id)) or any(o.id != obj_id and _top_m(seen, o.id) > top and
                                          o.footprint.intersects(fp) for o in seen.objects)


def _aside(seen: Scene, obj_id: int, rng: np.random.Generator, *, unseen=()) -> Pose2D | None:
    """A free pose on the table for ``obj_id``, ``ASIDE_MARGIN_M`` clear of every perceived object
    and of ``unseen`` (footprints, world frame: where objects lifted before it stood, and its own
    footprint, under which what the camera could not see may lie)."""
    from lgmcts.bench.layout import Layout
    from lgmcts.scene.geometry import footprint_at

    lay = Layout(seen.workspace)
    for o in seen.objects:
        if o.id != obj_id:
            lay.add(o.id, footprint_at(o.shape, o.pose))
    here = footprint_at(seen.obj(obj_id).shape, seen.pose(obj_id))
    for k, fp in enumerate((*unseen, here)):
        lay.add(-1 - k, fp)
    return lay.random_free_pose(seen.obj(obj_id).shape, rng, margin_m=ASIDE_MARGIN_M)


def perceive_task(task, mode: str, *, seed: int = 0) -> Look:
    """The task as the camera sees its start, after looking under every stack: each object
    seen on top of another, or resting on something hidden (``hidden_under``), is moved aside
    (to a free spot of the perceived table, an ``unstack`` move, in its true frame) and the
    table is seen again, at most ``MAX_LOOKS`` times; a lower object, mostly covered, is then
    seen whole. The moves are the plan's prelude."""
    return _looks(task, task.scene, (), mode, seed=seed, rng=np.random.default_rng(seed))


def _near_camera(seen: Scene, obj_id: int, rng: np.random.Generator, *, unseen=()) -> Pose2D | None:
    """Of ``NEAR_CAMERA_DRAWS`` free poses (:func:`_aside`), the one nearest the camera's foot on
    the table (the default camera's): there its samples lie closest together, and an outline in
    doubt is seen best."""
    from lgmcts.perception.camera import default_camera  # deferred: as in _perceive

    foot = np.asarray(default_camera(seen.workspace).position_m[:2])
    draws = [p for p in (_aside(seen, obj_id, rng, unseen=unseen) for _ in range(NEAR_CAMERA_DRAWS)) if p is not None]
    return min(draws, key=lambda p: float(np.hypot(*(np.asarray(p.xy) - foot)))) if draws else None


def _move_aside(ids, seen: Scene, truth: Scene, rng: np.random.Generator, purpose: str, near=()):
    """(true-frame moves, true scene after them): ``ids`` (highest first) moved to free spots of the
    perceived table (those in ``near``: to the free spot nearest the camera of a few drawn);
    objects with something seen above them, or with no free spot, stay, and so
    do objects the camera invented (a gripper reaching for one finds nothing to pick)."""
    from lgmcts.planner import apply_plan
    from lgmcts.planner.plan import Action, Plan
    from lgmcts.scene.geometry import footprint_at

    moves, placed, lifted = [], seen, []
    for i in sorted(ids, key=lambda k: -_top_m(seen, k)):  # the highest first
        if not truth.has(i):
            continue
        spot = _near_camera if i in near else _aside
        to = spot(placed, i, rng, unseen=tuple(lifted)) if not _under_something(seen, i) else None
        if to is not None:
            lifted.append(footprint_at(seen.obj(i).shape, seen.pose(i)))
            moves.append(Action(i, seen.pose(i), to, None, purpose))
            placed = placed.with_pose(i, to)
    if not moves:
        return (), truth
    moved = plan_in_true_frames(Plan("solved", tuple(moves)), seen, truth)
    return moved.actions, apply_plan(truth, moved)


def _looks(task, truth: Scene, prelude: tuple, mode: str, *, seed: int, rng: np.random.Generator) -> Look:
    """See ``truth``, moving aside what is seen on top of others until nothing is (``MAX_LOOKS``)."""
    prelude = list(prelude)
    for look in range(MAX_LOOKS + 1):
        seen, hidden, poor, doubts = _perceive(truth, mode, seed=seed + look)
        tops = sorted(set(hidden) | {o.id for o in seen.objects if o.on is not None})
        if not tops or look == MAX_LOOKS:
            break
        moves, truth = _move_aside(tops, seen, truth, rng, "unstack")
        if not moves:
            break
        prelude += list(moves)
    return Look(replace(task, scene=seen), truth, tuple(prelude), poor, doubts)


def doubtful_objects(seen: Scene, poor_fits=(), name_doubts=()) -> tuple[int, ...]:
    """Perceived objects that may hide or swallow others, the ones to move aside when the
    instruction cannot be grounded in what was seen: objects the camera could not name
    (``"object"``: often two touching objects of one colour seen as one), objects standing at
    least ``STACK_HEIGHT_RATIO`` times as tall as the flattest one (perhaps one on top of a
    hidden other), objects whose perceived footprints overlap (one may rest on the other),
    the ``poor_fits`` (ids whose outline explains their region poorly, as :class:`Look` lists them)
    and the objects of ``name_doubts`` (``(id, alternatives)``: a star that may be a flower, the
    one the instruction names perhaps)."""
    from lgmcts.scene.geometry import find_overlaps  # deferred: geometry with the moves it serves

    if not seen.objects:
        return ()
    flattest = min(o.height for o in seen.objects)
    out = {o.id for o in seen.objects if o.name == UNNAMED or o.height >= STACK_HEIGHT_RATIO * flattest}
    out |= {i for i in poor_fits if seen.has(i)}
    out |= {i for i, _ in name_doubts if seen.has(i)}
    for a, b, _ in find_overlaps(seen):
        out |= {a, b}
    return tuple(sorted(out))


def look_again(task, look: Look, mode: str, *, seed: int, ids=None) -> Look | None:
    """A second look after the method could not use the first (its instruction named what the
    camera did not see, or the perceived start was not a valid arrangement): the
    :func:`doubtful_objects` (or only ``ids``: the :func:`names_in_doubt` of a first look the
    method could use) are moved aside (``relocate`` moves, true frames, added to the prelude;
    objects whose names are in doubt to the free spot nearest the camera of ``NEAR_CAMERA_DRAWS``)
    and the table is seen again (with the look under stacks of :func:`perceive_task`).
    With ``ids``, the first look was usable and only those objects were in question: every other
    object the first look named without doubt keeps that name (the robot tracks what it did not
    touch; a fresh draw of the noise would otherwise put other far stars in doubt again).
    None when there is nothing doubtful or nothing could be moved."""
    rng = np.random.default_rng([seed, 1])
    seen = look.task.scene
    recheck = ids is not None
    ids = doubtful_objects(seen, look.poor_fits, look.name_doubts) if ids is None else tuple(ids)
    near = {i for i, _ in look.name_doubts}
    moves, truth = _move_aside(ids, seen, look.truth, rng, "relocate", near=near)
    if not moves:
        return None
    again = _looks(task, truth, look.prelude + tuple(moves), mode, seed=seed + SECOND_LOOK_SEED, rng=rng)
    if not recheck:
        return again
    settled = {o.id: o.name for o in seen.objects if o.id not in near and o.id not in {m.object for m in moves}}
    now = again.task.scene
    kept = now.with_objects(replace(o, name=settled.get(o.id, o.name)) for o in now.objects)
    return replace(again, task=replace(again.task, scene=kept),
                   name_doubts=tuple(d for d in again.name_doubts if d[0] not in settled))


def plan_in_true_frames(plan, perceived: Scene, truth: Scene):
    """The plan with every action's poses moved from perceived to true object frames."""
    actions = []
    for a in plan.actions:
        if not (perceived.has(a.object) and truth.has(a.object)):
            actions.append(a)  # an object the camera invented: execution will refuse it
            continue
        offset = _compose(_inverse(perceived.pose(a.object)), truth.pose(a.object))
        actions.append(replace(a, from_pose=_compose(a.from_pose, offset), to_pose=_compose(a.to_pose, offset)))
    return replace(plan, actions=tuple(actions))
