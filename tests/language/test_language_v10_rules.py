"""Unit tests of the tenth language round (issue 12): descriptions the scene does not record, reasons and
chat sentences, alternatives turned down, "except" after joined groups, order words in a line.

Each rule is tested both ways: where it reads the words, and where reading them could pick something else
(there it must refuse, naming what it could not tell apart). The phrasings are new ones, not the texts of
parse_cases_v9.jsonl.
"""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.bench.parse_eval import goals_agree
from lgmcts.language import parse

SCENES = load_case_scenes()
CAMP = SCENES["camping"]
# camping: green lantern 0, blue mug 1, red mug 2, blue mug 3, gray stove 4, black pot 5, red pot 6,
# red matchbox 7, yellow matchbox 8, blue water bottle 9, green water bottle 10, black flashlight 11, white plate 12


def agree(text, want, scene=CAMP, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


# -- descriptions the scene does not record --------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("put the steel pots in a row", [["line", [5, 6]]]),
    ("put the glass plate in front of the stove", [["spatial", [12], ["front"], 4]]),
    ("move the red enamel pot behind the plate", [["spatial", [6], ["behind"], 12]]),
    ("put the tiny flashlight left of the lantern", [["spatial", [11], ["left"], 0]]),  # one flashlight
    ("put the small red mug on the plate", [["tower", [12, 2]]]),
])
def test_a_material_or_look_word_before_a_scene_noun_is_dropped(text, want):
    agree(text, want)


def test_the_dropped_word_is_recorded_in_the_notes():
    notes = " ".join(parse("put the steel pots in a row", CAMP).notes)
    assert "'steel' dropped" in notes


@pytest.mark.parametrize("text,word", [
    ("put the big mug behind the stove", "big"),        # three mugs: which one is big?
    ("line up the clean mugs", "clean"),                # a plural state word may single some out
    ("put the heavy pot behind the plate", "heavy"),
])
def test_a_size_or_state_word_that_could_select_is_refused_naming_the_candidates(text, word):
    msg = refusal_of(text, CAMP)
    assert f"'{word}'" in msg and "could single out" in msg


def test_two_descriptions_that_share_objects_are_refused_but_a_colour_tells_them_apart():
    assert "cannot tell these objects apart" in refusal_of("put the old pot behind the new pot", CAMP)
    agree("put the new red mug behind the old black pot", [["spatial", [2], ["behind"], 5]])


def test_a_material_word_that_is_part_of_a_scene_name_is_never_dropped():
    sewing = SCENES["sewing"]  # the sewing scene has an object called "tin"
    agree("put the thimble behind the tin", [["spatial", [9], ["behind"], 8]], sewing)
    agree("put the metal thimble behind the tin", [["spatial", [9], ["behind"], 8]], sewing)


def test_a_description_before_a_generic_noun_is_refused():
    refusal_of("put the plastic things in a line", CAMP)  # the word is all that says which things


# -- reasons, purposes and chat sentences ----------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("stack the pots so we have more room", [["tower", [5, 6]]]),
    ("put the plate behind the stove because the kids are coming", [["spatial", [12], ["behind"], 4]]),
    ("Because it's windy, put the lantern left of the stove.", [["spatial", [0], ["left"], 4]]),
    ("line up the matchboxes in order to free up the table", [["line", [7, 8]]]),
])
def test_a_reason_that_asks_for_nothing_is_dropped(text, want):
    agree(text, want, any_order=True)


def test_a_reason_with_a_keep_word_is_refused():
    refusal_of("put the plate behind the stove because the kids keep bumping it", CAMP)  # 'keep': never dropped


def test_a_reason_that_places_other_objects_is_refused():
    msg = refusal_of("stack the pots so that the mugs can go on the plate", CAMP)
    assert "reason" in msg


def test_a_result_clause_about_the_moved_objects_is_still_read():
    agree("move the flashlight so that it is behind the plate", [["spatial", [11], ["behind"], 12]])


def test_so_before_a_request_is_a_sentence_boundary():
    agree("the lantern is fragile, so leave it where it is", [["keep", [0]]])


@pytest.mark.parametrize("text,want", [
    ("hi! we're off to the lake tomorrow. put the water bottles in a line", [["line", [9, 10]]]),
    ("Thanks so much. Stack the pots. You're the best!", [["tower", [5, 6]]]),
    ("evening, stack the pots", [["tower", [5, 6]]]),
    ("The pots are a mess. Stack them.", [["tower", [5, 6]]]),
    ("the red mug is the nicest. Put it behind the stove.", [["spatial", [2], ["behind"], 4]]),
    ("the lantern is mine. stack the pots and the lantern.", [["tower", [0, 5, 6]]]),
])
def test_a_chat_sentence_is_skipped_when_other_sentences_give_goals(text, want):
    agree(text, want, any_order=True)


@pytest.mark.parametrize("text", [
    "The stove is hot. Stack the pots.",            # about the stove, which no clause names again
    "The red mug is chipped. Line up the mugs.",    # the red mug is among the mugs: keep it out?
    "the red mug is the nicest. Put the blue mugs behind the stove.",
])
def test_a_statement_about_an_object_no_clause_names_again_is_refused(text):
    assert "asks for nothing" in refusal_of(text, CAMP)


def test_chat_alone_is_no_goal_and_a_fragment_is_no_chat():
    refusal_of("what a lovely day it is.", CAMP)
    refusal_of("Stack the pots. The kettles too.", CAMP)  # a fragment of a request, never skipped


# -- alternatives turned down ----------------------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("put the plate behind the lantern rather than the stove", [["spatial", [12], ["behind"], 0]]),
    ("line up the matchboxes instead of stacking them", [["line", [7, 8]]]),
    ("stack not the mugs but the pots", [["tower", [5, 6]]]),
    ("put the plate left of, not right of, the stove", [["spatial", [12], ["left"], 4]]),
    ("put the black pot, and not the red one, behind the stove", [["spatial", [5], ["behind"], 4]]),
])
def test_an_alternative_turned_down_is_dropped(text, want):
    agree(text, want, any_order=True)


def test_a_turned_down_member_of_the_group_is_refused_naming_both_readings():
    msg = refusal_of("put the pots behind the stove, not the red one", CAMP)
    assert "out of the objects named before it" in msg and "must not move" in msg


def test_do_not_before_but_stays_a_negation():
    refusal_of("do not stack the pots but the mugs", CAMP)


# -- "except" after joined groups, order words in a line -------------------------------------------------

def test_except_after_two_joined_groups_is_refused_naming_both_readings():
    msg = refusal_of("put all the matchboxes and pots except the red ones in a row", CAMP)
    assert "could leave out" in msg
    refusal_of("put the matchboxes and the pots in a row, except the red ones", CAMP)  # late: refused too


def test_except_after_one_group_is_still_read():
    agree("line up the mugs except the red one, and stack the pots", [["line", [1, 3]], ["tower", [5, 6]]],
          any_order=True)


@pytest.mark.parametrize("text", [
    "put the mugs in a circle with the red one in the middle",
    "line up the water bottles, green first",
    "put the matchboxes and the pots in a row alternately",  # was absorbed into the pattern phrase
    "put the pots in a descending line",
])
def test_order_words_in_a_line_or_circle_are_refused_never_a_tower(text):
    assert "keeps no order" in refusal_of(text, CAMP)


# -- ordinal words in a noun phrase ----------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    "put the first two mugs in a line",        # was read as the two lowest ids
    "put the first of the mugs behind the stove",  # was read as all the mugs ("first" a filler)
    "move the next pot behind the plate",
])
def test_an_ordinal_in_a_noun_phrase_is_refused(text):
    assert "order the scene does not have" in refusal_of(text, CAMP)


def test_first_as_a_sequence_word_is_still_read():
    agree("first put the mugs in a line", [["line", [1, 2, 3]]])
    agree("put the mugs in a line first", [["line", [1, 2, 3]]])
