"""Unit tests of the seventh round of parser rules (issue 12, from the misses of the fifth outsider set
and the families of parse_cases_v7.jsonl): "its/their colour", "B on it" after "A and", "the blue one"
of a kind that has another colour, colour post-modifiers ("whose colour is X", "coloured X", "in X"),
keep clauses in polite questions and "no need to move X", and colour words that are also scene nouns
("an orange").

The phrasings are new ones, not the texts of the case files; each family has cases that must still be
refused (the parser names the readings it will not choose between)."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of as _refusal_of

from lgmcts.bench.parse_eval import goals_agree

SCENES = load_case_scenes()
MIXED, BOARD, BAKERY, FRUIT, SEWING, OFFICE = (SCENES[n] for n in ("mixed", "boardgame", "bakery", "fruitstall",
                                                                    "sewing", "office"))
# mixed: red block 0, blue block 1, green block 2, yellow block 3, red bowl 4, blue bowl 5, yellow cup 6,
# green cup 7, white cup 8, white bottle 9, black phone 10, white phone 11, red heart 12, yellow star 13
# boardgame: red pawns 0 1, blue pawns 2 3, green pawn 4, yellow pawn 5, white dice 6 7, red die 8,
# blue card deck 9, gold coins 10 12 (12 on the deck), silver coin 11, hourglass 13, dice cup 14, score pad 15
# bakery: ..., silver tray 8, pink cupcake 9 (on the tray), loaf 10, white box 13, cookie 14 (on the box)
# fruitstall: apples 0 (red) 1 (green) 2 (red), oranges 3 4 (orange), lemon 5, banana 6, crate 7, pear 8 (on
# the crate), basket 9, melon 10, plums 11 13 (purple), scale 12
# sewing: spools 0 (red) 1 (blue) 2 (red), pincushion 3, scissors 4, buttons 5 (white) 6 (black) 7 (white),
# blue tin 8, thimble 9 (on the tin), tape measure 10, needle case 11, pin box 12, bobbin 13


def refusal_of(text, scene=MIXED):
    return _refusal_of(text, scene)


def agree(text, want, scene=MIXED, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


# -- "its colour" / "their colour" -----------------------------------------------------------------

@pytest.mark.parametrize("phrase", ["of its colour", "in its colour", "that match its colour", "sharing its colour",
                                    "with its colour", "that have its color"])
def test_its_colour_is_the_colour_of_the_phrase_before_the_narrowed_one(phrase):
    agree(f"put the red die in a line with the pawns {phrase}", [["line", [0, 1, 8]]], BOARD)


@pytest.mark.parametrize("phrase", ["of the same colour as it", "that are the same colour as it", "that are its colour"])
def test_the_same_colour_as_it_is_its_colour(phrase):
    agree(f"put the red die in a line with the pawns {phrase}", [["line", [0, 1, 8]]], BOARD)


def test_as_it_is_stays_a_keep_tail_next_to_the_same_colour_as_it():
    agree("leave the deck as it is and line up the pawns with the same colour as it", [["keep", [9]], ["line", [2, 3]]],
          BOARD)


def test_their_colour_takes_a_plural_phrase():
    agree("put the red pawns in a line with the die that shares their colour", [["line", [0, 1, 8]]], BOARD)


def test_its_colour_never_refers_to_the_phrase_it_narrows():
    # "the pawns of its colour" with nothing singular before "the pawns": refused, not the pawns' own colours
    assert "its colour" in refusal_of("put the pawns of its colour in a line", BOARD)


def test_its_colour_with_two_singular_phrases_of_different_colours_is_refused():
    msg = refusal_of("put the star in a line with the heart and the blocks of its colour")
    assert "'the star'" in msg and "'the heart'" in msg


def test_its_colour_of_a_phrase_that_names_no_definite_object_is_refused():
    refusal_of("put one pawn in a line with the dice of its colour", BOARD)


# -- "A and B on it" -------------------------------------------------------------------------------

@pytest.mark.parametrize("text", ["leave the box and the cookie on it alone", "don't touch the box or the cookie on it",
                                  "keep the box and the cookie sitting on it where they are",
                                  "do not move the box nor the cookie on top of it"])
def test_b_on_it_after_a_and_is_what_stands_on_a(text):
    agree(text, [["keep", [13, 14]]], BAKERY)


def test_on_it_with_nothing_standing_on_a_stays_a_tower_or_a_refusal():
    # the cupcake stands on the tray, not on the box: no description, the clause reader decides
    with pytest.raises(Exception):
        goals_of("leave the box and the cupcake on it alone", BAKERY)


def test_the_b_on_it_narrows_b_to_the_one_standing_on_a():
    agree("don't move the deck or the coin on it, just line up the pawns",
          [["keep", [9, 12]], ["line", [0, 1, 2, 3, 4, 5]]], BOARD)


# -- "the blue one": a kind with another colour ----------------------------------------------------

def test_the_blue_one_is_not_a_kind_whose_members_are_all_blue():
    # the tin is the only tin (blue): "the blue one" singles out a blue spool, not the tin
    agree("put the red spools left of the tin and the blue one right of it",
          [["spatial", [0, 2], ["left"], 8], ["spatial", [1], ["right"], 8]], SEWING)


def test_the_blue_one_of_two_kinds_with_several_colours_is_refused():
    msg = refusal_of("line up the red block and the red bowl, then put the blue one left of the star")
    assert "blue block" in msg and "blue bowl" in msg


# -- colour post-modifiers -------------------------------------------------------------------------

@pytest.mark.parametrize("phrase", ["whose colour is white", "whose color is white", "coloured white",
                                    "colored white", "in white", "that is coloured white", "thats coloured white",
                                    "with the colour white", "of colour white", "that are white in colour",
                                    "coloured in white", "that have a white colour", "in the colour white"])
def test_a_colour_after_the_noun_narrows_it(phrase):
    agree(f"put the buttons {phrase} in a row", [["line", [5, 7]]], SEWING)


def test_whose_colour_is_not_removes_that_colour():
    agree("put the spools whose colour is not blue in a row", [["line", [0, 2]]], SEWING)


def test_in_a_colour_before_a_noun_or_an_order_is_no_post_modifier():
    refusal_of("stack the blocks in red, blue, green order")  # an order of colours, never "the red, blue, green blocks"
    refusal_of("put the cups in red bowls")  # the colour of another noun


def test_in_a_coloured_pattern_does_not_narrow_the_objects():
    agree("put the cups in a white circle", [["circle", [6, 7, 8]]])  # as before this round: the circle's colour


def test_a_colour_post_modifier_that_matches_nothing_is_refused():
    refusal_of("put the buttons whose colour is purple in a row", SEWING)


# -- keep clauses --------------------------------------------------------------------------------

@pytest.mark.parametrize("lead", ["no need to move", "there's no need to touch", "dont bother moving",
                                  "you don't need to move", "there is no need for you to move", "you need not move"])
def test_no_need_to_move_x_is_a_keep_goal(lead):
    agree(f"{lead} the bottle, just stack the cups", [["keep", [9]], ["tower", [6, 7, 8]]], any_order=True)


@pytest.mark.parametrize("text", ["could you leave the bottle alone and stack the cups?",
                                  "can you keep the bottle still while you stack the cups",
                                  "would you keep the bottle where it is pls, and stack the cups",
                                  "you can leave the bottle alone and stack the cups"])
def test_a_keep_clause_inside_a_polite_question(text):
    agree(text, [["keep", [9]], ["tower", [6, 7, 8]]], any_order=True)


@pytest.mark.parametrize("text", ["no need to stack the cups, just line up the blocks",
                                  "no need to move the bottle to the left",
                                  "can you keep the cups in a line?",
                                  "there is no bottle, stack the blocks"])
def test_negations_and_keeps_that_are_no_keep_goal_are_still_refused(text):
    refusal_of(text)


def test_can_as_an_object_is_not_a_polite_question():
    agree("can you keep the can still and stack the cubes", [["keep", [10]], ["tower", [0, 1]]], SCENES["synonyms"],
          any_order=True)


# -- colour words that are scene nouns -------------------------------------------------------------

@pytest.mark.parametrize("text, want", [
    ("put the lemon behind an orange", [["spatial", [5], ["behind"], [3, 4]]]),
    ("put an orange and the lemon in a line", [["line", [3, 5]]]),
    ("stack an orange on the crate", [["tower", [7, 3]]]),
])
def test_a_colour_word_with_no_noun_after_it_is_the_scene_noun(text, want):
    agree(text, want, FRUIT)


def test_the_orange_with_two_oranges_is_still_ambiguous():
    assert "ambiguous" in refusal_of("put the orange behind the crate", FRUIT)


def test_a_colour_with_no_such_noun_in_the_scene_is_still_refused():
    refusal_of("put the star left of an orange", OFFICE)  # an orange block and an orange bowl, no fruit


# -- pronouns across an id list ----------------------------------------------------------------------

def test_it_after_the_other_x_skips_the_ids_written_for_them():
    # "the other spools" becomes "objects 0 , 2": its comma ends no clause
    agree("put the blue spool behind the tin and the other spools in front of it",
          [["spatial", [1], ["behind"], 8], ["spatial", [0, 2], ["front"], 8]], SEWING)


def test_a_colour_word_that_could_also_be_another_object_of_that_colour_is_refused():
    # an orange fruit and an orange block: "the orange" may be the fruit or the block ("the orange [block]")
    from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
    objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
                 for i, (n, c) in enumerate([("orange", "orange"), ("block", "orange"), ("block", "blue")]))
    msg = refusal_of("put the blue block left of an orange", Scene(Workspace(), objs))
    assert "orange block (id 1)" in msg and "orange orange (id 0)" in msg


def test_a_pronoun_skips_a_closer_phrase_of_the_other_number_when_one_phrase_agrees():
    # "it" after "left of": the spools (several) cannot be "it", the tin is the only singular phrase
    agree("put the buttons behind the tin, line up the spools and put the bobbin left of it",
          [["spatial", [5, 6, 7], ["behind"], 8], ["line", [0, 1, 2]], ["spatial", [13], ["left"], 8]], SEWING)


def test_a_pronoun_with_two_phrases_of_its_number_behind_a_closer_other_one_is_refused():
    msg = refusal_of("put the pincushion left of the tin, then line up the spools and put the bobbin behind it", SEWING)
    assert "'the pincushion'" in msg and "'the tin'" in msg
