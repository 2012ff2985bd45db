"""Spatial goals with a list of anchors (any one will do): format, checks and the planner's choice."""

from __future__ import annotations

import pytest

from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet, goals_from_dict, goals_to_dict
from lgmcts.patterns import check_goals, validate_goals
from lgmcts.planner import PlannerConfig, plan
from lgmcts.planner.anchors import anchor_resolutions
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

BLK = Box((0.04, 0.04, 0.04))


def _blocks(poses, first_id=0):
    return tuple(SceneObject(first_id + k, "block", "red", BLK, Pose2D(x, y)) for k, (x, y) in enumerate(poses))


def test_the_goal_format_takes_anchors_exclusive_with_anchor():
    doc = {"format": "lgmcts.goal/1", "goals": [{"pattern": "spatial", "objects": [2], "relation": ["left"],
                                                 "anchors": [0, 1]}]}
    gs = goals_from_dict(doc)
    assert gs.goals[0].anchors == (0, 1) and gs.goals[0].anchor is None
    assert goals_to_dict(gs) == doc
    with pytest.raises(GoalError) as info:
        goals_from_dict({"goals": [{"pattern": "spatial", "objects": [2], "relation": ["left"], "anchor": 0,
                                    "anchors": [0, 1]}]})
    assert "both 'anchor' and 'anchors'" in str(info.value)
    s = Scene(Workspace(), _blocks([(0.4, 0.0), (0.5, 0.0), (0.6, 0.0)]))
    with pytest.raises(GoalError):
        validate_goals(GoalSet((Goal("spatial", (2,), ("left",), None, (2, 1)),)), s)  # an anchor it moves
    with pytest.raises(GoalError):
        validate_goals(GoalSet((Goal("line", (0, 1), (), None, (2,)),)), s)  # anchors on a non-spatial goal


def test_a_goal_with_anchors_holds_when_any_anchor_works():
    s = Scene(Workspace(), _blocks([(0.4, 0.2), (0.6, -0.2), (0.6, -0.1)]))  # 2 is left of 1, not of 0
    assert check_goals(GoalSet((Goal("spatial", (2,), ("left",), None, (0, 1)),)), s).ok
    bad = check_goals(GoalSet((Goal("spatial", (2,), ("left",), None, (0,)),)), s)
    assert not bad.ok and "no anchor of [0] works" in bad.results[0].reason


def test_anchors_with_room_are_tried_first():
    s = Scene(Workspace(), _blocks([(0.5, -0.38), (0.5, 0.0), (0.4, 0.3)]))  # block 0 stands at the right edge
    goals = GoalSet((Goal("spatial", (2,), ("right",), None, (0, 1)),))
    assert [g.goals[0].anchor for g in anchor_resolutions(goals, s)] == [1, 0]
    r = plan(s, goals, PlannerConfig(max_iter=500), seed=0)
    assert r.status == "solved" and r.goals.goals[0].anchor == 1
    assert check_goals(goals, r.final_scene).ok  # the original goal (any anchor) holds too


def test_the_planner_tries_the_next_anchor_when_one_has_no_room():
    # right of anchor 0 is filled with blocks that must not move; anchor 1 has room
    fence = [(x, y) for x in (0.38, 0.44, 0.50, 0.56, 0.62) for y in (0.04, -0.02, -0.08, -0.14)]
    objs = _blocks([(0.5, 0.12), (0.6, 0.36), (0.34, -0.34)]) + _blocks(fence, first_id=3)
    s = Scene(Workspace(), objs)
    goals = GoalSet((Goal("spatial", (2,), ("right",), None, (0, 1)), Goal("keep", tuple(range(3, 3 + len(fence))))))
    assert [g.goals[0].anchor for g in anchor_resolutions(goals, s)][0] == 0  # tried first by the order rule
    r = plan(s, goals, PlannerConfig(max_iter=300), seed=0)
    assert r.status == "solved" and r.goals.goals[0].anchor == 1
    assert "tried before" in r.message
