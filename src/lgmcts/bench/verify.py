"""Validity of generated tasks, and the retry loop every generator uses.

A generated task is valid when its start scene loads through the full ``lgmcts.scene/1``
validation, its goal fits the start (:func:`lgmcts.patterns.validate_goals`), its target
arrangement is collision-free (towers excepted: stacked objects rest on their support) and
passes :func:`lgmcts.patterns.check_goals`, and the start does not already pass.
"""

from __future__ import annotations

from typing import Callable

from lgmcts.errors import BenchmarkError, LgmctsError
from lgmcts.patterns import check_goals, validate_goals
from lgmcts.scene import arrangement_problems, scene_from_dict, scene_to_dict

MAX_ATTEMPTS = 40  # sub-seeds tried per task before the generator reports a bug


class GenerationRetry(Exception):
    """This attempt's random stream gave no valid task; try the next sub-seed."""


def task_problems(task) -> list[str]:
    """Reasons ``task`` is invalid (empty list: valid)."""
    problems: list[str] = []
    try:
        scene_from_dict(scene_to_dict(task.scene), source="start")
        scene_from_dict(scene_to_dict(task.target), source="target")
    except LgmctsError as exc:
        return [f"scene does not load: {exc.message}"]
    try:
        validate_goals(task.goals, task.scene)
    except LgmctsError as exc:
        problems.append(f"goal does not fit the start: {exc.message}")
        return problems
    problems += [f"target: {p}" for p in arrangement_problems(task.target)]
    report = check_goals(task.goals, task.target, start=task.scene)
    if not report.ok:
        problems += [f"target fails: {line}" for line in report.failure_lines(task.goals)]
    if check_goals(task.goals, task.scene).ok:
        problems.append("the start already satisfies the goal")
    return problems


def verify_task(task) -> None:
    """Raise :class:`GenerationRetry` when ``task`` is invalid."""
    problems = task_problems(task)
    if problems:
        raise GenerationRetry("; ".join(problems))


def generate_with_retries(suite_id: str, index: int, build: Callable[[int, int], object]):
    """``build(index, attempt)`` for attempt 0, 1, ... until one gives a valid task."""
    reasons = []
    for attempt in range(MAX_ATTEMPTS):
        try:
            return build(index, attempt)
        except GenerationRetry as exc:
            reasons.append(str(exc))
    raise BenchmarkError(f"{suite_id} task {index}: no valid task in {MAX_ATTEMPTS} attempts "
                         f"(last reasons: {reasons[-3:]}).",
                         remedy="This is a generator bug; report the suite id and index.")
