"""Fitted footprints that overlap by a sliver are pushed apart; a real overlap is left and reported."""

import importlib

from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.geometry import find_overlaps

perceive_mod = importlib.import_module("lgmcts.perception.perceive")


def test_slivers_are_pushed_apart_and_big_overlaps_left_alone():
    b = Box((0.04, 0.04, 0.018))
    scene = Scene(Workspace(), (SceneObject(0, "square", "red", b, Pose2D(0.4, 0.0)),
                                SceneObject(1, "square", "blue", b, Pose2D(0.4395, 0.0)),  # 0.5 mm into 0
                                SceneObject(2, "square", "green", b, Pose2D(0.6, 0.0)),
                                SceneObject(3, "square", "white", b, Pose2D(0.62, 0.0))))  # half over 2
    warnings = []
    out = perceive_mod._separate(scene, warnings)
    assert [(a, b) for a, b, _ in find_overlaps(out)] == [(2, 3)]
    assert out.pose(2) == scene.pose(2) and out.pose(3) == scene.pose(3)
    moved = out.pose(1).x - out.pose(0).x - 0.0395
    assert 0.0 < moved <= 0.0015 and abs(out.pose(0).y) < 1e-12  # apart along the line between the centres
    assert len(warnings) == 1 and warnings[0].startswith("objects 0 and 1 overlapped")
