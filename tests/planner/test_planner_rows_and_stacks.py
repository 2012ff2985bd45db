"""Planning rows of different sizes, a table setting, and PMCTS targets stacked three high."""

import pytest

from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import check_goals
from lgmcts.planner import plan, plan_to_poses, validate_plan
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace

TABLE = Workspace((0.2, 1.0), (-0.5, 0.5))


def thing(i, name, shape, x, y, yaw=0.0, on=None):
    return SceneObject(i, name, "white", shape, Pose2D(x, y, yaw), on)


def test_a_row_with_a_plate_among_cups_is_planned():
    # spaced by the plate's radius the row would need > 1.1 m; gapped by each member's own size ~0.6 m
    cups = [thing(i, "cup", Cylinder(0.04, 0.09), 0.3 + 0.12 * (i % 5), 0.35 - 0.2 * (i // 5)) for i in range(5)]
    s = Scene(TABLE, tuple(cups) + (thing(5, "plate", Cylinder(0.11, 0.02), 0.75, -0.3),))
    goals = GoalSet((Goal("line", (0, 1, 5, 2, 3, 4)),))
    res = plan(s, goals, seed=0)
    assert res.status == "solved", res.summary()
    assert validate_plan(s, goals, res.plan).ok and check_goals(goals, res.final_scene).ok


def test_a_table_setting_with_the_fork_across_the_plate_is_planned():
    # tower plate-plate-bowl; fork left, knife and spoon right of the bottom plate, utensils in a line
    objs = (thing(0, "plate", Cylinder(0.1, 0.02), 0.35, 0.3), thing(1, "plate", Cylinder(0.095, 0.02), 0.8, 0.3),
            thing(2, "bowl", Cylinder(0.07, 0.06), 0.35, -0.3), thing(3, "fork", Box((0.19, 0.025, 0.013)), 0.6, 0.0),
            thing(4, "knife", Box((0.22, 0.02, 0.013)), 0.8, -0.15, 1.0),
            thing(5, "spoon", Box((0.17, 0.04, 0.013)), 0.75, -0.4))
    s = Scene(TABLE, objs)
    goals = GoalSet((Goal("tower", (0, 1, 2)), Goal("line", (3, 4, 5)), Goal("spatial", (3,), ("left",), 0),
                     Goal("spatial", (4,), ("right",), 0), Goal("spatial", (5,), ("right",), 0)))
    res = plan(s, goals, seed=0)
    assert res.status == "solved", res.summary()
    assert check_goals(goals, res.final_scene).ok


def test_pmcts_accepts_a_three_high_target_tower():
    objs = (thing(0, "plate", Cylinder(0.1, 0.02), 0.35, 0.3), thing(1, "plate", Cylinder(0.095, 0.02), 0.8, 0.3),
            thing(2, "bowl", Cylinder(0.07, 0.06), 0.35, -0.3))
    s = Scene(TABLE, objs)
    spot = Pose2D(0.6, 0.0, 0.0)
    res = plan_to_poses(s, {0: spot, 1: spot, 2: spot}, on={1: 0, 2: 1}, seed=0)
    assert res.status == "solved", res.summary()
    assert [a.object for a in res.plan.actions] == [0, 1, 2]
    assert res.final_scene.obj(2).on == 1 and res.final_scene.obj(1).on == 0
    assert validate_plan(s, None, res.plan).ok


def test_pmcts_still_rejects_overlapping_targets_outside_a_support_chain():
    objs = (thing(0, "plate", Cylinder(0.1, 0.02), 0.35, 0.3), thing(1, "plate", Cylinder(0.095, 0.02), 0.8, 0.3),
            thing(2, "bowl", Cylinder(0.07, 0.06), 0.35, -0.3))
    s = Scene(TABLE, objs)
    spot = Pose2D(0.6, 0.0, 0.0)
    with pytest.raises(GoalError):  # the bowl sits on plate 0, not on plate 1: plates 0 and 1 overlap
        plan_to_poses(s, {0: spot, 1: spot, 2: spot}, on={2: 0}, seed=0)
