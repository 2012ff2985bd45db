"""Robot program export: the JSON plan replays through FK, its schema, URScript, and the CLI."""

import json

import numpy as np
import pytest

from lgmcts.cli import main
from lgmcts.errors import ExecutionError
from lgmcts.planner import PlannerConfig, plan, save_plan
from lgmcts.goals import Goal, GoalSet
from lgmcts.planner.plan import Action, Plan
from lgmcts.robot import UR5E, BasePose
from lgmcts.robot.export import RobotPlanSpec, robot_plan, urscript
from lgmcts.robot.kinematics import fk_tcp, quat_to_matrix
from lgmcts.robot.reach import ArmReach
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace, save_scene

TCP_TOL_M = 5e-4  # the replay target: 0.5 mm


def _scene():
    blk = Box((0.04, 0.04, 0.04))
    return Scene(Workspace(), (
        SceneObject(0, "block", "red", blk, Pose2D(0.35, -0.2, 0.3)),
        SceneObject(1, "block", "red", blk, Pose2D(0.5, 0.1, -0.4)),
        SceneObject(2, "block", "red", blk, Pose2D(0.62, -0.3, 1.0)),
        SceneObject(3, "bowl", "green", Cylinder(0.05, 0.03), Pose2D(0.45, -0.1))))


@pytest.fixture(scope="module")
def planned():
    base = BasePose(-0.05, 0.02, 0.01, 0.1)
    s = _scene()
    r = plan(s, GoalSet((Goal("line", (0, 1, 2)),)), PlannerConfig(reach=ArmReach(UR5E, base), max_iter=300), seed=2)
    assert r.solved and len(r.plan.actions) >= 2
    return s, r.plan, base


def test_exported_plan_replays_through_forward_kinematics(planned):
    s, p, base = planned
    doc = robot_plan(s, p, UR5E, base)
    RobotPlanSpec.model_validate(doc)
    assert doc["base_pose"] == pytest.approx(base.as_list())
    w_from_b = base.world_from_base()
    state = s
    for act, a in zip(doc["actions"], p.actions):
        assert [w["name"] for w in act["waypoints"]] == ["approach", "grasp", "lift", "carry", "place", "release",
                                                         "retreat"]
        for w in act["waypoints"]:
            t = fk_tcp(UR5E, np.array(w["joints"]))
            assert np.linalg.norm(t[:3, 3] - w["tcp"][:3]) <= TCP_TOL_M
            assert np.allclose(t[:3, :3], quat_to_matrix(w["tcp"][3:]), atol=1e-6)
            assert t[2, 2] == pytest.approx(-1.0)  # the tool points down
        by = {w["name"]: w for w in act["waypoints"]}
        grasp = w_from_b @ fk_tcp(UR5E, np.array(by["grasp"]["joints"]))
        place = w_from_b @ fk_tcp(UR5E, np.array(by["place"]["joints"]))
        obj = state.obj(a.object)
        assert grasp[:2, 3] == pytest.approx([a.from_pose.x, a.from_pose.y], abs=TCP_TOL_M)  # boxes: centre grasp
        assert grasp[2, 3] == pytest.approx(state.base_z(a.object) + obj.height, abs=TCP_TOL_M)
        assert place[:2, 3] == pytest.approx([a.to_pose.x, a.to_pose.y], abs=TCP_TOL_M)
        assert by["grasp"]["suction"] and by["lift"]["suction"] and by["carry"]["suction"]
        assert not by["approach"]["suction"] and not by["place"]["suction"] and not by["retreat"]["suction"]
        lift_z, grasp_z = (w_from_b @ fk_tcp(UR5E, np.array(by["lift"]["joints"])))[2, 3], grasp[2, 3]
        assert lift_z > grasp_z + 0.05
        state = state.with_pose(a.object, a.to_pose, a.on)


def test_every_waypoint_is_on_the_working_branch(planned):
    s, p, base = planned
    doc = robot_plan(s, p, UR5E, base)
    qs = np.array([w["joints"] for a in doc["actions"] for w in a["waypoints"]])
    home = np.array(UR5E.home_rad)
    # the elbow (theta3) and the wrist (theta5) keep the sign they have at home: no branch flips
    assert (np.sign(qs[:, 2]) == np.sign(home[2])).all()
    assert (np.sign(np.sin(qs[:, 4])) == np.sign(np.sin(home[4]))).all()


def test_urscript_has_one_move_per_waypoint_and_switches_suction(planned):
    s, p, base = planned
    doc = robot_plan(s, p, UR5E, base)
    text = urscript(doc)
    n = sum(len(a["waypoints"]) for a in doc["actions"])
    assert text.count("movej(") + text.count("movel(") == n + 2  # plus home at start and end
    assert text.count("set_standard_digital_out(0, True)") == len(doc["actions"])
    assert text.count("set_standard_digital_out(0, False)") == len(doc["actions"]) + 1
    assert "x -0.0500 m, y 0.0200 m, z 0.0100 m" in text and "set_tcp(p[0.0, 0.0, 0.1200" in text
    assert text.rstrip().endswith("lgmcts_program()")


def test_an_unreachable_waypoint_is_refused_with_the_action_named():
    s = _scene()
    p = Plan("solved", (Action(1, Pose2D(0.5, 0.1), Pose2D(0.69, 0.39), None, "goal"),))
    with pytest.raises(ExecutionError, match="action 1 .*red block"):
        robot_plan(s, p, UR5E, BasePose(-0.3, 0.0, 0.0, 0.0))


def test_cli_export_and_schema(tmp_path, planned, capsys):
    s, p, base = planned
    save_scene(s, tmp_path / "s.json")
    save_plan(p, tmp_path / "p.json")
    b = ",".join(str(v) for v in (base.x, base.y, base.z, np.degrees(base.yaw_rad)))
    assert main(["export", "--scene", str(tmp_path / "s.json"), "--plan", str(tmp_path / "p.json"), "--robot", "ur5e",
                 f"--robot-base={b}", "--format", "json", "--out", str(tmp_path / "r.json")]) == 0
    doc = json.loads((tmp_path / "r.json").read_text())
    RobotPlanSpec.model_validate(doc)
    assert doc["base_pose"] == pytest.approx(base.as_list())
    assert main(["export", "--scene", str(tmp_path / "s.json"), "--plan", str(tmp_path / "p.json"), "--robot", "ur5e",
                 f"--robot-base={b}", "--format", "urscript", "--out", str(tmp_path / "r.script")]) == 0
    assert "movel(" in (tmp_path / "r.script").read_text()
    capsys.readouterr()
    assert main(["schema", "robot-plan"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "lgmcts.robot-plan/1"
    # bad input: exit 2 with a remedy, nothing written
    rc = main(["export", "--scene", str(tmp_path / "s.json"), "--plan", str(tmp_path / "p.json"), "--robot", "ur9",
               "--out", str(tmp_path / "x.json")])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown robot" in err and "fix:" in err and not (tmp_path / "x.json").exists()
    rc = main(["export", "--scene", str(tmp_path / "s.json"), "--plan", str(tmp_path / "p.json"), "--robot", "ur5e",
               "--robot-base", "1,2", "--out", str(tmp_path / "x.json")])
    assert rc == 2 and "fix:" in capsys.readouterr().err
    rc = main(["export", "--scene", str(tmp_path / "s.json"), "--plan", str(tmp_path / "p.json"), "--robot", "ur5e",
               "--out", str(tmp_path / "p.json")])
    assert rc == 2 and json.loads((tmp_path / "p.json").read_text())["format"] == "lgmcts.plan/1"


def test_repeated_turns_stay_within_the_joint_limits():
    from lgmcts.scene import Prism

    ell = Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.008), (-0.008, -0.008), (-0.008, 0.02), (-0.02, 0.02)), 0.02)
    s = Scene(Workspace(), (SceneObject(0, "letter L", "red", ell, Pose2D(0.45, 0.0, 0.0)),))
    acts, pose = [], Pose2D(0.45, 0.0, 0.0)
    for k in range(6):
        nxt = Pose2D(0.45 + 0.05 * ((k + 1) % 2), 0.1 * (k + 1) - 0.3, pose.yaw + 2.4)
        acts.append(Action(0, pose, nxt, None, "goal"))
        pose = nxt
    doc = robot_plan(s, Plan("solved", tuple(acts)), UR5E)
    qs = np.array([w["joints"] for a in doc["actions"] for w in a["waypoints"]])
    assert (np.abs(qs) <= 2 * np.pi + 1e-9).all()
    for act, a in zip(doc["actions"], acts):
        place = next(w for w in act["waypoints"] if w["name"] == "place")
        t = fk_tcp(UR5E, np.array(place["joints"]))
        assert np.arctan2(np.sin(np.arctan2(t[1, 0], t[0, 0]) - a.to_pose.yaw),
                          np.cos(np.arctan2(t[1, 0], t[0, 0]) - a.to_pose.yaw)) == pytest.approx(0.0, abs=1e-6)
