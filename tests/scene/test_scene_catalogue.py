"""Invariants of every canonical scene: JSON round trip, inside the table, no overlaps."""

import json

import pytest

from scene_catalogue import CATALOGUE
from lgmcts.scene import (
    find_overlaps,
    load_scene,
    objects_outside,
    save_scene,
    scene_from_dict,
    scene_to_dict,
    support_chain,
)


@pytest.fixture(params=sorted(CATALOGUE))
def scene(request):
    return CATALOGUE[request.param]()


def test_json_round_trip(scene, tmp_path):
    again = scene_from_dict(json.loads(json.dumps(scene_to_dict(scene))))
    assert again == scene
    path = tmp_path / "s.json"
    save_scene(scene, path)
    assert load_scene(path) == scene


def test_footprints_inside_table(scene):
    assert objects_outside(scene) == []


def test_no_overlaps_except_stacks(scene):
    assert find_overlaps(scene) == []


def test_footprints_are_valid_and_positive(scene):
    for o in scene.objects:
        assert o.footprint.is_valid
        assert o.footprint.area > 0
        assert o.radius > 0


def test_with_pose_returns_new_scene(scene):
    if not scene.objects:
        return
    first = scene.objects[0]
    moved = scene.with_pose(first.id, first.pose.with_xy(first.pose.x + 0.01, first.pose.y))
    assert moved.obj(first.id).pose.x == pytest.approx(first.pose.x + 0.01)
    assert scene.obj(first.id).pose == first.pose  # the original is unchanged


def test_stack_relations():
    from scene_catalogue import stacked

    s = stacked()
    assert s.children(0) == (1,)
    assert s.above(0) == (1, 2)
    assert not s.is_clear(0) and not s.is_clear(1) and s.is_clear(2)
    assert support_chain(s, 2) == (1, 0)
    assert s.base_z(2) == pytest.approx(0.04 + 0.02)


def test_overlap_detected_when_moved_onto_another():
    from scene_catalogue import crowded

    s = crowded()
    clash = s.with_pose(1, s.pose(0))
    assert (0, 1) in [(a, b) for a, b, _ in find_overlaps(clash)]


def test_touching_is_not_overlap():
    from scene_catalogue import WS, _block
    from lgmcts.scene import Scene

    s = Scene(WS, (_block(0, 0.5, 0.0), _block(1, 0.54, 0.0)))  # 4 cm blocks, edges touch
    assert find_overlaps(s) == []
    s2 = Scene(WS, (_block(0, 0.5, 0.0), _block(1, 0.539, 0.0)))
    assert len(find_overlaps(s2)) == 1
