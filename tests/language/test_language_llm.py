"""The LLM backend against a real loopback chat-completions server, driven by the real openai client."""

from __future__ import annotations

import json
import logging
import time

import pytest

from language_testkit import goals_doc

from lgmcts.errors import LLMError
from lgmcts.goals import Goal
from lgmcts.language import parse
from lgmcts.language.llm import LLMConfig, LLMParser, chat_json, extract_json

KEY = "sk-test-SECRET-0123456789abcdef"
GOOD = json.dumps(goals_doc([["line", [4, 5]], ["spatial", [9], ["behind"], 6]]))
TEXT = "Put the bowls in a line, then put the bottle behind the yellow cup."
EXPECTED = (Goal("line", (4, 5)), Goal("spatial", (9,), ("behind",), 6))


def _parser(server, **kw) -> LLMParser:
    cfg = dict(model="test-model", base_url=server.base_url, api_key=KEY, timeout_s=5.0, max_retries=0)
    cfg.update(kw)
    return LLMParser(LLMConfig(**cfg))


def test_good_answer_with_structured_output(chat_server, case_scenes):
    chat_server.script({"content": GOOD})
    r = _parser(chat_server).parse(TEXT, case_scenes["mixed"])
    assert r.goals.goals == EXPECTED
    assert r.backend == "llm:test-model"
    req = chat_server.requests[0]
    assert req["headers"]["authorization"] == f"Bearer {KEY}"
    assert req["body"]["response_format"]["type"] == "json_schema"
    enum = req["body"]["response_format"]["json_schema"]["schema"]["$defs"]["GoalSpec"]["properties"]["pattern"]["enum"]
    assert set(enum) >= {"line", "circle", "rectangle", "tower", "spatial"}
    msgs = req["body"]["messages"]
    assert msgs[0]["role"] == "system" and "lgmcts.goal/1" in msgs[0]["content"]
    assert '"name": "white bottle"' not in msgs[-1]["content"]  # names are separate fields
    assert '"id": 9, "name": "bottle", "color": "white"' in msgs[-1]["content"]
    assert TEXT in msgs[-1]["content"]
    assert any(m["role"] == "assistant" for m in msgs[1:-1])  # worked examples


def test_parse_front_door_uses_the_llm_backend(chat_server, case_scenes):
    chat_server.script({"content": GOOD})
    r = parse(TEXT, case_scenes["mixed"], llm="test-model", base_url=chat_server.base_url, api_key=KEY)
    assert r.goals.goals == EXPECTED


def test_environment_variables_configure_the_endpoint(chat_server, case_scenes, monkeypatch):
    monkeypatch.setenv("OPENAI_BASE_URL", chat_server.base_url)
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    chat_server.script({"content": GOOD})
    r = parse(TEXT, case_scenes["mixed"], llm="test-model")
    assert r.goals.goals == EXPECTED
    assert chat_server.requests[0]["headers"]["authorization"] == f"Bearer {KEY}"


def test_malformed_json_is_re_asked_with_the_error(chat_server, case_scenes):
    chat_server.script({"content": "Sure! Here are the goals: {goals: [line"}, {"content": "```json\n" + GOOD + "\n```"})
    r = _parser(chat_server).parse(TEXT, case_scenes["mixed"])
    assert r.goals.goals == EXPECTED
    assert r.notes == ("valid after 1 re-ask(s)",)
    second = chat_server.requests[1]["body"]["messages"]
    assert second[-2] == {"role": "assistant", "content": "Sure! Here are the goals: {goals: [line"}
    assert "not valid" in second[-1]["content"] and "JSON" in second[-1]["content"]


def test_hallucinated_ids_are_re_asked_then_fail_quoting_the_model(chat_server, case_scenes):
    bad = json.dumps(goals_doc([["line", [4, 99]]]))
    chat_server.script({"content": bad}, {"content": bad}, {"content": bad})
    with pytest.raises(LLMError) as info:
        _parser(chat_server, max_reasks=2).parse(TEXT, case_scenes["mixed"])
    msg = str(info.value)
    assert "99" in msg and "3 answers" in msg and '"objects": [4, 99]' in msg
    assert len(chat_server.requests) == 3
    assert "unknown object id(s) [99]" in chat_server.requests[1]["body"]["messages"][-1]["content"]


def test_wrong_ids_then_good_answer(chat_server, case_scenes):
    wrong = json.dumps(goals_doc([["spatial", [9], ["behind"], 9]]))  # anchor among its own objects
    chat_server.script({"content": wrong}, {"content": GOOD})
    assert _parser(chat_server).parse(TEXT, case_scenes["mixed"]).goals.goals == EXPECTED


def test_invented_pattern_names_go_through_the_prior_database(chat_server, case_scenes):
    doc = {"goals": [{"pattern": "row", "objects": [4, 5]}, {"pattern": "queue", "objects": [6, 7, 8]},
                     {"pattern": "Stack", "objects": [0, 1]}]}
    chat_server.script({"content": json.dumps(doc)})
    r = _parser(chat_server).parse("bowls in a row, cups in a queue, stack the red and blue blocks",
                                   case_scenes["mixed"])
    assert [g.pattern for g in r.goals] == ["line", "line", "tower"]
    assert "the model said pattern 'row' -> 'line' (exact key 'row')" in r.evidence[0].notes
    assert r.evidence[0].pattern_words == "row"


def test_invented_relation_pattern_name_becomes_spatial(chat_server, case_scenes):
    doc = {"goals": [{"pattern": "left of", "objects": [9], "anchor": 6}]}
    chat_server.script({"content": json.dumps(doc)})
    r = _parser(chat_server).parse("the bottle left of the yellow cup", case_scenes["mixed"])
    assert r.goals.goals == (Goal("spatial", (9,), ("left",), 6),)


def test_paper_style_spatial_names_are_understood(chat_server, case_scenes):
    doc = {"goals": [{"pattern": "spatial:left", "objects": [9], "anchor": 6},
                     {"pattern": "spatial_front_right", "objects": [12], "anchor": 4}]}
    chat_server.script({"content": json.dumps(doc)})
    r = _parser(chat_server).parse("bottle left of the yellow cup, heart front right of the red bowl",
                                   case_scenes["mixed"])
    assert r.goals.goals == (Goal("spatial", (9,), ("left",), 6), Goal("spatial", (12,), ("right", "front"), 4))


def test_unmatched_invented_pattern_is_re_asked(chat_server, case_scenes):
    doc = {"goals": [{"pattern": "teleport", "objects": [4, 5]}]}
    chat_server.script({"content": json.dumps(doc)}, {"content": GOOD})
    r = _parser(chat_server).parse(TEXT, case_scenes["mixed"])
    assert r.goals.goals == EXPECTED
    assert "teleport" in chat_server.requests[1]["body"]["messages"][-1]["content"]


def test_slow_answer_times_out_with_a_clear_error(chat_server, case_scenes):
    chat_server.script({"content": GOOD, "delay_s": 3.0})
    t0 = time.perf_counter()
    with pytest.raises(LLMError) as info:
        _parser(chat_server, timeout_s=0.5, max_retries=0).parse(TEXT, case_scenes["mixed"])
    assert time.perf_counter() - t0 < 2.5
    assert "did not answer within 0.5 s" in str(info.value)


def test_http_500_is_retried_with_backoff_then_succeeds(chat_server, case_scenes):
    chat_server.script({"status": 500, "error": "overloaded"}, {"content": GOOD})
    r = _parser(chat_server, max_retries=2).parse(TEXT, case_scenes["mixed"])
    assert r.goals.goals == EXPECTED
    assert len(chat_server.requests) == 2


def test_http_500_every_time_fails_clearly(chat_server, case_scenes):
    chat_server.script(*[{"status": 500, "error": "overloaded"}] * 3)
    with pytest.raises(LLMError) as info:
        _parser(chat_server, max_retries=1).parse(TEXT, case_scenes["mixed"])
    assert "HTTP 500" in str(info.value) and info.value.remedy


def test_rejected_response_format_falls_back_to_plain_json(chat_server, case_scenes):
    chat_server.script({"reject_response_format": True}, {"content": GOOD})
    r = _parser(chat_server).parse(TEXT, case_scenes["mixed"])
    assert r.goals.goals == EXPECTED
    formats = [req["body"].get("response_format", {}).get("type") for req in chat_server.requests]
    assert formats == ["json_schema", "json_object", None]


@pytest.mark.parametrize("body,ctype", [('{"not": "a completion"}', "application/json"),
                                        ("<html>proxy login</html>", "text/html")])
def test_answers_that_are_not_chat_completions_are_llm_errors(chat_server, case_scenes, body, ctype):
    chat_server.script({"raw_body": body, "content_type": ctype})
    with pytest.raises(LLMError):
        _parser(chat_server, max_reasks=0).parse(TEXT, case_scenes["mixed"])


def test_connection_refused_is_an_llm_error(case_scenes):
    cfg = LLMConfig(model="m", base_url="http://127.0.0.1:9/v1", api_key=KEY, timeout_s=1.0, max_retries=0)
    with pytest.raises(LLMError) as info:
        LLMParser(cfg).parse(TEXT, case_scenes["mixed"])
    assert "cannot connect" in str(info.value)


def test_api_key_never_appears_in_errors_logs_or_repr(chat_server, case_scenes, caplog, capsys):
    caplog.set_level(logging.DEBUG)
    bad = json.dumps(goals_doc([["line", [4, 99]]]))
    chat_server.script({"status": 500, "error": f"bad key {KEY}"}, {"content": bad}, {"content": bad},
                       {"content": bad})
    with pytest.raises(LLMError) as info:
        _parser(chat_server, max_retries=1, max_reasks=2).parse(TEXT, case_scenes["mixed"])
    out = capsys.readouterr()
    for text in (str(info.value), info.value.remedy, caplog.text, out.out, out.err):
        assert KEY not in text
    assert KEY not in repr(LLMConfig(model="m", api_key=KEY))
    chat_server.script({"status": 500, "error": f"bad key {KEY}"})
    with pytest.raises(LLMError) as info:
        _parser(chat_server).parse(TEXT, case_scenes["mixed"])
    assert KEY not in str(info.value) and "bad key ***" in str(info.value)


def test_chat_json_helper_is_reusable(chat_server):
    chat_server.script({"content": 'noise {"answer": 42} trailing'})
    cfg = LLMConfig(model="m", base_url=chat_server.base_url, api_key=KEY, max_retries=0)
    assert chat_json(cfg, [{"role": "user", "content": "hi"}]) == {"answer": 42}
    assert chat_server.requests[0]["body"]["response_format"] == {"type": "json_object"}
    chat_server.script({"content": "no json here"})
    with pytest.raises(LLMError) as info:
        chat_json(cfg, [{"role": "user", "content": "hi"}])
    assert "no json here" in str(info.value)


def test_extract_json_variants():
    assert extract_json('```json\n{"a": 1}\n```') == {"a": 1}
    assert extract_json('{"a": [1, {"b": 2}]}') == {"a": [1, {"b": 2}]}
    with pytest.raises(ValueError):
        extract_json("{not json}")


def test_missing_key_for_the_openai_endpoint_is_explained(case_scenes, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)
    with pytest.raises(LLMError) as info:
        parse(TEXT, case_scenes["mixed"], llm="gpt-4o")
    assert "OPENAI_API_KEY" in info.value.remedy
