"""``lgmcts parse``: single instructions, --json, --batch, errors and exit codes."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from lgmcts.cli import main

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "examples" / "scenes" / "format-example.json")


def test_parse_explains_in_words(capsys):
    assert main(["parse", "--scene", SCENE, "put the block to the left of the bowl"]) == 0
    out = capsys.readouterr().out
    assert "goal 1: red block (id 0) left of blue bowl (id 1)" in out
    assert "from 'to the left of'" in out and "from 'the block'" in out


def test_parse_json_is_a_goal_document(capsys):
    assert main(["parse", "--scene", SCENE, "--json", "put the block and the letter L in a line"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc == {"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 2]}]}
    from lgmcts.goals import goals_from_dict

    goals_from_dict(doc)


def test_parse_error_exits_2_with_the_words(capsys):
    assert main(["parse", "--scene", SCENE, "put the cups in a line"]) == 2
    err = capsys.readouterr().err  # after the note that Sentence-BERT loads, when it does
    assert err.startswith(("error: ", "loading Sentence-BERT")) and "\nerror: " in "\n" + err
    assert "'cups'" in err and "  fix: " in err


def test_instruction_or_batch_is_required(capsys):
    assert main(["parse", "--scene", SCENE]) == 2
    assert "either one INSTRUCTION or --batch" in capsys.readouterr().err


def test_base_url_needs_llm(capsys):
    assert main(["parse", "--scene", SCENE, "--base-url", "http://x/v1", "stack the bowl on the block"]) == 2


def test_batch_prints_one_line_per_input_line(tmp_path, capsys):
    f = tmp_path / "instructions.txt"
    f.write_text("put the block left of the bowl\nfly away\n\nstack the bowl on the block\n")
    assert main(["parse", "--scene", SCENE, "--batch", str(f)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 4
    docs = [json.loads(x) for x in lines]
    assert docs[0]["goals"][0]["relation"] == ["left"]
    assert "error" in docs[1] and "fly away" in docs[1]["error"]
    assert "error" in docs[2]
    assert docs[3]["goals"] == [{"pattern": "tower", "objects": [0, 1]}]


def test_batch_all_good_exits_0(tmp_path, capsys):
    f = tmp_path / "ok.txt"
    f.write_text("put the block left of the bowl\nput the letter L behind the block\n")
    assert main(["parse", "--scene", SCENE, "--batch", str(f), "--json"]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 2


def test_batch_against_the_loopback_llm(chat_server, tmp_path, capsys):
    good = json.dumps({"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 2]}]})
    chat_server.script({"content": good}, {"content": "not json"}, {"content": "nope"}, {"content": "still no"})
    f = tmp_path / "two.txt"
    f.write_text("line up the red block and the letter L\nsomething odd\n")
    os.environ["OPENAI_API_KEY"] = "sk-cli-test-key-000000"
    try:
        rc = main(["parse", "--scene", SCENE, "--batch", str(f), "--llm", "m", "--base-url", chat_server.base_url])
    finally:
        del os.environ["OPENAI_API_KEY"]
    out = capsys.readouterr().out
    assert rc == 1
    lines = [json.loads(x) for x in out.splitlines()]
    assert lines[0]["goals"] == [{"pattern": "line", "objects": [0, 2]}]
    assert "kept answering with invalid goals" in lines[1]["error"]
    assert "sk-cli-test-key-000000" not in out


def test_lgmcts_parse_process_end_to_end():
    out = subprocess.run([sys.executable, "-m", "lgmcts.cli", "parse", "--scene", SCENE, "--json",
                          "stack the bowl on the block"], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["goals"] == [{"pattern": "tower", "objects": [0, 1]}]
