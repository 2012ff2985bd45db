"""Golden files: the parsed goals, evidence and explanation of a fixed instruction set.

Regenerate after an intended change with ``LGMCTS_UPDATE_GOLDEN=1 pytest tests/language``
and review the diff of ``tests/data/parse_cases_golden.json``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from language_testkit import load_case_scenes

from lgmcts.goals import goals_to_dict
from lgmcts.language import parse

GOLDEN = Path(__file__).resolve().parents[1] / "data" / "parse_cases_golden.json"
INSTRUCTIONS = [
    ("mixed", "Move all blocks into a circle; while put the white bottle behind one block;"),
    ("mixed", "Put the bowls in a line, the phones in a row, and the cups in a ring."),
    ("mixed", "Put everything that has the same color as the star in a line."),
    ("mixed", "Put all blocks except the red one in a line."),
    ("mixed", "Put two of the cups in a line."),
    ("mixed", "Put the red block on top of the blue block."),
    ("mixed", "Put the white cup to the left of the red bowl and in front of the blue bowl."),
    ("mixed", "Put all cups to the left of one cup."),
    ("mixed", "Put the cups in a lengthwise queue."),
    ("mixed", "Move the red heart behind and to the right of the blue bowl."),
    ("synonyms", "Put the cell phones in a line."),
    ("synonyms", "Put the red cube on top of the brown box."),
    ("letters", "Put the ring in front of the heart."),
    ("letters", "Put the letters in a line, then put the star behind one letter."),
    ("fig5", "Put all boxes into a rectangle; and move the white bottle to the right of one box;"),
    ("fig5", "Move bottles into a line; and formulate all phones into another line;"),
    ("kitting", "Place all objects with the same color as the disc in a line, then put the pink ring in front of one star."),
    ("kitting", "Put the yellow flower in front of and to the left of one star."),
]


def _render() -> list[dict]:
    scenes = load_case_scenes()
    out = []
    for scene_name, text in INSTRUCTIONS:
        r = parse(text, scenes[scene_name])
        out.append({"scene": scene_name, "instruction": text, "goals": goals_to_dict(r.goals),
                    "evidence": r.evidence_dict(), "explain": r.explain(scenes[scene_name]).splitlines()})
    return out


def test_parsed_goals_match_the_golden_file():
    got = _render()
    if os.environ.get("LGMCTS_UPDATE_GOLDEN"):
        GOLDEN.write_text(json.dumps(got, indent=1) + "\n")
    want = json.loads(GOLDEN.read_text())
    assert [g["instruction"] for g in got] == [w["instruction"] for w in want]
    for g, w in zip(got, want):
        assert g == w, g["instruction"]
