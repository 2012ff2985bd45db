"""The lgmcts.goal/1 format: structure, round trip, schema, clear errors."""

import json

import pytest

from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet, goal_json_schema, goals_from_dict, goals_to_dict, load_goals

EXAMPLE = {"format": "lgmcts.goal/1", "goals": [
    {"pattern": "line", "objects": [0, 2, 5]},
    {"pattern": "circle", "objects": [3, 4, 6, 7]},
    {"pattern": "rectangle", "objects": [8, 9, 10, 11]},
    {"pattern": "tower", "objects": [12, 13, 14]},
    {"pattern": "spatial", "relation": ["left", "behind"], "objects": [1], "anchor": 3},
]}


def test_example_parses_and_round_trips(tmp_path):
    gs = goals_from_dict(EXAMPLE)
    assert gs.goals[4] == Goal("spatial", (1,), ("left", "behind"), 3)
    assert goals_to_dict(gs) == EXAMPLE
    p = tmp_path / "g.json"
    p.write_text(json.dumps(EXAMPLE))
    assert load_goals(p) == gs


def test_moved_objects_and_membership():
    gs = goals_from_dict(EXAMPLE)
    assert gs.moved_objects[:3] == (0, 2, 5)
    assert 3 not in goals_from_dict({"goals": [EXAMPLE["goals"][4]]}).moved_objects
    assert gs.goals_of(3) == (1,)


@pytest.mark.parametrize("raw, needle", [
    ({"format": "lgmcts.goal/2", "goals": []}, "format"),
    ({"format": "lgmcts.goal/1", "goals": []}, "goals"),
    ({"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [-1, 2]}]}, "goal #1"),
    ({"format": "lgmcts.goal/1", "goals": [{"pattern": "spatial", "relation": ["up"], "objects": [1], "anchor": 2}]},
     "relation"),
    ({"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [1, 2], "extra": 1}]}, "extra"),
    ([1], "JSON object"),
])
def test_bad_goal_files(raw, needle):
    with pytest.raises(GoalError) as info:
        goals_from_dict(raw, source="goal.json")
    assert needle in str(info.value)
    assert info.value.remedy


def test_schema_restricts_patterns_when_asked():
    schema = goal_json_schema(patterns=["line", "circle"])
    assert schema["$defs"]["GoalSpec"]["properties"]["pattern"]["enum"] == ["line", "circle"]
    assert "enum" not in goal_json_schema()["$defs"]["GoalSpec"]["properties"]["pattern"]


def test_goalset_is_immutable():
    gs = GoalSet((Goal("line", (1, 2)),))
    with pytest.raises(AttributeError):
        gs.goals = ()
