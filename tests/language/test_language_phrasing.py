"""Phrasings as people type them: pattern modifiers, phrasal verbs, colour comparisons, keep clauses.

Each rule lives in :mod:`lgmcts.language.discourse` (rewrites), :mod:`lgmcts.language.typos`
(ordinary words are never corrected) or :mod:`lgmcts.language.priors_db` (shape nouns).
"""

from __future__ import annotations

import pytest

from language_testkit import load_case_scenes

from lgmcts.errors import ParseError
from lgmcts.goals import Goal
from lgmcts.language import parse
from lgmcts.language.typos import correct_tokens

MIXED = load_case_scenes()["mixed"]  # blocks 0-3 (red blue green yellow), bowls 4-5, cups 6-8, ...


def goals(text, scene=MIXED):
    return sorted(parse(text, scene).goals.goals, key=lambda g: (g.pattern, g.objects))


# -- the typo corrector leaves ordinary English words alone ---------------------------------

@pytest.mark.parametrize("word,target", [("spaced", "stacked"), ("orderly", "order"), ("neat", "near"),
                                         ("loop", "look")])
def test_an_ordinary_word_is_never_corrected_to_a_lexicon_word(word, target):
    fixed, notes = correct_tokens(["put", word], frozenset({target, "put"}))
    assert fixed == ["put", word] and notes == []


def test_a_real_misspelling_is_still_corrected():
    assert correct_tokens(["stakced"], frozenset({"stacked"}))[0] == ["stacked"]


# -- modifiers before a pattern noun ----------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("put the blocks in an evenly spaced row", Goal("line", (0, 1, 2, 3))),
    ("arrange the cups into a nice orderly circle", Goal("circle", (6, 7, 8))),
    ("i'd like the bowls in a neat line please", Goal("line", (4, 5))),
    ("the cups should form a tidy ring", Goal("circle", (6, 7, 8))),
])
def test_modifiers_before_a_pattern_noun_leave_the_pattern_to_the_noun(text, want):
    assert goals(text) == [want]


def test_another_before_a_modified_pattern_noun():
    assert goals("line up the cups, then put the blocks in another evenly spaced row") == [
        Goal("line", (0, 1, 2, 3)), Goal("line", (6, 7, 8))]


def test_a_modifier_that_qualifies_no_pattern_noun_is_not_dropped():
    with pytest.raises(ParseError, match="neat"):
        parse("put the neat blocks in a row", MIXED)


# -- phrasal verbs ----------------------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("lay out the bowls in a row", Goal("line", (4, 5))),
    ("Lay out all the cups into a circle.", Goal("circle", (6, 7, 8))),
    ("set out the cups in an evenly spaced row", Goal("line", (6, 7, 8))),
    ("make a ring out of the cups", Goal("circle", (6, 7, 8))),
    ("make a neat row out of the blocks", Goal("line", (0, 1, 2, 3))),
    ("form a circle with the blocks", Goal("circle", (0, 1, 2, 3))),
    ("place the cups so that they form a circle", Goal("circle", (6, 7, 8))),
    ("put the blocks in a rectangular border", Goal("rectangle", (0, 1, 2, 3))),
    ("arrange the blocks as a rectangle outline", Goal("rectangle", (0, 1, 2, 3))),
])
def test_phrasal_verbs_and_shape_nouns(text, want):
    assert goals(text) == [want]


def test_forming_after_while_is_a_second_goal():
    assert goals("put the bowls in a line while forming a ring with the cups") == [
        Goal("circle", (6, 7, 8)), Goal("line", (4, 5))]


# -- colour comparisons -------------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    "put the other objects of the red block's colour in a row",
    "put the objects that match the red block's color in a row",
    "put the pieces that share the red block's colour in a row",
    "put everything coloured like the red block in a row",
])
def test_colour_comparisons_name_the_other_objects_of_that_colour(text):
    assert goals(text) == [Goal("line", (4, 12))]  # red bowl, red heart; never the red block itself


# -- relations to the robot ---------------------------------------------------------------------

def test_closer_to_the_robot_is_in_front_and_farther_is_behind():
    near = goals("put the yellow cup closer to the robot than the blue bowl")
    far = goals("put the yellow cup farther from the robot than the blue bowl")
    assert [(g.pattern, g.relation, g.objects, g.anchor) for g in near] == [("spatial", ("front",), (6,), 5)]
    assert [(g.pattern, g.relation, g.objects, g.anchor) for g in far] == [("spatial", ("behind",), (6,), 5)]


# -- keep clauses at the end ----------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    "put the blocks in an evenly spaced row, and leave the white cup alone",
    "make a neat row out of the blocks without moving the white cup",
])
def test_a_keep_clause_after_a_pattern_clause(text):
    assert goals(text) == [Goal("keep", (8,)), Goal("line", (0, 1, 2, 3))]


@pytest.mark.parametrize("text", ["make another circular loop out of the cups",
                                  "form another circular loop with the cups"])
def test_a_widened_shape_phrase_is_matched_without_its_verb_and_glue(text):
    r = parse(text, MIXED)
    assert list(r.goals.goals) == [Goal("circle", (6, 7, 8))]
    assert r.evidence[0].match.startswith("Sentence-BERT")  # no exact key: the embedding decided


@pytest.mark.parametrize("text", [
    "the blocks should form a row, and form a row with the cups",
    "put the blocks into a circle and make another neat ring with the cups",
])
def test_one_pattern_named_twice_with_objects_on_both_sides_is_two_goals(text):
    got = goals(text)  # never one goal of blocks and cups together
    assert len(got) == 2 and {g.objects for g in got} == {(0, 1, 2, 3), (6, 7, 8)}
