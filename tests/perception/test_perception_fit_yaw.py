"""Yaw and size of stacked and regular outlines (issue 14's footprint targets: yaw within 5
degrees modulo the shape's symmetry, sizes within 5 mm, for every object).

Two rules, each checked on the development scenes (catalogue seeds 1, 2 and 6; seed 0 is the
test split) where it made the difference, rendered with realistic noise and perceived without
masks, and on synthetic regions:

* the readings of a lower surface in the wall cells of an object standing on it, within
  ``LOWER_SURFACE_TOL_M`` of its top, are not the object's, also for an 18 mm kitting step
  (``LOWER_SURFACE_MIN_STEP_M``): a square on a square took them and came out 5 mm too wide, a
  hexagon on a pentagon turned towards them;
* a regular outline (triangle, pentagon, hexagon) takes its yaw from the phase of its corners
  on the observed boundary (``fit.harmonic_pose``), not from the IoU alone, which the side the
  camera sees the walls of pulls round (the mean of the phases of the whole region's boundary
  and of the top face's alone, ``perceive.FACE_FIT_TOL_M``); a pentagon and a hexagon close in IoU are told apart
  by how much of each one's corners the boundary holds (``fit.regular_choice``).
"""

import math

import numpy as np
import pytest
import shapely

from lgmcts.perception.catalogue import catalogue_scene, score_scene
from lgmcts.perception.fit import HARMONIC_MIN_AMP_M, harmonic_pose, observed_raster
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene.catalogue import kitting_shape
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import footprint_at

# (catalogue seed, scene): the dev scenes these rules were found on
DEV_SCENES = ((2, 11), (2, 35), (1, 3), (6, 7), (2, 22), (2, 31), (1, 36), (5, 24))


@pytest.fixture(scope="module")
def dev():
    out = {}
    for seed, i in DEV_SCENES:
        scene = catalogue_scene(i, seed=seed)
        res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1000 * seed + i))
        out[seed, i] = {o.true_id: o for o in score_scene(scene, res.scene).objects}, scene
    return out


def _obj(dev, seed, i, obj_id):
    scores, scene = dev[seed, i]
    return scores[obj_id], scene.obj(obj_id)


@pytest.mark.parametrize("seed, i, obj_id", [(2, 11, 2), (2, 35, 4)])
def test_a_kitting_part_on_another_keeps_its_yaw(dev, seed, i, obj_id):
    # a 12 mm square on a hexagon (was 6.6 degrees off), a 32 mm hexagon on a pentagon (5.7)
    o, t = _obj(dev, seed, i, obj_id)
    assert t.on is not None and o.shape_ok
    assert math.degrees(o.yaw_err_rad) <= 5.0


def test_a_square_on_a_square_is_not_widened_by_the_lower_top(dev):
    o, t = _obj(dev, 2, 35, 2)  # 29 mm, was perceived 34 x 35 mm
    assert t.on is not None and o.shape_ok
    assert o.size_err_m <= 0.005


@pytest.mark.parametrize("seed, i, obj_id", [(1, 3, 5), (6, 7, 2), (2, 22, 12)])
def test_regular_outlines_take_the_yaw_of_their_corners(dev, seed, i, obj_id):
    # hexagons of 33 and 25 mm on towers (6.0 and 8.7 degrees off by IoU), a 54 mm triangle (5.1)
    o, t = _obj(dev, seed, i, obj_id)
    assert o.shape_ok and t.name in ("hexagon", "triangle")
    assert math.degrees(o.yaw_err_rad) <= 5.0


@pytest.mark.parametrize("seed, i, obj_id", [(1, 36, 0), (5, 24, 5)])
def test_a_hexagon_alone_takes_the_phase_of_its_whole_outline_and_of_its_top_face(dev, seed, i, obj_id):
    # 45 and 39 mm hexagons on the table: 7.8 and under 5 degrees off by IoU, 5.3 and 6.2 by the
    # whole region's corners alone (the near walls widen it), under 5 with the top face's too
    o, t = _obj(dev, seed, i, obj_id)
    assert t.name == "hexagon" and t.on is None and o.shape_ok
    assert math.degrees(o.yaw_err_rad) <= 5.0


def test_a_hexagon_whose_iou_favours_a_pentagon_is_named_by_its_corners(dev):
    # a 30 mm hexagon under another: IoU 0.846 as a pentagon, 0.812 as a hexagon, but the
    # boundary holds 1.19 of a hexagon's corners and 0.58 of a pentagon's
    o, t = _obj(dev, 2, 31, 1)
    assert t.name == "hexagon" and t.on is not None
    assert o.shape_ok and math.degrees(o.yaw_err_rad) <= 5.0


def _region(name, across_m, yaw, blocked_side=None):
    fp = footprint_at(kitting_shape(name, across_m), Pose2D(0.3, -0.1, yaw))
    g = np.mgrid[0.26:0.34:0.001, -0.14:-0.06:0.001].reshape(2, -1).T
    r = observed_raster(g[shapely.contains_xy(fp, g[:, 0], g[:, 1])], 0.001)
    blocked = np.zeros_like(r.observed)
    if blocked_side is not None:  # an object on top covers the side x > blocked_side (raster columns)
        cols = np.arange(r.observed.shape[1])
        blocked[:, r.origin[0] + (cols + 0.5) * 0.001 > blocked_side] = 1
        r.observed[blocked > 0] = 0
    return fp, r, blocked


@pytest.mark.parametrize("name, n", [("hexagon", 6), ("pentagon", 5), ("triangle", 3)])
def test_harmonic_pose_turns_to_the_corners_about_the_centroid(name, n):
    true_yaw, start_yaw = 0.5, 0.5 + math.radians(8)
    fp, r, blocked = _region(name, 0.045, true_yaw)
    start = Pose2D(0.3, -0.1, start_yaw)  # an IoU fit 8 degrees off
    pose = harmonic_pose(r, blocked, name, 0.045, start)
    period = 2 * math.pi / n
    d = (pose.yaw - true_yaw) % period
    assert math.degrees(min(d, period - d)) <= 1.5
    before = footprint_at(kitting_shape(name, 0.045), start).centroid
    assert footprint_at(kitting_shape(name, 0.045), pose).centroid.distance(before) < 1e-6


@pytest.mark.parametrize("true_yaw", [0.2, 0.45])
def test_harmonic_pose_ignores_the_boundary_where_something_lies_on_it(true_yaw):
    # the far 30 % of a 50 mm hexagon covered: the straight cut is not its edge (taken as
    # one, 7 and 14 degrees off)
    fp, r, blocked = _region("hexagon", 0.05, true_yaw, blocked_side=0.31)
    pose = harmonic_pose(r, blocked, "hexagon", 0.05, Pose2D(0.3, -0.1, true_yaw + 0.1))
    d = (pose.yaw - true_yaw) % (math.pi / 3)
    assert math.degrees(min(d, math.pi / 3 - d)) <= 2.0


def test_harmonic_pose_keeps_the_iou_yaw_of_corners_below_the_raster():
    across = 0.9 * HARMONIC_MIN_AMP_M / 0.027  # a hexagon's corner harmonic is 0.027 of its across
    _, r, blocked = _region("hexagon", across, 0.2)
    pose = Pose2D(0.3, -0.1, 0.35)
    assert harmonic_pose(r, blocked, "hexagon", across, pose) == pose
