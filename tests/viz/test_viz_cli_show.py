"""``lgmcts show`` and ``lgmcts show-prior`` through lgmcts.cli.main."""

from __future__ import annotations

import json

import pytest

from lgmcts.cli import main

SCENE = {
    "format": "lgmcts.scene/1",
    "workspace": {"x": [0.3, 0.7], "y": [-0.4, 0.4]},
    "objects": [
        {"id": 0, "name": "block", "color": "red", "shape": {"type": "box", "size": [0.05, 0.05, 0.05]},
         "pose": [0.45, 0.10, 0.0]},
        {"id": 1, "name": "bowl", "color": "blue", "shape": {"type": "cylinder", "radius": 0.04, "height": 0.03},
         "pose": [0.45, 0.10, 0.0], "on": 0},
        {"id": 2, "name": "letter L", "color": "green",
         "shape": {"type": "prism", "polygon": [[-0.02, -0.02], [0.02, -0.02], [0.02, -0.01], [-0.01, -0.01],
                                                [-0.01, 0.02], [-0.02, 0.02]], "height": 0.02},
         "pose": [0.5, -0.2, 0.6]},
        {"id": 3, "name": "cup", "color": "yellow", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.08},
         "pose": [0.6, 0.25, 0.0]},
        {"id": 4, "name": "cube", "color": "purple", "shape": {"type": "box", "size": [0.04, 0.04, 0.04]},
         "pose": [0.35, -0.3, 0.3]},
    ],
}
GOALS = {"format": "lgmcts.goal/1", "goals": [
    {"pattern": "line", "objects": [2, 3, 4]},
    {"pattern": "spatial", "relation": ["left"], "objects": [3], "anchor": 2},
]}


@pytest.fixture
def files(tmp_path):
    scene = tmp_path / "table.json"
    scene.write_text(json.dumps(SCENE))
    goals = tmp_path / "goals.json"
    goals.write_text(json.dumps(GOALS))
    return scene, goals


def test_show_default_name_in_cwd(files, tmp_path, monkeypatch, capsys):
    scene, _ = files
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    assert main(["show", str(scene)]) == 0
    assert (work / "table.png").stat().st_size > 5000
    assert "wrote table.png" in capsys.readouterr().out


def test_show_with_goals_and_out(files, tmp_path, capsys):
    scene, goals = files
    out = tmp_path / "pics" / "s.png"
    assert main(["show", str(scene), "--goal", str(goals), "--out", str(out)]) == 0
    assert out.stat().st_size > 5000
    assert str(out) in capsys.readouterr().out


def test_show_bad_scene_is_exit_2_with_a_fix(tmp_path, capsys):
    bad = dict(SCENE, objects=[dict(SCENE["objects"][0], shape={"type": "sphere", "radius": 0.02})])
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    assert main(["show", str(path), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "error:" in err and "bad.json" in err and "sphere" in err and "fix:" in err
    assert not (tmp_path / "x.png").exists()


def test_show_missing_and_broken_files(tmp_path, capsys):
    assert main(["show", str(tmp_path / "nope.json")]) == 2
    assert "does not exist" in capsys.readouterr().err
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    assert main(["show", str(broken)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_show_bad_goal_is_exit_2(files, tmp_path, capsys):
    scene, _ = files
    g = tmp_path / "g.json"
    g.write_text(json.dumps({"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [2, 3, 99]}]}))
    assert main(["show", str(scene), "--goal", str(g), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "error:" in err and "99" in err and "fix:" in err


def test_show_unknown_output_type(files, tmp_path, capsys):
    scene, _ = files
    assert main(["show", str(scene), "--out", str(tmp_path / "x.txt")]) == 2
    assert ".png" in capsys.readouterr().err


def test_show_prior_writes_both_pictures(files, tmp_path, capsys):
    scene, goals = files
    out = tmp_path / "prior.png"
    assert main(["show-prior", str(scene), "--goal", str(goals), "--seed", "3", "--out", str(out)]) == 0
    assert out.stat().st_size > 5000
    assert (tmp_path / "prior-sequence.png").stat().st_size > 5000
    text = capsys.readouterr().out
    assert "object 4 after 2 placed" in text and "prior-sequence.png" in text


def test_show_prior_spatial_goal(files, tmp_path):
    scene, goals = files
    out = tmp_path / "sp.png"
    assert main(["show-prior", str(scene), "--goal", str(goals), "--index", "1", "--out", str(out)]) == 0
    assert out.exists() and (tmp_path / "sp-sequence.png").exists()


@pytest.mark.parametrize("argv, needle", [
    (["--index", "5"], "--index 5 is out of range"),
    (["--placed", "3"], "--placed 3"),
])
def test_show_prior_bad_arguments(files, tmp_path, capsys, argv, needle):
    scene, goals = files
    assert main(["show-prior", str(scene), "--goal", str(goals), "--out", str(tmp_path / "p.png"), *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and "fix:" in err


def test_show_prior_bad_scene(tmp_path, files, capsys):
    _, goals = files
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(dict(SCENE, format="lgmcts.scene/9")))
    assert main(["show-prior", str(path), "--goal", str(goals)]) == 2
    assert "format" in capsys.readouterr().err
