"""``lgmcts.client.Client`` against the real service: the library's names, typed errors."""

from __future__ import annotations

import pytest

import lgmcts
from lgmcts.client import AuthError, Client, RequestError, ServiceUnavailableError
from lgmcts.planner import plan_from_dict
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
    as_value = plan_from_dict(plan)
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


def test_extra_fields_of_an_error_travel_as_detail():
    import httpx

    from lgmcts.client import _error_of
    from lgmcts.service.pool import _call

    def ambiguous():
        exc = lgmcts.ParseError("'the block' could mean two objects.", remedy="Say which.")
        exc.readings = [{"objects": [0]}, {"objects": [3]}]
        exc.scene_obj = object()  # not JSON: left out
        raise exc

    outcome = _call(ambiguous, ())
    assert outcome == ("error", "ParseError", "'the block' could mean two objects.", "Say which.",
                       {"readings": [{"objects": [0]}, {"objects": [3]}]})
    body = {"error": "ParseError", "message": outcome[2], "remedy": outcome[3], "detail": outcome[4]}
    exc = _error_of(httpx.Response(422, json=body))
    assert isinstance(exc, lgmcts.ParseError) and exc.readings == [{"objects": [0]}, {"objects": [3]}]
