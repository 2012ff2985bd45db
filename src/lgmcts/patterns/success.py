"""Success of a finished arrangement: every goal's check plus physical validity.

This is the product's definition of success; the planner, the physics check and the
benchmarks all call :func:`check_goals`.

>>> from lgmcts.goals import Goal, GoalSet
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.5, 0.1 * i)) for i in range(2)))
>>> check_goals(GoalSet((Goal("line", (0, 1)),)), s).ok
True
"""

from __future__ import annotations

from dataclasses import dataclass

from lgmcts.goals.model import Goal, GoalSet
from lgmcts.patterns.base import CheckResult
from lgmcts.patterns.keep import check_keep
from lgmcts.patterns.registry import PatternRegistry, resolve_registry
from lgmcts.scene.geometry import arrangement_problems
from lgmcts.scene.model import Scene


@dataclass(frozen=True)
class SuccessReport:
    """Verdict over a whole goal set.

    Attributes:
        ok: every goal holds and the arrangement is physically valid.
        results: one CheckResult per goal, in goal order.
        problems: physical problems (footprints outside the workspace, overlaps).
    """

    ok: bool
    results: tuple[CheckResult, ...]
    problems: tuple[str, ...]

    @property
    def failures(self) -> tuple[str, ...]:
        """One line per failed goal (``"goal 2 (circle of objects [3, 4, 5]): ..."``) and per problem."""
        return self.failure_lines()

    def failure_lines(self, goals: GoalSet | None = None) -> tuple[str, ...]:
        lines = []
        for k, r in enumerate(self.results):
            if not r.ok:
                what = f" ({goals.goals[k].describe()})" if goals is not None else ""
                lines.append(f"goal {k + 1}{what}: {r.reason}")
        return tuple(lines) + self.problems


def check_goal(goal: Goal, scene: Scene, registry: PatternRegistry | None = None) -> CheckResult:
    """The success check of one goal's pattern."""
    return resolve_registry(registry).get(goal.pattern).check(goal, scene)


def check_goals(goals: GoalSet, scene: Scene, registry: PatternRegistry | None = None, *,
                start: Scene | None = None) -> SuccessReport:
    """Judge a finished arrangement: every goal's check and :func:`arrangement_problems`.

    Args:
        start: the scene before the plan; with it, goals of immovable patterns (``keep``)
            are checked against it (:func:`~lgmcts.patterns.keep.check_keep`), without it
            they cannot see motion and pass.
    """
    reg = resolve_registry(registry)
    results = tuple(check_keep(g, start, scene) if start is not None and reg.get(g.pattern).immovable
                    else reg.get(g.pattern).check(g, scene) for g in goals.goals)
    problems = tuple(arrangement_problems(scene))
    return SuccessReport(all(r.ok for r in results) and not problems, results, problems)
