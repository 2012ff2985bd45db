"""Scoring of a perceived scene against the truth: a box's yaw error compares footprints."""

import math

import pytest

from lgmcts.perception.catalogue import score_scene
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box

WS = Workspace((0.3, 0.7), (-0.3, 0.3))


def _one(size, yaw):
    return Scene(WS, (SceneObject(0, "box", "brown", Box(size), Pose2D(0.5, 0.0, yaw)),))


@pytest.mark.parametrize("turn_deg, want_deg", [(0.0, 0.0), (3.0, 3.0), (30.0, 30.0), (-20.0, 20.0)])
def test_box_yaw_error_is_that_of_its_footprint_whichever_side_is_x(turn_deg, want_deg):
    # a 94 x 102 mm box at yaw t is the footprint of a 102 x 94 mm one at t + 90 degrees
    truth = _one((0.094, 0.102, 0.048), -0.81)
    seen = _one((0.102, 0.094, 0.048), -0.81 + math.pi / 2 + math.radians(turn_deg))
    (o,) = score_scene(truth, seen).objects
    assert math.degrees(o.yaw_err_rad) == pytest.approx(want_deg, abs=1e-6)
    assert o.size_err_m == pytest.approx(0.0, abs=1e-9)


def test_box_turned_by_ninety_degrees_is_ninety_off():
    truth = _one((0.094, 0.102, 0.048), 0.2)
    seen = _one((0.094, 0.102, 0.048), 0.2 + math.pi / 2)
    (o,) = score_scene(truth, seen).objects
    assert math.degrees(o.yaw_err_rad) == pytest.approx(90.0, abs=1e-6)
