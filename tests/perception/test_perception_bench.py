"""``bench run --perceive``: plans made on the perceived scene, executed on the true one."""

import math

import pytest

from lgmcts.bench.methods import RunConfig, evaluate
from lgmcts.bench.perceived import match_ids, plan_in_true_frames, relabel
from lgmcts.errors import BenchmarkError
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

TRUE = Scene(Workspace(), (SceneObject(4, "block", "red", Box((0.05, 0.03, 0.03)), Pose2D(0.4, 0.1, 0.2)),
                           SceneObject(7, "block", "blue", Box((0.04, 0.04, 0.03)), Pose2D(0.6, -0.2, 0.0))))


def test_perceived_objects_take_the_true_ids_and_invented_ones_fresh_ids():
    seen = Scene(Workspace(), (SceneObject(0, "block", "blue", Box((0.04, 0.04, 0.03)), Pose2D(0.601, -0.199, 0.01)),
                               SceneObject(1, "block", "red", Box((0.05, 0.03, 0.03)), Pose2D(0.402, 0.1, 0.21)),
                               SceneObject(2, "block", "red", Box((0.05, 0.03, 0.03)), Pose2D(0.5, 0.3, 0.0))))
    assert match_ids(seen, TRUE) == {0: 7, 1: 4}
    assert sorted(o.id for o in relabel(seen, TRUE).objects) == [4, 7, 8]


def test_plans_move_objects_by_the_planned_rigid_motion_in_their_true_frames():
    # the camera saw object 4 2 mm off and turned by 0.05 rad
    seen = TRUE.with_pose(4, Pose2D(0.402, 0.1, 0.25))
    plan = Plan("solved", (Action(4, seen.pose(4), Pose2D(0.5, 0.2, 0.25 + math.pi / 2), None, "goal"),))
    moved = plan_in_true_frames(plan, seen, TRUE).actions[0]
    # the motion perceived -> planned is a quarter turn about the perceived centre plus a shift;
    # applied to the true pose it lands 2 mm (turned a quarter) from the planned pose
    assert math.isclose(moved.to_pose.yaw, 0.2 + math.pi / 2, abs_tol=1e-9)
    assert math.isclose(math.hypot(moved.to_pose.x - 0.5, moved.to_pose.y - 0.2), 0.002, abs_tol=1e-9)
    f, t = moved.from_pose, TRUE.pose(4)
    assert math.isclose(f.x, t.x, abs_tol=1e-12) and math.isclose(f.y, t.y, abs_tol=1e-12)
    assert math.isclose(f.yaw, t.yaw, abs_tol=1e-12)


def test_unknown_perception_mode_is_refused():
    with pytest.raises(BenchmarkError, match="perception mode"):
        RunConfig(perceive="blurry")


def test_a_task_through_the_camera_is_judged_on_the_true_end():
    from lgmcts.bench import get_suite

    task = get_suite("elgr-v1").generate(3)
    ev = evaluate(task, "lgmcts", RunConfig(execute="fast", max_iter=2000, perceive="clean"))
    rec = ev.record
    assert rec["plan_ok"] is True and rec["exec_ok"] is True, rec
    assert ev.final_scene is not None and set(ev.final_scene.ids) == set(task.scene.ids)
