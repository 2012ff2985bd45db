"""Unit tests of the fifth round of parser rules (issue 12, from the misses of the second outsider
set and the phrasing families of parse_cases_v4.jsonl): hedges before a relation, modal requests,
"neither A nor B", members joined by "together with", "the same X", "on top of that", a tower
position that names a listed object again, a typo tie before "of", "stack A and B into a tower",
and a tower and a relation in one clause.

The phrasings are new ones, not the texts of the case files; each family has cases that must
still be refused."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.bench.parse_eval import goals_agree

SCENES = load_case_scenes()
MIXED, OFFICE, KITCHEN, FIG5, TOYS = (SCENES[n] for n in ("mixed", "office", "kitchen", "fig5", "toys"))
# mixed: red block 0, blue block 1, green block 2, yellow block 3, red bowl 4, blue bowl 5, yellow cup 6,
# green cup 7, white cup 8, white bottle 9, black phone 10, white phone 11, red heart 12, yellow star 13
# office: red mug 0, blue mug 1, green mug 2, black phone 3, silver phone 4, orange block 5, purple block 6,
# orange bowl 7, yellow star 8, blue plate 9, white bottle 10, green heart 11, red block 12, yellow block 13
# kitchen: white plate 0, blue plate 1, red bowl 2, white bowl 3, ..., apple 9, banana 10, basket 11
# fig5: blocks red 0, yellow 1, blue 2, green 3; bottles white 4, green 9, blue 10; boxes yellow 5, red 6,
# blue 13, green 14; phones black 7, white 8
# toys: ..., green block 7, white block 8, pink block 9, red cup 10, green bowl 11


def agree(text, want, scene=MIXED, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


# -- hedges: how far, never where --------------------------------------------------------------

@pytest.mark.parametrize("hedge", ["a tiny bit", "somewhat", "approximately", "a little", "more or less",
                                   "just a bit", "a few centimetres"])
def test_a_hedge_before_a_relation_is_dropped(hedge):
    agree(f"put the heart {hedge} behind the star", [["spatial", [12], ["behind"], 13]])
    agree(f"place the star {hedge} to the right of the bottle", [["spatial", [13], ["right"], 9]])


def test_a_hedged_second_relation_to_the_same_anchor_is_one_diagonal_goal():
    agree("set the star behind the white bottle, slightly to the left of it",
          [["spatial", [13], ["left", "behind"], 9]])
    agree("the green mug goes in front of the basket, over on its left", [["spatial", [7], ["left", "front"], 11]],
          KITCHEN)


@pytest.mark.parametrize("text", [
    "put the little cup left of the bottle",  # a size word is no hedge: it could single one cup out
    "put the star a bit more to the left",  # no reference object
    "put the star a little in the bowl",  # a hedge before no relation
])
def test_words_that_are_no_hedge_are_still_refused(text):
    refused = refusal_of(text, MIXED)
    assert refused


# -- modal requests ------------------------------------------------------------------------------

def test_a_request_with_a_modal_is_the_plain_request():
    agree("the yellow cup has to be behind the red bowl", [["spatial", [6], ["behind"], 4]])
    agree("would you be so good as to stack the red block on the blue block", [["tower", [1, 0]]])
    agree("the phones need to be in a row", [["line", [10, 11]]])


# -- neither ... nor -----------------------------------------------------------------------------

def test_neither_nor_of_colours_removes_both():
    agree("put the blocks that are neither red nor green in a line", [["line", [1, 3]]])
    agree("put the cup which is neither white nor green behind the star", [["spatial", [6], ["behind"], 13]])


def test_neither_nor_that_leaves_several_or_names_objects_is_refused():
    assert "ambiguous" in refusal_of("put the box that is neither yellow nor red in front of the banana", FIG5)
    refusal_of("move neither the cup nor the bowl", MIXED)


# -- members joined by "with" ------------------------------------------------------------------

def test_members_joined_by_together_with_or_along_with():
    agree("line up the plates along with the basket", [["line", [0, 1, 11]]], KITCHEN)
    agree("put the bowls in a circle together with the heart and the star", [["circle", [4, 5, 12, 13]]])
    agree("arrange the mugs in a row, with the bottle too", [["line", [0, 1, 2, 10]]], OFFICE)


def test_with_that_names_a_patterns_own_members_or_a_place_is_not_joined():
    # "another line with the phones" is a second line, never the phones in the first one
    agree("put the cups into a row and make another row with the phones", [["line", [6, 7, 8]], ["line", [10, 11]]])
    refusal_of("make a line of the cups with the bottle in front of them", MIXED)
    refusal_of("put the cups in a circle with the heart", MIXED)  # the heart in the circle, or its centre?


# -- "the same X" --------------------------------------------------------------------------------

def test_the_same_x_is_the_one_x_named_before():
    agree("put the banana behind the red bowl, then put the apple left of the same bowl",
          [["spatial", [10], ["behind"], 2], ["spatial", [9], ["left"], 2]], KITCHEN)
    agree("put the heart in front of the white bottle and the star behind that same bottle",
          [["spatial", [12], ["front"], 9], ["spatial", [13], ["behind"], 9]])
    agree("put the star to the left of the blue plate, then the heart to the right of the very same plate",
          [["spatial", [8], ["left"], 9], ["spatial", [11], ["right"], 9]], OFFICE)


def test_the_same_x_with_two_or_no_candidates_or_a_chosen_anchor_is_refused():
    assert "could be any of" in refusal_of(
        "put the heart left of the green cup and the star right of the yellow cup, then the bottle behind the "
        "same cup", MIXED)
    refusal_of("put the bottle behind the same phone", MIXED)
    refusal_of("put the heart behind one cup and the star in front of the same cup", MIXED)


# -- "on top of that" ----------------------------------------------------------------------------

def test_on_top_of_that_is_the_object_placed_last():
    agree("set the yellow block onto the red block, and then the purple block onto that", [["tower", [12, 13, 6]]],
          OFFICE)
    agree("the green block goes on the pink block and the white block on top of that one", [["tower", [9, 7, 8]]],
          TOYS)


def test_on_top_of_that_without_an_object_placed_before_is_refused():
    refusal_of("put the red block on top of that", MIXED)
    refusal_of("line up the cups and put the star on top of that", MIXED)


# -- a tower position naming a listed object again ----------------------------------------------

def test_a_position_word_with_a_colour_names_the_listed_object():
    agree("stack the green block and the red block, red on top", [["tower", [3, 0]]], FIG5)
    agree("make a tower of the yellow block and the blue block with the blue one at the bottom", [["tower", [2, 1]]],
          FIG5)


def test_a_position_colour_that_fits_two_listed_objects_is_refused():
    assert "could be any of" in refusal_of("stack the blue block and the blue box, blue at the bottom", FIG5)


# -- typos before "of" -----------------------------------------------------------------------------

def test_a_typo_tie_before_of_goes_to_the_side_against_a_verb():
    agree("move the star lft of the red bowl", [["spatial", [13], ["left"], 4]])
    agree("put the star to the right off the bottle", [["spatial", [13], ["right"], 9]])


def test_a_typo_tie_before_of_against_a_colour_stays_refused():
    refusal_of("put the star to the balck of the red bowl", MIXED)  # 'back' or 'black'


# -- towers named as one -------------------------------------------------------------------------

def test_stack_a_and_b_into_a_tower_is_one_tower():
    agree("pile the blue block and the green block into one stack", [["tower", [1, 2]]], any_order=True)
    agree("stack the red block, the blue block and the yellow block into a tower", [["tower", [0, 1, 3]]],
          any_order=True)


def test_a_second_verb_still_makes_a_second_tower():
    agree("stack the cups and stack the blocks into a tower", [["tower", [6, 7, 8]], ["tower", [0, 1, 2, 3]]],
          any_order=True)
    agree("stack the cups and put the blocks into a tower", [["tower", [6, 7, 8]], ["tower", [0, 1, 2, 3]]],
          any_order=True)  # 'put' is a second request, never one tower of cups and blocks


# -- a tower and a relation in one clause ----------------------------------------------------------

def test_a_tower_and_a_relation_in_one_clause_are_two_goals():
    agree("place the blue block on the yellow block and put the star behind the red bowl",
          [["tower", [3, 1]], ["spatial", [13], ["behind"], 4]])
    got = goals_of("put the green block on the red block and put the heart in front of it", MIXED)
    assert any(g.pattern == "tower" and list(g.objects) == [0, 2] for g in got)
    assert all(list(g.objects) == [12] for g in got if g.pattern == "spatial")  # never the green block too


# -- second round: objects added with "too", conditions, comparatives, slips --------------------------

def test_an_object_added_with_too_after_the_reference_object_moves_as_well():
    agree("place the heart in front of the red bowl and the star as well", [["spatial", [12, 13], ["front"], 4]])
    agree("the red mug goes left of the plate, and the blue mug too", [["spatial", [0, 1], ["left"], 9]], OFFICE)


def test_too_after_a_second_request_is_no_extra_mover():
    agree("put the heart behind the bottle and line up the cups too",
          [["spatial", [12], ["behind"], 9], ["line", [6, 7, 8]]])


@pytest.mark.parametrize("text", ["stack the cups, if you could", "if possible, stack the cups",
                                  "stack the cups if you don't mind"])
def test_a_polite_if_asks_for_nothing(text):
    agree(text, [["tower", [6, 7, 8]]], any_order=True)


@pytest.mark.parametrize("text", ["stack the cups if the bottle is white", "if there is room, line up the phones",
                                  "put the heart behind the star if it fits"])
def test_a_condition_is_refused(text):
    assert "condition" in refusal_of(text, MIXED)


def test_a_comparative_of_a_side_is_that_side():
    agree("move the heart farther to the right than the bottle", [["spatial", [12], ["right"], 9]])
    agree("the star should end up more to the left than the red bowl", [["spatial", [13], ["left"], 4]])


def test_slips_of_in_front_and_commas_around_an_exclusion():
    agree("set the heart infrnt of the bottle", [["spatial", [12], ["front"], 9]])
    agree("put the blocks, apart from the green one, behind the bottle", [["spatial", [0, 1, 3], ["behind"], 9]])


@pytest.mark.parametrize("verb", ["pop", "stick", "plonk", "shove", "park", "nudge"])
def test_placement_verbs_with_a_relation(verb):
    agree(f"{verb} the heart behind the bottle", [["spatial", [12], ["behind"], 9]])


def test_a_placement_verb_without_a_place_is_still_refused():
    refusal_of("chuck the heart", MIXED)
    refusal_of("throw the heart behind the bottle", MIXED)  # 'throw' is no placement verb here


# -- third round: "do the same with X", "both", "everything else" after "A on B" ---------------------

def test_do_the_same_with_x_repeats_the_clause_before_for_x():
    agree("move the heart in front of the bottle and then do the same for the star",
          [["spatial", [12], ["front"], 9], ["spatial", [13], ["front"], 9]])
    agree("put the cups in a circle. The same with the blocks.", [["circle", [6, 7, 8]], ["circle", [0, 1, 2, 3]]])


def test_do_the_same_without_a_clause_before_is_refused():
    refusal_of("do the same with the heart", MIXED)


def test_both_after_two_joined_objects_is_dropped_but_not_after_three():
    agree("the white cup and the bottle both go to the right of the heart", [["spatial", [8, 9], ["right"], 12]])
    refusal_of("the white cup, the bottle and the star both go right of the heart", MIXED)


def test_everything_else_after_a_on_b_keeps_neither_of_them():
    got = goals_of("put the blue block on the green block and leave everything else alone", MIXED)
    kept = {i for g in got if g.pattern == "keep" for i in g.objects}
    assert kept == set(range(14)) - {1, 2}


# -- a distance to an object is no side ---------------------------------------------------------------

@pytest.mark.parametrize("text", ["put the heart closer to the star", "bring the star nearer to the bottle",
                                  "move the heart further from the star", "the star goes farther away from the cups"])
def test_closer_to_an_object_is_refused_never_read_as_front_or_behind(text):
    assert "how near" in refusal_of(text, MIXED)


def test_closer_to_the_viewer_than_an_object_is_still_a_side():
    agree("put the heart closer to me than the star", [["spatial", [12], ["front"], 13]])
    agree("put the heart further from the robot than the star", [["spatial", [12], ["behind"], 13]])


def test_on_top_of_that_after_one_anaphora_points_at_the_last_placed():
    agree("put the red block on the blue one, then the green one on top of that, and the yellow one on top of that",
          [["tower", [1, 0, 2, 3]]])
