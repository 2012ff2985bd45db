"""Rendering RGB-D frames of scenes from a calibrated camera, and the sensor noise."""

from dataclasses import replace

import numpy as np
import pytest

from lgmcts.perception.camera import default_camera
from lgmcts.perception.cloud import back_project
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.render import render_frame
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace

SCENE = Scene(Workspace(), (
    SceneObject(0, "block", "red", Box((0.05, 0.03, 0.04)), Pose2D(0.5, 0.0, 0.3)),
    SceneObject(4, "can", "blue", Cylinder(0.03, 0.1), Pose2D(0.38, 0.25)),
))


@pytest.fixture(scope="module")
def frame():
    return render_frame(SCENE, default_camera())


@pytest.mark.parametrize("intrinsics", [{}, {"fx": 400.0, "fy": 370.0, "cx": 300.0, "cy": 250.0}])
def test_renders_back_project_onto_the_true_geometry(intrinsics):
    cam = replace(default_camera(), **intrinsics)
    f = render_frame(SCENE, cam)
    pts = back_project(f.depth_m, cam)
    table = (f.segmentation == 0) & (f.depth_m > 0) & (np.abs(pts[..., 2]) < 0.02)
    inside = table & (pts[..., 0] > 0.32) & (pts[..., 0] < 0.68) & (np.abs(pts[..., 1]) < 0.38)
    assert inside.sum() > 50_000
    assert np.abs(pts[..., 2][inside]).max() < 1e-3  # the table top is at z = 0
    top = (f.segmentation == 1) & (pts[..., 2] > 0.035)
    assert abs(np.median(pts[..., 2][top]) - 0.04) < 1e-3
    # the box's top face lies inside its footprint (a wrong principal point shifts it by centimetres)
    fp = SCENE.obj(0).footprint.buffer(0.002)
    from shapely import points as shp_points

    assert fp.contains(shp_points(pts[top][:, :2])).all()


def test_segmentation_holds_object_id_plus_one(frame):
    ids = set(np.unique(frame.segmentation).tolist())
    assert ids == {0, 1, 5}
    assert frame.rgb.dtype == np.uint8 and frame.depth_m.dtype == np.float32


def test_realistic_noise_is_seeded_and_sized_like_a_d455(frame):
    a, b, c = (add_realistic_noise(frame, seed) for seed in (7, 7, 8))
    assert np.array_equal(a.depth_m, b.depth_m) and np.array_equal(a.rgb, b.rgb)
    assert not np.array_equal(a.depth_m, c.depth_m)
    pts = back_project(frame.depth_m, frame.camera)
    on_table = (np.abs(pts[..., 2]) < 0.005) & (frame.segmentation == 0)  # the table top, 0.55 to 0.8 m away
    both = (frame.depth_m > 0) & (a.depth_m > 0) & on_table
    err = (a.depth_m - frame.depth_m)[both]
    assert 0.0008 < float(np.std(err)) < 0.0025  # 1-2 mm at about 0.7 m
    q = a.depth_m[both] / a.camera.depth_unit_m
    assert np.allclose(q, np.round(q), atol=1e-2)  # quantised to 1 mm
    dropped = (frame.depth_m > 0) & (a.depth_m == 0)
    assert 0.001 < dropped.mean() < 0.05
    # dropouts concentrate at the objects' edges
    edge = np.zeros_like(dropped)
    obj = frame.segmentation > 0
    import cv2

    edge = cv2.dilate(obj.astype(np.uint8), np.ones((9, 9), np.uint8)) > 0
    edge &= ~(cv2.erode(obj.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0)
    assert dropped[edge].mean() > 10 * dropped[~edge].mean()
    assert 1.0 < float(np.abs(a.rgb.astype(int) - frame.rgb.astype(int)).mean()) < 30.0


def test_a_distorted_lens_is_rendered_and_perception_undistorts_it():
    from lgmcts.perception.perceive import perceive_frame

    lens = replace(default_camera(), distortion=(-0.12, 0.05, 0.0, 0.0, 0.0))  # barrel, as wide lenses are
    f = render_frame(SCENE, lens)
    pinhole = render_frame(SCENE, default_camera())
    assert (f.segmentation == 1).sum() > 100 and not np.array_equal(f.segmentation, pinhole.segmentation)
    # the box's top face, back-projected through the lens, lies where the box is
    pts = back_project(f.depth_m, lens)
    top = (f.segmentation == 1) & (pts[..., 2] > 0.035)
    from shapely import points as shp_points

    assert SCENE.obj(0).footprint.buffer(0.002).contains(shp_points(pts[top][:, :2])).all()
    seen = perceive_frame(f, workspace=SCENE.workspace).scene
    assert sorted(o.pose.distance_to(SCENE.pose(i)) < 0.003 for o, i in zip(
        sorted(seen.objects, key=lambda o: o.pose.x), (4, 0))) == [True, True]
    # the same images read as if through a pinhole put the objects elsewhere
    wrong = perceive_frame(replace(f, camera=default_camera()), workspace=SCENE.workspace).scene
    assert max(min(o.pose.distance_to(SCENE.pose(i)) for o in wrong.objects) for i in (0, 4)) > 0.005
