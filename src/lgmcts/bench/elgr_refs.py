"""elgr-v1 drafting, step 1: the objects' roles and the referring expressions of the goals.

Each shape goal gets a reference kind (``GROUP_REF_WEIGHTS``: all of one colour, all of one
name, the same colour as a named object, all of a name except one), spatial goals a
``unique`` object and a ``unique`` or ``any_name`` anchor (``ANY_NAME_ANCHOR_RATE``); the
anchor is a member of the other goal's group with ``ANCHOR_IN_GROUP_RATE``. Colours and
names are reserved (:class:`Names`) so that every reference denotes exactly its goal's
objects; :mod:`lgmcts.bench.elgr` checks that with :func:`lgmcts.bench.templates.denotation`
once the scene exists. The objects are mutable drafts local to one generation attempt.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lgmcts.bench import templates as T
from lgmcts.bench.objects import ELGR_ACROSS_M, ELGR_COLORS, KITTING, kitting_shape
from lgmcts.bench.verify import GenerationRetry
from lgmcts.errors import BenchmarkError
from lgmcts.scene import Pose2D
from lgmcts.scene.shapes import Shape

MAX_OBJECTS = 10
GROUP_SIZES = {"line": (3, 5), "circle": (3, 5), "rectangle": (4, 5)}  # inclusive ranges
GROUP_REF_WEIGHTS = {"color_all": 0.3, "all_name": 0.3, "same_color": 0.2, "except": 0.2}
ANCHOR_IN_GROUP_RATE = 0.5  # spatial anchor is a member of the other goal's group
ANY_NAME_ANCHOR_RATE = 0.4  # spatial anchor referred to as "one {name}"
SHARED_ANCHOR_RATE = 0.3  # spatial+spatial: both goals use the same anchor
EXTRA_DISTRACTORS = (0, 2)  # inclusive range of plain distractors


@dataclass
class Draft:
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
class GoalDraft:
    pattern: str
    members: list[int] = field(default_factory=list)  # draft indices
    kind: str = ""  # reference kind of the group / "unique" for spatial objects
    ref_name: str = ""  # same_color reference name / except name / all_name name
    ref_color: str = ""
    relation: tuple[str, ...] = ()
    anchor: int | None = None
    anchor_kind: str = ""


def _weighted(options: dict[str, float], rng: np.random.Generator) -> str:
    keys = list(options)
    p = np.array([options[k] for k in keys], dtype=float)
    return keys[int(rng.choice(len(keys), p=p / p.sum()))]


class Names:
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

    def fill(self, objs: list[Draft]) -> None:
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


def plan_objects(pair: tuple[str, str], rng: np.random.Generator, stacked: bool, crowded: bool):
    """Choose roles, references, colours and names. Returns (objs, goal drafts)."""
    names = Names(rng)
    objs: list[Draft] = []
    goals: list[GoalDraft] = []

    def new(role: str, **kw) -> int:
        objs.append(Draft(role, **kw))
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
        g = GoalDraft(pattern, kind=kind)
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
        g = GoalDraft("spatial", kind="unique")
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


def object_ref(g: GoalDraft) -> T.ObjectRef:
    if g.kind == "color_all":
        return T.ObjectRef("color_all", color=g.ref_color)
    if g.kind == "same_color":
        return T.ObjectRef("same_color", name=g.ref_name)
    if g.kind == "all_name":
        return T.ObjectRef("all_name", name=g.ref_name, plural=KITTING[g.ref_name])
    raise BenchmarkError(f"unknown kind of elgr object reference {g.kind!r}.",
                         remedy="Use 'color_all', 'same_color' or 'all_name' (a bug in the elgr generator).")
