"""Arm mode: the UR5e executes planner plans; arm collisions and unreachable poses have their own codes."""

import json

import numpy as np
import pytest

from conftest import random_scene
from lgmcts.goals import Goal, GoalSet
from lgmcts.physics import ExecutionConfig, execute_plan
from lgmcts.planner import PlannerConfig, plan, save_plan
from lgmcts.planner.plan import Action, Plan
from lgmcts.robot import UR5E, BasePose
from lgmcts.robot.reach import ArmReach
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace, save_scene

BLOCK = Box((0.04, 0.04, 0.04))


@pytest.mark.parametrize("seed,kind", [(1, "line"), (3, "tower")])
def test_planned_plans_execute_with_the_arm(seed, kind):
    scene = random_scene(100 + seed, n=5, n_stacked=1 if kind == "tower" else 0)
    rng = np.random.default_rng(seed)
    ids = [o.id for o in scene.objects]
    if kind == "tower":
        bases = [o.id for o in scene.objects if o.name in ("square", "round", "hexagon", "block")]
        members = tuple(int(i) for i in rng.choice(bases, 2, replace=False))
    else:
        members = tuple(int(i) for i in rng.choice(ids, 3, replace=False))
    goals = GoalSet((Goal(kind, members),))
    result = plan(scene, goals, PlannerConfig(reach=ArmReach(UR5E)), seed=seed)
    assert result.solved and result.plan.actions
    r = execute_plan(scene, result.plan, goals=goals, mode="arm")
    assert r.success, r.summary()
    assert r.mode == "arm" and len(r.actions) == len(result.plan.actions)
    assert all(a.position_error_m < 0.005 for a in r.actions)


def test_the_arm_hitting_a_tall_neighbour_is_an_arm_collision():
    tower = Box((0.04, 0.04, 0.3))
    s = Scene(Workspace(), (SceneObject(0, "block", "red", BLOCK, Pose2D(0.5, 0.0)),
                            SceneObject(1, "block", "blue", tower, Pose2D(0.5, 0.05))))
    p = Plan("solved", (Action(0, Pose2D(0.5, 0.0), Pose2D(0.5, -0.2), None, "goal"),))
    assert execute_plan(s, p, mode="gripper").success  # the floating cup has no arm to hit with
    r = execute_plan(s, p, mode="arm")
    assert not r.success and r.code == "arm_collision" and r.failed_action == 1
    assert "blue block" in r.reason


def test_a_place_out_of_reach_is_unreachable():
    s = Scene(Workspace(), (SceneObject(0, "block", "red", BLOCK, Pose2D(0.4, 0.0)),))
    p = Plan("solved", (Action(0, Pose2D(0.4, 0.0), Pose2D(0.68, 0.38), None, "goal"),))
    far = ExecutionConfig(robot_base=BasePose(-0.3, 0.0, 0.0, 0.0))
    r = execute_plan(s, p, mode="arm", config=far)
    assert not r.success and r.code == "unreachable"
    assert execute_plan(s, p, mode="arm").success  # from the default base it is within reach


def test_cli_execute_in_arm_mode(tmp_path, capsys):
    from lgmcts.cli import main

    s = Scene(Workspace(), (SceneObject(0, "block", "red", BLOCK, Pose2D(0.4, 0.0)),))
    p = Plan("solved", (Action(0, Pose2D(0.4, 0.0), Pose2D(0.55, 0.2, 0.4), None, "goal"),))
    save_scene(s, tmp_path / "s.json")
    save_plan(p, tmp_path / "p.json")
    rc = main(["execute", "--scene", str(tmp_path / "s.json"), "--plan", str(tmp_path / "p.json"), "--mode", "arm",
               "--robot-base=0.02,0,0,5", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["success"] and out["mode"] == "arm"


def test_turning_the_same_way_again_and_again_keeps_wrist_3_within_its_limits():
    # an L-shaped part (no symmetry) turned by +2.4 rad five times: 12 rad in total, more than
    # wrist 3's +-360 deg; the arm must turn the long way round when the short way runs out
    from lgmcts.scene import Prism

    ell = Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.008), (-0.008, -0.008), (-0.008, 0.02), (-0.02, 0.02)), 0.02)
    s = Scene(Workspace(), (SceneObject(0, "letter L", "red", ell, Pose2D(0.45, 0.0, 0.0)),))
    acts, pose = [], Pose2D(0.45, 0.0, 0.0)
    for k in range(5):
        nxt = Pose2D(0.45 + 0.05 * ((k + 1) % 2), 0.1 * (k + 1) - 0.25, pose.yaw + 2.4)
        acts.append(Action(0, pose, nxt, None, "goal"))
        pose = nxt
    r = execute_plan(s, Plan("solved", tuple(acts)), mode="arm")
    assert r.success, r.summary()
    assert max(a.yaw_error_rad for a in r.actions) < 0.05


def test_far_picks_and_places_work_from_a_base_further_back():
    # from 0.15 m further back the far corner is near the edge of reach at table height but out
    # of reach at the home height: the arm must come down before it travels there
    base = BasePose(-0.15, 0.0, 0.0, 0.0)
    s = Scene(Workspace(), (SceneObject(0, "block", "red", BLOCK, Pose2D(0.66, 0.33)),))
    p = Plan("solved", (Action(0, Pose2D(0.66, 0.33), Pose2D(0.66, -0.3, 0.3), None, "goal"),))
    reach = ArmReach(UR5E, base)
    assert reach.check(s, 0, s.pose(0), None) is None and reach.check(s, 0, p.actions[0].to_pose, None) is None
    r = execute_plan(s, p, mode="arm", config=ExecutionConfig(robot_base=base))
    assert r.success, r.summary()


def test_joint_speeds_stay_within_the_limits(monkeypatch):
    from lgmcts.physics import arm

    seen = []
    original = arm.ArmSimulation.command

    def spy(self, q, qd):
        seen.append(np.abs(np.asarray(qd)))
        original(self, q, qd)

    monkeypatch.setattr(arm.ArmSimulation, "command", spy)
    s = Scene(Workspace(), (SceneObject(0, "block", "red", BLOCK, Pose2D(0.35, -0.35)),))
    p = Plan("solved", (Action(0, Pose2D(0.35, -0.35), Pose2D(0.65, 0.35, 3.0), None, "goal"),))
    assert execute_plan(s, p, mode="arm").success
    top = np.max(seen, axis=0)
    limit = np.asarray(UR5E.joint_speed_rad_s) * arm.JOINT_SPEED_FRACTION
    assert (top <= limit * (1 + 1e-9)).all()
    assert (top > 0.5 * limit).any()  # the long carry does use the speed it is allowed


def test_a_tall_object_elsewhere_raises_the_travel_height_the_planner_checks():
    # a 0.4 m box far from the block: the arm carries above it, and at that height the far
    # corner is out of reach; the reach check says so, and the arm indeed cannot get there
    tall = Box((0.06, 0.06, 0.4))
    s = Scene(Workspace(), (SceneObject(0, "block", "red", BLOCK, Pose2D(0.4, 0.0)),
                            SceneObject(1, "box", "blue", tall, Pose2D(0.35, -0.3))))
    far = Pose2D(0.68, 0.38, 0.0)
    reach = ArmReach(UR5E)
    why = reach.check(s, 0, far, None)
    assert why is not None and "out of reach" in why
    flat = Scene(Workspace(), (s.obj(0), SceneObject(1, "box", "blue", BLOCK, Pose2D(0.35, -0.3))))
    assert reach.check(flat, 0, far, None) is None
    p = Plan("solved", (Action(0, Pose2D(0.4, 0.0), far, None, "goal"),))
    assert execute_plan(s, p, mode="arm").code == "unreachable"
    assert execute_plan(flat, p, mode="arm").success
