"""/v1/export and /v1/perceive: the same documents as ``lgmcts export`` and ``lgmcts perceive``.

The app runs under uvicorn on loopback from a thread of the test process (no language model).
"""

from __future__ import annotations

import io

import cv2
import httpx
import numpy as np
import pytest

import lgmcts
from lgmcts.client import Client
from lgmcts.service import ServiceConfig, create_app
from servicekit import ThreadServer, example

DEMO = example("demo-unstack-relocate")
LINE = {"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 1, 2]}]}


@pytest.fixture(scope="module")
def srv():
    server = ThreadServer(create_app(ServiceConfig(workers=1, warm=False)))
    yield server
    server.close()


@pytest.fixture(scope="module")
def client(srv):
    with Client(srv.url) as c:
        yield c


@pytest.fixture(scope="module")
def planned():
    scene = lgmcts.scene_from_dict(DEMO["scene"])
    goals = lgmcts.goals_from_dict(LINE)
    result = lgmcts.plan(scene, goals, seed=0)
    assert result.status == "solved"
    return scene, result.plan


def test_export_returns_the_robot_plan_of_the_library(client, planned):
    from lgmcts.robot import UR5E, BasePose
    from lgmcts.robot.export import robot_plan, urscript

    scene, plan = planned
    base = BasePose.parse("0.02,0,0,5")
    doc = client.export(scene, plan, robot_base="0.02,0,0,5")
    assert doc == robot_plan(scene, plan, UR5E, base)
    assert doc["format"] == "lgmcts.robot-plan/1" and len(doc["actions"]) == len(plan.actions)
    program = client.export(scene, plan, robot_base="0.02,0,0,5", format="urscript")
    assert program == {"format": "urscript", "program": urscript(doc)}


def test_export_bad_input_is_422_with_a_remedy(srv, planned):
    scene, plan = planned
    body = {"scene": lgmcts.scene_to_dict(scene), "plan": lgmcts.planner.plan_to_dict(plan)}
    for extra, kind in (({"format": "pdf"}, "ExecutionError"), ({"robot_base": "left"}, "ExecutionError"),
                        ({"robot": "r2d2"}, None)):
        r = httpx.post(srv.url + "/v1/export", json={**body, **extra}, timeout=60)
        assert r.status_code == 422, r.text
        assert r.json()["remedy"]
        if kind:
            assert r.json()["error"] == kind


def _frame_bytes(scene):
    from lgmcts.perception import default_camera, render_frame

    frame = render_frame(scene, default_camera(scene.workspace))
    ok, png = cv2.imencode(".png", frame.rgb[..., ::-1])
    assert ok
    buf = io.BytesIO()
    np.save(buf, frame.depth_m.astype(np.float32))
    return frame, png.tobytes(), buf.getvalue()


def test_perceive_returns_the_scene_the_library_perceives(client):
    from lgmcts.perception.camera import camera_to_dict
    from lgmcts.perception.perceive import perceive

    scene = lgmcts.scene_from_dict(DEMO["scene"])
    frame, rgb, depth = _frame_bytes(scene)
    answer = client.perceive(rgb, depth, camera=frame.camera)
    mine = perceive(cv2.imdecode(np.frombuffer(rgb, np.uint8), cv2.IMREAD_COLOR)[..., ::-1].copy(),
                    frame.depth_m.astype(np.float32), frame.camera)
    assert answer["scene"] == lgmcts.scene_to_dict(mine.scene)
    assert len(answer["scene"]["objects"]) == len(scene.objects)
    assert answer["warnings"] == list(mine.warnings)
    again = client.perceive(rgb, depth, camera=camera_to_dict(frame.camera))
    assert again["scene"] == answer["scene"]


def test_perceive_bad_input_is_422_naming_the_field(srv):
    scene = lgmcts.scene_from_dict(DEMO["scene"])
    frame, rgb, depth = _frame_bytes(scene)
    import base64

    good = {"rgb": base64.b64encode(rgb).decode(), "depth": base64.b64encode(depth).decode()}
    cases = [({"rgb": "not base64!"}, "rgb"), ({"depth": base64.b64encode(b"junk").decode()}, "depth"),
             ({"depth_format": "tiff"}, "depth_format"), ({"workspace": [0.3, 0.7]}, "workspace")]
    for change, word in cases:
        r = httpx.post(srv.url + "/v1/perceive", json={**good, **change}, timeout=60)
        assert r.status_code == 422, r.text
        body = r.json()
        assert body["error"] == "PerceptionError" and word in body["message"] and body["remedy"]
    small = cv2.imencode(".png", frame.rgb[::2, ::2, ::-1])[1].tobytes()
    r = httpx.post(srv.url + "/v1/perceive", json={**good, "rgb": base64.b64encode(small).decode()}, timeout=60)
    assert r.status_code == 422 and r.json()["error"] == "PerceptionError"
