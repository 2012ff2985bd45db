"""The prior database: exact keys, Sentence-BERT matching, user patterns, lazy model loading."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from language_testkit import ScriptedChatServer

from lgmcts.errors import ParseError
from lgmcts.language import parse
from lgmcts.language.llm import LLMConfig, LLMParser
from lgmcts.language.priors_db import (
    MIN_SIMILARITY,
    PriorDatabase,
    default_embedder,
    normalize_phrase,
    prior_database,
)
from lgmcts.patterns import DEFAULT_REGISTRY, PatternSpec, pattern_names, register_pattern


class ZigzagPattern(PatternSpec):
    name = "zigzag"
    key_phrases = ("zigzag", "in a zigzag", "zig zag", "in a zigzag line")
    min_objects = 2


@pytest.fixture()
def zigzag():
    register_pattern(ZigzagPattern())
    try:
        yield
    finally:
        DEFAULT_REGISTRY.unregister("zigzag")


def test_database_keys_come_from_the_registry():
    from lgmcts.patterns import RELATION_PHRASES, get_pattern

    db = prior_database()
    # keep goals come from negations read by rules ("do not move X"), never from the embedding match
    movable = [n for n in pattern_names() if not get_pattern(n).immovable]
    assert set(db.patterns) == set(movable) and "keep" not in db.patterns
    for name in movable:
        if name != "spatial":
            for p in get_pattern(name).key_phrases:
                assert db.lookup_exact(p).pattern == name
    for rel, phrases in RELATION_PHRASES.items():
        for p in phrases:
            m = db.lookup_exact(p)
            assert m.pattern == "spatial" and set(m.relation) == set(rel)


@pytest.mark.parametrize("phrase,pattern", [
    ("in a row", "line"), ("Into a straight-line shape", "line"), ("queue", "line"), ("a ring", "circle"),
    ("round", "circle"), ("box shape", "rectangle"), ("frame", "rectangle"), ("on top of each other", "tower"),
    ("pile", "tower"), ("stack", "tower"),
])
def test_exact_matches_do_not_need_the_model(phrase, pattern):
    m = prior_database().lookup_exact(phrase)
    assert m is not None and m.exact and m.pattern == pattern


def test_normalize_phrase_strips_articles_and_shape_words():
    assert normalize_phrase("into a neat circle pattern") == "circle"
    assert normalize_phrase("In A Row!") == "row"


@pytest.mark.parametrize("phrase,pattern,relation", [
    ("in a straight queue formation", "line", ()),
    ("in a horizontal row", "line", ()),
    ("vertically stacked up", "tower", ()),
    ("on the left-hand side of", "spatial", ("left",)),
])
def test_sentence_bert_matches_paraphrases(phrase, pattern, relation):
    m = prior_database().match(phrase)
    assert (m.pattern, m.relation) == (pattern, relation)
    assert not m.exact and MIN_SIMILARITY <= m.score <= 1.0
    assert "Sentence-BERT" in m.describe()


@pytest.mark.parametrize("phrase", ["in the fridge", "upside down", "eat", "in a loop-de-loop spiral"])
def test_dissimilar_phrases_are_refused_naming_the_phrase(phrase):
    with pytest.raises(ParseError) as info:
        prior_database().match(phrase)
    assert phrase in str(info.value) and info.value.remedy


def test_embedder_returns_unit_vectors_and_caches():
    emb = default_embedder()
    v = emb.encode(("in a line", "in a circle", "in a line"))
    assert v.shape == (3, 384)
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-5)
    assert np.array_equal(v[0], v[2])
    assert emb.loaded and emb.load_time_s is not None


def test_offline_parser_uses_embedding_for_unknown_pattern_words(case_scenes):
    r = parse("Put the cups in a lengthwise queue.", case_scenes["mixed"])
    assert r.goals.goals[0].pattern == "line"
    assert "Sentence-BERT" in r.evidence[0].match


def test_user_registered_pattern_is_picked_up_by_the_offline_parser(zigzag, case_scenes):
    r = parse("Put the cups in a zigzag.", case_scenes["mixed"])
    assert r.goals.goals[0].pattern == "zigzag" and r.goals.goals[0].objects == (6, 7, 8)
    assert r.evidence[0].match == "exact key 'in a zigzag'"


def test_user_registered_pattern_disappears_when_unregistered(case_scenes):
    register_pattern(ZigzagPattern())
    DEFAULT_REGISTRY.unregister("zigzag")
    with pytest.raises(ParseError):
        parse("Put the cups in a zigzag.", case_scenes["mixed"])


def test_user_registered_pattern_is_in_the_llm_prompt_and_schema(zigzag, case_scenes):
    server = ScriptedChatServer()
    try:
        server.script({"content": json.dumps({"goals": [{"pattern": "zig-zag", "objects": [6, 7]}]})})
        p = LLMParser(LLMConfig(model="m", base_url=server.base_url, api_key="k", max_retries=0))
        r = p.parse("Put two cups in a zigzag.", case_scenes["mixed"])
        body = server.requests[0]["body"]
    finally:
        server.close()
    assert r.goals.goals[0].pattern == "zigzag"  # "zig-zag" matched the key "zig zag"
    assert '"zigzag"' in body["messages"][0]["content"]
    assert "zigzag" in body["response_format"]["json_schema"]["schema"]["$defs"]["GoalSpec"]["properties"][
        "pattern"]["enum"]


def test_custom_database_is_honoured(case_scenes):
    from lgmcts.language.offline import OfflineParser
    from lgmcts.language.priors_db import PriorKey

    db = PriorDatabase((PriorKey("in a row", "line"),))
    p = OfflineParser(database=db)
    assert p.parse("put the bowls in a row", case_scenes["mixed"]).goals.goals[0].pattern == "line"
    with pytest.raises(ParseError):
        p.parse("put the cups in a circle", case_scenes["mixed"])  # "circle" is no key here


def test_exact_parses_do_not_import_sentence_transformers():
    code = ("import sys, json\n"
            "from lgmcts.scene import load_scene\n"
            "from lgmcts.language import parse\n"
            "s = load_scene('examples/scenes/format-example.json')\n"
            "r = parse('put the block to the left of the bowl, then put the letter L behind the bowl', s)\n"
            "print(json.dumps([sorted(m for m in ('torch', 'sentence_transformers') if m in sys.modules), "
            "len(r.goals)]))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         cwd=str(__import__("pathlib").Path(__file__).resolve().parents[2]))
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == [[], 2]
