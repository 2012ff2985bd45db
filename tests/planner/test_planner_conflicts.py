"""Placements in each other's way: a goal whose first members fix where the rest go, and
placements of other goals standing on those places (PatternTargets.conflicts), the reward
that counts them, the goal moves that avoid them, and fixed poses that leave the table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import get_pattern
from lgmcts.patterns.base import PriorContext
from lgmcts.planner import PlannerConfig, plan
from lgmcts.planner.domain import RearrangementProblem
from lgmcts.planner.targets import PatternTargets
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid
from lgmcts.search import EXHAUSTED

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
BLOCK = Box((0.04, 0.04, 0.04))
UP = math.pi / 2  # yaw of a square member in a row along +y


def blocks(n, **at):
    """``n`` blocks parked along the far edge, with some at given (x, y) by id."""
    objs = []
    for i in range(n):
        x, y = at.get(f"o{i}", (0.33 + 0.045 * (i % 9), 0.36 - 0.05 * (i // 9)))
        objs.append(SceneObject(i, "block", "red", BLOCK, Pose2D(x, y)))
    return Scene(WS, tuple(objs))


def line_of_four(scene, goals):
    """The model and a state with the first two members of the line (0, 1, 2, 3) placed along +y:
    0 at (0.4, -0.2), 1 at (0.4, -0.14); the open places are then (0.4, -0.08) and (0.4, -0.02)."""
    model = PatternTargets(goals, Grid(WS))
    s = model.root(scene)
    s = model.apply(s, 0, Pose2D(0.4, -0.2, UP), None, "goal")
    s = model.apply(s, 1, Pose2D(0.4, -0.14, UP), None, "goal")
    return model, s


def test_line_open_places_follow_the_row_and_match_the_next_members_prior():
    scene = blocks(7)
    goal = Goal("line", (0, 1, 2, 3))
    placed = ((0, Pose2D(0.4, -0.2, UP)), (1, Pose2D(0.4, -0.14, UP)))
    spec = get_pattern("line")
    poses = spec.slot_poses(goal, placed, scene, 2)
    assert poses.shape == (2, 3)
    np.testing.assert_allclose(poses[:, :2], [[0.4, -0.08], [0.4, -0.02]], atol=1e-9)  # gap 0.02 m repeated
    np.testing.assert_allclose(poses[:, 2], UP, atol=1e-9)
    ctx = PriorContext(goal, 2, placed, scene)
    np.testing.assert_allclose(poses[0, :2], spec.nominal(ctx), atol=0)
    assert poses[0, 2] == pytest.approx(spec.yaw_hint(ctx))
    assert spec.slot_poses(goal, placed[:1], scene, 2) is None  # one member fixes nothing


def test_curve_open_places_are_the_remaining_positions():
    scene = blocks(7)
    goal = Goal("rectangle", (0, 1, 2, 3, 4))
    spec = get_pattern("rectangle")
    placed = ((0, Pose2D(0.4, -0.1, 0.0)), (1, Pose2D(0.55, -0.1, 0.0)), (2, Pose2D(0.55, 0.0, UP)))
    poses = spec.slot_poses(goal, placed, scene, 3)
    full = spec.positions(np.array([0.4, -0.1]), np.array([0.55, -0.1]), 5)
    np.testing.assert_allclose(poses[:, :2], full[3:], atol=1e-12)
    np.testing.assert_allclose(poses[:, 2], spec.tangents(np.array([0.4, -0.1]), np.array([0.55, -0.1]), 5)[3:])
    assert get_pattern("tower").slot_poses(Goal("tower", (0, 1)), placed[:2], scene, 1) is None


@pytest.mark.parametrize("x, conflict", [(0.4, True), (0.442, True), (0.444, False), (0.5, False)])
def test_a_placed_member_of_another_goal_on_an_open_place_is_a_conflict(x, conflict):
    # block 4 (the other line's first member) beside the place at (0.4, -0.02): at x = 0.442 its
    # footprint (0.422 to 0.462) comes 2 mm from the place's (0.38 to 0.42), closer than the 3 mm
    # clearance; at 0.444 it keeps 4 mm
    scene = blocks(7)
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("line", (4, 5, 6))))
    model, s = line_of_four(scene, goals)
    s = model.apply(s, 4, Pose2D(x, -0.02, 0.0), None, "goal")
    # moving block 4 costs its line 1 member, restarting the line of four costs 2: 1 must move again
    assert model.conflicts(s) == (1 if conflict else 0)


def test_the_cheaper_way_out_is_counted():
    scene = blocks(7)
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("line", (4, 5, 6))))
    model, s = line_of_four(scene, goals)
    s = model.apply(s, 5, Pose2D(0.6, -0.3, 0.0), None, "goal")  # far away, placed first
    s = model.apply(s, 4, Pose2D(0.4, -0.02, 0.0), None, "goal")  # then on the open place
    assert model.conflicts(s) == 1  # moving 4 loses only 4 (5 was placed before it)
    # the same placement made first: moving it would undo both, restarting the row of four two
    s2 = model.apply(line_of_four(scene, goals)[1], 4, Pose2D(0.4, -0.02, 0.0), None, "goal")
    s2 = model.apply(s2, 5, Pose2D(0.6, -0.3, 0.0), None, "goal")
    assert model.conflicts(s2) == 2


def test_unplaced_objects_cost_nothing_and_kept_objects_cost_the_whole_goal():
    free = blocks(7, o6=(0.4, -0.02))  # block 6 is in no goal: it is relocated like any obstacle
    goals = GoalSet((Goal("line", (0, 1, 2, 3)),))
    model, s = line_of_four(free, goals)
    assert model.conflicts(s) == 0
    kept = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("keep", (6,))))
    model, s = line_of_four(free, kept)
    assert model.conflicts(s) == 2  # a kept object cannot move: the row must start again


def test_two_fixed_goals_whose_open_places_overlap_conflict():
    scene = blocks(7)
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("line", (4, 5, 6))))
    model, s = line_of_four(scene, goals)
    # a row along -x whose next place is (0.40, -0.02), the line of four's last place
    s = model.apply(s, 4, Pose2D(0.52, -0.02, math.pi), None, "goal")
    s = model.apply(s, 5, Pose2D(0.46, -0.02, math.pi), None, "goal")
    assert model.conflicts(s) == 2
    apart = model.apply(line_of_four(scene, goals)[1], 4, Pose2D(0.62, 0.2, math.pi), None, "goal")
    apart = model.apply(apart, 5, Pose2D(0.56, 0.2, math.pi), None, "goal")
    assert model.conflicts(apart) == 0


def test_the_reward_counts_members_that_must_move_again_as_not_placed():
    scene = blocks(7)
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("line", (4, 5, 6))))
    model, s = line_of_four(scene, goals)
    problem = RearrangementProblem(model, Grid(WS), PlannerConfig())
    blocked = model.apply(s, 4, Pose2D(0.4, -0.02, 0.0), None, "goal")
    clear = model.apply(s, 4, Pose2D(0.6, 0.2, 0.0), None, "goal")
    assert blocked.n_placed == clear.n_placed == 3
    assert problem.reward(clear) == pytest.approx(3 / 7)
    assert problem.reward(blocked) == pytest.approx(2 / 7)


def test_a_second_member_is_placed_where_its_row_keeps_clear_of_the_other_row():
    # the other line's first member stands beside the open places; its second member's band
    # (a ring around it) reaches into them and points many of its row's directions through them
    scene = blocks(7)
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("line", (4, 5, 6))))
    model, s = line_of_four(scene, goals)
    s = model.apply(s, 4, Pose2D(0.47, -0.05, 0.0), None, "goal")
    assert model.conflicts(s) == 0
    problem = RearrangementProblem(model, Grid(WS), PlannerConfig())
    moves = [problem.simulate(s, 5, np.random.default_rng(seed)) for seed in range(40)]
    goal_moves = [m for m in moves if m is not None and m.action is not None and m.action.purpose == "goal"]
    assert len(goal_moves) >= 35
    assert sum(model.conflicts(m.state) > 0 for m in goal_moves) <= 1


def test_a_stacked_member_whose_only_pose_leaves_the_table_is_a_dead_end():
    cup, box = Cylinder(0.022, 0.06), Box((0.06, 0.04, 0.03))
    scene = Scene(WS, (SceneObject(0, "cup", "red", cup, Pose2D(0.4, 0.0)),
                       SceneObject(1, "box", "blue", box, Pose2D(0.5, 0.2))))
    goals = GoalSet((Goal("tower", (0, 1)),))
    model = PatternTargets(goals, Grid(WS))
    s = model.apply(model.root(scene), 0, Pose2D(0.7 - 0.025, 0.0, 0.0), None, "goal")  # the cup fits, the box not
    problem = RearrangementProblem(model, Grid(WS), PlannerConfig())
    assert problem.simulate(s, 1, np.random.default_rng(0)) is EXHAUSTED
    assert problem.dead_ends[("off-table", 1)] == 1


def test_a_tower_base_is_placed_where_its_widest_member_fits():
    cup, box = Cylinder(0.022, 0.06), Box((0.06, 0.04, 0.03))
    scene = Scene(WS, (SceneObject(0, "cup", "red", cup, Pose2D(0.65, 0.3)),
                       SceneObject(1, "box", "blue", box, Pose2D(0.4, -0.3))))
    goals = GoalSet((Goal("tower", (0, 1)),))
    for seed in range(10):
        res = plan(scene, goals, PlannerConfig(max_iter=200), seed=seed)
        assert res.status == "solved", res.summary()
        p = res.final_scene.pose(1)
        r = res.final_scene.obj(1).radius
        assert WS.x[0] + r <= p.x <= WS.x[1] - r and WS.y[0] + r <= p.y <= WS.y[1] - r


@pytest.mark.parametrize("relation, roomless", [(("left",), True), (("right",), False)])
def test_an_anchor_whose_open_places_leave_its_goal_no_room_is_a_conflict(relation, roomless):
    # the row runs along +y towards the table's left edge (+y); its last member 3 anchors "4 <relation>
    # of 3": at the open places (0.4, 0.34) and (0.4, 0.40) there is no room left of it, plenty right
    scene = blocks(7)
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("spatial", (4,), relation, 3)))
    model = PatternTargets(goals, Grid(WS))
    s = model.root(scene)
    s = model.apply(s, 0, Pose2D(0.4, 0.22, UP), None, "goal")
    assert model.conflicts(s) == 0  # one member fixes nothing
    s = model.apply(s, 1, Pose2D(0.4, 0.28, UP), None, "goal")
    assert model.conflicts(s) == (2 if roomless else 0)


@pytest.mark.parametrize("in_the_way", [True, False])
def test_a_member_is_not_counted_as_placed_where_it_stands_in_another_goals_way(in_the_way):
    # block 1 stands where the row from block 0 may continue (a second member's place); counting it
    # as placed there fixes the row's next places, one of which block 4 (placed for its own line) holds
    at = {"o1": (0.4, -0.14)}
    scene = Scene(WS, tuple(o if o.id != 1 else o.moved(Pose2D(0.4, -0.14, UP)) for o in blocks(7, **at).objects))
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("line", (4, 5, 6))))
    model = PatternTargets(goals, Grid(WS))
    s = model.apply(model.root(scene), 0, Pose2D(0.4, -0.2, UP), None, "goal")
    if in_the_way:
        s = model.apply(s, 4, Pose2D(0.4, -0.08, 0.0), None, "goal")
    problem = RearrangementProblem(model, Grid(WS), PlannerConfig(keep_prob=1.0))
    kept = [problem.simulate(s, 1, np.random.default_rng(seed)) for seed in range(10)]
    kept = [t for t in kept if t is not None and t.action is None]
    assert len(kept) == (0 if in_the_way else 10)
