"""validate_plan says no to broken plans, with the right action number and reason."""

from __future__ import annotations

from lgmcts.goals import Goal, GoalSet
from lgmcts.planner import Action, Plan, validate_plan
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
BLOCK = Box((0.04, 0.04, 0.04))
SMALL = Box((0.03, 0.03, 0.03))


def scene():
    return Scene(WS, (
        SceneObject(0, "block", "red", BLOCK, Pose2D(0.4, 0.0)),
        SceneObject(1, "cube", "blue", SMALL, Pose2D(0.4, 0.0), on=0),
        SceneObject(2, "block", "green", BLOCK, Pose2D(0.6, 0.2)),
        SceneObject(3, "block", "yellow", BLOCK, Pose2D(0.6, -0.2)),
    ))


def act(s, oid, x, y, yaw=0.0, on=None, purpose="goal"):
    return Action(oid, s.pose(oid), Pose2D(x, y, yaw), on, purpose)


def test_a_sound_plan_is_ok():
    s = scene()
    p = Plan("solved", (act(s, 1, 0.5, 0.3, purpose="unstack"), act(s, 0, 0.5, 0.0)))
    assert validate_plan(s, None, p).ok


def test_picking_a_covered_object_is_caught():
    s = scene()
    rep = validate_plan(s, None, Plan("solved", (act(s, 2, 0.5, 0.3), act(s, 0, 0.5, 0.0))))
    assert not rep.ok and rep.action_index == 2
    assert "rests on it" in rep.message and "id 1" in rep.message


def test_overlap_is_caught_with_the_area():
    s = scene()
    rep = validate_plan(s, None, Plan("solved", (act(s, 3, 0.61, 0.19),)))
    assert not rep.ok and rep.action_index == 1
    assert "overlaps" in rep.message and "id 2" in rep.message and "mm^2" in rep.message


def test_touching_is_not_an_overlap():
    s = scene()
    assert validate_plan(s, None, Plan("solved", (act(s, 3, 0.6, 0.16),))).ok  # edges meet at y = 0.18


def test_outside_the_workspace_is_caught():
    s = scene()
    rep = validate_plan(s, None, Plan("solved", (act(s, 3, 0.69, -0.2),)))
    assert not rep.ok and rep.action_index == 1 and "leaves the workspace" in rep.message


def test_stacking_on_a_covered_or_missing_support_is_caught():
    s = scene()
    rep = validate_plan(s, None, Plan("solved", (act(s, 2, 0.4, 0.0, on=0),)))
    assert not rep.ok and "has blue cube (id 1) on it" in rep.message
    rep = validate_plan(s, None, Plan("solved", (act(s, 2, 0.4, 0.0, on=9),)))
    assert not rep.ok and "not in the scene" in rep.message
    rep = validate_plan(s, None, Plan("solved", (act(s, 2, 0.5, 0.1, on=3),)))
    assert not rep.ok and "not over that object" in rep.message


def test_stacking_onto_a_clear_support_is_fine():
    s = scene()
    assert validate_plan(s, None, Plan("solved", (act(s, 2, 0.6, -0.2, on=3),))).ok


def test_wrong_from_pose_is_caught():
    s = scene()
    bad = Action(2, Pose2D(0.5, 0.0, 0.0), Pose2D(0.5, 0.3, 0.0), None, "goal")
    rep = validate_plan(s, None, Plan("solved", (bad,)))
    assert not rep.ok and rep.action_index == 1 and "'from'" in rep.message


def test_final_pattern_wrong_is_caught_without_an_action_number():
    s = scene()
    goals = GoalSet((Goal("line", (0, 2, 3)),))
    p = Plan("solved", (act(s, 1, 0.5, 0.3, purpose="unstack"), act(s, 0, 0.45, 0.0)))
    rep = validate_plan(s, goals, p)
    assert not rep.ok and rep.action_index is None
    assert "line" in rep.message
    assert rep.describe().startswith("final arrangement:")
    good = Plan("solved", (act(s, 1, 0.35, 0.3, purpose="unstack"), act(s, 0, 0.6, 0.0)))
    assert validate_plan(s, goals, good).ok


def test_unknown_object_is_caught():
    s = scene()
    rep = validate_plan(s, None, Plan("solved", (Action(42, Pose2D(0.4, 0.0), Pose2D(0.5, 0.0), None, "goal"),)))
    assert not rep.ok and rep.action_index == 1 and "42" in rep.message
