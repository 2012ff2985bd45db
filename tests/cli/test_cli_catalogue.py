"""Catalogue of bad inputs and unsafe outputs for every command (issue 10), through lgmcts.cli.main.

Every case: exit 2 with `error:` and `fix:` lines naming the problem, no traceback, and no file written
or replaced that the user did not ask for.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from clikit import assert_bad_input, run
from lgmcts.cli import main

ROOT = Path(__file__).resolve().parents[2]
DEMO_SCENE = ROOT / "examples/scenes/demo-unstack-relocate.json"
DEMO_GOAL = ROOT / "examples/goals/demo-unstack-relocate.json"
SCENE = json.loads(DEMO_SCENE.read_text())
GOAL = json.loads(DEMO_GOAL.read_text())




def write(path: Path, doc) -> Path:
    path.write_text(json.dumps(doc) if not isinstance(doc, str) else doc)
    return path


def tree(path: Path) -> dict[str, bytes]:
    return {str(p.relative_to(path)): p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def demo_plan(tmp_path_factory):
    d = tmp_path_factory.mktemp("plan")
    assert main(["plan", "--scene", str(DEMO_SCENE), "--goal", str(DEMO_GOAL), "--plan-file", str(d / "plan.json")]) == 0
    return json.loads((d / "plan.json").read_text())


@pytest.fixture()
def cwd(tmp_path, monkeypatch):
    """Run in an empty folder, so that files written to the current folder show."""
    d = tmp_path / "cwd"
    d.mkdir()
    monkeypatch.chdir(d)
    return d


# ---------------------------------------------------------------- output paths


def test_plan_file_naming_a_directory_is_refused_before_the_search(tmp_path, capsys):
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--plan-file", tmp_path)
    assert_bad_input(code, err, str(tmp_path), "directory")


def test_output_under_a_regular_file_is_refused(tmp_path, capsys):
    blocker = write(tmp_path / "file.txt", "x")
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--out", blocker / "out")
    assert_bad_input(code, err, str(blocker))
    code, _, err = run(capsys, "show", DEMO_SCENE, "--out", blocker / "x.png")
    assert_bad_input(code, err, str(blocker))
    code, _, err = run(capsys, "execute", "--scene", DEMO_SCENE, "--plan", DEMO_GOAL.parent / "nope.json",
                       "--mode", "fast", "--video", blocker / "v.mp4")
    assert code == 2


def test_video_into_a_missing_folder_or_bad_suffix_is_refused_before_execution(tmp_path, capsys, demo_plan):
    plan = write(tmp_path / "plan.json", demo_plan)
    blocker = write(tmp_path / "file.txt", "x")
    code, out, err = run(capsys, "execute", "--scene", DEMO_SCENE, "--plan", plan, "--mode", "fast",
                         "--video", blocker / "v.mp4")
    assert_bad_input(code, err, str(blocker / "v.mp4"))
    assert "executed" not in out
    code, _, err = run(capsys, "execute", "--scene", DEMO_SCENE, "--plan", plan, "--mode", "fast",
                       "--video", tmp_path / "v.avi")
    assert_bad_input(code, err, ".mp4")


def _as_nobody(argv: list[str], cwd: str) -> subprocess.CompletedProcess:
    """Run the CLI as an unprivileged user (root ignores permission bits)."""
    cmd = [sys.executable, "-m", "lgmcts.cli", *argv]
    if os.geteuid() == 0:
        setpriv = shutil.which("setpriv")
        if setpriv is None:
            pytest.skip("running as root without setpriv: cannot make a folder unwritable")
        cmd = [setpriv, "--reuid=65534", "--regid=65534", "--clear-groups", *cmd]
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "HOME": cwd, "MPLCONFIGDIR": cwd}
    return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env, timeout=120)


def test_read_only_output_folders_give_exit_2_naming_the_path():
    base = tempfile.mkdtemp(prefix="lgmcts-ro-")
    try:
        os.chmod(base, 0o777)
        ro = Path(base) / "ro"
        ro.mkdir()
        for src in (DEMO_SCENE, DEMO_GOAL):
            shutil.copy(src, base)
        os.chmod(ro, 0o555)
        scene, goal = f"{base}/{DEMO_SCENE.name}", f"{base}/goals.json"
        shutil.move(f"{base}/{DEMO_GOAL.name}", goal)
        cases = [
            ["plan", "--scene", scene, "--goal", goal, "--out", f"{ro}/out"],
            ["plan", "--scene", scene, "--goal", goal, "--plan-file", f"{ro}/p.json"],
            ["plan", "--scene", scene, "--goal", goal, "--out", str(ro)],
            ["show", scene, "--out", f"{ro}/s.png"],
            ["plan", "--scene", scene, "--goal", goal, "--plan-file", f"{base}/p.json",
             "--execute", "--mode", "fast", "--video", f"{ro}/v.mp4"],
            ["bench", "generate", "elgr-v1", "--limit", "1", "--out", f"{ro}/tasks"],
            ["bench", "run", "elgr-v1", "--limit", "1", "--method", "sequential", "--out", f"{ro}/run"],
        ]
        for argv in cases:
            r = _as_nobody(argv, base)
            assert r.returncode == 2, (argv, r.stderr)
            assert "Traceback" not in r.stderr and "error:" in r.stderr and "fix:" in r.stderr, r.stderr
            assert str(ro) in r.stderr, r.stderr
        assert sorted(os.listdir(ro)) == []
        assert not os.path.exists(f"{base}/p.json")  # nothing written when one output cannot be
    finally:
        os.chmod(Path(base) / "ro", 0o755)
        shutil.rmtree(base)


def test_bench_report_outputs_that_cannot_be_written(tmp_path, capsys):
    code, _, _ = run(capsys, "bench", "run", "structformer-v1", "--limit", "1", "--method", "sequential",
                     "--workers", "1", "--no-progress", "--out", tmp_path / "r")
    assert code in (0, 1)
    blocker = write(tmp_path / "file.txt", "x")
    code, _, err = run(capsys, "bench", "report", tmp_path / "r", "--markdown", blocker / "r.md", "--no-plots")
    assert_bad_input(code, err, str(blocker))
    code, _, err = run(capsys, "bench", "report", tmp_path / "r", "--out", blocker / "rep", "--no-plots")
    assert_bad_input(code, err, str(blocker))
    code, _, err = run(capsys, "bench", "report", tmp_path / "r", "--markdown", tmp_path / "r", "--no-plots")
    assert_bad_input(code, err, "directory")


# ---------------------------------------------------------------- numbers


def test_non_finite_numbers_in_a_plan(tmp_path, capsys, demo_plan):
    for bad in (float("nan"), float("inf"), 1e308):
        doc = copy.deepcopy(demo_plan)
        doc["actions"][0]["to"][0] = bad
        plan = tmp_path / "plan.json"
        plan.write_text(json.dumps(doc))  # json writes NaN and Infinity
        code, _, err = run(capsys, "validate", DEMO_SCENE, DEMO_GOAL, plan)
        assert_bad_input(code, err, "plan", "to")
        code, out, err = run(capsys, "execute", "--scene", DEMO_SCENE, "--plan", plan, "--mode", "fast")
        assert_bad_input(code, err, "to")


@pytest.mark.parametrize("ws", [[0.3, 1e308], [float("-inf"), 0.7], [float("nan"), 0.7], [0.3, 1000.3]])
def test_absurd_workspaces(tmp_path, capsys, ws):
    doc = copy.deepcopy(SCENE)
    doc["workspace"]["x"] = ws
    scene = write(tmp_path / "s.json", doc)
    code, _, err = run(capsys, "show", scene, "--out", tmp_path / "s.png")
    assert_bad_input(code, err, "workspace")
    assert not (tmp_path / "s.png").exists()


def test_negative_and_huge_seeds_and_budgets_are_refused(tmp_path, capsys, demo_plan):
    plan = write(tmp_path / "plan.json", demo_plan)
    base = ["plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--plan-file", tmp_path / "p.json"]
    for flag, value in (("--seed", "-1"), ("--seed", str(2**70)), ("--max-iter", "0"), ("--max-iter", "-5"),
                        ("--samples", "0"), ("--time-limit", "nan"), ("--time-limit", "-1"),
                        ("--time-limit", "inf")):
        code, _, err = run(capsys, *base, flag, value)
        assert_bad_input(code, err, flag)
    assert not (tmp_path / "p.json").exists()
    for flag, value in (("--seed", "-1"), ("--place-noise", "nan"), ("--place-noise", "-0.01"),
                        ("--place-noise", "5")):
        code, _, err = run(capsys, "execute", "--scene", DEMO_SCENE, "--plan", plan, flag, value)
        assert_bad_input(code, err, flag)
    for flag, value in (("--seed", "-1"), ("--index", "-1"), ("--placed", "-2")):
        code, _, err = run(capsys, "show-prior", DEMO_SCENE, "--goal", DEMO_GOAL, "--out", tmp_path / "p.png",
                           flag, value)
        assert_bad_input(code, err, flag)


# ---------------------------------------------------------------- execute checks the plan against the scene


def test_execute_refuses_a_plan_made_for_another_scene(tmp_path, capsys, demo_plan):
    doc = copy.deepcopy(SCENE)
    doc["objects"][6]["pose"] = [0.43, 0.30, 0.0]  # blue block 6 moved: the plan's `from` no longer matches
    scene = write(tmp_path / "other.json", doc)
    plan_doc = copy.deepcopy(demo_plan)
    plan_doc["actions"][0]["from"] = [0.1, 0.1, 0.0]
    plan = write(tmp_path / "plan.json", plan_doc)
    code, out, err = run(capsys, "execute", "--scene", DEMO_SCENE, "--plan", plan, "--mode", "fast")
    assert_bad_input(code, err, "action 1", "from")
    assert "executed" not in out


# ---------------------------------------------------------------- size limits


def _scene_with(tmp_path, mutate):
    doc = copy.deepcopy(SCENE)
    mutate(doc)
    return write(tmp_path / "s.json", doc)


def test_size_limits_are_refused_at_load_and_documented(tmp_path, capsys):
    import math

    from lgmcts.scene import limits

    readme = (ROOT / "README.md").read_text()
    n = limits.MAX_POLYGON_VERTICES + 1
    big_polygon = [[0.02 * math.cos(2 * math.pi * k / n), 0.02 * math.sin(2 * math.pi * k / n)] for k in range(n)]
    cases = {
        "vertices": lambda d: d["objects"][9]["shape"].__setitem__("polygon", big_polygon),
        "name": lambda d: d["objects"][0].__setitem__("name", "x" * (limits.MAX_NAME_CHARS + 1)),
        "workspace": lambda d: d["workspace"].__setitem__("y", [-limits.MAX_WORKSPACE_SIDE_M, 0.4]),
        "objects": lambda d: d.__setitem__("objects", [
            {"id": k, "name": "block", "color": "red", "shape": {"type": "box", "size": [0.01, 0.01, 0.01]},
             "pose": [0.3 + 0.001 * k, 0.0, 0.0]} for k in range(limits.MAX_OBJECTS + 1)]),
        "size": lambda d: d["objects"][0]["shape"].__setitem__("size", [1e-12, 0.045, 0.045]),
        "radius": lambda d: d["objects"][4]["shape"].__setitem__("radius", limits.MIN_SIZE_M / 2),
        "height": lambda d: d["objects"][9]["shape"].__setitem__("height", 1e-9),
    }
    for word, mutate in cases.items():
        code, _, err = run(capsys, "show", _scene_with(tmp_path, mutate), "--out", tmp_path / "x.png")
        assert_bad_input(code, err, word)
    for value in (limits.MAX_POLYGON_VERTICES, limits.MAX_NAME_CHARS, limits.MAX_OBJECTS, limits.MIN_SIZE_M,
                  limits.MAX_WORKSPACE_SIDE_M):
        assert f"{value:g}" in readme, value


def test_clockwise_polygons_are_accepted_and_normalised(tmp_path, capsys):
    from lgmcts.scene import load_scene

    doc = copy.deepcopy(SCENE)
    doc["objects"][9]["shape"]["polygon"] = list(reversed(doc["objects"][9]["shape"]["polygon"]))
    scene = load_scene(write(tmp_path / "cw.json", doc))
    ccw = load_scene(DEMO_SCENE)
    poly = scene.objects[9].shape.polygon
    area2 = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]))
    assert area2 > 0
    assert scene.objects[9].shape.footprint_area() if hasattr(scene.objects[9].shape, "footprint_area") else True
    assert sorted(map(tuple, poly)) == sorted(map(tuple, ccw.objects[9].shape.polygon))
    assert "clockwise" in (ROOT / "README.md").read_text()


# ---------------------------------------------------------------- ids


def test_string_ids_have_one_rule_in_every_file(tmp_path, capsys, demo_plan):
    scene_doc = copy.deepcopy(SCENE)
    scene_doc["objects"][0]["id"] = "0"
    goal_doc = copy.deepcopy(GOAL)
    goal_doc["goals"][0]["objects"][0] = "0"
    plan_doc = copy.deepcopy(demo_plan)
    plan_doc["actions"][0]["object"] = str(plan_doc["actions"][0]["object"])
    scene_bad, goal_bad, plan_bad = (write(tmp_path / f"{k}.json", d) for k, d in
                                     (("s", scene_doc), ("g", goal_doc), ("p", plan_doc)))
    for argv in (["validate", scene_bad, DEMO_GOAL, write(tmp_path / "ok.json", demo_plan)],
                 ["validate", DEMO_SCENE, goal_bad, tmp_path / "ok.json"],
                 ["validate", DEMO_SCENE, DEMO_GOAL, plan_bad]):
        code, _, err = run(capsys, *argv)
        assert_bad_input(code, err, "integer")
    bool_doc = copy.deepcopy(SCENE)
    bool_doc["objects"][1]["id"] = True
    code, _, err = run(capsys, "show", write(tmp_path / "b.json", bool_doc), "--out", tmp_path / "b.png")
    assert_bad_input(code, err, "integer")


# ---------------------------------------------------------------- plan writes only where asked


def test_plan_writes_nothing_unless_asked(cwd, capsys):
    code, out, _ = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL)
    assert code == 0 and out.startswith("solved")
    code, out, _ = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--json")
    assert code == 0 and json.loads(out)["format"] == "lgmcts.plan/1"
    assert os.listdir(cwd) == []


def test_plan_never_writes_over_its_inputs(tmp_path, capsys):
    scene = Path(shutil.copy(DEMO_SCENE, tmp_path / "scene.json"))
    goal = Path(shutil.copy(DEMO_GOAL, tmp_path / "goal.json"))
    before = tree(tmp_path)
    for argv in (["--plan-file", scene], ["--plan-file", goal, "--force"], ["--plan-file", scene, "--force"]):
        code, _, err = run(capsys, "plan", "--scene", scene, "--goal", goal, *argv)
        assert_bad_input(code, err, "input", str(argv[1]))
    assert tree(tmp_path) == before
    # a benchmark task folder: planning into it must not replace its goal.json (the ground truth)
    code, out, err = run(capsys, "plan", "--scene", scene, "--goal", goal, "--out", tmp_path, "--force")
    assert (tmp_path / "goal.json").read_bytes() == before["goal.json"]
    assert (tmp_path / "scene.json").read_bytes() == before["scene.json"]


def test_plan_refuses_existing_outputs_without_force_and_says_what_it_wrote(tmp_path, capsys):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / "goal.json").write_text("precious")
    instruction = "put the red blocks in a line"
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, instruction, "--out", out_dir)
    assert_bad_input(code, err, "goal.json", "--force")
    assert (out_dir / "goal.json").read_text() == "precious"
    assert sorted(os.listdir(out_dir)) == ["goal.json"]
    code, out, err = run(capsys, "plan", "--scene", DEMO_SCENE, instruction, "--out", out_dir, "--force")
    assert code == 0, err
    assert json.loads((out_dir / "goal.json").read_text())["format"] == "lgmcts.goal/1"
    for name in os.listdir(out_dir):
        assert name in out + err, name  # every file written is named
    pf = write(tmp_path / "p.json", "old")
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--plan-file", pf, "--json")
    assert_bad_input(code, err, str(pf), "--force")
    code, out, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--plan-file", pf, "--json",
                         "--force")
    assert code == 0 and json.loads(out) == json.loads(pf.read_text())
    assert str(pf) in err  # with --json, stdout is the JSON document only


def test_two_outputs_of_one_command_never_share_a_path(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = run(capsys, "plan", "--scene", DEMO_SCENE, "--goal", DEMO_GOAL, "--out", out,
                       "--plan-file", out / "start.png")
    assert_bad_input(code, err, "two outputs", "start.png")
    assert not out.exists()


def test_show_and_show_prior_refuse_to_overwrite_without_force(tmp_path, capsys):
    pic = write(tmp_path / "s.png", "old")
    code, _, err = run(capsys, "show", DEMO_SCENE, "--out", pic)
    assert_bad_input(code, err, str(pic), "--force")
    code, _, err = run(capsys, "show", DEMO_SCENE, "--out", DEMO_SCENE, "--force")
    assert_bad_input(code, err, "input")
    code, out, err = run(capsys, "show", DEMO_SCENE, "--out", pic, "--force")
    assert code == 0 and pic.read_bytes()[:4] == b"\x89PNG"


# ---------------------------------------------------------------- MuJoCo log


def test_mujoco_messages_go_to_logging_not_to_a_file_in_the_cwd(cwd, caplog, capfd):
    import logging

    import mujoco
    import numpy as np

    import lgmcts.physics  # noqa: F401  (routes MuJoCo's warnings to logging)

    m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><body><freejoint/><geom size='.1'/></body>"
                                       "</worldbody></mujoco>")
    d = mujoco.MjData(m)
    d.qpos[:] = np.nan  # MuJoCo warns: "Nan, Inf or huge value in QPOS"
    with caplog.at_level(logging.WARNING, logger="lgmcts.physics"):
        mujoco.mj_step(m, d)
    assert d.warning[mujoco.mjtWarning.mjWARN_BADQPOS].number == 1  # the warning did happen
    assert not (cwd / "MUJOCO_LOG.TXT").exists()
    assert any("QPOS" in r.getMessage() for r in caplog.records)
    assert "QPOS" not in capfd.readouterr().out


# ---------------------------------------------------------------- usability


def test_debug_is_accepted_after_the_subcommand(tmp_path, capsys):
    from lgmcts.errors import SceneError

    bad = write(tmp_path / "bad.json", "{")
    code, _, err = run(capsys, "show", bad)
    assert_bad_input(code, err, "not valid JSON")
    for argv in (["--debug", "show", bad], ["show", bad, "--debug"]):  # --debug: the traceback (a raise here)
        with pytest.raises(SceneError):
            main([str(a) for a in argv])


def test_schema_covers_every_format_written(capsys):
    for fmt in ("scene", "goal", "plan", "execution", "record", "task", "run"):
        code, out, err = run(capsys, "schema", fmt)
        assert code == 0, (fmt, err)
        doc = json.loads(out)
        body = doc["items"] if doc["type"] == "array" else doc
        assert body["type"] == "object" and body["properties"], fmt
    # the schemas describe what the writers write: a plan and a bench record validate
    import jsonschema

    from lgmcts.bench.results import make_record

    plan = json.loads(_plan_json())
    jsonschema.validate(plan, json.loads(_schema(capsys, "plan")))
    jsonschema.validate(make_record(task="t", suite="s", method="m"), json.loads(_schema(capsys, "record")))


def _schema(capsys, kind: str) -> str:
    assert main(["schema", kind]) == 0
    return capsys.readouterr().out


def _plan_json() -> str:
    from lgmcts.planner import plan, plan_to_dict
    from lgmcts.goals import load_goals
    from lgmcts.scene import load_scene

    result = plan(load_scene(DEMO_SCENE), load_goals(DEMO_GOAL), seed=0)
    return json.dumps(plan_to_dict(result.plan))


def test_show_prior_names_both_pictures_and_the_demo_prior_is_not_empty(tmp_path, capsys):
    """The Makefile's show-prior call (on the demo's goals) pictures a non-empty f_prior x f_free."""
    import re
    import shlex

    make = (ROOT / "Makefile").read_text().replace("\\\n", " ")
    line = next(ln for ln in make.splitlines() if "lgmcts show-prior" in ln)
    argv = shlex.split(line.split("lgmcts", 1)[1])
    flags = {k: argv[argv.index(k) + 1] for k in ("--index", "--placed") if k in argv}
    assert re.search(r"--goal \S*goal\.json", line)
    out_png = tmp_path / "prior.png"
    code, out, err = run(capsys, "show-prior", DEMO_SCENE, "--goal", DEMO_GOAL, *sum(map(list, flags.items()), []),
                         "--out", out_png)
    assert code == 0, err
    assert str(out_png) in out and str(tmp_path / "prior-sequence.png") in out
    assert "empty" not in (out + err).lower()
    assert out_png.stat().st_size > 0 and (tmp_path / "prior-sequence.png").stat().st_size > 0
    # the pictured f_prior x f_free itself, computed as show-prior does (seed 0)
    import numpy as np

    from lgmcts.goals import load_goals
    from lgmcts.scene import load_scene
    from lgmcts.viz.prior_plot import prior_panels, sample_members

    scene, goals = load_scene(DEMO_SCENE), load_goals(DEMO_GOAL)
    index = int(flags.get("--index", 0))
    n = len(goals.goals[index].objects)
    k = int(flags.get("--placed", min(2, n - 1)))
    after, placed = sample_members(scene, goals, index, k, rng=np.random.default_rng(0))
    assert prior_panels(after, goals, index, goals.goals[index].objects[k], placed=placed).product.any()


def test_readme_documents_every_flag():
    """Every --flag of every command appears on a README line that names the command."""
    import argparse

    from lgmcts import cli

    lines = (ROOT / "README.md").read_text().splitlines()
    missing = []

    def walk(p: argparse.ArgumentParser, path: str):
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    walk(sub, f"{path} {name}")
            for opt in action.option_strings:
                if not opt.startswith("--") or opt in ("--help", "--debug"):
                    continue
                if not any(f"`{path} " in line and opt in line for line in lines):
                    missing.append(f"{path} {opt}")

    walk(cli.build_parser(), "lgmcts")
    assert not missing, missing
    assert any("--debug" in line for line in lines)
