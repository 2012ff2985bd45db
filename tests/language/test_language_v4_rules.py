"""Unit tests of the fourth round of parser rules (issue 12, from the misses of the outsider case
set): the family of colour comparisons ("that matches X", "matching X", "goes with X"), elliptical
comparisons whose comparand is the other object of the clause ("the block of the same colour",
"the matching block"), a partitive after a pronoun ("one of them" = "one of all the X"), typo ties
resolved by grammar (a colour between a determiner and a noun), and tails saying the order is free.

The phrasings are new ones, not the texts of the case files."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.goals import Goal
from lgmcts.language.typos import correct_tokens

SCENES = load_case_scenes()
MIXED, LETTERS, TOYS, KITCHEN = SCENES["mixed"], SCENES["letters"], SCENES["toys"], SCENES["kitchen"]
# mixed: red block 0, blue block 1, green block 2, yellow block 3, red bowl 4, blue bowl 5, yellow cup 6,
# green cup 7, white cup 8, white bottle 9, black phone 10, white phone 11, red heart 12, yellow star 13
# letters: red A 0, green B 1, blue C 2, green heart 3, blue star 4, red triangle 5, ..., red block 9
# toys: ..., white heart 3, yellow heart 4, red star 5, black star 6, green block 7, ..., green bowl 11


def goals(text, scene=MIXED):
    return goals_of(text, scene)


def refused(text, scene=MIXED) -> str:
    return refusal_of(text, scene)


# -- the family of "same colour as" ---------------------------------------------------------

@pytest.mark.parametrize("phrase", [
    "that matches the heart", "which match the heart", "matching the heart", "that goes with the heart",
    "which matches the heart's colour", "that matches the heart in colour", "that has the colour of the heart",
    "in the colour of the heart", "coloured like the heart", "of the heart's colour",
    "which is the same colour as the heart", "with the same colour as the heart",
])
def test_every_wording_of_a_colour_comparison_names_the_object_of_that_colour(phrase):
    # the red bowl: the only bowl of the red heart's colour
    assert goals(f"move the bowl {phrase} to the right of the bottle") == [Goal("spatial", (4,), ("right",), 9)]


def test_a_match_with_an_ambiguous_or_colourless_comparand_is_refused():
    assert "ambiguous" in refused("put the block that matches the cup behind the phone")  # three cups
    assert "no object" in refused("move the bowl that matches the black phone left of the heart")  # no black bowl


# -- elliptical comparisons: the comparand is the other object of the clause ---------------------

@pytest.mark.parametrize("text", [
    "the heart goes in front of the bowl of the same colour",
    "set the heart in front of the bowl that has the same colour",
    "place the heart in front of the matching bowl",
    "the heart should sit in front of the bowl in the same shade",
    "put the heart in front of the same-coloured bowl",
    "put the heart in front of the bowl in a matching colour",
    "put the heart in front of the bowl coloured the same",
    "put the heart in front of the bowl that matches",
    "put the heart in front of the bowl which is of the same colour",
])
def test_an_elliptical_comparison_compares_with_the_other_object_of_the_clause(text):
    assert goals(text) == [Goal("spatial", (12,), ("front",), 4)]


def test_an_elliptical_comparison_in_a_later_clause_reads_only_its_own_clause():
    assert goals("line up the cups, then put the star left of the block of the same colour") == \
        [Goal("line", (6, 7, 8)), Goal("spatial", (13,), ("left",), 3)]
    assert goals("put the triangle to the left of the letter with the same colour", LETTERS) == \
        [Goal("spatial", (5,), ("left",), 0)]


def test_an_elliptical_comparison_with_two_possible_comparands_is_refused():
    msg = refused("put the heart and the star in front of the block with the same colour")
    assert "'the heart'" in msg and "'the star'" in msg


def test_an_elliptical_comparison_with_no_comparand_is_still_refused():
    assert "same" in refused("put the blocks of the same colour in a row")


@pytest.mark.parametrize("text", ["pick up the heart and put the bowl that matches it behind the bottle",
                                  "put the bowl that matches behind the heart"])
def test_a_comparison_through_a_pronoun_or_without_its_object_is_refused(text):
    # "it" may be the heart of the clause before, not the bottle of this one: never guessed
    refused(text)


# -- "one of them" --------------------------------------------------------------------------

@pytest.mark.parametrize("text, pattern, members", [
    ("line up all the cups, then put the black phone to the left of one of them", "line", (6, 7, 8)),
    ("arrange every block in a circle and set the star in front of any of them", "circle", (0, 1, 2, 3)),
])
def test_a_partitive_pronoun_after_all_x_takes_the_members(text, pattern, members):
    g = goals(text)
    assert g[0] == Goal(pattern, members)
    assert g[1].anchors == members and g[1].anchor is None


# -- typo ties resolved by grammar ------------------------------------------------------------

def test_a_tie_between_a_determiner_and_a_noun_is_the_colour():
    assert goals("move the white heart to the right of the balck star", TOYS) == \
        [Goal("spatial", (3,), ("right",), 6)]
    fixed, notes = correct_tokens(["a", "balck", "star"], frozenset({"back", "black", "star"}),
                                  colors=frozenset({"black"}), nouns=frozenset({"star"}))
    assert fixed == ["a", "black", "star"] and "only the colour fits" in notes[0]


@pytest.mark.parametrize("tokens", [["the", "balck", "of", "the", "star"],  # a direction fits: "the back of"
                                    ["move", "balck", "star"],                # no determiner before it
                                    ["the", "balck"]])                        # no noun after it
def test_a_tie_where_a_direction_word_could_fit_stays_refused(tokens):
    fixed, notes = correct_tokens(tokens, frozenset({"back", "black", "star", "move"}),
                                  colors=frozenset({"black"}), nouns=frozenset({"star"}))
    assert "balck" in fixed and "not corrected" in notes[0]


def test_without_context_words_a_tie_stays_refused():
    assert correct_tokens(["the", "balck", "star"], frozenset({"back", "black", "star"}))[0][1] == "balck"


# -- the order does not matter ----------------------------------------------------------------

@pytest.mark.parametrize("tail", [", it does not matter which one ends up on top", "; the order doesn't matter",
                                  " no matter which order", " in whatever order", ", don't matter which is first",
                                  " regardless of order", " in any order"])
def test_a_tail_saying_the_order_is_free_asks_for_nothing(tail):
    assert goals(f"pile the green and yellow blocks{tail}") == [Goal("tower", (2, 3))]


def test_a_free_order_tail_ends_at_its_clause():
    assert goals("stack the red and blue blocks, doesn't matter which is on top, and put the bottle behind the star") \
        == [Goal("tower", (0, 1)), Goal("spatial", (9,), ("behind",), 13)]


# -- a lateral and a depth relation to one anchor are one diagonal goal ----------------------
# (from the second outsider set's misses; new phrasings)


@pytest.mark.parametrize("text, relation", [
    ("move the red heart behind the blue bowl and to the right of it", ("right", "behind")),
    ("the yellow star goes left of the red bowl and in front of the red bowl", ("left", "front")),
])
def test_a_lateral_and_a_depth_relation_to_one_anchor_are_one_goal(text, relation):
    (g,) = goals(text)
    assert g.pattern == "spatial" and set(g.relation) == set(relation) and g.relation[0] in ("left", "right")


def test_relations_to_different_anchors_or_of_one_axis_stay_apart():
    two = goals("put the red heart behind the blue bowl and to the right of the red bowl")
    assert [(g.relation, g.anchor) for g in two] == [(("behind",), 5), (("right",), 4)]
    other = goals("put the red heart behind the blue bowl and the yellow star to the left of it")
    assert len(other) == 2


@pytest.mark.parametrize("text, ids", [
    ("stack the three cups, any order is fine", (6, 7, 8)),
    ("pile up the bowls in no particular order", (4, 5)),
    ("stack the red and blue blocks; the order is up to you", (0, 1)),
    ("build a tower from the cups, whichever order works", (6, 7, 8)),
])
def test_more_tails_saying_the_order_is_free_ask_for_nothing(text, ids):
    (g,) = goals(text)
    assert g.pattern == "tower" and set(g.objects) == set(ids)
