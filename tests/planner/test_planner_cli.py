"""`lgmcts plan` and `lgmcts validate` through lgmcts.cli.main: files, output, exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from clikit import run
from lgmcts.goals import Goal, GoalSet, save_goals
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace, save_scene

ROOT = Path(__file__).resolve().parents[2]
DEMO_SCENE = str(ROOT / "examples/scenes/demo-unstack-relocate.json")
DEMO_GOAL = str(ROOT / "examples/goals/demo-unstack-relocate.json")


def test_plan_demo_writes_plan_and_pictures_and_validates(tmp_path, capsys):
    out_dir = tmp_path / "out"
    code, out, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--out", str(out_dir))
    assert code == 0, err
    assert out.startswith("solved:")
    for name in ("plan.json", "start.png", "end.png", "storyboard.png"):
        assert (out_dir / name).stat().st_size > 0, name
    doc = json.loads((out_dir / "plan.json").read_text())
    assert doc["format"] == "lgmcts.plan/1" and doc["status"] == "solved"
    purposes = {a["purpose"] for a in doc["actions"]}
    assert {"goal", "relocate", "unstack"} <= purposes  # the bundled demo needs both kinds of clearing
    code, out, _ = run(capsys, "validate", DEMO_SCENE, DEMO_GOAL, str(out_dir / "plan.json"))
    assert code == 0 and out.strip() == "OK"


def test_plan_json_output_is_the_plan_document(tmp_path, capsys):
    code, out, _ = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--json", "--seed", "3",
                       "--plan-file", str(tmp_path / "p.json"))
    assert code == 0
    doc = json.loads(out)
    assert doc == json.loads((tmp_path / "p.json").read_text())
    assert doc["stats"]["iterations"] >= 1 and doc["stats"]["seed"] == 3


def test_plan_is_deterministic_through_the_cli(tmp_path, capsys):
    docs = []
    for k in range(2):
        code, out, _ = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--json", "--seed", "5",
                           "--max-iter", "500", "--samples", "3", "--plan-file", str(tmp_path / f"p{k}.json"))
        assert code == 0
        doc = json.loads(out)
        doc["stats"].pop("time_s")
        docs.append(doc)
    assert docs[0] == docs[1]


@pytest.fixture()
def impossible(tmp_path):
    scene = Scene(Workspace(), tuple(SceneObject(i, "block", "red", Box((0.04, 0.04, 0.04)),
                                                 Pose2D(0.33 + 0.07 * (i % 6), -0.37 + 0.2 * (i // 6)))
                                     for i in range(20)))
    save_scene(scene, tmp_path / "s.json")
    save_goals(GoalSet((Goal("line", tuple(range(20))),)), tmp_path / "g.json")
    return str(tmp_path / "s.json"), str(tmp_path / "g.json")


def test_unsolvable_goal_exits_1_with_a_report(impossible, tmp_path, capsys):
    scene, goal = impossible
    code, out, _ = run(capsys, "plan", "--scene", scene, "--goal", goal, "--plan-file", str(tmp_path / "p.json"))
    assert code == 1
    assert out.startswith(("infeasible", "unsolved")) and "fit" in out
    assert json.loads((tmp_path / "p.json").read_text())["status"] in ("infeasible", "unsolved")


def test_bad_input_exits_2(tmp_path, capsys):
    p = str(tmp_path / "p.json")
    code, _, err = run(capsys, "plan", "--scene", str(tmp_path / "missing.json"), "--goal", DEMO_GOAL, "--plan-file", p)
    assert code == 2 and "does not exist" in err
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "line them up", "--plan-file", p)
    assert code == 2 and "not both" in err and "fix:" in err
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--plan-file", p)
    assert code == 2 and "nothing to plan" in err
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--max-iter", "0", "--plan-file", p)
    assert code == 2 and "--max-iter" in err
    save_goals(GoalSet((Goal("line", (0, 99)),)), tmp_path / "bad_goal.json")
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", str(tmp_path / "bad_goal.json"), "--plan-file", p)
    assert code == 2 and "99" in err
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--video", "x.mp4", "--plan-file", p)
    assert code == 2 and "--execute" in err
    assert not Path(p).exists()


def test_validate_reports_the_first_violation(tmp_path, capsys):
    code, _, _ = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--plan-file", str(tmp_path / "p.json"))
    assert code == 0
    doc = json.loads((tmp_path / "p.json").read_text())
    doc["actions"][1]["to"] = [0.95, 0.0, 0.0]  # off the table
    (tmp_path / "broken.json").write_text(json.dumps(doc))
    code, out, _ = run(capsys, "validate", DEMO_SCENE, DEMO_GOAL, str(tmp_path / "broken.json"))
    assert code == 1 and out.startswith("action 2:") and "workspace" in out
    code, out, _ = run(capsys, "validate", DEMO_SCENE, DEMO_GOAL, str(tmp_path / "broken.json"), "--json")
    assert code == 1 and json.loads(out)["action"] == 2
    doc["actions"] = doc["actions"][:1]  # sound, but the goals are not met
    (tmp_path / "short.json").write_text(json.dumps(doc))
    code, out, _ = run(capsys, "validate", DEMO_SCENE, DEMO_GOAL, str(tmp_path / "short.json"))
    assert code == 1 and out.startswith("final arrangement:")
    (tmp_path / "garbage.json").write_text("{not json")
    code, _, err = run(capsys, "validate", DEMO_SCENE, DEMO_GOAL, str(tmp_path / "garbage.json"))
    assert code == 2 and "not valid JSON" in err


def test_plan_from_an_instruction(tmp_path, capsys):
    out_dir = tmp_path / "o"
    code, out, err = run(capsys, "plan", "--scene", DEMO_SCENE, "put the red blocks in a line", "--out", str(out_dir))
    assert code == 0, err
    assert out.startswith("goals: line of objects [0, 1, 2]")
    goal = json.loads((out_dir / "goal.json").read_text())
    assert goal["goals"] == [{"pattern": "line", "objects": [0, 1, 2]}]


def test_plan_and_execute_fast(tmp_path, capsys):
    code, out, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--execute", "--mode", "fast",
                         "--json", "--plan-file", str(tmp_path / "p.json"))
    doc = json.loads(out)
    assert isinstance(doc["execution"]["success"], bool)
    assert code == (0 if doc["execution"]["success"] else 1)
