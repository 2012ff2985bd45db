"""Every bad scene file fails with a SceneError naming the file, object and field, with a fix."""

import copy
import json

import pytest

from lgmcts.errors import SceneError
from lgmcts.scene import load_scene, scene_from_dict

GOOD = {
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
    ],
}


def bad(mutate):
    raw = copy.deepcopy(GOOD)
    mutate(raw)
    return raw


def error_of(raw) -> SceneError:
    with pytest.raises(SceneError) as info:
        scene_from_dict(raw, source="scene.json")
    return info.value


def test_good_file_loads():
    assert len(scene_from_dict(GOOD).objects) == 3


CASES = {
    "wrong format": (lambda r: r.update(format="lgmcts.scene/9"), ["format", "lgmcts.scene/1"]),
    "unknown shape type": (lambda r: r["objects"][0]["shape"].update(type="sphere"),
                           ["object 0 (block)", "box", "cylinder", "prism"]),
    "box size wrong length": (lambda r: r["objects"][0]["shape"].update(size=[0.05, 0.05]),
                              ["object 0 (block)", "size"]),
    "negative size": (lambda r: r["objects"][0]["shape"].update(size=[0.05, -0.05, 0.05]),
                      ["object 0 (block)", "size"]),
    "negative radius": (lambda r: r["objects"][1]["shape"].update(radius=-0.01), ["object 1 (bowl)", "radius"]),
    "pose wrong length": (lambda r: r["objects"][2].update(pose=[0.5, 0.2]), ["object 2 (letter L)", "pose"]),
    "duplicate ids": (lambda r: r["objects"][2].update(id=0), ["id 0", "unique"]),
    "on names missing object": (lambda r: r["objects"][1].update(on=7), ["object 1 (bowl)", "'on'", "7"]),
    "on cycle": (lambda r: r["objects"][0].update(on=1), ["cycle", "'on'"]),
    "on itself": (lambda r: r["objects"][0].update(on=0), ["itself"]),
    "outside workspace": (lambda r: r["objects"][2].update(pose=[0.9, 0.0, 0.0]),
                          ["object 2 (letter L)", "workspace"]),
    "overlapping on table": (lambda r: r["objects"][2].update(pose=[0.46, 0.11, 0.0]),
                             ["object 0 (block)", "object 2 (letter L)", "overlap"]),
    "self-intersecting polygon": (
        lambda r: r["objects"][2]["shape"].update(polygon=[[0, 0], [0.02, 0.02], [0.02, 0], [0, 0.02]]),
        ["object 2 (letter L)", "polygon"]),
    "unknown field": (lambda r: r["objects"][0].update(colour="red"), ["object 0 (block)", "colour"]),
    "missing objects": (lambda r: r.pop("objects"), ["objects"]),
    "empty workspace": (lambda r: r.update(workspace={"x": [0.7, 0.3], "y": [-0.4, 0.4]}), ["workspace"]),
    "stacked centre not above support": (lambda r: r["objects"][1].update(pose=[0.6, 0.3, 0.0]),
                                          ["object 1 (bowl)", "support"]),
    "not an object": (lambda r: r.clear() or r.update(format="lgmcts.scene/1", workspace=[1, 2], objects=[]),
                      ["workspace"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_scene_names_the_problem(case):
    mutate, needles = CASES[case]
    err = error_of(bad(mutate))
    text = str(err)
    assert text.startswith("scene.json: "), text
    for needle in needles:
        assert needle.lower() in text.lower(), f"{needle!r} not in {text!r}"
    assert err.remedy, "every scene error carries a remedy"


def test_top_level_not_object():
    err = error_of([1, 2, 3])
    assert "JSON object" in str(err)


def test_missing_file(tmp_path):
    with pytest.raises(SceneError, match="does not exist"):
        load_scene(tmp_path / "nope.json")


def test_invalid_json(tmp_path):
    p = tmp_path / "broken.json"
    p.write_text('{"format": "lgmcts.scene/1", "objects": [')
    with pytest.raises(SceneError, match=r"broken.json: not valid JSON \(line 1"):
        load_scene(p)


def test_loading_never_half_succeeds(tmp_path):
    """A file with one bad object yields no scene at all (an exception, not a partial value)."""
    raw = bad(lambda r: r["objects"][2].update(pose=[0.9, 0.0, 0.0]))
    p = tmp_path / "s.json"
    p.write_text(json.dumps(raw))
    with pytest.raises(SceneError):
        load_scene(p)
