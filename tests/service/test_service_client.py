"""``lgmcts.client.Client`` against the real service: the library's names, typed errors."""

from __future__ import annotations

import pytest

import lgmcts
from lgmcts.client import AuthError, Client, RequestError, ServiceUnavailableError
from servicekit import example, free_port

DEMO = example("demo-unstack-relocate")


@pytest.fixture(scope="module")
def client(server):
    with Client(server.url, token=server.token) as c:
        yield c


def test_client_round_trip_with_library_values(client, http):
    scene = lgmcts.scene_from_dict(DEMO["scene"])
    parsed = client.parse(DEMO["instruction"], scene)
    goals = lgmcts.goals_from_dict(parsed["goals"])
    plan = client.plan(scene, goals, seed=1)
    assert plan == http.post("/v1/plan", json={"scene": DEMO["scene"], "goal": parsed["goals"],
                                               "options": {"seed": 1}}).json() | {"stats": plan["stats"]}
    assert plan["status"] == "solved"
    as_value = lgmcts.planner.plan_from_dict(plan)
    assert client.validate(scene, goals, as_value) == client.validate_plan(DEMO["scene"], parsed["goals"], plan) == {
        "ok": True, "action": None, "message": ""}
    run = client.execute(scene, plan, goals=goals, mode="fast")
    assert run["success"] is True and client.download(run["pictures"][1])[:4] == b"\x89PNG"
    assert client.health()["ready"] is True


def test_client_raises_the_library_error_classes(client):
    with pytest.raises(lgmcts.ParseError) as exc:
        client.parse("   ", DEMO["scene"])
    assert exc.value.message == "the instruction is empty." and exc.value.remedy and exc.value.status == 422
    with pytest.raises(lgmcts.GoalError) as exc:
        client.plan(DEMO["scene"], None)
    assert exc.value.message == "nothing to plan for: no --goal and no instruction."
    with pytest.raises(lgmcts.SceneError):
        client.plan({"format": "lgmcts.scene/1"}, None, instruction="put the blocks in a line")
    with pytest.raises(RequestError):
        client.execute(DEMO["scene"], {"format": "lgmcts.plan/1", "actions": []}, seed="not a number")


def test_client_service_errors(server):
    with Client(server.url) as anonymous, pytest.raises(AuthError) as exc:
        anonymous.health()
    assert exc.value.status == 401 and "Bearer" in exc.value.remedy
    with Client(f"http://127.0.0.1:{free_port()}") as nobody, pytest.raises(ServiceUnavailableError) as exc:
        nobody.health()
    assert "lgmcts serve" in exc.value.remedy
    assert issubclass(AuthError, lgmcts.LgmctsError)
