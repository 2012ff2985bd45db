"""The HTTP API against a real ``lgmcts serve`` on loopback: every endpoint, every error class, the token.

Answers are compared with what the library and the command line say for the same input.
"""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time

import httpx
import numpy as np
import pytest

from servicekit import ROOT, example, grid_scene, three_lines_goal

DEMO = example("demo-unstack-relocate")
DEMO_GOAL = {"format": "lgmcts.goal/1", "goals": [
    {"pattern": "line", "objects": [0, 1, 2]}, {"pattern": "spatial", "objects": [5], "relation": ["left"], "anchor": 4}]}


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "lgmcts.cli", *args], capture_output=True, text=True, cwd=cwd,
                          env={"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin", "HF_HUB_OFFLINE": "1",
                               "TRANSFORMERS_OFFLINE": "1", "MUJOCO_GL": "egl"}, timeout=300)


def _cli_error(stderr: str) -> tuple[str, str]:
    lines = stderr.strip().splitlines()
    at = next((k for k, line in enumerate(lines) if line.startswith("error: ")), None)  # after a usage block
    assert at is not None and lines[at + 1].startswith("  fix: "), stderr
    return lines[at][len("error: "):], lines[at + 1][len("  fix: "):]


def _without_time(doc):
    doc = json.loads(json.dumps(doc))
    doc["stats"].pop("time_s")
    return doc


# -- service -----------------------------------------------------------------------------------
def test_health_docs_and_page_are_served(server, http):
    h = http.get("/v1/health").json()
    assert h["status"] == "ok" and h["ready"] and h["model"] == "warm" and h["workers"] == 2
    spec = http.get("/openapi.json").json()
    for path in ("/v1/parse", "/v1/plan", "/v1/validate", "/v1/execute", "/v1/health", "/v1/prior"):
        assert path in spec["paths"], path
    assert "swagger" in http.get("/docs").text.lower()
    page = httpx.get(server.url + "/")  # the page and its assets need no token: they hold no data
    assert page.status_code == 200 and "lgmcts viewer" in page.text
    assert httpx.get(server.url + "/static/viewer.js").status_code == 200


@pytest.mark.parametrize("header", [None, "Bearer wrong-token-of-some-length", "Basic abc", "Bearer"])
def test_every_api_request_needs_the_token(server, header):
    headers = {"Authorization": header} if header else {}
    for method, path in (("GET", "/v1/health"), ("POST", "/v1/plan"), ("GET", "/v1/examples")):
        r = httpx.request(method, server.url + path, headers=headers, json={})
        assert r.status_code == 401, (path, r.text)
        assert r.json()["error"] == "AuthError" and "Authorization: Bearer" in r.json()["remedy"]
        assert r.headers["www-authenticate"] == "Bearer"


def test_server_binds_loopback_by_default():
    from lgmcts.cli import build_parser

    args = build_parser().parse_args(["serve"])
    assert args.host == "127.0.0.1" and args.port == 8765


# -- parse -------------------------------------------------------------------------------------
def test_parse_answers_the_goals_and_the_words_that_chose_them(http):
    import lgmcts

    r = http.post("/v1/parse", json={"scene": DEMO["scene"], "instruction": DEMO["instruction"]})
    assert r.status_code == 200, r.text
    body = r.json()
    lib = lgmcts.parse(DEMO["instruction"], lgmcts.scene_from_dict(DEMO["scene"]))
    assert body["goals"] == lgmcts.goals_to_dict(lib.goals) == DEMO_GOAL
    assert body["evidence"] == [e.to_dict() for e in lib.evidence]
    assert body["evidence"][0]["pattern_words"] == "in a line" and body["evidence"][0]["object_words"] == "the red blocks"
    assert body["backend"] == "offline" and body["explanation"] == lib.explain(lgmcts.scene_from_dict(DEMO["scene"]))


def test_parse_error_is_422_with_the_library_message(http):
    import lgmcts

    scene = lgmcts.scene_from_dict(DEMO["scene"])
    for words in ("   ", "put the red blocks in a line and " * 40):  # errors found without the language model
        with pytest.raises(lgmcts.ParseError) as exc:
            lgmcts.parse(words, scene)
        r = http.post("/v1/parse", json={"scene": DEMO["scene"], "instruction": words})
        assert r.status_code == 422
        assert r.json() == {"error": "ParseError", "message": exc.value.message, "remedy": exc.value.remedy}
    r = http.post("/v1/parse", json={"scene": DEMO["scene"], "instruction": "put the purple elephants in a line"})
    assert r.status_code == 422 and r.json()["error"] == "ParseError"
    assert r.json()["message"].startswith("could not place the words ['purple', 'elephants']") and r.json()["remedy"]


def test_bad_scene_is_422_with_the_library_message(http):
    import lgmcts

    bad = json.loads(json.dumps(DEMO["scene"]))
    bad["objects"][3]["pose"] = bad["objects"][4]["pose"]  # two objects in one place
    with pytest.raises(lgmcts.SceneError) as exc:
        lgmcts.scene_from_dict(bad, source="scene")
    for path, body in (("/v1/parse", {"instruction": "put the blocks in a line"}), ("/v1/plan", {"goal": DEMO_GOAL}),
                       ("/v1/validate", {"goal": DEMO_GOAL, "plan": {"format": "lgmcts.plan/1", "actions": []}})):
        r = http.post(path, json={"scene": bad, **body})
        assert r.status_code == 422, path
        assert r.json() == {"error": "SceneError", "message": exc.value.message, "remedy": exc.value.remedy}
    assert exc.value.message.startswith("scene: ")


# -- plan --------------------------------------------------------------------------------------
def test_plan_is_the_document_lgmcts_plan_json_prints(http, tmp_path):
    (tmp_path / "scene.json").write_text(json.dumps(DEMO["scene"]))
    (tmp_path / "goal.json").write_text(json.dumps(DEMO_GOAL))
    cli = _cli("plan", "--scene", "scene.json", "--goal", "goal.json", "--seed", "3", "--json", cwd=tmp_path)
    assert cli.returncode == 0, cli.stderr
    r = http.post("/v1/plan", json={"scene": DEMO["scene"], "goal": DEMO_GOAL, "options": {"seed": 3}})
    assert r.status_code == 200
    doc = r.json()
    assert list(doc) == ["format", "status", "actions", "stats"]
    assert _without_time(doc) == _without_time(json.loads(cli.stdout))
    assert doc["status"] == "solved" and {a["purpose"] for a in doc["actions"]} >= {"goal", "relocate", "unstack"}
    by_words = http.post("/v1/plan", json={"scene": DEMO["scene"], "instruction": DEMO["instruction"],
                                           "options": {"seed": 3}}).json()
    assert _without_time(by_words) == _without_time(doc)


def test_unsolved_plan_is_200_with_its_best_partial_plan(http):
    r = http.post("/v1/plan", json={"scene": DEMO["scene"], "goal": DEMO_GOAL, "options": {"max_iter": 2}})
    assert r.status_code == 200
    assert r.json()["status"] == "unsolved" and 0 < len(r.json()["actions"]) <= 2
    assert r.headers["x-lgmcts-message"].startswith("unsolved: the budget of 2 iterations ran out")


def test_plan_options_fail_with_the_cli_texts(http, tmp_path):
    (tmp_path / "scene.json").write_text(json.dumps(DEMO["scene"]))
    (tmp_path / "goal.json").write_text(json.dumps(DEMO_GOAL))
    cases = [(["--max-iter", "0"], {"goal": DEMO_GOAL, "options": {"max_iter": 0}}),
             (["--time-limit", "0"], {"goal": DEMO_GOAL, "options": {"time_limit": 0}}),
             (["put the blocks in a line"], {"goal": DEMO_GOAL, "instruction": "put the blocks in a line"}),
             ([], {})]
    for flags, body in cases:
        cli_goal = ["--goal", "goal.json"] if "goal" in body else []
        cli = _cli("plan", "--scene", "scene.json", *cli_goal, *flags, cwd=tmp_path)
        assert cli.returncode == 2, (flags, cli.stderr)
        message, remedy = _cli_error(cli.stderr)
        r = http.post("/v1/plan", json={"scene": DEMO["scene"], **body})
        assert r.status_code == 422, body
        assert r.json() == {"error": "GoalError", "message": message, "remedy": remedy}


def test_malformed_requests_are_422_request_errors(http):
    cases = [({"scene": DEMO["scene"], "goal": DEMO_GOAL, "options": {"max_itr": 5}}, "options.max_itr"),
             ({"goal": DEMO_GOAL}, "scene"),
             ({"scene": "/etc/passwd", "goal": DEMO_GOAL}, "scene"),  # documents, never server paths
             ({"scene": DEMO["scene"], "goal": DEMO_GOAL, "options": {"seed": "x"}}, "options.seed")]
    for body, field in cases:
        r = http.post("/v1/plan", json=body)
        assert r.status_code == 422 and r.json()["error"] == "RequestError", r.text
        assert f"field '{field}'" in r.json()["message"] and r.json()["remedy"]
    r = http.post("/v1/plan", content=b"{not json", headers={"Content-Type": "application/json"})
    assert r.status_code == 422 and "not valid JSON" in r.json()["message"]


def test_goal_that_does_not_fit_the_scene_is_a_goal_error(http):
    import lgmcts

    goal = {"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 1, 99]}]}
    with pytest.raises(lgmcts.GoalError) as exc:
        lgmcts.validate_goals(lgmcts.goals_from_dict(goal, source="goal"), lgmcts.scene_from_dict(DEMO["scene"]))
    r = http.post("/v1/plan", json={"scene": DEMO["scene"], "goal": goal})
    assert r.status_code == 422
    assert r.json() == {"error": "GoalError", "message": exc.value.message, "remedy": exc.value.remedy}


def test_health_stays_responsive_during_a_long_plan_cut_at_its_time_limit(http):
    answer = {}

    def long_plan():
        t0 = time.perf_counter()
        answer["r"] = http.post("/v1/plan", json={"scene": grid_scene(), "goal": three_lines_goal(),
                                                  "options": {"max_iter": 10_000_000, "time_limit": 4}})
        answer["wall_s"] = time.perf_counter() - t0

    thread = threading.Thread(target=long_plan)
    thread.start()
    time.sleep(0.5)
    latencies, busy_seen = [], False
    while thread.is_alive() and len(latencies) < 200:
        t0 = time.perf_counter()
        h = http.get("/v1/health").json()
        latencies.append(time.perf_counter() - t0)
        busy_seen |= h["planning"]["in_flight"] > 0
        time.sleep(0.1)
    thread.join()
    assert busy_seen and len(latencies) >= 10
    assert max(latencies) < 0.5, latencies
    r = answer["r"]
    assert r.status_code == 200 and r.json()["status"] == "unsolved" and r.json()["actions"]
    assert 3.5 < r.json()["stats"]["time_s"] < 5.5 and answer["wall_s"] < 8


# -- validate ----------------------------------------------------------------------------------
def test_validate_answers_like_lgmcts_validate_json(http, tmp_path):
    plan = http.post("/v1/plan", json={"scene": DEMO["scene"], "goal": DEMO_GOAL}).json()
    broken = json.loads(json.dumps(plan))
    broken["actions"][1]["to"] = [0.9, 0.0, 0.0]  # off the table
    for name, doc in (("scene.json", DEMO["scene"]), ("goal.json", DEMO_GOAL), ("plan.json", plan),
                      ("broken.json", broken)):
        (tmp_path / name).write_text(json.dumps(doc))
    for plan_doc, plan_file, code in ((plan, "plan.json", 0), (broken, "broken.json", 1)):
        cli = _cli("validate", "scene.json", "goal.json", plan_file, "--json", cwd=tmp_path)
        assert cli.returncode == code, cli.stderr
        r = http.post("/v1/validate", json={"scene": DEMO["scene"], "goal": DEMO_GOAL, "plan": plan_doc})
        assert r.status_code == 200 and r.json() == json.loads(cli.stdout)
    assert json.loads(cli.stdout)["ok"] is False and json.loads(cli.stdout)["action"] == 2


def test_plan_naming_an_unknown_object_is_a_plan_file_error(http):
    plan = {"format": "lgmcts.plan/1", "actions": [{"object": 42, "to": [0.5, 0.0, 0.0]}]}
    r = http.post("/v1/validate", json={"scene": DEMO["scene"], "goal": DEMO_GOAL, "plan": plan})
    assert r.status_code == 422 and r.json()["error"] == "PlanFileError"
    assert r.json()["message"] == "plan: action 1, field 'object': object 42 is not in the scene."


# -- execute -----------------------------------------------------------------------------------
def test_execute_answers_the_result_with_pictures_and_video_as_urls(http, server):
    plan = http.post("/v1/plan", json={"scene": DEMO["scene"], "goal": DEMO_GOAL}).json()
    r = http.post("/v1/execute", json={"scene": DEMO["scene"], "goal": DEMO_GOAL, "plan": plan, "mode": "fast",
                                       "video": "mp4"})
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["format"] == "lgmcts.execution/1" and doc["success"] is True and doc["goals_checked"]
    assert len(doc["actions"]) == len(plan["actions"])
    urls = doc["pictures"] + [doc["video"]]
    assert [u.rsplit("/", 1)[1] for u in urls] == ["start.png", "end.png", "execution.mp4"]
    for url in urls:
        assert url.startswith("/v1/files/")
        got = http.get(url)
        assert got.status_code == 200 and len(got.content) > 1000
        assert httpx.get(server.url + url).status_code == 401  # files need the token too
    assert http.get(doc["pictures"][0]).content[:8] == b"\x89PNG\r\n\x1a\n"
    assert http.get(doc["video"]).content[4:8] == b"ftyp"
    run = doc["pictures"][0].split("/")[3]
    for bad in (f"/v1/files/{run}/final_scene.json", f"/v1/files/{run}/..%2F..%2Fetc%2Fpasswd",
                "/v1/files/0000000000000000/start.png", "/v1/files/../../etc/passwd"):
        assert http.get(bad).status_code == 404, bad


def test_execute_bad_input_is_422(http):
    plan = {"format": "lgmcts.plan/1", "actions": []}
    r = http.post("/v1/execute", json={"scene": DEMO["scene"], "plan": plan, "mode": "teleport"})
    assert r.status_code == 422 and r.json()["error"] == "ExecutionError"
    r = http.post("/v1/execute", json={"scene": DEMO["scene"], "plan": plan, "video": "avi"})
    assert r.status_code == 422 and r.json()["error"] == "ExecutionError" and "mp4" in r.json()["remedy"]


# -- prior, examples ---------------------------------------------------------------------------
def test_prior_maps_match_the_library(http):
    import lgmcts
    from lgmcts.viz.prior_plot import prior_panels, sample_members

    body = {"scene": DEMO["scene"], "goal": DEMO_GOAL, "index": 0, "placed": 1, "seed": 4}
    r = http.post("/v1/prior", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    scene, goals = lgmcts.scene_from_dict(DEMO["scene"]), lgmcts.goals_from_dict(DEMO_GOAL)
    after, placed = sample_members(scene, goals, 0, 1, rng=np.random.default_rng(4))
    panels = prior_panels(after, goals, 0, 1, placed=placed)
    assert d["object"] == 1 and d["placed"] == [[oid, p.as_list()] for oid, p in placed]
    for key in ("prior", "free", "product"):
        got, want = np.array(d[key]), getattr(panels, key)
        assert got.shape == want.shape == (d["grid"]["ny"], d["grid"]["nx"])
        np.testing.assert_allclose(got, want / want.max(), atol=6e-4)
    png = http.post("/v1/prior", json={**body, "format": "png"})
    assert png.status_code == 200 and png.headers["content-type"] == "image/png"
    assert png.content[:8] == b"\x89PNG\r\n\x1a\n"
    r = http.post("/v1/prior", json={**body, "index": 5})
    assert r.status_code == 422 and r.json()["error"] == "GoalError" and "between 0 and 1" in r.json()["remedy"]


def test_examples_are_listed_and_served_by_name_only(http):
    names = [e["name"] for e in http.get("/v1/examples").json()]
    assert {"demo-unstack-relocate", "elgr-v1-0001", "elgr-v1-0010"} <= set(names)
    assert http.get("/v1/examples/demo-unstack-relocate").json()["scene"] == DEMO["scene"]
    for bad in ("nope", "..%2Fapp.py", "../static/index.html"):
        assert http.get(f"/v1/examples/{bad}").status_code == 404


@pytest.mark.parametrize("flags, text", [(["--workers", "0"], "workers must be >= 1"),
                                         (["--time-limit", "-1"], "time_limit_s must be > 0"),
                                         (["--token-file", "short"], "at least 16 are needed"),
                                         (["--token-file", "missing"], "cannot read token file"),
                                         (["--port", "TAKEN"], "cannot listen on 127.0.0.1:")])
def test_serve_bad_flags_exit_2_before_serving(flags, text, tmp_path, capsys, monkeypatch):
    from lgmcts.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "short").write_text("abc\n")
    with socket.socket() as busy:  # the port is taken: also an error before serving
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        flags = [a.replace("TAKEN", str(busy.getsockname()[1])) for a in flags]
        assert main(["serve", *flags]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and text in err and "\n  fix: " in err
