"""Limits of the service: body size, scene size, plan length, time, queue, and the hard deadline.

The app is built with small limits and served by uvicorn on loopback from a thread of the test
process (no language model needed: only exact pattern words are parsed here).
"""

from __future__ import annotations

import json
import threading
import time

import httpx
import pytest

from lgmcts.service import ServiceConfig, create_app
from servicekit import ThreadServer, example, grid_scene, three_lines_goal

DEMO = example("demo-unstack-relocate")
ELGR = example("elgr-v1-0010")
LINE = {"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 1, 2]}]}
LIMITS = dict(workers=1, max_body_bytes=60_000, max_objects=30, max_plan_actions=3, time_limit_s=1.5,
              hard_grace_s=0.5, max_queued=0, warm=False)


@pytest.fixture(scope="module")
def small():
    srv = ThreadServer(create_app(ServiceConfig(**LIMITS)))
    yield srv
    srv.close()


def test_no_token_configured_means_no_header_needed(small):
    assert httpx.get(small.url + "/v1/health").json()["limits"]["max_objects"] == 30


def test_body_over_the_limit_is_413(small):
    big = {"scene": DEMO["scene"], "instruction": "put the red blocks in a line", "llm": "x" * 70_000}
    r = httpx.post(small.url + "/v1/parse", json=big)
    assert r.status_code == 413 and r.json()["error"] == "RequestTooLarge" and "60000" in r.json()["message"]

    def chunks():  # no Content-Length: the limit holds on the bytes actually received
        data = json.dumps(big).encode()
        for k in range(0, len(data), 8192):
            yield data[k:k + 8192]

    r = httpx.post(small.url + "/v1/parse", content=chunks(), headers={"Content-Type": "application/json"})
    assert r.status_code == 413 and r.json()["error"] == "RequestTooLarge"
    assert httpx.get(small.url + "/v1/health").status_code == 200


def test_scene_over_the_object_limit_is_422(small):
    r = httpx.post(small.url + "/v1/plan", json={"scene": grid_scene(6, 6), "goal": three_lines_goal()})
    assert r.status_code == 422
    assert r.json() == {"error": "SceneError", "message": "scene: 36 objects; this service accepts at most 30.",
                        "remedy": "Send a smaller scene, or start the service with a larger --max-objects."}
    assert httpx.post(small.url + "/v1/plan", json={"scene": ELGR["scene"], "goal": LINE}).status_code == 200


def test_plan_over_the_action_limit_is_422(small):
    plan = {"format": "lgmcts.plan/1", "actions": [{"object": 0, "to": [0.5, 0.0, 0.0]}] * 4}
    r = httpx.post(small.url + "/v1/validate", json={"scene": DEMO["scene"], "plan": plan})
    assert r.status_code == 422 and r.json()["error"] == "PlanFileError" and "at most 3" in r.json()["message"]


def test_search_is_cut_at_the_server_limit_and_a_full_queue_answers_503(small):
    scene, goal = grid_scene(), three_lines_goal()
    out = {}

    def long_plan():
        t0 = time.perf_counter()
        out["r"] = httpx.post(small.url + "/v1/plan", timeout=30,
                              json={"scene": scene, "goal": goal, "options": {"max_iter": 10_000_000, "time_limit": 60}})
        out["wall_s"] = time.perf_counter() - t0

    t = threading.Thread(target=long_plan)
    t.start()
    time.sleep(0.4)
    busy = httpx.post(small.url + "/v1/plan", json={"scene": DEMO["scene"], "goal": LINE})
    t.join()
    doc = out["r"].json()
    if doc["status"] == "solved":
        pytest.skip("the search solved the problem within the 1.5 s limit (fast machine)")
    assert out["r"].status_code == 200 and doc["status"] == "unsolved" and doc["actions"]
    assert doc["stats"]["time_s"] < 2.5 and out["wall_s"] < 4  # the client's 60 s are capped at the server's 1.5 s
    assert busy.status_code == 503 and busy.json()["error"] == "ServiceBusy" and busy.headers["retry-after"] == "2"


TOGGLES = 40  # extra gripper actions: seconds of simulation on any machine, far past a 1 s hard deadline


def test_job_past_its_hard_deadline_is_504():
    roomy = ThreadServer(create_app(ServiceConfig(workers=1, warm=False)))  # the plan itself is not under test
    try:
        plan = httpx.post(roomy.url + "/v1/plan", json={"scene": DEMO["scene"], "goal": LINE}, timeout=60).json()
    finally:
        roomy.close()
    srv = ThreadServer(create_app(ServiceConfig(workers=1, max_plan_actions=200, time_limit_s=0.5, hard_grace_s=0.5,
                                                warm=False)))
    try:
        last = plan["actions"][-1]  # move its object back and forth: every action stays valid, the run long
        assert last["on"] is None and all(o.get("on") is None for o in DEMO["scene"]["objects"]
                                          if o["id"] == last["object"])  # table to table, both ways
        back = dict(last, **{"from": last["to"], "to": last["from"], "purpose": "relocate"})
        plan["actions"] += [back if k % 2 == 0 else last for k in range(TOGGLES)]
        t0 = time.monotonic()
        r = httpx.post(srv.url + "/v1/execute", timeout=60,
                       json={"scene": DEMO["scene"], "plan": plan, "mode": "gripper", "video": "mp4"})
        assert r.status_code == 504, r.text[:300]
        assert r.json()["error"] == "ServiceTimeout" and r.json()["remedy"]
        assert time.monotonic() - t0 < 10  # answered at the deadline, not when the job ends
        assert httpx.get(srv.url + "/v1/health", timeout=1).status_code == 200
    finally:
        srv.close()


def test_llm_parse_uses_the_servers_endpoint_and_its_failures_are_502(monkeypatch):
    import sys

    sys.path.insert(0, str(__import__("servicekit").ROOT / "tests" / "language"))
    from language_testkit import ScriptedChatServer

    chat = ScriptedChatServer()
    monkeypatch.setenv("OPENAI_BASE_URL", chat.base_url)  # the server's environment, never the request's
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test-service")
    srv = ThreadServer(create_app(ServiceConfig(workers=1, warm=False)))  # default limits: an LLM call takes time
    try:
        chat.script({"content": json.dumps(LINE)})
        r = httpx.post(srv.url + "/v1/parse", timeout=60,
                       json={"scene": DEMO["scene"], "instruction": "line up the red blocks", "llm": "test-model"})
        assert r.status_code == 200, r.text
        assert r.json()["goals"] == LINE and r.json()["backend"].startswith("llm")
        assert chat.requests[0]["headers"]["authorization"] == "Bearer sk-test-service"
        chat.script({"status": 401, "error": "invalid api key"})  # not retried: answered at once
        r = httpx.post(srv.url + "/v1/parse", timeout=120,
                       json={"scene": DEMO["scene"], "instruction": "line up the red blocks", "llm": "test-model"})
        assert r.status_code == 502 and r.json()["error"] == "LLMError" and r.json()["remedy"]
    finally:
        srv.close()
        chat.close()
