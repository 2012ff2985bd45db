"""The ``elgr-v1`` suite: multi-pattern tabletop tasks with infeasible starts (paper V-C).

Each task composes two goals from line, circle, rectangle and spatial; task ``i`` uses the
pattern pair ``PAIRS[i % 10]`` (all unordered pairs with repetition, 160 tasks each in the
default 1,600). The table is x 0.3..0.7, y -0.4..0.4 m with at most 10 flat kitting objects
(:mod:`lgmcts.bench.objects`).

Construction, for one attempt's random stream:

1. Referring expressions first: each shape goal gets a reference kind
   (``GROUP_REF_WEIGHTS``), spatial goals a ``unique`` object and a ``unique`` or
   ``any_name`` anchor (``ANY_NAME_ANCHOR_RATE``); the anchor is a member of the other
   goal's group with ``ANCHOR_IN_GROUP_RATE``. Colours and names are reserved so that
   every reference denotes exactly its goal's objects, which is checked with
   :func:`lgmcts.bench.templates.denotation`.
2. The ground-truth arrangement by direct geometric construction: lines, circles and
   rectangles spaced by bounding circles (never overlapping), spatial objects in a sector
   within 15 deg of the direction; anchors that no goal moves keep their start pose.
3. The start: with ``CROWDED_RATE`` one to three non-goal objects sit on goal slots of the
   ground truth; with ``STACKED_RATE`` a non-goal object rests on a goal object (with
   ``DOUBLE_STACK_RATE`` a second one on top of it), centre of mass over the contact region
   (``STACK_STABILITY_MARGIN_M`` inside it) so that the stack stands. Flags record what was realised.
4. Verification: the start loads with full validation, the target is collision-free and
   passes ``check_goals``, the start does not already pass. A failed attempt moves on to
   the next sub-seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import Point

from lgmcts.bench import templates as T
from lgmcts.bench.layout import Layout, footprint_at, place_pattern
from lgmcts.bench.objects import ELGR_ACROSS_M, ELGR_COLORS, KITTING, kitting_shape
from lgmcts.bench.suite import SuiteSpec, Task, task_rng
from lgmcts.bench.verify import GenerationRetry, generate_with_retries, verify_task
from lgmcts.errors import BenchmarkError
from lgmcts.goals import Goal, GoalSet
from lgmcts.goals.model import RELATION_DIRECTIONS
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.shapes import Shape, bounding_radius

SUITE_ID = "elgr-v1"
DEFAULT_SIZE = 1600
WORKSPACE = Workspace((0.3, 0.7), (-0.4, 0.4))
MAX_OBJECTS = 10
PAIRS = (("line", "line"), ("line", "circle"), ("line", "rectangle"), ("line", "spatial"),
         ("circle", "circle"), ("circle", "rectangle"), ("circle", "spatial"),
         ("rectangle", "rectangle"), ("rectangle", "spatial"), ("spatial", "spatial"))
GROUP_SIZES = {"line": (3, 5), "circle": (3, 5), "rectangle": (4, 5)}  # inclusive ranges
GROUP_REF_WEIGHTS = {"color_all": 0.3, "all_name": 0.3, "same_color": 0.2, "except": 0.2}
CROWDED_RATE = 0.5  # start has non-goal objects on ground-truth goal slots
STACKED_RATE = 0.35  # start has an object resting on a goal object
DOUBLE_STACK_RATE = 0.3  # of stacked starts: a second object on top of the first
ANCHOR_IN_GROUP_RATE = 0.5  # spatial anchor is a member of the other goal's group
ANY_NAME_ANCHOR_RATE = 0.4  # spatial anchor referred to as "one {name}"
SHARED_ANCHOR_RATE = 0.3  # spatial+spatial: both goals use the same anchor
EXTRA_DISTRACTORS = (0, 2)  # inclusive range of plain distractors
SPACING_GAP_M = (0.006, 0.03)  # gap between bounding circles of pattern neighbours (m)
SPATIAL_GAP_M = (0.006, 0.035)  # gap between bounding circles of object and anchor (m)
SPATIAL_JITTER_RAD = math.radians(15.0)  # ground-truth spatial direction jitter
STACK_OFFSET_M = 0.003  # largest offset (m) of a stacked object's centroid from its support's centroid
STACK_STABILITY_MARGIN_M = 0.004  # centre of mass at least this far inside the contact region
STACK_RADIUS_RATIO = 1.25  # a stacked object's bounding radius at most this times its support's
LAYOUT_TRIES = 60


@dataclass
class _Draft:
    """One object while the task is being built (mutable, local to one attempt)."""

    role: str  # member, moved, anchor, ref, except, twin, distractor
    color: str | None = None
    name: str | None = None
    shape: Shape | None = None
    start: Pose2D | None = None
    start_on: int | None = None  # draft index
    target: Pose2D | None = None
    id: int = -1

    @property
    def movable_extra(self) -> bool:
        return self.role in ("ref", "except", "twin", "distractor")


@dataclass
class _GoalDraft:
    pattern: str
    members: list[int] = field(default_factory=list)  # draft indices
    kind: str = ""  # reference kind of the group / "unique" for spatial objects
    ref_name: str = ""  # same_color reference name / except name / all_name name
    ref_color: str = ""
    relation: tuple[str, ...] = ()
    anchor: int | None = None
    anchor_kind: str = ""


def family_of(index: int) -> str:
    return "+".join(PAIRS[index % len(PAIRS)])


def _weighted(options: dict[str, float], rng: np.random.Generator) -> str:
    keys = list(options)
    p = np.array([options[k] for k in keys], dtype=float)
    return keys[int(rng.choice(len(keys), p=p / p.sum()))]


class _Names:
    """Colour and name reservations that keep references unambiguous."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.colors = [str(c) for c in rng.permutation(ELGR_COLORS)]
        self.names = [str(n) for n in rng.permutation(list(KITTING))]
        self.reserved_colors: set[str] = set()
        self.reserved_names: set[str] = set()

    def take_color(self) -> str:
        c = next(c for c in self.colors if c not in self.reserved_colors)
        self.reserved_colors.add(c)
        return c

    def take_name(self, plural: bool) -> str:
        n = next(n for n in self.names if n not in self.reserved_names and (KITTING[n] or not plural))
        self.reserved_names.add(n)
        return n

    def fill(self, objs: list[_Draft]) -> None:
        used = {(o.color, o.name) for o in objs if o.color and o.name}
        free_colors = [c for c in self.colors if c not in self.reserved_colors]
        free_names = [n for n in self.names if n not in self.reserved_names]
        for o in objs:
            if o.color and o.name:
                continue
            options = [(c, n) for c in ([o.color] if o.color else free_colors)
                       for n in ([o.name] if o.name else free_names) if (c, n) not in used]
            if not options:
                raise GenerationRetry("no unused colour/name pair left")
            o.color, o.name = options[int(self.rng.integers(len(options)))]
            used.add((o.color, o.name))


def _plan_objects(pair: tuple[str, str], rng: np.random.Generator, stacked: bool, crowded: bool):
    """Choose roles, references, colours and names. Returns (objs, goal drafts)."""
    names = _Names(rng)
    objs: list[_Draft] = []
    goals: list[_GoalDraft] = []

    def new(role: str, **kw) -> int:
        objs.append(_Draft(role, **kw))
        return len(objs) - 1

    # Group sizes first, shrunk to the object budget.
    shape_patterns = [p for p in pair if p != "spatial"]
    sizes = [int(rng.integers(GROUP_SIZES[p][0], GROUP_SIZES[p][1] + 1)) for p in shape_patterns]
    kinds = [_weighted(GROUP_REF_WEIGHTS, rng) for _ in shape_patterns]
    extra = sum(1 for k in kinds if k in ("same_color", "except")) + 3 * pair.count("spatial")
    while sum(sizes) + extra > MAX_OBJECTS - 1:
        k = int(np.argmax([s - GROUP_SIZES[p][0] for s, p in zip(sizes, shape_patterns)]))
        if sizes[k] <= GROUP_SIZES[shape_patterns[k]][0]:
            break
        sizes[k] -= 1

    for pattern, size, kind in zip(shape_patterns, sizes, kinds):
        g = _GoalDraft(pattern, kind=kind)
        if kind in ("color_all", "same_color"):
            g.ref_color = names.take_color()
            g.members = [new("member", color=g.ref_color) for _ in range(size)]
            if kind == "same_color":
                g.ref_name = names.take_name(plural=False)
                new("ref", color=g.ref_color, name=g.ref_name)
        else:
            g.ref_name = names.take_name(plural=True)
            g.members = [new("member", name=g.ref_name) for _ in range(size)]
            if kind == "except":
                new("except", name=g.ref_name)
        goals.append(g)

    shape_goals = list(goals)
    first_spatial_anchor: int | None = None
    for _ in range(pair.count("spatial")):
        g = _GoalDraft("spatial", kind="unique")
        g.members = [new("moved")]
        g.relation = T.RELATIONS_12[int(rng.integers(len(T.RELATIONS_12)))]
        g.anchor_kind = "any_name" if rng.random() < ANY_NAME_ANCHOR_RATE else "unique"
        if shape_goals and rng.random() < ANCHOR_IN_GROUP_RATE:
            group = shape_goals[0]
            g.anchor = group.members[int(rng.integers(len(group.members)))]
        elif first_spatial_anchor is not None and rng.random() < SHARED_ANCHOR_RATE:
            g.anchor = first_spatial_anchor
        else:
            g.anchor = new("anchor")
            if g.anchor_kind == "any_name":
                objs[g.anchor].name = names.take_name(plural=False)
                new("twin", name=objs[g.anchor].name)
        if first_spatial_anchor is None:
            first_spatial_anchor = g.anchor
        goals.append(g)

    n_needed = (1 if stacked else 0) + (1 if crowded else 0)
    n_extra = sum(1 for o in objs if o.movable_extra)
    n_add = max(0, n_needed - n_extra) + int(rng.integers(EXTRA_DISTRACTORS[0], EXTRA_DISTRACTORS[1] + 1))
    for _ in range(max(0, min(n_add, MAX_OBJECTS - len(objs)))):
        new("distractor")
    if len(objs) > MAX_OBJECTS:
        raise GenerationRetry(f"{len(objs)} objects exceed the budget of {MAX_OBJECTS}")
    names.fill(objs)
    for o in objs:
        o.shape = kitting_shape(o.name, float(rng.uniform(*ELGR_ACROSS_M)))
    return objs, goals


# ---- ground-truth geometry -------------------------------------------------------------------

def _place_group(objs: list[_Draft], g: _GoalDraft, target: Layout, rng: np.random.Generator) -> None:
    poses = place_pattern(g.pattern, [objs[i].shape for i in g.members], list(g.members), target, rng,
                          gap_m=SPACING_GAP_M, tries=LAYOUT_TRIES)
    if poses is None:
        raise GenerationRetry(f"no room for the {g.pattern} of {len(g.members)} objects")
    for i, p in zip(g.members, poses):
        objs[i].target = p


def _place_spatial(objs: list[_Draft], g: _GoalDraft, target: Layout, rng: np.random.Generator) -> None:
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


def _layout(objs: list[_Draft], goals: list[_GoalDraft], rng: np.random.Generator, crowded: bool, stacked: bool):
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
                pose = _centred_on(o.shape, start.polys[int(b)], rng)
                poly = footprint_at(o.shape, pose)
                if (start.fits(poly, ignore=tuple(chain)) and start.polys[int(b)].contains(Point(pose.x, pose.y))
                        and _stable(objs, start, k, poly, int(b))):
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


def _centred_on(shape: Shape, base_poly, rng: np.random.Generator) -> Pose2D:
    """A random-yaw pose whose footprint centroid (the prism's centre of mass) sits over the
    centroid of ``base_poly``, within ``STACK_OFFSET_M``."""
    yaw = float(rng.uniform(-math.pi, math.pi))
    c_local = shape.footprint.centroid
    c, s = math.cos(yaw), math.sin(yaw)
    gx = base_poly.centroid.x + float(rng.uniform(-STACK_OFFSET_M, STACK_OFFSET_M))
    gy = base_poly.centroid.y + float(rng.uniform(-STACK_OFFSET_M, STACK_OFFSET_M))
    return Pose2D(gx - (c * c_local.x - s * c_local.y), gy - (s * c_local.x + c * c_local.y), yaw)


def _supported(top_poly, base_poly, com) -> bool:
    """The centre of mass ``com`` lies inside the contact region's convex hull, with margin."""
    contact = top_poly.intersection(base_poly).convex_hull.buffer(-STACK_STABILITY_MARGIN_M)
    return contact.contains(com)


def _stable(objs: list[_Draft], start: Layout, k: int, poly, b: int) -> bool:
    """Object ``k`` at ``poly`` resting on ``b`` stands, and so does the stack below it."""
    if not _supported(poly, start.polys[b], poly.centroid):
        return False
    below = objs[b].start_on
    if below is None:
        return True
    upper = [start.polys[b], poly]
    area = sum(p.area for p in upper)  # equal heights and densities: area-weighted centroid
    com = Point(sum(p.centroid.x * p.area for p in upper) / area, sum(p.centroid.y * p.area for p in upper) / area)
    return _supported(start.polys[b], start.polys[below], com)


def _chain(objs: list[_Draft], k: int) -> list[int]:
    out = [k]
    while objs[out[-1]].start_on is not None:
        out.append(objs[out[-1]].start_on)
    return out


# ---- assembly ---------------------------------------------------------------------------------

def _ref(g: _GoalDraft) -> T.ObjectRef:
    if g.kind == "color_all":
        return T.ObjectRef("color_all", color=g.ref_color)
    if g.kind == "same_color":
        return T.ObjectRef("same_color", name=g.ref_name)
    if g.kind == "all_name":
        return T.ObjectRef("all_name", name=g.ref_name, plural=KITTING[g.ref_name])
    raise BenchmarkError(f"unknown kind of elgr object reference {g.kind!r}.",
                         remedy="Use 'color_all', 'same_color' or 'all_name' (a bug in the elgr generator).")


@dataclass(frozen=True)
class TaskDraft:
    """A generated task before its instruction is worded (shared by elgr-v1 and elgr-v2).

    ``rng`` is the task's random stream, positioned where the wording starts; ``clauses`` say
    in structure what ``goals`` say in ids (same order).
    """

    suite: str
    index: int
    start: Scene
    target: Scene
    goals: GoalSet
    clauses: tuple
    meta: dict
    rng: np.random.Generator

    @property
    def scene_names(self) -> frozenset[str]:
        return frozenset(o.name for o in self.start.objects)

    def task(self, instruction: str, *, goals: GoalSet | None = None, meta: dict | None = None) -> Task:
        """The verified task with ``instruction`` (and, for elgr-v2, extra goals and meta)."""
        task = Task(self.suite, self.index, family_of(self.index), self.start, goals or self.goals, self.target,
                    instruction, {**self.meta, **(meta or {})})
        verify_task(task)
        return task


def _build(index: int, attempt: int) -> Task:
    draft = draft_task(SUITE_ID, index, attempt)
    instruction = T.render_instruction(list(draft.clauses), draft.rng, scene_names=draft.scene_names)
    return draft.task(instruction)


def draft_task(suite_id: str, index: int, attempt: int) -> TaskDraft:
    """Scene, goals and clauses of task ``index`` drawn from the stream of ``suite_id``.

    Raises :class:`GenerationRetry` when this attempt's draw cannot make a valid task.
    """
    rng = task_rng(suite_id, index, attempt)
    pair = PAIRS[index % len(PAIRS)]
    crowded, stacked = bool(rng.random() < CROWDED_RATE), bool(rng.random() < STACKED_RATE)
    objs, goals = _plan_objects(pair, rng, stacked, crowded)
    real_crowded, real_stacked = _layout(objs, goals, rng, crowded, stacked)
    for new_id, k in enumerate(rng.permutation(len(objs))):
        objs[int(k)].id = new_id
    ordered = sorted(objs, key=lambda o: o.id)

    def scene_of(poses: str) -> Scene:
        out = []
        for o in ordered:
            on = objs[o.start_on].id if poses == "start" and o.start_on is not None else None
            out.append(SceneObject(o.id, o.name, o.color, o.shape, getattr(o, poses), on))
        return Scene(WORKSPACE, tuple(out))

    start, target = scene_of("start"), scene_of("target")
    if rng.random() < 0.5:
        goals = goals[::-1]
    goal_values, clauses, anchor_choices = [], [], {}
    for gi, g in enumerate(goals):
        ids = tuple(objs[i].id for i in g.members)
        if g.pattern == "spatial":
            moved, anchor = objs[g.members[0]], objs[g.anchor]
            obj_ref = T.ObjectRef("unique", name=moved.name, color=moved.color)
            anchor_ref = (T.ObjectRef("any_name", name=anchor.name) if g.anchor_kind == "any_name"
                          else T.ObjectRef("unique", name=anchor.name, color=anchor.color))
            if anchor_ref.kind == "any_name" and moved.name == anchor.name:
                raise GenerationRetry("'one X' anchor shares the moved object's name")
            if T.denotation(obj_ref, start) != ids:
                raise GenerationRetry("spatial object reference is ambiguous")
            choices = T.denotation(anchor_ref, start, exclude=ids)
            if anchor.id not in choices or (anchor_ref.kind == "unique" and choices != (anchor.id,)):
                raise GenerationRetry("anchor reference is ambiguous")
            if anchor_ref.kind == "any_name":
                anchor_choices[str(gi)] = list(choices)
            goal_values.append(Goal("spatial", ids, tuple(g.relation), anchor.id))
            clauses.append(T.Clause("spatial", obj_ref, tuple(g.relation), anchor_ref))
        else:
            if g.kind == "except":
                excluded = next(o for o in objs if o.role == "except" and o.name == g.ref_name)
                ref = T.ObjectRef("except", name=g.ref_name, plural=KITTING[g.ref_name], color=excluded.color)
            else:
                ref = _ref(g)
            if set(T.denotation(ref, start)) != set(ids):
                raise GenerationRetry(f"reference {ref} does not denote exactly the group")
            goal_values.append(Goal(g.pattern, tuple(sorted(ids))))
            clauses.append(T.Clause(g.pattern, ref))
    meta = {"attempt": attempt, "crowded": real_crowded, "stacked": real_stacked, "n_objects": len(objs),
            "anchor_choices": anchor_choices, "references": [c.objects.kind for c in clauses]}
    return TaskDraft(suite_id, index, start, target, GoalSet(tuple(goal_values)), tuple(clauses), meta, rng)


def generate(index: int) -> Task:
    """Task ``index`` of ``elgr-v1`` (deterministic; independent of every other index)."""
    return generate_with_retries(SUITE_ID, index, _build)


def suite_spec() -> SuiteSpec:
    return SuiteSpec(SUITE_ID, DEFAULT_SIZE, generate, family_of, tuple("+".join(p) for p in PAIRS),
                     default_execute="fast", parsed=True,
                     description=("ELGR-style multi-pattern tasks: two goals from line, circle, rectangle and "
                                  "spatial (12 relations), up to 10 flat kitting objects on a 0.4 x 0.8 m table, "
                                  f"crowded starts at a nominal {CROWDED_RATE:.0%} and stacked starts at "
                                  f"{STACKED_RATE:.0%}, instructions from templates."))
