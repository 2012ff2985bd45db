"""The render / perceive commands, and bad input (exit 2 with what was wrong)."""

import json

import numpy as np
import pytest

from lgmcts.cli import main
from lgmcts.scene.io import load_scene

SCENE = {"format": "lgmcts.scene/1", "workspace": {"x": [0.3, 0.7], "y": [-0.4, 0.4]},
         "objects": [
             {"id": 0, "name": "block", "color": "red", "shape": {"type": "box", "size": [0.05, 0.04, 0.04]},
              "pose": [0.5, 0.0, 0.3]},
             {"id": 1, "name": "plate", "color": "white", "shape": {"type": "cylinder", "radius": 0.09,
                                                                    "height": 0.018}, "pose": [0.55, 0.2, 0.0]},
             {"id": 2, "name": "bowl", "color": "blue", "shape": {"type": "cylinder", "radius": 0.06,
                                                                  "height": 0.05}, "pose": [0.55, 0.2, 0.0], "on": 1}]}


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    d = tmp_path_factory.mktemp("render")
    (d / "scene.json").write_text(json.dumps(SCENE))
    assert main(["render", str(d / "scene.json"), "--noise", "realistic", "--seed", "2", "--out", str(d / "r")]) == 0
    return d


def _args(d, *extra):
    r = d / "r"
    return ["perceive", "--rgb", str(r / "rgb.png"), "--depth", str(r / "depth.npy"), "--camera",
            str(r / "camera.json"), *extra]


def test_render_writes_the_four_files(rendered):
    import cv2

    r = rendered / "r"
    seg = cv2.imread(str(r / "segmentation.png"), cv2.IMREAD_UNCHANGED)
    assert seg.dtype == np.uint16 and set(np.unique(seg).tolist()) == {0, 1, 2, 3}
    depth = np.load(r / "depth.npy")
    assert depth.dtype == np.float32 and depth.shape == seg.shape
    assert json.loads((r / "camera.json").read_text())["format"] == "lgmcts.camera/1"


def test_perceive_writes_a_scene_and_debug_pictures(rendered, capsys):
    out = rendered / "perceived.json"
    dbg = rendered / "debug"
    assert main(_args(rendered, "--out", str(out), "--debug-dir", str(dbg))) == 0
    scene = load_scene(out)
    assert sorted((o.color, o.name) for o in scene.objects) == [("blue", "bowl"), ("red", "block"), ("white", "plate")]
    bowl = next(o for o in scene.objects if o.name == "bowl")
    assert scene.obj(bowl.on).name == "plate"
    assert abs(bowl.height - 0.05) < 0.003
    for name in ("overlay.png", "topview.png", "scene.png", "perception.json"):
        assert (dbg / name).stat().st_size > 0
    assert "perceived 3 object(s)" in capsys.readouterr().out


def test_labels_name_the_masked_objects(rendered, tmp_path, capsys):
    labels = tmp_path / "labels.json"
    labels.write_text(json.dumps({"1": "brick", "2": "dish", "3": "basin"}))
    assert main(_args(rendered, "--masks", str(rendered / "r" / "segmentation.png"), "--labels", str(labels),
                      "--json")) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {o["id"]: o["name"] for o in doc["objects"]} == {0: "brick", 1: "dish", 2: "basin"}


def _fails(capsys, argv, *words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "  fix: " in err
    for w in words:
        assert w in err, err
    return err


def test_mismatched_image_sizes(rendered, tmp_path, capsys):
    import cv2

    small = tmp_path / "small.png"
    cv2.imwrite(str(small), np.zeros((240, 320, 3), np.uint8))
    argv = _args(rendered)
    argv[argv.index("--rgb") + 1] = str(small)
    _fails(capsys, argv, "320x240", "640x480")
    d = tmp_path / "d.npy"
    np.save(d, np.zeros((10, 10), np.float32))
    argv = _args(rendered)
    argv[argv.index("--depth") + 1] = str(d)
    _fails(capsys, argv, "depth image has shape (10, 10)")


def test_no_table_in_view(rendered, tmp_path, capsys):
    d = tmp_path / "far.npy"
    np.save(d, np.full((480, 640), 3.0, np.float32))  # a wall 3 m away
    argv = _args(rendered)
    argv[argv.index("--depth") + 1] = str(d)
    _fails(capsys, argv, "no table in view")


def test_camera_not_seeing_the_workspace(rendered, capsys):
    _fails(capsys, _args(rendered, "--workspace", "0.3", "1.5", "-0.4", "0.4"), "does not see the whole workspace")


def test_depth_in_millimetres_is_refused(rendered, tmp_path, capsys):
    d = tmp_path / "mm.npy"
    np.save(d, np.load(rendered / "r" / "depth.npy") * 1000)
    argv = _args(rendered)
    argv[argv.index("--depth") + 1] = str(d)
    _fails(capsys, argv, "metres")


def test_unfittable_segment_is_reported_and_left_out(rendered, tmp_path, capsys):
    import cv2

    seg = cv2.imread(str(rendered / "r" / "segmentation.png"), cv2.IMREAD_UNCHANGED).astype(np.uint16)
    rng = np.random.default_rng(0)
    junk = (seg == 1) & (rng.random(seg.shape) < 0.04)  # a sparse speckle of the block's pixels
    seg[seg == 1] = 0
    seg[junk] = 9
    masks = tmp_path / "masks.png"
    cv2.imwrite(str(masks), seg)
    assert main(_args(rendered, "--masks", str(masks), "--json")) == 0
    cap = capsys.readouterr()
    assert "warning: mask 9" in cap.err
    doc = json.loads(cap.out)
    assert sorted(o["name"] for o in doc["objects"]) == ["bowl", "plate"]


def test_schema_camera(capsys):
    assert main(["schema", "camera"]) == 0
    assert json.loads(capsys.readouterr().out)["title"] == "lgmcts.camera/1"


def test_run_closes_the_loop_on_the_perceived_end(tmp_path, capsys):
    demo = "examples/scenes/demo-unstack-relocate.json"
    assert main(["render", demo, "--noise", "realistic", "--seed", "1", "--out", str(tmp_path / "cam")]) == 0
    cam = tmp_path / "cam"
    capsys.readouterr()
    rc = main(["run", "--rgb", str(cam / "rgb.png"), "--depth", str(cam / "depth.npy"), "--camera",
               str(cam / "camera.json"), "put the red blocks in a line", "--execute", "--mode", "fast",
               "--out", str(tmp_path / "loop"), "--json"])
    report = json.loads(capsys.readouterr().out)
    assert rc == 0, report
    assert report["plan"] == "solved" and report["execution"]["success"]
    assert report["perceived_end"] == {"ok": True, "failures": []}
    end = load_scene(tmp_path / "loop" / "end.scene.json")
    assert sum(o.color == "red" and o.name == "block" for o in end.objects) == 3
    assert (tmp_path / "loop" / "end" / "rgb.png").exists()
