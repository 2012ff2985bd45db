"""The ``elgr-v2`` suite: elgr-v1's task distribution, instructions as people type them.

Scenes, goals and target arrangements are drawn exactly as in elgr-v1 (:func:`lgmcts.bench.
elgr.draft_task`, from elgr-v2's own random streams); the instruction is worded by
:mod:`lgmcts.bench.templates_v2` (many sentence forms, pattern and relation phrasings that no
exact key covers, every kind of referring expression, typos). In ``KEEP_RATE`` of the tasks a
third goal is added: a ``keep`` goal on an object that the target leaves where it is ("..., but
don't move the red star"); the planner must then never pick that object up.

Development split: the first half of the indices; test split: the second half. The suite was
written before its figures were measured; tune on the development split only.
"""

from __future__ import annotations

from lgmcts.bench import elgr
from lgmcts.bench import templates_v2 as W
from lgmcts.bench.suite import SuiteSpec, Task
from lgmcts.bench.templates import ObjectRef, denotation
from lgmcts.bench.verify import generate_with_retries
from lgmcts.goals import Goal, GoalSet

SUITE_ID = "elgr-v2"
DEFAULT_SIZE = 1600
KEEP_RATE = 0.3  # tasks with a third, "keep" goal
KEEP_POSE_TOL_M = 1e-9  # an object the target leaves exactly where it starts


def keep_candidates(draft) -> list[int]:
    """Objects a keep goal may name: in no goal, not an anchor, resting on the table with
    nothing on them, and left exactly where they are by the target arrangement."""
    busy = {i for g in draft.goals.goals for i in g.objects} | {g.anchor for g in draft.goals.goals}
    busy |= {i for choices in draft.meta["anchor_choices"].values() for i in choices}
    out = []
    for o in draft.start.objects:
        t = draft.target.obj(o.id)
        if (o.id in busy or o.on is not None or draft.start.children(o.id) or t.on is not None
                or abs(t.pose.x - o.pose.x) > KEEP_POSE_TOL_M or abs(t.pose.y - o.pose.y) > KEEP_POSE_TOL_M):
            continue
        out.append(o.id)
    return out


def _build(index: int, attempt: int) -> Task:
    draft = elgr.draft_task(SUITE_ID, index, attempt)
    rng = draft.rng
    goals = draft.goals
    keep = None
    candidates = keep_candidates(draft)
    if candidates and rng.random() < KEEP_RATE:
        kept = candidates[int(rng.integers(len(candidates)))]
        ref = ObjectRef("unique", name=draft.start.obj(kept).name, color=draft.start.obj(kept).color)
        if denotation(ref, draft.start) == (kept,):
            keep = ref
            goals = GoalSet(goals.goals + (Goal("keep", (kept,)),))
    wording = W.render_instruction_v2(list(draft.clauses), rng, scene=draft.start, keep=keep,
                                      scene_names=draft.scene_names)
    meta = {"forms": list(wording.forms), "typo": list(wording.typo) if wording.typo else None,
            "keep": keep is not None}
    return draft.task(wording.text, goals=goals, meta=meta)


def generate(index: int) -> Task:
    """Task ``index`` of ``elgr-v2`` (deterministic; independent of every other index)."""
    return generate_with_retries(SUITE_ID, index, _build)


def suite_spec() -> SuiteSpec:
    return SuiteSpec(SUITE_ID, DEFAULT_SIZE, generate, elgr.family_of, tuple("+".join(p) for p in elgr.PAIRS),
                     default_execute="fast", parsed=True,
                     description=("elgr-v1's task distribution with instructions worded as people type them: "
                                  "many sentence forms, pattern and relation phrasings outside the exact keys "
                                  "(decided by Sentence-BERT), every kind of referring expression, typos, and "
                                  f"a third 'keep' goal in {KEEP_RATE:.0%} of the tasks."))
