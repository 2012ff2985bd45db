"""Reachability: the f_reach mask against the exact check, arm collisions, and the planner hook."""

import math

import numpy as np
import pytest

from lgmcts.goals import Goal, GoalSet
from lgmcts.planner import PlannerConfig, plan, plan_to_poses
from lgmcts.robot import UR5E, BasePose
from lgmcts.robot.reach import ArmReach
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid

BLOCK = Box((0.04, 0.04, 0.04))


def _scene(*objs):
    return Scene(Workspace(), tuple(objs))


def _block(i, x, y, color="red", shape=BLOCK):
    return SceneObject(i, "block", color, shape, Pose2D(x, y))


def test_mask_cells_are_reachable_everywhere_inside_and_far_cells_are_not():
    base = BasePose(-0.2, 0.1, 0.0, 0.3)  # part of the table is out of reach from here
    reach = ArmReach(UR5E, base)
    s = _scene(_block(0, 0.45, 0.0))
    grid = Grid(s.workspace, 0.01)
    mask = reach.mask(s, grid, 0, 0.0, None)
    assert 0.2 < mask.mean() < 0.98
    rng = np.random.default_rng(0)
    ii, jj = np.nonzero(mask)
    for k in rng.choice(len(ii), 40, replace=False):
        x = grid.xs[jj[k]] + rng.uniform(-0.5, 0.5) * grid.dx
        y = grid.ys[ii[k]] + rng.uniform(-0.5, 0.5) * grid.dy
        assert reach.check(s, 0, Pose2D(x, y, rng.uniform(-3, 3)), None) is None
    limit = reach.reach_at(0.04)
    far = [(i, j) for i, j in zip(*np.nonzero(~mask))
           if math.hypot(grid.xs[j] - base.x, grid.ys[i] - base.y) > limit + 0.01]
    assert far
    for i, j in far[:20]:
        why = reach.check(s, 0, Pose2D(grid.xs[j], grid.ys[i], 0.0), None)
        assert why is not None and "out of reach" in why


def test_reach_shrinks_with_height_and_yaw_does_not_matter():
    reach = ArmReach(UR5E)
    assert reach.reach_at(0.0) > reach.reach_at(0.2) > reach.reach_at(0.4) > 0.5
    s = _scene(_block(0, 0.45, 0.0))
    r = reach.reach_at(0.04) - 0.005
    for yaw in np.linspace(-math.pi, math.pi, 9):
        assert reach.check(s, 0, Pose2D(r * math.cos(0.4), r * math.sin(0.4), yaw), None) is None


def test_a_tall_neighbour_in_the_way_of_the_wrist_is_a_collision():
    tower = Box((0.04, 0.04, 0.3))
    s = _scene(_block(0, 0.5, 0.0), _block(1, 0.5, 0.05, "blue", tower))
    reach = ArmReach(UR5E)
    why = reach.check(s, 0, s.pose(0), None)
    assert why is not None and "blue block" in why and "hit" in why
    assert reach.check(_scene(_block(0, 0.5, 0.0)), 0, Pose2D(0.5, 0.0), None) is None
    # far enough away, the same tower is no obstacle
    s_far = _scene(_block(0, 0.5, 0.0), _block(1, 0.5, 0.2, "blue", tower))
    assert reach.check(s_far, 0, s_far.pose(0), None) is None


def test_placing_on_a_support_checks_the_stacked_height():
    s = _scene(_block(0, 0.45, 0.0), _block(1, 0.55, 0.1, "blue"))
    reach = ArmReach(UR5E)
    assert reach.check(s, 0, s.pose(1), 1) is None
    high = ArmReach(UR5E, BasePose(0.0, 0.0, -0.6, 0.0))  # base 0.6 m below the table top
    why = high.check(s, 0, Pose2D(0.7, 0.38), None)
    assert why is not None and "out of reach" in why


def test_planner_with_reach_only_proposes_reachable_picks_and_places():
    base = BasePose(-0.25, 0.0, 0.0, 0.0)
    reach = ArmReach(UR5E, base)
    s = _scene(*(_block(i, 0.35 + 0.08 * i, -0.25 + 0.12 * i, c) for i, c in enumerate(["red", "red", "red", "blue"])))
    goals = GoalSet((Goal("line", (0, 1, 2)),))
    r = plan(s, goals, PlannerConfig(reach=reach, max_iter=300), seed=1)
    assert r.solved
    state = s
    for a in r.plan.actions:
        assert reach.check(state, a.object, state.pose(a.object), state.obj(a.object).on) is None
        nxt = state.with_pose(a.object, a.to_pose, a.on)
        assert reach.check(nxt, a.object, a.to_pose, a.on) is None
        state = nxt
    again = plan(s, goals, PlannerConfig(reach=reach, max_iter=300), seed=1)
    assert [a.to_pose for a in again.plan.actions] == [a.to_pose for a in r.plan.actions]


def test_an_unreachable_target_is_infeasible_with_the_object_and_region():
    reach = ArmReach(UR5E, BasePose(-0.3, 0.0, 0.0, 0.0))
    s = _scene(_block(0, 0.4, 0.0), _block(1, 0.45, 0.2, "blue"))
    r = plan_to_poses(s, {0: Pose2D(0.68, 0.38, 0.0)}, PlannerConfig(reach=reach, max_iter=200), seed=0)
    assert r.status == "infeasible"
    assert "object 0" in r.message and "x 0.680 m, y 0.380 m" in r.message and "out of reach" in r.message
    assert plan_to_poses(s, {0: Pose2D(0.68, 0.38, 0.0)}, PlannerConfig(max_iter=200), seed=0).solved


def test_an_unreachable_object_cannot_be_picked():
    reach = ArmReach(UR5E, BasePose(-0.3, 0.0, 0.0, 0.0))
    s = _scene(_block(0, 0.68, 0.38), _block(1, 0.4, 0.0))
    r = plan_to_poses(s, {0: Pose2D(0.4, -0.2, 0.0)}, PlannerConfig(reach=reach, max_iter=200), seed=0)
    assert r.status == "infeasible"
    assert "cannot be picked" in r.message and "red block (id 0)" in r.message


@pytest.mark.parametrize("far_y", [0.33])
def test_reach_mask_keeps_a_line_goal_inside_the_reachable_region(far_y):
    # only the near half of the table is reachable: the line must be drawn there
    base = BasePose(-0.35, 0.0, 0.0, 0.0)
    reach = ArmReach(UR5E, base)
    s = _scene(_block(0, 0.32, -0.1), _block(1, 0.33, 0.0), _block(2, 0.34, 0.1))
    r = plan(s, GoalSet((Goal("line", (0, 1, 2)),)), PlannerConfig(reach=reach, max_iter=500), seed=0)
    assert r.solved
    for a in r.plan.actions:
        assert math.hypot(a.to_pose.x - base.x, a.to_pose.y - base.y) <= reach.reach_at(0.04) + 1e-9


def test_a_goal_region_wholly_out_of_reach_is_infeasible_with_the_region():
    # "behind" a block near the far edge: the whole region lies beyond the arm's reach
    reach = ArmReach(UR5E, BasePose(-0.3, 0.0, 0.0, 0.0))
    s = _scene(_block(0, 0.4, 0.0), _block(1, 0.6, 0.0, "blue"))
    goals = GoalSet((Goal("spatial", (0,), ("behind",), 1),))
    r = plan(s, goals, PlannerConfig(reach=reach, max_iter=200), seed=0)
    assert r.status == "infeasible"
    assert "object 0" in r.message and "goal region (x" in r.message and "outside the arm's reach" in r.message
    assert plan(s, goals, PlannerConfig(max_iter=200), seed=0).solved


def test_links_over_the_table_must_stay_above_its_top():
    # a base mounted 0.2 m below the table top: its shoulder is below the top, which is fine
    # when the table starts 0.3 m away, and a collision when the table reaches the base
    reach = ArmReach(UR5E, BasePose(0.0, 0.0, -0.2, 0.0))
    blk = _block(0, 0.45, 0.0)
    far_table = Scene(Workspace((0.3, 0.7), (-0.4, 0.4)), (blk,))
    near_table = Scene(Workspace((0.05, 0.7), (-0.4, 0.4)), (blk,))
    assert reach.check(far_table, 0, Pose2D(0.45, 0.1), None) is None
    why = reach.check(near_table, 0, Pose2D(0.45, 0.1), None)
    assert why is not None and "touch the table" in why
    assert not reach.mask(near_table, Grid(near_table.workspace, 0.01), 0, 0.0, None).any()
    assert reach.mask(far_table, Grid(far_table.workspace, 0.01), 0, 0.0, None).mean() > 0.5


def test_a_pick_blocked_by_a_neighbour_waits_for_the_neighbour_to_move():
    # the tall box next to the block is in the way of the wrist; both must move, so the plan
    # has to move the tall box first (picking the block first is not a dead end of the search)
    tower = Box((0.04, 0.04, 0.3))
    s = _scene(_block(0, 0.5, 0.0), _block(1, 0.5, 0.05, "blue", tower))
    reach = ArmReach(UR5E)
    assert reach.check(s, 0, s.pose(0), None) is not None
    targets = {0: Pose2D(0.4, -0.3, 0.0), 1: Pose2D(0.6, 0.3, 0.0)}
    for seed in range(4):
        r = plan_to_poses(s, targets, PlannerConfig(reach=reach, max_iter=300), seed=seed)
        assert r.solved, r.message
        assert [a.object for a in r.plan.actions][0] == 1
