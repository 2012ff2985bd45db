"""The camera model and the lgmcts.camera/1 format."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from lgmcts.errors import PerceptionError
from lgmcts.perception.camera import (camera_from_dict, camera_json_schema, camera_to_dict, default_camera,
                                      load_camera, look_at_quaternion)
from lgmcts.scene import Workspace


def test_default_camera_sees_the_default_workspace_from_the_robot_side():
    cam = default_camera()
    ok, why = cam.workspace_in_view(Workspace())
    assert ok, why
    assert cam.position_m[0] < 0.3 and cam.position_m[2] > 0.5  # in front of the table (robot side), above it
    # image up is the world's +x: the far edge of the table is higher in the image than the near edge
    near, far = cam.project_world([[0.3, 0.0, 0.0], [0.7, 0.0, 0.0]])
    assert far[1] < near[1]
    # the robot's left (+y) is on the image's left
    left, right = cam.project_world([[0.5, 0.3, 0.0], [0.5, -0.3, 0.0]])
    assert left[0] < right[0]


def test_a_camera_behind_or_beside_the_table_does_not_see_it():
    cam = replace(default_camera(), position_m=(0.5, 2.0, 0.6))
    ok, why = cam.workspace_in_view(Workspace())
    assert not ok and "outside" in why


def test_camera_json_round_trip_and_schema():
    cam = replace(default_camera(), fx=400.0, fy=390.0, cx=300.0, cy=250.0, distortion=(0.01, 0.0, 0.0, 0.0, 0.0))
    doc = json.loads(json.dumps(camera_to_dict(cam)))
    assert camera_from_dict(doc) == cam
    schema = camera_json_schema()
    assert schema["title"] == "lgmcts.camera/1"
    assert {"width", "height", "intrinsics", "pose"} <= set(schema["required"])


@pytest.mark.parametrize("edit, words", [
    (lambda d: d.update(format="lgmcts.scene/1"), "format"),
    (lambda d: d["pose"].update(quaternion_wxyz=[1.0, 1.0, 0.0, 0.0]), "unit quaternion"),
    (lambda d: d["intrinsics"].update(fx=-3), "intrinsics.fx"),
    (lambda d: d.pop("width"), "width"),
])
def test_bad_camera_files_say_what_is_wrong(edit, words):
    doc = camera_to_dict(default_camera())
    edit(doc)
    with pytest.raises(PerceptionError) as exc:
        camera_from_dict(doc, source="cam.json")
    assert words in exc.value.message and exc.value.remedy


def test_load_camera_missing_file(tmp_path):
    with pytest.raises(PerceptionError, match="does not exist"):
        load_camera(tmp_path / "nope.json")


def test_look_at_points_the_optical_axis_at_the_target():
    eye, target = np.array([0.1, -0.2, 0.8]), np.array([0.5, 0.1, 0.0])
    cam = replace(default_camera(), position_m=tuple(eye), quaternion_wxyz=look_at_quaternion(eye, target))
    u, v, z = cam.project_world([target])[0]
    assert math.isclose(u, cam.cx, abs_tol=1e-6) and math.isclose(v, cam.cy, abs_tol=1e-6)
    assert math.isclose(z, float(np.linalg.norm(target - eye)), rel_tol=1e-9)


def test_projection_and_back_projection_agree_with_distortion():
    from lgmcts.perception.cloud import back_project

    cam = replace(default_camera(), distortion=(-0.05, 0.01, 0.001, -0.001, 0.0))
    pts = np.array([[0.35, 0.3, 0.02], [0.65, -0.35, 0.0], [0.5, 0.0, 0.1]])
    uvz = cam.project_world(pts)
    depth = np.zeros((cam.height_px, cam.width_px), np.float32)
    rays = cam.rays_camera()
    for (u, v, z), p in zip(uvz, pts):
        iu, iv = int(round(u)), int(round(v))
        depth[iv, iu] = z
        world = back_project(depth, cam)[iv, iu]
        # the pixel centre is within half a pixel of the point: about a millimetre at this range
        assert np.linalg.norm(world - p) < 0.003
        assert rays.shape == (cam.height_px, cam.width_px, 3)
