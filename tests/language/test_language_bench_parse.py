"""``lgmcts bench parse``: scoring backends on case files (offline, and an LLM on the loopback server)."""

from __future__ import annotations

import json
import os

from language_testkit import DATA, SCENES_DIR

from lgmcts.bench.parse_eval import canonical_goals, goals_agree, load_parse_cases
from lgmcts.cli import main

CASES = [
    {"scene": "mixed", "text": "line up the bowls", "goals": [["line", [4, 5]]]},
    {"scene": "mixed", "text": "put the star behind the heart", "goals": [["spatial", [13], ["behind"], 12]]},
    {"scene": "mixed", "text": "put the block in a line", "error": "ambiguous"},
    # a wrong expectation on purpose: the parser's (right) answer must count as silently wrong
    {"scene": "mixed", "text": "put the cups in a circle", "goals": [["line", [6, 7, 8]]]},
]


def _write(tmp_path, cases):
    f = tmp_path / "cases.jsonl"
    f.write_text("".join(json.dumps(c) + "\n" for c in cases))
    return f


def test_offline_scores_count_correct_refusals_and_silent_wrong(tmp_path, capsys):
    f = _write(tmp_path, CASES)
    out = tmp_path / "per_case.jsonl"
    rc = main(["bench", "parse", str(f), "--scenes", str(SCENES_DIR), "--json", "--out", str(out)])
    summary = json.loads(capsys.readouterr().out)
    assert rc == 1  # one silent wrong answer
    assert (summary["cases"], summary["correct"], summary["silent_wrong"], summary["refusals"]) == (4, 3, 1, 1)
    rows = [json.loads(x) for x in out.read_text().splitlines()]
    assert [r["outcome"] for r in rows] == ["correct", "correct", "correct", "silent_wrong"]


def test_the_shipped_case_files_score_without_silent_wrong_answers(capsys):
    rc = main(["bench", "parse", str(DATA / "parse_cases.jsonl"), "--scenes", str(SCENES_DIR)])
    assert rc == 0 and "0 silently wrong" in capsys.readouterr().out


def test_an_llm_is_scored_with_the_same_validation(tmp_path, chat_server, capsys):
    answers = {
        "line up the bowls": {"goals": [{"pattern": "line", "objects": [4, 5]}]},
        # names the opposite of what was asked every time: rejected, re-asked, then a backend error
        "put the star behind the heart": {"goals": [{"pattern": "spatial", "objects": [13], "relation": ["front"],
                                                     "anchor": 12}]},
        "put the block in a line": {"goals": [{"pattern": "line", "objects": [0, 1]}]},
        "put the cups in a circle": {"goals": [{"pattern": "circle", "objects": [6, 7, 8]}]},
    }

    def respond(body):  # the same answer to the first ask and to every re-ask of an instruction
        for m in reversed(body["messages"]):
            for k, v in answers.items():
                if m["role"] == "user" and k in m["content"]:
                    return {"content": json.dumps(v)}
        return {"content": "{}"}

    chat_server.responder = respond
    f = _write(tmp_path, CASES)
    os.environ["OPENAI_API_KEY"] = "sk-bench-parse-test"
    try:
        rc = main(["bench", "parse", str(f), "--scenes", str(SCENES_DIR), "--llm", "scripted", "--base-url",
                   chat_server.base_url, "--json"])
    finally:
        del os.environ["OPENAI_API_KEY"]
    summary = json.loads(capsys.readouterr().out)
    assert summary["backend"] == "llm:scripted"
    assert summary["crashed"] == 1  # the opposite relation was never accepted
    # "put the block in a line" answered with two blocks: goals where a refusal was expected
    assert summary["silent_wrong"] == 2 and rc == 1


def test_goals_are_compared_by_meaning():
    assert canonical_goals([["tower", [0, 1]], ["tower", [1, 2]]]) == (("tower", (0, 1, 2)),)
    assert goals_agree([["spatial", [1, 2], ["left"], 4]], [["spatial", [2], ["left"], 4], ["spatial", [1], ["left"], 4]])
    assert goals_agree([["spatial", [1], ["left"], 5]], [["spatial", [1], ["left"], [4, 5]]])
    assert not goals_agree([["spatial", [1], ["left"], 3]], [["spatial", [1], ["left"], [4, 5]]])
    assert not goals_agree([["tower", [1, 0]]], [["tower", [0, 1]]])
    assert goals_agree([["tower", [1, 0]]], [["tower", [0, 1]]], any_order=True)
    assert len(load_parse_cases(DATA / "parse_cases_heldback.jsonl")) >= 150
