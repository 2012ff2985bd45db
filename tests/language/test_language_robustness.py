"""Robustness: odd instructions and odd scenes never crash a parser, break the prompt, or
produce ids outside the scene."""

from __future__ import annotations

import json
import string

from hypothesis import HealthCheck, given, settings, strategies as st

from language_testkit import load_case_scenes

from lgmcts.errors import GoalError, ParseError
from lgmcts.language.llm import _check_answer
from lgmcts.language.offline import MAX_INSTRUCTION_CHARS, OfflineParser
from lgmcts.language.priors_db import prior_database
from lgmcts.language.prompt import build_messages
from lgmcts.patterns import pattern_names, validate_goals
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

SCENES = load_case_scenes()
PARSER = OfflineParser()
SETTINGS = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
FEW = settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
WORDS = ["put", "the", "all", "red", "blue", "blocks", "block", "cups", "one", "two", "of", "in", "a", "line",
         "circle", "row", "stack", "on", "top", "left", "right", "front", "behind", "and", ",", ";", "then",
         "while", "except", "object", "3", "99", "same", "color", "as", "whose", "is", "heart", "star", "every",
         "into", "to", "everything", "that", "has", "bowl", "bowls", "ring", "square", "ones", "both", "any"]


def _check_result(result, scene):
    validate_goals(result.goals, scene)
    ids = set(scene.ids)
    for g in result.goals:
        assert set(g.objects) <= ids
        assert g.anchor is None or g.anchor in ids
    assert len(result.evidence) == len(result.goals)
    result.explain(scene)


def _parse_or_refuse(text, scene):
    try:
        result = PARSER.parse(text, scene)
    except ParseError as exc:
        assert exc.message
        return None
    _check_result(result, scene)
    return result


@SETTINGS
@given(st.text(max_size=200))
def test_random_text_never_crashes(text):
    _parse_or_refuse(text, SCENES["mixed"])


@SETTINGS
@given(st.lists(st.sampled_from(WORDS), max_size=25).map(" ".join))
def test_random_word_salad_never_crashes(text):
    _parse_or_refuse(text, SCENES["mixed"])


def test_empty_and_whitespace_are_refused():
    for text in ("", " ", "\n\t", ";;;", "..."):
        assert _parse_or_refuse(text, SCENES["mixed"]) is None


def test_very_long_inputs_are_refused_or_parsed_quickly():
    import time

    long = "put the cups in a circle; " * (MAX_INSTRUCTION_CHARS // 26)
    t0 = time.perf_counter()
    r = _parse_or_refuse(long[:MAX_INSTRUCTION_CHARS], SCENES["mixed"])
    assert r is not None and len(r.goals) >= 100
    assert _parse_or_refuse(long * 2, SCENES["mixed"]) is None
    assert _parse_or_refuse("put the cups in a circle, " * 150, SCENES["mixed"]) is None
    assert _parse_or_refuse("put the " + "red and " * 1000 + "blocks in a line", SCENES["mixed"]) is None
    assert time.perf_counter() - t0 < 20.0


_NAME_CHARS = string.ascii_letters + string.digits + " '\"{}[]\\\n-_:;,.%$"
_names = st.text(alphabet=_NAME_CHARS, min_size=0, max_size=12)


@st.composite
def odd_scenes(draw):
    n = draw(st.integers(1, 8))
    names = draw(st.lists(st.one_of(_names, st.sampled_from(["line", "circle", "left", "object 3", "{}", "\"",
                                                                "the", "all", "red"])),
                          min_size=n, max_size=n))
    colors = draw(st.lists(st.one_of(_names, st.sampled_from(["red", "", "blue", "line"])), min_size=n, max_size=n))
    ids = draw(st.lists(st.integers(0, 50), min_size=n, max_size=n, unique=True))
    objs = tuple(SceneObject(i, name, color, Box((0.04, 0.04, 0.04)), Pose2D(0.34 + 0.08 * (k // 5),
                                                                            -0.32 + 0.16 * (k % 5), 0.0))
                 for k, (i, name, color) in enumerate(zip(ids, names, colors)))
    return Scene(Workspace(), objs)


@FEW
@given(odd_scenes(), st.text(max_size=80))
def test_odd_names_never_crash_the_offline_parser(scene, text):
    _parse_or_refuse(text, scene)
    for o in scene.objects[:3]:
        _parse_or_refuse(f"put the {o.color} {o.name} in a line and all {o.name}s in a circle", scene)
        _parse_or_refuse(f"put the {o.name} to the left of object {o.id}", scene)


@SETTINGS
@given(odd_scenes(), st.text(max_size=200))
def test_odd_names_and_instructions_never_break_the_llm_prompt(scene, text):
    names = tuple(pattern_names())
    msgs = build_messages(text, scene, patterns=names)
    again = json.loads(json.dumps(msgs))
    assert again == msgs
    assert [m["role"] for m in msgs][0] == "system" and msgs[-1]["role"] == "user"
    system = msgs[0]["content"]
    assert system == build_messages("x", SCENES["mixed"], patterns=names)[0]["content"]  # scene-free
    user = msgs[-1]["content"]
    for o in scene.objects:
        line = json.dumps({"id": o.id, "name": o.name, "color": o.color,
                           "position": [round(o.pose.x, 3), round(o.pose.y, 3)]}, ensure_ascii=False)
        assert line in user
    # every object line of the description decodes to exactly that object
    lines = user.split("\n")
    decoded = [json.loads(ln) for ln in lines if ln.startswith('{"id": ')]
    assert [d["id"] for d in decoded] == [o.id for o in scene.objects]
    assert json.loads(user.split("Instruction: ", 1)[1]) == text


_json = st.recursive(st.none() | st.booleans() | st.integers(-5, 60) | st.text(max_size=8),
                     lambda c: st.lists(c, max_size=4) | st.dictionaries(
                         st.sampled_from(["pattern", "objects", "relation", "anchor", "goals", "format", "x"]),
                         c, max_size=4), max_leaves=20)


@SETTINGS
@given(st.one_of(st.text(max_size=100), _json.map(json.dumps)))
def test_any_model_answer_is_validated_or_refused(answer):
    scene = SCENES["mixed"]
    try:
        goals, notes, renamed = _check_answer(answer, scene, prior_database(), tuple(pattern_names()))
    except (ValueError, GoalError, ParseError):
        return
    validate_goals(goals, scene)
    for g in goals:
        assert set(g.objects) <= set(scene.ids)
