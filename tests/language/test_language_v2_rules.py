"""Unit tests of the language-v2 rules: negation/keep, pronouns, tower order, typos, taxonomy."""

from __future__ import annotations

import json

import pytest

from language_testkit import load_case_scenes

from lgmcts.errors import ParseError
from lgmcts.goals import Goal
from lgmcts.language import parse, taxonomy
from lgmcts.language.priors_db import prior_database
from lgmcts.language.typos import correct_word

SCENES = load_case_scenes()
MIXED, KITCHEN, LETTERS = SCENES["mixed"], SCENES["kitchen"], SCENES["letters"]


def goals(text, scene=MIXED):
    return list(parse(text, scene).goals.goals)


# -- negation and keep ----------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    "Line up the blocks but don't move the white cup.",
    "line up the blocks and leave the white cup where it is",
    "line up the blocks without touching the white cup",
    "Line up the blocks; keep the white cup in place.",
    "line up the blocks, the white cup stays where it is",
    "do not touch the white cup, but put the blocks in a line",
])
def test_negated_clauses_become_keep_goals(text):
    got = goals(text)
    assert Goal("keep", (8,)) in got and Goal("line", (0, 1, 2, 3)) in got and len(got) == 2


def test_an_instruction_with_only_keep_goals_is_valid():
    assert goals("Don't move the blue bowl.") == [Goal("keep", (5,))]


def test_keep_and_move_of_the_same_object_is_refused_naming_both_goals():
    with pytest.raises(ParseError) as info:
        parse("put the blocks in a line but don't move the blue block", MIXED)
    assert "keeps blue block (id 1) in place" in str(info.value) and "moves it" in str(info.value)


@pytest.mark.parametrize("text", ["Don't stack the blocks.", "do not put the cups in a line",
                                  "never line up the bowls"])
def test_a_negated_clause_that_is_no_keep_goal_is_refused(text):
    with pytest.raises(ParseError) as info:
        parse(text, MIXED)
    assert "negated" in str(info.value)


def test_negation_inside_a_reference_is_not_a_negated_clause():
    assert goals("put the blocks that are not red in a line") == [Goal("line", (1, 2, 3))]
    assert goals("put all cups that aren't white in a row") == [Goal("line", (6, 7))]


def test_anything_else_keeps_every_object_no_other_goal_moves():
    got = goals("put the red block behind the blue bowl and don't move anything else")
    assert got[0] == Goal("spatial", (0,), ("behind",), 5)
    assert got[1] == Goal("keep", tuple(range(1, 14)))  # the anchor stays too


# -- pronouns -------------------------------------------------------------------------------

def test_it_refers_to_the_most_recent_phrase_of_the_same_number():
    assert goals("pick up the red heart and put it behind the blue bowl") == [Goal("spatial", (12,), ("behind",), 5)]
    assert goals("grab the cups and put them in a circle") == [Goal("circle", (6, 7, 8))]
    assert goals("find the red bowl and put the blue block to its left") == [Goal("spatial", (1,), ("left",), 4)]
    r = parse("look at the white bottle: put the green cup behind it", MIXED)
    assert r.goals.goals == (Goal("spatial", (7,), ("behind",), 9),)
    assert "'it' -> 'the white bottle'" in r.notes


@pytest.mark.parametrize("text,word", [
    ("put it behind the blue bowl", "nothing to refer to"),
    ("put them in a line", "nothing to refer to"),
    ("take the red block and the blue block and put it on the green block", "cannot refer to"),
])
def test_a_pronoun_without_a_compatible_antecedent_is_refused(text, word):
    with pytest.raises(ParseError) as info:
        parse(text, MIXED)
    assert word in str(info.value)


def test_the_other_x_is_the_one_not_named_before():
    assert goals("put the black phone left of the other phone") == [Goal("spatial", (10,), ("left",), 11)]
    with pytest.raises(ParseError):
        parse("put the white phone left of the other white phone", MIXED)


# -- towers ---------------------------------------------------------------------------------

@pytest.mark.parametrize("text,tower", [
    ("build a tower: red block at the bottom, then the blue block, then the green block on top", (0, 1, 2)),
    ("make a tower with the yellow block on the bottom, the green block in the middle and the red block on top",
     (3, 2, 0)),
    ("I want a tower of the blocks: yellow, green, blue, red from bottom to top", (3, 2, 1, 0)),
    ("stack the cups from top to bottom: white, green, yellow", (6, 7, 8)),
    ("stack the bowls, red one on the bottom", (4, 5)),
    ("put the blue block at the bottom and the red block on top of it", (1, 0)),
    ("put the yellow block underneath the green block", (3, 2)),
    ("put the green block on the red block and the blue block on top of the green block", (0, 2, 1)),
])
def test_tower_order_words(text, tower):
    assert goals(text) == [Goal("tower", tower)]


def test_stack_a_and_b_is_one_tower():
    assert goals("stack the red block and the blue block into one tower") == [Goal("tower", (0, 1))]
    assert goals("stack the red block and the blue block") == [Goal("tower", (0, 1))]


def test_tower_positions_that_clash_are_refused():
    with pytest.raises(ParseError):
        parse("stack the blocks with red at the bottom and blue at the bottom", MIXED)


# -- typos ----------------------------------------------------------------------------------

def test_typos_are_corrected_within_the_edit_bound_and_recorded():
    r = parse("put the blokcs in a row", MIXED)
    assert r.goals.goals == (Goal("line", (0, 1, 2, 3)),)
    assert "'blokcs' read as 'blocks' (1 edit)" in r.notes
    assert goals("put the yelow star in front of the black phone") == [Goal("spatial", (13,), ("front",), 10)]


@pytest.mark.parametrize("word,targets,expect", [
    ("botl", {"bowl", "bottle"}, None),  # one edit to bowl, but bottle is closer in letters: a tie
    ("bled", {"blue", "red"}, None),  # two edits to each: beyond the bound
    ("yelow", {"yellow", "below"}, "yellow"),
    ("boxs", {"box", "boxes"}, "boxes"),
    ("cap", {"cup"}, None),  # three letters: only swapped letters are corrected
    ("teh", {"the"}, "the"),
])
def test_typo_bound_and_ties(word, targets, expect):
    assert correct_word(word, frozenset(targets))[0] == expect


def test_a_tied_typo_is_refused_naming_the_word():
    with pytest.raises(ParseError) as info:
        parse("put the botl in front of the red bowl", MIXED)
    assert "botl" in str(info.value)


# -- taxonomy -------------------------------------------------------------------------------

def test_category_words_name_their_members():
    assert goals("put the utensils in a line", KITCHEN) == [Goal("line", (4, 5, 6))]
    assert goals("line up the cutlery", KITCHEN) == [Goal("line", (4, 5, 6))]
    assert goals("put the fruit behind the basket", KITCHEN) == [Goal("spatial", (9, 10), ("behind",), 11)]
    assert goals("put the dishes in a circle", KITCHEN) == [Goal("circle", (0, 1, 2, 3))]


def test_users_extend_the_taxonomy_from_a_file(tmp_path):
    f = tmp_path / "cats.json"
    f.write_text(json.dumps([{"name": "tableware", "words": ["serving piece"], "members": ["plate", "mug"]}]))
    try:
        assert taxonomy.load_categories(f) == 1
        assert goals("put the serving pieces in a row", KITCHEN) == [Goal("line", (0, 1, 7, 8))]
    finally:
        taxonomy.unregister_user_categories()
    with pytest.raises(ParseError):
        parse("put the serving pieces in a row", KITCHEN)


# -- embedding guard ------------------------------------------------------------------------

def test_an_embedding_match_never_flips_a_direction():
    db = prior_database()
    with pytest.raises(ParseError) as info:
        db.match("farther from the robot than")  # its nearest key is "nearer to the robot than"
    assert "disagree" in str(info.value)
    assert goals("put the blue block farther from the robot than the red bowl") == [
        Goal("spatial", (1,), ("behind",), 4)]
