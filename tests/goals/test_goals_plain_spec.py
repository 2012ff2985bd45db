"""The plain reading of goal files (no pydantic) against the pydantic models that define the format.

``goals_from_dict`` reads a document on a plain path and asks the models only when that path
declines it: the plain path must never accept a document the models reject, nor read a field
differently, and it should accept every ordinary goal file.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from lgmcts.goals import goals_from_dict
from lgmcts.goals import io as goals_io
from lgmcts.goals.spec import GoalFileSpec

from fuzzkit import mutated as fuzz_mutated

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "examples" / "goals").glob("*.json"))
SPATIAL = {"goals": [{"pattern": "spatial", "objects": [3], "relation": ["left", "behind"], "anchor": 0},
                     {"pattern": "spatial", "objects": [4], "relation": ["front"], "anchors": [1, 2, 1]}]}
TOWER = {"format": "lgmcts.goal/1", "goals": [{"pattern": " Tower ", "objects": [2, 1, 0]}]}
BASES = [json.loads(p.read_text()) for p in FILES] + [SPATIAL, TOWER]
WEIRD = [math.nan, 1.0, 0, -1, 2**53, 2**53 + 1, 2**70, "0", "", "left", "left\n", "up", "x" * 200, None, True,
         [], {}, [0], [0, 0], ["left"], ["left", "front", "right"], [True], [-1]]


def plain(v):
    if isinstance(v, SimpleNamespace):
        return {k: plain(x) for k, x in vars(v).items()}
    if isinstance(v, list):
        return [plain(x) for x in v]
    return v


def assert_agrees(raw) -> bool:
    spec = goals_io._plain_spec(raw) if isinstance(raw, dict) else None
    if spec is None:
        return False
    dumped = GoalFileSpec.model_validate(raw).model_dump()  # raises if the plain path accepted something invalid
    assert plain(spec) == dumped
    assert json.dumps(plain(spec)) == json.dumps(dumped)
    return True


def mutated(base: dict):
    """``base`` with one or two mutations."""
    return fuzz_mutated(base, weird=WEIRD, extra_keys=["extra", "relation", "anchor", "anchors", "format"],
                        values=st.sampled_from(WEIRD) | st.integers() | st.text(max_size=5), max_mutations=2)


@pytest.mark.parametrize("k", range(len(BASES)))
def test_every_example_goal_file_is_read_on_the_plain_path(k):
    assert assert_agrees(BASES[k])


def test_the_plain_path_keeps_pydantic_out_of_loading_goals(monkeypatch):
    def refuse(raw, w):
        raise AssertionError("the models were asked")

    monkeypatch.setattr(goals_io, "_model_spec", refuse)
    assert goals_from_dict(TOWER).goals[0].pattern == "tower"
    assert goals_from_dict(SPATIAL).goals[1].anchors == (1, 2)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(BASES).flatmap(mutated))
def test_the_plain_path_never_accepts_what_the_models_reject(raw):
    assert_agrees(raw)


@pytest.mark.parametrize("goal", [
    {"pattern": "", "objects": [0]}, {"pattern": "line", "objects": []}, {"pattern": "line", "objects": [True]},
    {"pattern": "line", "objects": [0], "relation": ["left\n"]}, {"pattern": "line", "objects": [0], "relation": []},
    {"pattern": "line", "objects": [0], "anchor": -1}, {"pattern": "line", "objects": [0], "anchors": []},
    {"pattern": "line", "objects": [0], "extra": 1}, {"pattern": 3, "objects": [0]}, {"objects": [0]},
])
def test_a_bad_goal_goes_to_the_models_and_fails_there(goal):
    raw = {"goals": [goal]}
    assert goals_io._plain_spec(raw) is None
    with pytest.raises(ValidationError):
        GoalFileSpec.model_validate(raw)
