"""The MuJoCo check of keep goals: a kept object must end where it started."""

from __future__ import annotations

from lgmcts.goals import Goal, GoalSet
from lgmcts.physics import execute_plan
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

BLK = Box((0.04, 0.04, 0.04))
SCENE = Scene(Workspace(), (SceneObject(0, "block", "red", BLK, Pose2D(0.40, 0.00)),
                            SceneObject(1, "block", "blue", BLK, Pose2D(0.60, 0.30))))
KEEP = GoalSet((Goal("keep", (1,)),))


def test_moving_a_kept_object_fails_the_end_check():
    moved = Plan("solved", (Action(1, SCENE.pose(1), Pose2D(0.5, 0.15), None, "relocate"),))
    r = execute_plan(SCENE, moved, goals=KEEP, mode="fast")
    assert not r.success and r.code == "goals_not_met"
    assert "object 1 moved" in r.goal_problems[0]


def test_a_kept_object_that_stays_passes_after_settling():
    other = Plan("solved", (Action(0, SCENE.pose(0), Pose2D(0.45, -0.2), None, "goal"),))
    r = execute_plan(SCENE, other, goals=KEEP, mode="fast")
    assert r.success, r.reason
