"""The ``elgr-v1`` suite: multi-pattern tabletop tasks with infeasible starts (paper V-C).

Each task composes two goals from line, circle, rectangle and spatial; task ``i`` uses the
pattern pair ``PAIRS[i % 10]`` (all unordered pairs with repetition, 160 tasks each in the
default 1,600). The table is x 0.3..0.7, y -0.4..0.4 m with at most 10 flat kitting objects
(:mod:`lgmcts.bench.objects`).

Construction, for one attempt's random stream:

1. Referring expressions first (:mod:`lgmcts.bench.elgr_refs`): each shape goal gets a
   reference kind (``GROUP_REF_WEIGHTS``), spatial goals a ``unique`` object and a
   ``unique`` or ``any_name`` anchor (``ANY_NAME_ANCHOR_RATE``); the anchor is a member of
   the other goal's group with ``ANCHOR_IN_GROUP_RATE``. Colours and names are reserved so
   that every reference denotes exactly its goal's objects, which is checked here with
   :func:`lgmcts.bench.templates.denotation`.
2. The ground-truth arrangement by direct geometric construction
   (:mod:`lgmcts.bench.elgr_layout`): lines, circles and rectangles spaced by bounding
   circles (never overlapping), spatial objects in a sector within 15 deg of the direction;
   anchors that no goal moves keep their start pose.
3. The start: with ``CROWDED_RATE`` one to three non-goal objects sit on goal slots of the
   ground truth; with ``STACKED_RATE`` a non-goal object rests on a goal object (with
   ``DOUBLE_STACK_RATE`` a second one on top of it), centre of mass over the contact region
   (``STACK_STABILITY_MARGIN_M`` inside it, :func:`lgmcts.bench.layout.stack_stands`) so
   that the stack stands. Flags record what was realised.
4. Verification: the start loads with full validation, the target is collision-free and
   passes ``check_goals``, the start does not already pass. A failed attempt moves on to
   the next sub-seed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgmcts.bench import templates as T
from lgmcts.bench.elgr_layout import WORKSPACE, lay_out
from lgmcts.bench.elgr_refs import object_ref, plan_objects
from lgmcts.bench.objects import KITTING
from lgmcts.bench.suite import SuiteSpec, Task, task_rng
from lgmcts.bench.verify import GenerationRetry, generate_with_retries, verify_task
from lgmcts.goals import Goal, GoalSet
from lgmcts.scene import Scene, SceneObject

SUITE_ID = "elgr-v1"
DEFAULT_SIZE = 1600
PAIRS = (("line", "line"), ("line", "circle"), ("line", "rectangle"), ("line", "spatial"),
         ("circle", "circle"), ("circle", "rectangle"), ("circle", "spatial"),
         ("rectangle", "rectangle"), ("rectangle", "spatial"), ("spatial", "spatial"))
CROWDED_RATE = 0.5  # start has non-goal objects on ground-truth goal slots
STACKED_RATE = 0.35  # start has an object resting on a goal object


def family_of(index: int) -> str:
    return "+".join(PAIRS[index % len(PAIRS)])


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
    objs, goals = plan_objects(pair, rng, stacked, crowded)
    real_crowded, real_stacked = lay_out(objs, goals, rng, crowded, stacked)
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
                ref = object_ref(g)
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
