"""Test kit of the language tests: the case files and a real loopback chat-completions server.

:class:`ScriptedChatServer` is a stdlib ``http.server`` on 127.0.0.1 (ephemeral port) that
speaks ``POST /v1/chat/completions`` and answers from a script: a list of steps consumed in
order, or a responder function of the request. A step is a dict with any of

* ``content``: the assistant message text (HTTP 200);
* ``status`` + ``error``: an HTTP error with an OpenAI-style error body;
* ``delay_s``: sleep before answering (for timeouts);
* ``raw_body``: HTTP 200 with this body instead of a chat completion;
* ``reject_response_format``: answer HTTP 400 when the request has ``response_format``
  (and fall through to the next step when it has none).

Every request (decoded JSON body and headers) is recorded in ``server.requests``.
"""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest

from lgmcts.errors import ParseError
from lgmcts.language import parse
from lgmcts.scene import scene_from_dict

DATA = Path(__file__).resolve().parents[1] / "data"


SCENES_DIR = DATA / "parse_scenes"  # one lgmcts.scene/1 file per scene name (also `lgmcts bench parse --scenes`)
CASE_FILES = ("parse_cases.jsonl", "parse_cases_heldback.jsonl", "parse_cases_fresh.jsonl", "parse_cases_v3.jsonl",
              "parse_cases_outsider.jsonl",  # outsider: first run 244/252 (96.8%), 0 silently wrong
              "parse_cases_outsider2.jsonl",  # second outsider: first run 180/193 (93.3%), 2 scored silently wrong
              "parse_cases_v4.jsonl",  # new phrasing families, written before the code: first run 90/128 (70.3%)
              "parse_cases_v5.jsonl",  # a second round of families: first run 63/76 (82.9%)
              "parse_cases_v6.jsonl",  # a third round: first run 49/53 (92.5%)
              "parse_cases_outsider3.jsonl",  # third outsider: first run 211/259 (81.5%) on main
              "parse_cases_outsider4.jsonl",  # fourth outsider: first run 269/296 (90.9%), 3 scored silently wrong
              "parse_cases_outsider5.jsonl",  # fifth outsider: first run 235/249 (94.4%), 3 silently wrong
              "parse_cases_v7.jsonl",  # the fifth outsider's families, written before the code: first run 40/63 (63.5%)
              "parse_cases_outsider6.jsonl",  # sixth outsider: first run 263/273 (96.3%), 3 scored silently wrong
              "parse_cases_v8.jsonl",  # the sixth outsider's families, written before the code: first run 20/54 (37.0%)
              "parse_cases_outsider7.jsonl",  # seventh outsider, scored once on the round's final parser: 257/264 (97.3%)
              "parse_cases_v9.jsonl",  # the tenth round's families, written before the code: first run 51/111 (45.9%)
              "parse_cases_outsider8.jsonl",  # eighth outsider (a development set): first run on main 240/261 (92.0%)
              "parse_cases_v10.jsonl",  # the eighth outsider's families, written before the code: first run 33/61 (54.1%)
              "parse_cases_outsider9.jsonl",  # ninth outsider, held back, scored once on the final parser: 238/251 (94.8%)
              "parse_cases_v11.jsonl",  # the eleventh round's own cases on new scenes, written first: first run 72/95 (75.8%)
              "parse_cases_outsider10.jsonl",  # tenth outsider, held back, scored once: 261/273 (95.6%), 3 silently wrong
              "parse_cases_outsider11.jsonl",  # eleventh outsider, held back, scored once: 260/266 (97.7%), 3 silently wrong
              "parse_cases_outsider12.jsonl")  # twelfth outsider, held back, scored once: 239/251 (95.2%), 1 silently wrong


def load_case_scenes() -> dict:
    return {p.stem: scene_from_dict(json.loads(p.read_text())) for p in sorted(SCENES_DIR.glob("*.json"))}


def goals_of(text: str, scene) -> list:
    """The offline parser's goals for ``text`` in ``scene``, as a list."""
    return list(parse(text, scene).goals.goals)


def refusal_of(text: str, scene) -> str:
    """The message of the ParseError ``text`` must raise in ``scene`` (it must carry a remedy)."""
    with pytest.raises(ParseError) as info:
        parse(text, scene)
    assert info.value.remedy
    return str(info.value)


def load_cases(name: str = "parse_cases.jsonl") -> list[dict]:
    return [json.loads(line) for line in (DATA / name).read_text().splitlines() if line.strip()]


def goal_from_compact(c):
    from lgmcts.goals import Goal

    if c[0] == "spatial":
        if isinstance(c[3], list):  # any one of these anchors
            return Goal("spatial", tuple(c[1]), tuple(c[2]), None, tuple(c[3]))
        return Goal("spatial", tuple(c[1]), tuple(c[2]), c[3])
    return Goal(c[0], tuple(c[1]))


def goals_doc(compact) -> dict:
    return {"format": "lgmcts.goal/1", "goals": [goal_from_compact(c).to_dict() for c in compact]}


def completion(content: str, model: str = "scripted") -> dict:
    return {"id": "chatcmpl-test", "object": "chat.completion", "created": 0, "model": model,
            "choices": [{"index": 0, "message": {"role": "assistant", "content": content},
                         "finish_reason": "stop"}],
            "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}}


class ScriptedChatServer:
    def __init__(self) -> None:
        self.steps: list[dict] = []
        self.responder = None
        self.requests: list[dict] = []
        self._lock = threading.Lock()
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):  # keep test output clean
                pass

            def _send(self, status: int, body: dict) -> None:
                data = json.dumps(body).encode()
                try:
                    self.send_response(status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def do_POST(self):  # noqa: N802 - http.server API
                length = int(self.headers.get("Content-Length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                if not self.path.endswith("/chat/completions"):
                    self._send(404, {"error": {"message": f"no route {self.path}", "type": "not_found"}})
                    return
                with server._lock:
                    server.requests.append({"body": body, "headers": {k.lower(): v for k, v in self.headers.items()}})
                    step = server._next(body)
                if step.get("delay_s"):
                    time.sleep(step["delay_s"])
                if "raw_body" in step:  # not a chat completion at all
                    data = step["raw_body"].encode()
                    self.send_response(200)
                    self.send_header("Content-Type", step.get("content_type", "application/json"))
                    self.send_header("Content-Length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                    return
                if step.get("status", 200) != 200:
                    self._send(step["status"], {"error": {"message": step.get("error", "error"),
                                                          "type": "server_error", "code": None}})
                    return
                self._send(200, completion(step.get("content", ""), body.get("model", "scripted")))

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self.thread.start()

    def _next(self, body: dict) -> dict:
        while self.steps:
            step = self.steps[0]
            if step.get("reject_response_format"):
                if "response_format" in body:
                    return {"status": 400, "error": "response_format is not supported by this server"}
                self.steps.pop(0)
                continue
            return self.steps.pop(0)
        if self.responder is not None:
            return self.responder(body)
        return {"status": 500, "error": "script exhausted"}

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"

    def script(self, *steps: dict) -> None:
        self.steps = list(steps)
        self.requests = []

    def close(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
