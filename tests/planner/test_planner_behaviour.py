"""The planner does what Algorithm 1 says: unstacking, relocation, towers, multi-pattern goals."""

from __future__ import annotations

import math
import time

import pytest

from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import check_goals
from lgmcts.planner import PLACEMENT_CLEARANCE_M, PlannerConfig, plan, plan_to_dict, plan_to_poses, validate_plan
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
BLOCK = Box((0.04, 0.04, 0.04))


def obj(i, x, y, shape=BLOCK, on=None, name="block", color="red", yaw=0.0):
    return SceneObject(i, name, color, shape, Pose2D(x, y, yaw), on)


def assert_valid(scene, goals, result):
    assert result.status == "solved", result.summary()
    report = validate_plan(scene, goals, result.plan)
    assert report.ok, report.describe()
    assert check_goals(goals, result.final_scene).ok


def test_goal_object_under_two_others_is_unstacked_first():
    small = Box((0.03, 0.03, 0.03))
    scene = Scene(WS, (
        obj(0, 0.45, 0.0),
        obj(1, 0.45, 0.0, small, on=0, name="cube"),
        obj(2, 0.45, 0.0, small, on=1, name="cube"),
        obj(3, 0.6, -0.3),
        obj(4, 0.6, 0.3),
    ))
    goals = GoalSet((Goal("line", (0, 3, 4)),))
    res = plan(scene, goals, seed=0)
    assert_valid(scene, goals, res)
    acts = res.plan.actions
    purposes = [(a.object, a.purpose) for a in acts]
    first_goal_0 = purposes.index((0, "goal"))
    unstacks = [a.object for a in acts[:first_goal_0] if a.purpose == "unstack"]
    assert unstacks[:2] == [2, 1], purposes  # the top of the pile first, then the one below
    assert all(a.on is None for a in acts if a.purpose == "unstack")


def test_occupied_goal_region_forces_a_relocation_outside_the_region():
    # Anchor 0 near the left edge (+y): "left of 0" only has room in a strip that three
    # obstacles fill; the goal object must get there, so one obstacle has to go.
    scene = Scene(WS, (
        obj(0, 0.5, 0.30, name="plate", color="white"),
        obj(1, 0.44, 0.36, color="blue"), obj(2, 0.5, 0.36, color="blue"), obj(3, 0.56, 0.36, color="blue"),
        obj(4, 0.4, -0.2, Cylinder(0.02, 0.03), name="bowl", color="green"),
    ))
    goals = GoalSet((Goal("spatial", (4,), ("left",), 0),))
    res = plan(scene, goals, seed=0)
    assert_valid(scene, goals, res)
    relocated = [a for a in res.plan.actions if a.purpose == "relocate"]
    assert relocated, [(a.object, a.purpose) for a in res.plan.actions]
    assert {a.object for a in relocated} <= {1, 2, 3}
    anchor = scene.pose(0)
    for a in relocated:  # moved out of the goal's region (left of the anchor, within 0.15 m)
        dx, dy = a.to_pose.x - anchor.x, a.to_pose.y - anchor.y
        in_region = dy > 0 and abs(math.degrees(math.atan2(dx, dy))) <= 45 and math.hypot(dx, dy) < 0.2
        assert not in_region, a


def test_tower_places_each_member_on_the_one_below():
    scene = Scene(WS, (obj(0, 0.4, -0.2), obj(1, 0.6, 0.1), obj(2, 0.45, 0.3, Box((0.03, 0.03, 0.03)))))
    goals = GoalSet((Goal("tower", (0, 1, 2)),))
    res = plan(scene, goals, seed=1)
    assert_valid(scene, goals, res)
    final = res.final_scene
    assert final.obj(1).on == 0 and final.obj(2).on == 1 and final.obj(0).on is None
    stacked = [a for a in res.plan.actions if a.on is not None]
    assert [(a.object, a.on) for a in stacked] == [(1, 0), (2, 1)]


def test_multi_pattern_line_plus_spatial_on_a_line_member():
    scene = Scene(WS, tuple(obj(i, 0.35 + 0.06 * (i % 3), -0.3 + 0.12 * i, color=c)
                            for i, c in enumerate(("red", "red", "red", "red", "blue", "green"))))
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("spatial", (4,), ("left",), 1)))
    res = plan(scene, goals, seed=3)
    assert_valid(scene, goals, res)
    order = [a.object for a in res.plan.actions if a.purpose == "goal"]
    assert order.index(1) < order.index(4)  # the anchor is placed by the line first


def test_multi_pattern_shared_object_uses_the_product_of_priors():
    scene = Scene(WS, tuple(obj(i, 0.35 + 0.07 * (i % 4), -0.3 + 0.1 * i) for i in range(6)))
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("spatial", (2,), ("behind",), 5)))
    for seed in range(3):
        res = plan(scene, goals, seed=seed)
        assert_valid(scene, goals, res)
        assert sum(a.object == 2 and a.purpose == "goal" for a in res.plan.actions) >= 1


def test_same_inputs_same_plan_and_seed_matters():
    scene = Scene(WS, tuple(obj(i, 0.35 + 0.08 * (i % 4), -0.3 + 0.11 * i) for i in range(7)))
    goals = GoalSet((Goal("circle", (0, 1, 2, 3)), Goal("spatial", (4,), ("front",), 6)))
    a = plan(scene, goals, PlannerConfig(), seed=7)
    b = plan(scene, goals, PlannerConfig(), seed=7)
    c = plan(scene, goals, PlannerConfig(), seed=8)
    strip = lambda r: [x.to_dict() for x in r.plan.actions]  # noqa: E731
    assert a.status == "solved"
    assert strip(a) == strip(b) and (a.iterations, a.nodes) == (b.iterations, b.nodes)
    assert strip(a) != strip(c)


def test_impossible_line_is_reported_quickly_not_a_hang():
    # 20 blocks of 4 cm in a line cannot fit a 0.4 x 0.8 m table (the diagonal is 0.89 m)
    scene = Scene(WS, tuple(obj(i, 0.33 + 0.07 * (i % 6), -0.37 + 0.2 * (i // 6)) for i in range(20)))
    goals = GoalSet((Goal("line", tuple(range(20))),))
    t0 = time.perf_counter()
    res = plan(scene, goals, seed=0)
    assert time.perf_counter() - t0 < 5.0
    assert res.status in ("infeasible", "unsolved")
    assert res.remaining_goals == (0,)
    assert "line" in res.message and "fit" in res.message
    assert res.plan.status == res.status and plan_to_dict(res.plan)["status"] == res.status


def test_budget_exhaustion_gives_unsolved_with_a_valid_partial_plan():
    # shared members make circle and rectangle hard to satisfy together
    scene = Scene(WS, tuple(obj(i, 0.35 + 0.08 * (i % 4), -0.3 + 0.15 * (i // 4) + 0.02 * i) for i in range(8)))
    goals = GoalSet((Goal("circle", (6, 5, 1, 0)), Goal("rectangle", (3, 1, 2, 5, 6))))
    res = plan(scene, goals, PlannerConfig(max_iter=150, time_budget_s=None), seed=1)
    if res.status == "solved":
        pytest.skip("solved within the small budget; nothing to check here")
    assert res.status in ("unsolved", "infeasible")
    if res.status == "unsolved":
        assert res.iterations == 150
    assert res.remaining_goals
    assert validate_plan(scene, None, res.plan).ok  # the partial plan is still executable
    assert "requirements" in res.message or "dead end" in res.message


def test_refine_never_lengthens_the_plan():
    scene = Scene(WS, (obj(0, 0.5, 0.0), obj(1, 0.5, 0.0, Box((0.03, 0.03, 0.03)), on=0),
                       obj(2, 0.4, 0.2), obj(3, 0.6, -0.2), obj(4, 0.62, 0.25)))
    goals = GoalSet((Goal("line", (0, 2, 3, 4)),))
    first = plan(scene, goals, seed=2)
    refined = plan(scene, goals, PlannerConfig(refine=True, refine_iter=300), seed=2)
    assert_valid(scene, goals, first)
    assert_valid(scene, goals, refined)
    assert len(refined.plan.actions) <= len(first.plan.actions)


def test_placements_keep_the_clearance():
    scene = Scene(WS, tuple(obj(i, 0.34 + 0.065 * (i % 6), -0.35 + 0.1 * (i // 6)) for i in range(12)))
    goals = GoalSet((Goal("line", (0, 3, 6, 9)), Goal("spatial", (11,), ("left",), 5)))
    res = plan(scene, goals, seed=4)
    assert_valid(scene, goals, res)
    s = scene
    for a in res.plan.actions:
        s = s.with_pose(a.object, a.to_pose, a.on)
        mine = s.obj(a.object).footprint
        for o in s.objects:
            if o.id != a.object and o.id != a.on:
                assert mine.distance(o.footprint) >= PLACEMENT_CLEARANCE_M - 1e-9


def test_already_met_goals_need_no_actions():
    scene = Scene(WS, tuple(obj(i, 0.4 + 0.08 * i, 0.0) for i in range(3)))
    res = plan(scene, GoalSet((Goal("line", (0, 1, 2)),)), seed=0)
    assert res.status == "solved" and res.plan.actions == ()


def test_bad_goals_raise_goal_error():
    scene = Scene(WS, (obj(0, 0.4, 0.0), obj(1, 0.6, 0.0)))
    with pytest.raises(GoalError):
        plan(scene, GoalSet((Goal("line", (0, 7)),)))


def test_pmcts_swaps_two_objects_with_a_relocation():
    scene = Scene(WS, (obj(0, 0.4, 0.0), obj(1, 0.6, 0.0), obj(2, 0.5, 0.3)))
    targets = {0: Pose2D(0.6, 0.0, 0.0), 1: Pose2D(0.4, 0.0, 0.0)}
    res = plan_to_poses(scene, targets, seed=0)
    assert res.status == "solved", res.summary()
    assert validate_plan(scene, None, res.plan).ok
    assert any(a.purpose == "relocate" for a in res.plan.actions)
    for oid, pose in targets.items():
        assert res.final_scene.pose(oid) == pose


def test_pmcts_stacks_onto_given_support():
    scene = Scene(WS, (obj(0, 0.4, 0.0), obj(1, 0.6, 0.2, Box((0.03, 0.03, 0.03)))))
    res = plan_to_poses(scene, {0: Pose2D(0.5, -0.2, 0.0), 1: Pose2D(0.5, -0.2, 0.0)}, on={1: 0}, seed=0)
    assert res.status == "solved", res.summary()
    assert [a.object for a in res.plan.actions] == [0, 1]
    assert res.final_scene.obj(1).on == 0
    assert validate_plan(scene, None, res.plan).ok


def test_pmcts_rejects_overlapping_targets():
    scene = Scene(WS, (obj(0, 0.4, 0.0), obj(1, 0.6, 0.0)))
    with pytest.raises(GoalError):
        plan_to_poses(scene, {0: Pose2D(0.5, 0.0, 0.0), 1: Pose2D(0.51, 0.0, 0.0)})


def test_moving_a_placed_member_puts_its_requirements_back():
    from lgmcts.planner.targets import PatternTargets
    from lgmcts.scene.grid import Grid

    scene = Scene(WS, tuple(obj(i, 0.35 + 0.08 * i, -0.3 + 0.1 * i) for i in range(5)))
    goals = GoalSet((Goal("line", (0, 1, 2)), Goal("spatial", (3,), ("left",), 0)))
    model = PatternTargets(goals, Grid(WS))
    s = model.root(scene)
    for oid, (x, y) in zip((0, 1, 2), ((0.4, 0.0), (0.5, 0.0), (0.6, 0.0))):
        s = model.apply(s, oid, Pose2D(x, y), None, "goal")
    s = model.apply(s, 3, Pose2D(0.4, 0.1), None, "goal")
    assert s.n_placed == 4 and [i for i, _ in s.placed[0]] == [0, 1, 2]
    moved = model.apply(s, 1, Pose2D(0.6, 0.3), None, "relocate")
    assert [i for i, _ in moved.placed[0]] == [0]  # 1 and everything placed after it are off the list
    assert [i for i, _ in moved.placed[1]] == [3]
    anchor_moved = model.apply(s, 0, Pose2D(0.35, -0.3), None, "relocate")
    assert anchor_moved.placed[1] == ()  # the spatial goal is reset with its anchor
    assert anchor_moved.placed[0] == ()


def test_pmcts_leaves_objects_already_on_target_alone():
    scene = Scene(WS, (obj(0, 0.4, 0.0), obj(1, 0.6, 0.0)))
    res = plan_to_poses(scene, {0: Pose2D(0.4, 0.0, 0.0), 1: Pose2D(0.6, 0.3, 0.0)}, seed=0)
    assert res.status == "solved"
    assert [a.object for a in res.plan.actions] == [1]
    done = plan_to_poses(scene, {0: Pose2D(0.4, 0.0, 0.0)}, seed=0)
    assert done.status == "solved" and done.plan.actions == ()


def test_invalid_start_that_no_goal_touches_is_infeasible():
    big = Box((0.06, 0.06, 0.02))
    scene = Scene(WS, (obj(0, 0.4, 0.0), obj(1, 0.41, 0.0, big, on=0, name="tray"), obj(2, 0.455, 0.0),
                       obj(3, 0.6, -0.2), obj(4, 0.6, 0.2)))  # the tray overhangs block 2
    res = plan(scene, GoalSet((Goal("line", (3, 4)),)), seed=0)
    assert res.status == "infeasible" and "tray" in res.message and "overlaps" in res.message
