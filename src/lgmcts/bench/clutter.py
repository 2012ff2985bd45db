"""The ``clutter-v1`` suite: dense tables, three-pattern compounds, household scale (issue 11).

Task ``i`` has kind ``KINDS[i % 3]`` (the three kinds in equal parts, 200 each in the default
600; the development split is the first half of the indices, the test split the second):

* ``dense``: 15 to 25 flat kitting objects on a 0.3 x 0.5 m table, two goals from line,
  circle, rectangle (4 to 6 members) and spatial; the start puts clutter onto every slot
  the goal objects left that it can, buries up to two goal objects, and leaves under
  ``DENSE_FREE_MAX`` of the table free for a typical goal object.
* ``compound``: 10 to 14 kitting objects, three goals (two planar patterns and a tower, or
  a planar pattern, a tower and a spatial goal, or two planar patterns and a spatial goal);
  goal objects buried under one or two others, towers up to three high, spatial anchors
  (which no goal moves) stacked on another object or pushed against the table edge.
* ``household``: plates (8.5 to 11 cm radius), bowls, utensils (16 to 23 cm), cups and
  clutter on a 0.8 x 1.0 m table; a dinner setting (plates and bowl in a tower, fork left
  of the bottom plate, knife and spoon right of it, the utensils in a line), sometimes a
  line of cups; the plate (tower base and anchor) starts by the edge where its relation has
  no room, and clutter sits on the target slots.

Construction: the target arrangement first (patterns spaced by bounding circles, verified by
``check_goals`` and the overlap and workspace checks), then the start derived from it by
legal moves (:class:`lgmcts.bench.scramble.Scrambler`). The meta records the witness plan
(the moves undone in reverse, validated with :func:`lgmcts.planner.validate_plan`), its
length, the lower bound of :func:`lgmcts.planner.bounds.plan_lower_bound`, the kind, the
object count and the free fraction of the start.
"""

from __future__ import annotations

import math

import numpy as np

from lgmcts.bench.layout import Layout, footprint_at, place_pattern
from lgmcts.bench.objects import ELGR_ACROSS_M, ELGR_COLORS, HOUSEHOLD_COLORS, KITTING, household_shape, kitting_shape
from lgmcts.bench.scramble import Scrambler, free_fraction, witness_plan
from lgmcts.bench.structformer import describe_goals
from lgmcts.bench.suite import SuiteSpec, Task, task_rng
from lgmcts.bench.verify import GenerationRetry, generate_with_retries, verify_task
from lgmcts.goals import Goal, GoalSet
from lgmcts.goals.model import RELATION_DIRECTIONS
from lgmcts.planner import plan_to_dict, validate_plan
from lgmcts.planner.bounds import plan_lower_bound
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.shapes import Box, Cylinder, bounding_radius

SUITE_ID = "clutter-v1"
DEFAULT_SIZE = 600
KINDS = ("dense", "compound", "household")
DENSE_WORKSPACE = Workspace((0.3, 0.6), (-0.25, 0.25))
COMPOUND_WORKSPACE = Workspace((0.3, 0.7), (-0.4, 0.4))
HOUSEHOLD_WORKSPACE = Workspace((0.2, 1.0), (-0.5, 0.5))
DENSE_OBJECTS = (15, 25)  # inclusive
COMPOUND_OBJECTS = (10, 14)
HOUSEHOLD_CLUTTER = (5, 9)
DENSE_FREE_MAX = 0.3  # dense starts leave less than this share of the table free for a goal object
GROUP_SIZES = {"line": (3, 5), "circle": (3, 5), "rectangle": (4, 5)}
DENSE_GROUP_SIZES = {"line": (4, 6), "circle": (4, 6), "rectangle": (4, 6)}
PLANAR = ("line", "circle", "rectangle")
SPACING_GAP_M = (0.006, 0.03)  # gap between bounding circles of pattern neighbours (m)
SPATIAL_GAP_M = (0.01, 0.035)  # gap between bounding circles of object and anchor (m)
SPATIAL_JITTER_RAD = math.radians(12.0)
UTENSIL_GAP_M = (0.012, 0.03)
TARGET_MARGIN_M = 0.004  # m: gap between target footprints of different groups and clutter
LAYOUT_TRIES = 60
CLUTTER_NAMES = ("cup", "mug", "can", "bottle", "box", "bowl")


def family_of(index: int) -> str:
    if not 0 <= index < DEFAULT_SIZE:
        raise IndexError(f"{SUITE_ID} has tasks 0..{DEFAULT_SIZE - 1}, not {index}")
    return KINDS[index % len(KINDS)]


# -- drafts --------------------------------------------------------------------------------

class _Draft:
    """Objects of one attempt: shape, name, colour, target pose and support (by draft index)."""

    def __init__(self, workspace: Workspace) -> None:
        self.ws = workspace
        self.objs: list[dict] = []
        self.layout = Layout(workspace)
        self.goals: list[tuple] = []  # (pattern, member indices, relation, anchor index)

    def new(self, name: str, color: str, shape) -> int:
        self.objs.append({"name": name, "color": color, "shape": shape, "target": None, "on": None})
        return len(self.objs) - 1

    def put(self, k: int, pose: Pose2D, on: int | None = None) -> None:
        self.objs[k]["target"], self.objs[k]["on"] = pose, on
        if on is None:
            self.layout.add(k, footprint_at(self.objs[k]["shape"], pose))

    def free_pose(self, k: int, rng, margin_m: float = TARGET_MARGIN_M) -> Pose2D | None:
        return self.layout.random_free_pose(self.objs[k]["shape"], rng, margin_m=margin_m)

    def pattern(self, pattern: str, members: list[int], rng) -> None:
        poses = place_pattern(pattern, [self.objs[k]["shape"] for k in members], members, self.layout, rng,
                              gap_m=SPACING_GAP_M, tries=LAYOUT_TRIES)
        if poses is None:
            raise GenerationRetry(f"no room for the {pattern}")
        for k, p in zip(members, poses):
            self.objs[k]["target"] = p
        self.goals.append((pattern, members, (), None))

    def spatial(self, k: int, relation: tuple[str, ...], anchor: int, rng) -> None:
        a = self.objs[anchor]
        d = np.sum([RELATION_DIRECTIONS[r] for r in relation], axis=0)
        base = math.atan2(d[1], d[0])
        for _ in range(LAYOUT_TRIES):
            phi = base + float(rng.uniform(-SPATIAL_JITTER_RAD, SPATIAL_JITTER_RAD))
            dist = bounding_radius(a["shape"]) + bounding_radius(self.objs[k]["shape"]) + float(
                rng.uniform(*SPATIAL_GAP_M))
            pose = Pose2D(a["target"].x + dist * math.cos(phi), a["target"].y + dist * math.sin(phi),
                          float(rng.uniform(-math.pi, math.pi)))
            poly = footprint_at(self.objs[k]["shape"], pose)
            if self.layout.fits(poly) and not self.layout.hits(poly.buffer(TARGET_MARGIN_M)):
                self.put(k, pose)
                self.goals.append(("spatial", [k], relation, anchor))
                return
        raise GenerationRetry("no room next to the spatial anchor")

    def clutter(self, k: int, rng) -> bool:
        pose = self.free_pose(k, rng)
        if pose is None:
            return False
        self.put(k, pose)
        return True


def _kitting(d: _Draft, rng, n: int) -> list[int]:
    names = list(KITTING)
    out = []
    for _ in range(n):
        name = str(names[int(rng.integers(len(names)))])
        color = str(ELGR_COLORS[int(rng.integers(len(ELGR_COLORS)))])
        out.append(d.new(name, color, kitting_shape(name, float(rng.uniform(*ELGR_ACROSS_M)))))
    return out


def _relation(rng) -> tuple[str, ...]:
    return (str(rng.choice(["left", "right", "front", "behind"])),)


def _size(pattern: str, rng, sizes=GROUP_SIZES) -> int:
    lo, hi = sizes[pattern]
    return int(rng.integers(lo, hi + 1))


# -- the three kinds: target arrangement, then the scrambled start ---------------------------

def _dense(rng) -> tuple[_Draft, dict]:
    d = _Draft(DENSE_WORKSPACE)
    n = int(rng.integers(DENSE_OBJECTS[0], DENSE_OBJECTS[1] + 1))
    ids = _kitting(d, rng, n)
    pats = [str(p) for p in rng.choice(PLANAR + ("spatial",), size=2)]
    if pats == ["spatial", "spatial"]:
        pats[0] = str(rng.choice(PLANAR))
    free = list(ids)
    members_all = []
    for p in sorted(pats, key=lambda p: p == "spatial"):
        if p == "spatial":
            anchor = free.pop()
            pose = d.free_pose(anchor, rng)
            if pose is None:
                raise GenerationRetry("no room for the anchor")
            d.put(anchor, pose)
            k = free.pop()
            d.spatial(k, _relation(rng), anchor, rng)
            members_all.append(k)
        else:
            m = [free.pop() for _ in range(_size(p, rng, DENSE_GROUP_SIZES))]
            d.pattern(p, m, rng)
            members_all += m
    placed_clutter = [k for k in free if d.clutter(k, rng)]
    _drop_unplaced(d)
    if len(d.objs) < DENSE_OBJECTS[0]:
        raise GenerationRetry("too few objects fit")
    return d, {"displace": 1.0, "squat": (6, 12), "bury": (0, 2), "clutter_pool": len(placed_clutter)}


def _drop_unplaced(d: _Draft) -> None:
    """Forget the objects that found no target pose, renumbering the goals' draft indices."""
    keep = [k for k, o in enumerate(d.objs) if o["target"] is not None]
    new = {k: j for j, k in enumerate(keep)}
    d.objs = [d.objs[k] for k in keep]
    for o in d.objs:
        o["on"] = new[o["on"]] if o["on"] is not None else None
    d.goals = [(p, [new[k] for k in m], rel, new[a] if a is not None else None) for p, m, rel, a in d.goals]


def _compound(rng) -> tuple[_Draft, dict]:
    d = _Draft(COMPOUND_WORKSPACE)
    combo = int(rng.integers(3))
    planar = [str(p) for p in rng.choice(PLANAR, size=2 if combo != 1 else 1)]
    tower_n = int(rng.integers(2, 4)) if combo in (0, 1) else 0
    for p in planar:
        n_m = _size(p, rng)
        m = _kitting(d, rng, n_m)
        d.pattern(p, m, rng)
    meta = {"displace": 0.7, "squat": (0, 2), "bury": (1, 2), "edge_anchor": False}
    if tower_n:
        across = sorted((float(rng.uniform(0.045, 0.058)) for _ in range(tower_n)), reverse=True)
        tower = []
        for a in across:
            shape = Box((a, a, 0.018)) if rng.random() < 0.5 else Cylinder(a / 2, 0.018)
            tower.append(d.new("square" if isinstance(shape, Box) else "disc",
                               str(ELGR_COLORS[int(rng.integers(len(ELGR_COLORS)))]), shape))
        pose = d.free_pose(tower[0], rng)
        if pose is None:
            raise GenerationRetry("no room for the tower")
        d.put(tower[0], pose)
        for below, above in zip(tower, tower[1:]):
            d.put(above, Pose2D(pose.x, pose.y, float(rng.uniform(-math.pi, math.pi))), below)
        d.goals.append(("tower", tower, (), None))
    if combo in (1, 2):
        rel = _relation(rng)
        anchor = _kitting(d, rng, 1)[0]
        stacked = rng.random() < 0.5
        if stacked:
            base = d.new("square", str(ELGR_COLORS[int(rng.integers(len(ELGR_COLORS)))]), Box((0.058, 0.058, 0.018)))
            pose = d.free_pose(base, rng, margin_m=0.07)
            if pose is None:
                raise GenerationRetry("no room for the stacked anchor")
            d.put(base, pose)
            d.objs[anchor]["shape"] = kitting_shape("disc", 0.05)
            d.objs[anchor]["name"] = "disc"
            d.put(anchor, Pose2D(pose.x, pose.y, 0.0), base)
            d.layout.add(anchor, footprint_at(d.objs[anchor]["shape"], Pose2D(pose.x, pose.y, 0.0)))
        else:
            pose = d.free_pose(anchor, rng, margin_m=0.07)
            if pose is None:
                raise GenerationRetry("no room for the anchor")
            d.put(anchor, pose)
            meta["edge_anchor"] = True
        k = _kitting(d, rng, 1)[0]
        d.spatial(k, rel, anchor, rng)
    n = int(rng.integers(COMPOUND_OBJECTS[0], COMPOUND_OBJECTS[1] + 1))
    extra = _kitting(d, rng, max(2, n - len(d.objs)))
    for k in extra:
        d.clutter(k, rng)
    _drop_unplaced(d)
    return d, meta


def _household(rng) -> tuple[_Draft, dict]:
    d = _Draft(HOUSEHOLD_WORKSPACE)

    def new(name: str) -> int:
        return d.new(name, str(HOUSEHOLD_COLORS[int(rng.integers(len(HOUSEHOLD_COLORS)))]), household_shape(name, rng))

    tower = sorted([new("plate") for _ in range(1 if rng.random() < 0.6 else 2)] + [new("bowl")],
                   key=lambda k: -bounding_radius(d.objs[k]["shape"]))
    names = ["fork", "knife", "spoon"] if rng.random() < 0.5 else (["fork", "knife"] if rng.random() < 0.5
                                                                   else ["fork", "spoon"])
    utensils = [new(n) for n in names]
    plate = tower[0]
    r_plate = bounding_radius(d.objs[plate]["shape"])
    for _ in range(LAYOUT_TRIES):
        pose = d.free_pose(plate, rng, margin_m=0.30)
        if pose is None:
            break
        y_left, y_right, ok, poses = pose.y + r_plate, pose.y - r_plate, True, {}
        for k in utensils:
            w = d.objs[k]["shape"].size[1]
            gap = float(rng.uniform(*UTENSIL_GAP_M))
            if d.objs[k]["name"] == "fork":
                y, y_left = y_left + gap + w / 2, y_left + gap + w
            else:
                y, y_right = y_right - gap - w / 2, y_right - gap - w
            poses[k] = Pose2D(pose.x + float(rng.uniform(-0.004, 0.004)), y, 0.0)
            ok = ok and d.layout.fits(footprint_at(d.objs[k]["shape"], poses[k]))
        if ok and d.layout.fits(footprint_at(d.objs[plate]["shape"], pose)):
            break
    else:
        raise GenerationRetry("no room for the table setting")
    if pose is None:
        raise GenerationRetry("no room for the table setting")
    d.put(plate, pose)
    for below, above in zip(tower, tower[1:]):
        d.put(above, Pose2D(pose.x, pose.y, float(rng.uniform(-math.pi, math.pi))), below)
    for k in utensils:
        d.put(k, poses[k])
    d.goals.append(("tower", tower, (), None))
    d.goals.append(("line", sorted(utensils), (), None))
    for k in utensils:
        d.goals.append(("spatial", [k], ("left",) if d.objs[k]["name"] == "fork" else ("right",), plate))
    if rng.random() < 0.5:
        cups = [new(str(rng.choice(["cup", "mug", "can"]))) for _ in range(int(rng.integers(3, 5)))]
        d.pattern("line", cups, rng)
    for _ in range(int(rng.integers(HOUSEHOLD_CLUTTER[0], HOUSEHOLD_CLUTTER[1] + 1))):
        d.clutter(new(str(rng.choice(CLUTTER_NAMES))), rng)
    _drop_unplaced(d)
    side = str(rng.choice(["left", "right"]))
    return d, {"displace": 0.8, "squat": (2, 4), "bury": (0, 1), "plate_edge": side}


def _build(index: int, attempt: int) -> Task:
    rng = task_rng(SUITE_ID, index, attempt)
    kind = family_of(index)
    d, how = {"dense": _dense, "compound": _compound, "household": _household}[kind](rng)
    n = len(d.objs)
    ids = [int(i) for i in rng.permutation(n)]
    order = sorted(range(n), key=lambda k: ids[k])
    target = Scene(d.ws, tuple(SceneObject(ids[k], d.objs[k]["name"], d.objs[k]["color"], d.objs[k]["shape"],
                                           d.objs[k]["target"], ids[d.objs[k]["on"]] if d.objs[k]["on"] is not None
                                           else None) for k in order))
    goals = GoalSet(tuple(Goal(p, tuple(ids[k] for k in m) if p == "tower" else tuple(sorted(ids[k] for k in m)),
                               rel, ids[a] if a is not None else None) for p, m, rel, a in d.goals))
    start, moves = _scramble(target, goals, how, rng)
    goal_ids = frozenset(goals.moved_objects)
    witness = witness_plan(start, moves, goal_ids)

    report = validate_plan(start, goals, witness)
    if not report.ok:
        raise GenerationRetry(f"witness plan invalid: {report.describe()}")
    member = sorted(goal_ids)
    radii = sorted((start.obj(o).radius, o) for o in member)
    ff = free_fraction(start, radii[len(radii) // 2][1])
    if kind == "dense" and ff >= DENSE_FREE_MAX:
        raise GenerationRetry(f"dense start leaves {ff:.0%} of the table free")
    meta = {"attempt": attempt, "kind": kind, "n_objects": n, "crowded": kind == "dense",
            "stacked": any(o.on is not None for o in start.objects), "anchor_choices": {},
            "free_fraction": round(ff, 4), "witness_length": len(witness.actions),
            "lower_bound": plan_lower_bound(start, goals), "witness": plan_to_dict(witness)}
    task = Task(SUITE_ID, index, kind, start, goals, target, describe_goals(goals, start), meta)
    verify_task(task)
    return task


def _scramble(target: Scene, goals: GoalSet, how: dict, rng) -> tuple[Scene, list]:
    """The start scene and the scrambling moves (see the module docstring)."""
    s = Scrambler(target, rng)
    goal_ids = set(goals.moved_objects)
    anchors = {g.anchor for g in goals if g.anchor is not None}
    clutter = [o.id for o in target.objects if o.id not in goal_ids and o.id not in anchors and o.on is None
               and not target.children(o.id)]
    # take towers apart (top first), then displace goal objects (top of any pile first)
    slots = []
    members = [o for g in goals for o in (reversed(g.objects) if g.pattern == "tower" else g.objects)]
    seen = set()
    for o in members:
        if o in seen:
            continue
        seen.add(o)
        if rng.random() < how["displace"] or (target.obj(o).on is not None):
            before = s.scene.pose(o)
            if s.displace(o, away_from=before, min_dist_m=0.05) and s.scene.obj(o).on is None:
                slots.append(before)
    if not s.moves:
        raise GenerationRetry("nothing was displaced")
    if "plate_edge" in how:  # household: the plate goes by the edge on the side of a relation
        plate = next(g.objects[0] for g in goals if g.pattern == "tower")
        s.push_to_edge(plate, RELATION_DIRECTIONS[how["plate_edge"]])
    if how.get("edge_anchor"):  # compound: an anchor no goal moves goes by the edge its relation points to
        for g in goals:
            if g.anchor is not None and g.anchor not in goal_ids and target.obj(g.anchor).on is None:
                s.push_to_edge(g.anchor, RELATION_DIRECTIONS[g.relation[0]])
    rng.shuffle(clutter)
    lo, hi = how["squat"]
    n_squat = int(rng.integers(lo, hi + 1))
    for slot in slots:
        if n_squat <= 0 or not clutter:
            break
        for c in list(clutter):
            if s.squat(c, slot):
                clutter.remove(c)
                n_squat -= 1
                break
    lo, hi = how["bury"]
    n_bury = int(rng.integers(lo, hi + 1))
    bases = [o for o in members if s.scene.obj(o).on is None and s.scene.is_clear(o)]
    rng.shuffle(bases)
    for base in bases:
        if n_bury <= 0:
            break
        for c in list(clutter):
            if s.bury(c, base):
                clutter.remove(c)
                n_bury -= 1
                if rng.random() < 0.5:  # a second one on top
                    for c2 in list(clutter):
                        if s.bury(c2, c):
                            clutter.remove(c2)
                            break
                break
    return s.scene, s.moves


def generate(index: int) -> Task:
    """Task ``index`` of ``clutter-v1`` (deterministic; independent of every other index)."""
    return generate_with_retries(SUITE_ID, index, _build)


def suite_spec() -> SuiteSpec:
    return SuiteSpec(SUITE_ID, DEFAULT_SIZE, generate, family_of, KINDS, default_execute="none", parsed=False,
                     description=("Planning in clutter (issue 11): dense tables (15-25 objects, two patterns, "
                                  "clutter on the target slots), three-pattern compounds (buried goal objects, "
                                  "towers, stacked or edge anchors) and household-scale dinner settings with "
                                  "clutter, 200 each; feasible by construction with a validated witness plan; "
                                  "the goal is given."))
