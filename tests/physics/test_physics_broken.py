"""Deliberately broken plans fail with the right reason, in both modes: the checker says no."""

import math

import pytest

from conftest import KIT_H, make_obj
from lgmcts.physics import execute_plan
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, Workspace

MODES = ("fast", "gripper")
SQUARE = Box((0.04, 0.04, KIT_H))
BAR = Box((0.12, 0.03, 0.02))


def _scene(*objs):
    return Scene(Workspace(), tuple(objs))


def _move(scene, oid, x, y, yaw=0.0, on=None, purpose="goal"):
    return Action(oid, scene.pose(oid), Pose2D(x, y, yaw), on, purpose)


def _fails(result, code, action, *mentions):
    assert not result.success, result.summary()
    assert result.failed_action == action, result.summary()
    assert result.code == code, result.summary()
    for m in mentions:
        assert m in result.reason, (m, result.reason)
    assert result.to_dict()["success"] is False


@pytest.mark.parametrize("mode", MODES)
def test_place_onto_another_objects_footprint(mode):
    s = _scene(make_obj(0, "square", SQUARE, 0.4, 0.0), make_obj(1, "square", SQUARE, 0.55, 0.1))
    plan = Plan("solved", (_move(s, 0, 0.56, 0.11, 0.3),))
    _fails(execute_plan(s, plan, mode=mode), "collision", 1, "(id 0)", "(id 1)")


@pytest.mark.parametrize("mode", MODES)
def test_pick_a_covered_object(mode):
    s = _scene(make_obj(0, "square", SQUARE, 0.45, 0.0), make_obj(1, "round", Cylinder(0.015, KIT_H), 0.45, 0.0, on=0),
               make_obj(2, "square", SQUARE, 0.6, 0.2))
    plan = Plan("solved", (_move(s, 2, 0.6, -0.2), _move(s, 0, 0.4, 0.25)))
    r = execute_plan(s, plan, mode=mode)
    _fails(r, "covered_pick", 2, "cannot pick", "(id 0)", "(id 1)")
    assert r.actions[0].ok and len(r.actions) == 2


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("x, y", [(0.85, 0.0), (0.5, 0.395)])
def test_place_outside_the_table(mode, x, y):
    s = _scene(make_obj(0, "square", SQUARE, 0.4, 0.0))
    _fails(execute_plan(s, Plan("solved", (_move(s, 0, x, y),)), mode=mode), "outside_table", 1, "(id 0)", "table")


@pytest.mark.parametrize("mode", MODES)
def test_tower_in_the_wrong_order_covers_the_middle(mode):
    # Goal tower [0, 1, 2]: putting 2 on 1 first covers 1, which then cannot be picked.
    s = _scene(make_obj(0, "square", SQUARE, 0.4, 0.0), make_obj(1, "square", SQUARE, 0.5, 0.2),
               make_obj(2, "square", SQUARE, 0.6, -0.2))
    plan = Plan("solved", (_move(s, 2, 0.5, 0.2, on=1), _move(s, 1, 0.4, 0.0, on=0)))
    _fails(execute_plan(s, plan, mode=mode), "covered_pick", 2, "(id 1)", "(id 2)")


@pytest.mark.parametrize("mode", MODES)
def test_tower_in_the_wrong_order_hits_the_top(mode):
    # Goal tower [0, 1, 2]: 2 goes on 0 first, then 1 "on 0" meets 2 sitting there.
    s = _scene(make_obj(0, "square", SQUARE, 0.4, 0.0), make_obj(1, "square", SQUARE, 0.5, 0.2),
               make_obj(2, "square", SQUARE, 0.6, -0.2))
    plan = Plan("solved", (_move(s, 2, 0.4, 0.0, on=0), _move(s, 1, 0.4, 0.0, on=0)))
    _fails(execute_plan(s, plan, mode=mode), "collision", 2, "(id 1)", "(id 2)")


@pytest.mark.parametrize("mode", MODES)
def test_a_yaw_that_makes_objects_collide(mode):
    s = _scene(make_obj(0, "bar", BAR, 0.5, 0.0), make_obj(1, "bar", BAR, 0.5, 0.045),
               make_obj(2, "bar", BAR, 0.4, -0.2))
    fine = Plan("solved", (_move(s, 0, 0.5, 0.0, 0.02),))
    assert execute_plan(s, fine, mode=mode).success
    plan = Plan("solved", (_move(s, 0, 0.5, 0.0, math.pi / 2),))
    _fails(execute_plan(s, plan, mode=mode), "collision", 1, "(id 0)", "(id 1)")


@pytest.mark.parametrize("mode", MODES)
def test_wrong_support_named_in_plan(mode):
    # The plan says "on the table" at a spot over a low box: the object lands on the box.
    low = Box((0.12, 0.12, 0.004))
    s = _scene(make_obj(0, "plate", low, 0.5, 0.0), make_obj(1, "square", SQUARE, 0.4, 0.25))
    r = execute_plan(s, Plan("solved", (_move(s, 1, 0.5, 0.0),)), mode=mode)
    assert not r.success and r.failed_action == 1
    assert r.code in ("collision", "wrong_support"), r.summary()
    assert "(id 0)" in r.reason


@pytest.mark.parametrize("mode", MODES)
def test_goal_check_says_no_when_the_plan_misses_the_goal(mode):
    from lgmcts.goals import Goal, GoalSet

    s = _scene(make_obj(0, "square", SQUARE, 0.4, -0.2), make_obj(1, "square", SQUARE, 0.5, 0.0),
               make_obj(2, "square", SQUARE, 0.4, 0.2))
    goals = GoalSet((Goal("line", (0, 1, 2)),))
    bad = Plan("solved", (_move(s, 1, 0.6, 0.0),))
    r = execute_plan(s, bad, goals=goals, mode=mode)
    assert not r.success and r.failed_action is None and r.code == "goals_not_met" and r.goals_checked
    assert r.goal_problems
    good = Plan("solved", (_move(s, 1, 0.4, 0.0),))
    assert execute_plan(s, good, goals=goals, mode=mode).success


@pytest.mark.parametrize("mode", MODES)
def test_placing_off_the_supports_edge_topples(mode):
    s = _scene(make_obj(0, "post", Cylinder(0.012, 0.04), 0.45, 0.0), make_obj(1, "bar", BAR, 0.6, 0.2))
    centred = Plan("solved", (_move(s, 1, 0.45, 0.0, on=0),))
    assert execute_plan(s, centred, mode=mode).success
    off = Plan("solved", (_move(s, 1, 0.47, 0.0, on=0),))
    _fails(execute_plan(s, off, mode=mode), "toppled", 1, "toppled", "deg")


def _overhang_scene():
    # A wide plate balanced on a post overhangs a small square beside the post.
    return _scene(make_obj(0, "post", Cylinder(0.015, 0.05), 0.5, 0.0),
                  make_obj(1, "plate", Box((0.16, 0.16, 0.005)), 0.5, 0.0, on=0),
                  make_obj(2, "square", Box((0.03, 0.03, KIT_H)), 0.5, 0.045),
                  make_obj(3, "square", Box((0.03, 0.03, KIT_H)), 0.4, 0.25))


@pytest.mark.parametrize("mode", MODES)
def test_picking_an_object_under_an_overhang_fails(mode):
    s = _overhang_scene()
    _fails(execute_plan(s, Plan("solved", (_move(s, 2, 0.4, -0.2),)), mode=mode), "grasp_failed", 1,
           "(id 2)", "(id 1)")


@pytest.mark.parametrize("mode", MODES)
def test_placing_under_an_overhang_collides(mode):
    s = _overhang_scene()
    _fails(execute_plan(s, Plan("solved", (_move(s, 3, 0.5, -0.045),)), mode=mode), "collision", 1,
           "(id 3)", "(id 1)")
