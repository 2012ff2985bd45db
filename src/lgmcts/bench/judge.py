"""The grader: goal equality, the ground-truth check, and the judgement of a method's plan.

Every SR_ep and failure class in the reports comes from :func:`judge` (execute, or validate
and replay the plan when execution is off) -> :func:`truth_holds`, and the ``goal_match``
column from :func:`goals_match`. ``benchmarks/mutate_grader.py`` breaks each of them in a
scratch copy and checks that the tests notice.
"""

from __future__ import annotations

import itertools
import time
from typing import TYPE_CHECKING

from lgmcts.errors import LgmctsError
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import check_goal
from lgmcts.scene import arrangement_problems

if TYPE_CHECKING:  # methods calls the grader; these are only its argument types
    from lgmcts.bench.methods import MethodOutcome, RunConfig


def _same_goal(parsed: Goal, truth: Goal, anchors: tuple[int, ...]) -> bool:
    if parsed.pattern != truth.pattern:
        return False
    if truth.pattern == "tower":
        if tuple(parsed.objects) != tuple(truth.objects):
            return False
    elif set(parsed.objects) != set(truth.objects):
        return False
    if set(parsed.relation) != set(truth.relation):
        return False
    if truth.anchor is None:
        return not parsed.anchor_choices
    chosen = parsed.anchor_choices  # one anchor, or a parsed list of which any will do
    return bool(chosen) and set(chosen) <= set(anchors)


def goals_match(parsed: GoalSet, truth: GoalSet, anchor_choices: dict[int, tuple[int, ...]] | None = None) -> bool:
    """Whether a parsed goal equals the ground truth.

    Equal means a one-to-one pairing of goals (their order is irrelevant) with the same
    pattern, the same object set (towers: the same bottom-to-top order), the same set of
    relation labels and the same anchor; for a "one X" anchor, ``anchor_choices[k]`` lists
    every id the k-th ground-truth goal accepts (any X), and a parsed goal may give one of
    them or a list (``anchors``) of them.
    """
    choices = anchor_choices or {}
    if len(parsed) != len(truth):
        return False
    t = truth.goals
    anchors = [tuple(choices.get(k, (g.anchor,))) for k, g in enumerate(t)]
    for perm in itertools.permutations(range(len(t))):
        if all(_same_goal(parsed.goals[i], t[j], anchors[j]) for i, j in enumerate(perm)):
            return True
    return False


def truth_holds(task, scene) -> tuple[bool, list[str]]:
    """Whether ``scene`` satisfies the task's ground-truth goal and is physically valid.

    A "one X" anchor is satisfied by any of its ``anchor_choices``. Returns the verdict and
    the problems found.
    """
    problems = list(arrangement_problems(scene))
    choices = task.anchor_choices
    for k, g in enumerate(task.goals.goals):
        options = choices.get(k, (g.anchor,)) if g.anchor is not None else (None,)
        reasons = []
        for a in options:
            res = check_goal(Goal(g.pattern, g.objects, g.relation, a), scene)
            if res.ok:
                break
            reasons.append(res.reason)
        else:
            problems.append(f"goal {k + 1} ({g.describe()}): {reasons[0]}")
    return not problems, problems


def judge(task, plan, out: MethodOutcome, config: RunConfig, fields: dict):
    """Execute (or replay) a method's plan and check the ground truth.

    Args:
        task: the :class:`~lgmcts.bench.suite.Task`; plan: the method's :class:`~lgmcts.planner.Plan`.
        out: the method's outcome (its ``goals`` are given to the executor, its ``goal_match``
            labels a wrong end "wrong goal" rather than "semantic").
        config: the run's ``execute`` mode (``none``: the plan is validated and replayed
            geometrically) and ``seed``.
        fields: the record being built; ``exec_time_s`` is set in it.

    Returns:
        ``(final scene or None, failure reason or None, exec_ok)`` (``exec_ok`` None when execution is off).
    """
    from lgmcts.planner import apply_plan, validate_plan  # deferred: report/generate commands need no planner

    if config.execute == "none":  # judged geometrically: every action must be valid, then the truth
        report = validate_plan(task.scene, None, plan)
        if not report.ok:
            return None, f"invalid plan: {report.describe()}", None
        final = apply_plan(task.scene, plan)
        ok, problems = truth_holds(task, final)
        return final, None if ok else _wrong(out, problems), None
    from lgmcts.physics import execute_plan  # deferred: MuJoCo is slow to import; only executed runs use it

    t0 = time.perf_counter()
    try:
        res = execute_plan(task.scene, plan, goals=out.goals if len(out.goals) else None, mode=config.execute,
                           seed=config.seed)
    except LgmctsError as exc:
        fields["exec_time_s"] = time.perf_counter() - t0
        return None, f"exec error: {exc.message}", False
    fields["exec_time_s"] = res.wall_time_s
    if not res.success:
        where = f"action {res.failed_action} " if res.failed_action else ""
        return res.final_scene, f"exec {res.code or 'failed'}: {where}{res.reason}", False
    ok, problems = truth_holds(task, res.final_scene)
    return res.final_scene, None if ok else _wrong(out, problems), ok


def _wrong(out: MethodOutcome, problems: list[str]) -> str:
    label = "wrong goal" if out.goal_match is False else "semantic"
    return f"{label}: {'; '.join(problems)}"
