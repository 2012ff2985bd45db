import dataclasses

import pytest

from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import SuccessReport, check_goals

from pattern_scenes import scene_at

LINE = Goal("line", (0, 1, 2))


def test_all_goals_hold_and_arrangement_valid():
    s = scene_at([(0.5, -0.1), (0.5, 0.0), (0.5, 0.1), (0.5, 0.1)], on=[None, None, None, 2])
    rep = check_goals(GoalSet((LINE, Goal("tower", (2, 3)))), s)
    assert rep.ok and rep.problems == () and all(r.ok for r in rep.results)
    assert isinstance(rep, SuccessReport) and len(rep.results) == 2


def test_failed_goal_is_reported_in_goal_order():
    s = scene_at([(0.5, -0.1), (0.55, 0.0), (0.5, 0.1), (0.6, 0.2)])
    rep = check_goals(GoalSet((Goal("line", (0, 3)), LINE)), s)
    assert not rep.ok and rep.results[0].ok and not rep.results[1].ok
    lines = rep.failure_lines(GoalSet((Goal("line", (0, 3)), LINE)))
    assert lines == (f"goal 2 (line of objects [0, 1, 2]): {rep.results[1].reason}",)


def test_overlaps_and_objects_outside_fail_even_when_patterns_hold():
    s = scene_at([(0.5, -0.1), (0.5, -0.09), (0.5, 0.1)])
    rep = check_goals(GoalSet((LINE,)), s)
    assert rep.results[0].ok and not rep.ok
    assert any("overlaps" in p for p in rep.problems)
    s = scene_at([(0.5, -0.1), (0.5, 0.0), (0.5, 0.395)])
    rep = check_goals(GoalSet((LINE,)), s)
    assert not rep.ok and any("outside the workspace" in p for p in rep.problems)
    assert rep.failures == rep.problems


def test_report_is_frozen():
    rep = check_goals(GoalSet((LINE,)), scene_at([(0.5, -0.1), (0.5, 0.0), (0.5, 0.1)]))
    with pytest.raises(dataclasses.FrozenInstanceError):
        rep.ok = False
