"""Pictures, videos and the `lgmcts execute` command (exit codes 0 / 1 / 2, --json)."""

import json

import numpy as np
import pytest

from conftest import KIT_H, make_obj
from lgmcts.cli import main
from lgmcts.physics import execute_plan
from lgmcts.planner.plan import Action, Plan, save_plan
from lgmcts.scene import Box, Pose2D, Scene, Workspace, save_scene

SQUARE = Box((0.04, 0.04, KIT_H))


def _case(tmp_path, broken=False):
    s = Scene(Workspace(), (make_obj(0, "square", SQUARE, 0.4, 0.0), make_obj(1, "square", SQUARE, 0.6, 0.2)))
    to = Pose2D(0.6, 0.21) if broken else Pose2D(0.5, -0.2, 0.4)
    plan = Plan("solved", (Action(0, s.pose(0), to, None, "goal"),))
    save_scene(s, tmp_path / "scene.json")
    save_plan(plan, tmp_path / "plan.json")
    return s, plan


def test_pictures_show_the_coloured_objects_on_the_table(tmp_path):
    import imageio.v3 as iio

    s, plan = _case(tmp_path)
    r = execute_plan(s, plan, mode="fast", images_dir=tmp_path / "pics")
    if r.render_note:
        pytest.skip(r.render_note)
    assert [p.split("/")[-1] for p in r.pictures] == ["start.png", "end.png"]
    start, end = (iio.imread(p) for p in r.pictures)
    assert start.shape == (480, 640, 3)
    red = (start[..., 0] > 150) & (start[..., 1] < 80) & (start[..., 2] < 80)  # the red square
    assert red.sum() > 50
    assert np.abs(start.astype(int) - end.astype(int)).sum() > 0  # the red square moved


def test_video_mp4_and_gif(tmp_path):
    s, plan = _case(tmp_path)
    for name in ("run.mp4", "run.gif"):
        r = execute_plan(s, plan, mode="gripper", video=tmp_path / name)
        if r.render_note:
            pytest.skip(r.render_note)
        assert r.success and r.video == str(tmp_path / name) and (tmp_path / name).stat().st_size > 1000
    from PIL import Image

    gif = Image.open(tmp_path / "run.gif")
    gif.seek(1)
    assert gif.n_frames > 10 and gif.info["duration"] == 80  # ms per frame


def test_cli_success_json(tmp_path, capsys):
    _case(tmp_path)
    code = main(["execute", "--scene", str(tmp_path / "scene.json"), "--plan", str(tmp_path / "plan.json"),
                 "--mode", "fast", "--json", "--out", str(tmp_path / "out")])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert d["success"] is True and d["mode"] == "fast"
    assert (tmp_path / "out" / "final_scene.json").exists() and (tmp_path / "out" / "result.json").exists()


def test_cli_failed_execution_exits_1(tmp_path, capsys):
    _case(tmp_path, broken=True)
    code = main(["execute", "--scene", str(tmp_path / "scene.json"), "--plan", str(tmp_path / "plan.json"),
                 "--mode", "gripper"])
    out = capsys.readouterr().out
    assert code == 1 and "FAILED at action 1 (collision)" in out


def test_cli_bad_input_exits_2(tmp_path, capsys):
    _case(tmp_path)
    assert main(["execute", "--scene", str(tmp_path / "missing.json"), "--plan", str(tmp_path / "plan.json")]) == 2
    assert "error:" in capsys.readouterr().err
    assert main(["execute", "--scene", str(tmp_path / "scene.json"), "--plan", str(tmp_path / "plan.json"),
                 "--video", str(tmp_path / "v.avi")]) == 2
    assert ".mp4 or .gif" in capsys.readouterr().err
    assert main(["execute", "--scene", str(tmp_path / "scene.json"), "--plan", str(tmp_path / "plan.json"),
                 "--place-noise", "-0.1"]) == 2
    assert "--place-noise" in capsys.readouterr().err


def test_without_rendering_the_check_still_runs_and_says_so(tmp_path, monkeypatch):
    import mujoco

    def broken(*args, **kwargs):
        raise RuntimeError("no OpenGL context")

    monkeypatch.setattr(mujoco, "Renderer", broken)
    s, plan = _case(tmp_path)
    r = execute_plan(s, plan, mode="fast", images_dir=tmp_path / "pics", video=tmp_path / "v.mp4")
    assert r.success and r.pictures == () and r.video is None
    assert "no picture was made" in r.render_note and "no OpenGL context" in r.render_note
    assert "no video was made" in r.render_note
    assert r.to_dict()["render_note"] == r.render_note


def test_cli_goal_not_met_exits_1(tmp_path, capsys):
    from lgmcts.goals import Goal, GoalSet, goals_to_dict

    _case(tmp_path)
    (tmp_path / "goal.json").write_text(json.dumps(goals_to_dict(GoalSet((Goal("tower", (0, 1)),)))))
    code = main(["execute", "--scene", str(tmp_path / "scene.json"), "--plan", str(tmp_path / "plan.json"),
                 "--goal", str(tmp_path / "goal.json"), "--mode", "fast", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 1 and d["success"] is False and d["code"] == "goals_not_met" and d["failed_action"] is None
    assert any("tower" in line for line in d["goal_problems"])
