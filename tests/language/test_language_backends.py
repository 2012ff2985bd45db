"""One test suite for every parser backend: offline, and the LLM backend over a loopback server.

The loopback server plays a model that answers each instruction with its expected goals
(looked up from the case set), so the LLM path is exercised end to end: prompt, HTTP,
structured output, validation. Contract checks are the same for both backends.
"""

from __future__ import annotations

import dataclasses
import json

import pytest

from language_testkit import ScriptedChatServer, goal_from_compact, goals_doc, load_case_scenes, load_cases

from lgmcts.errors import LgmctsError
from lgmcts.language import ParseResult, Parser
from lgmcts.language.llm import LLMConfig, LLMParser
from lgmcts.language.offline import OfflineParser
from lgmcts.patterns import validate_goals

CASES = [c for c in load_cases() if "goals" in c][::6]
SCENES = load_case_scenes()
ANSWERS = {c["text"]: json.dumps(goals_doc(c["goals"])) for c in CASES}


def _answer(body: dict) -> dict:
    last = body["messages"][-1]["content"]
    instruction = json.loads(last.split("Instruction: ", 1)[1])
    if instruction in ANSWERS:
        return {"content": ANSWERS[instruction]}
    return {"content": json.dumps(goals_doc([["line", [0, 999]]]))}  # a model that hallucinates ids


@pytest.fixture(scope="module", params=["offline", "llm"])
def backend(request):
    if request.param == "offline":
        yield OfflineParser()
        return
    server = ScriptedChatServer()
    server.responder = _answer
    try:
        yield LLMParser(LLMConfig(model="loopback", base_url=server.base_url, api_key="k", timeout_s=5.0,
                                  max_retries=0, max_reasks=1))
    finally:
        server.close()


def test_backend_answers_the_parser_protocol(backend):
    assert isinstance(backend, Parser)
    assert isinstance(backend.name, str) and backend.name


@pytest.mark.parametrize("case", CASES, ids=[c["text"][:40] for c in CASES])
def test_backend_parses_the_case(backend, case):
    scene = SCENES[case["scene"]]
    result = backend.parse(case["text"], scene)
    assert isinstance(result, ParseResult)
    assert list(result.goals.goals) == [goal_from_compact(g) for g in case["goals"]]
    validate_goals(result.goals, scene)
    ids = set(scene.ids)
    for g in result.goals:
        assert set(g.objects) <= ids and (g.anchor is None or g.anchor in ids)
    assert len(result.evidence) == len(result.goals)
    text = result.explain(scene)
    assert text.count("goal ") >= len(result.goals)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.goals = None  # type: ignore[misc]


def test_backend_refuses_with_a_typed_error_and_a_remedy(backend):
    with pytest.raises(LgmctsError) as info:
        backend.parse("Put the flamingos in a zigzag.", SCENES["mixed"])
    assert info.value.remedy


def test_backend_refuses_empty_instructions(backend):
    with pytest.raises(LgmctsError):
        backend.parse("   ", SCENES["mixed"])
