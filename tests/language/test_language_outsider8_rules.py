"""Unit tests of the eighth outsider round (issue 12, from the eighth outsider's misses): a pronoun that is
the reference object of a new step ("..., then put C behind it") after a clause with two phrases of its
number is refused naming both; "the only X"; a keep clause at the end of a run-on instruction; "stays
put"; result openers ("by the end", "the final layout should have"); polite leads ("would you mind",
"if it's not too much trouble"); text speak; size words between objects of one name.

The phrasings are new ones (tests/data/parse_cases_v10.jsonl has more), not the outsider's texts."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.bench.parse_eval import goals_agree

SCENES = load_case_scenes()
MIXED = SCENES["mixed"]
# mixed: red block 0, blue block 1, green block 2, yellow block 3, red bowl 4, blue bowl 5, yellow cup 6,
# green cup 7, white cup 8, white bottle 9, black phone 10, white phone 11, red heart 12, yellow star 13


def agree(text, want, scene=MIXED, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


# -- a pronoun as the reference object of a new step -----------------------------------------------------

@pytest.mark.parametrize("text", [
    "put the red heart behind the white bottle, then put the yellow star in front of it",
    "Put the red heart behind the white bottle and then place the yellow star left of it.",
    "put the red heart behind the white bottle. put the yellow star to the right of it",
    "put the red heart behind the white bottle and put the yellow star on it",
    "put the red heart behind the white bottle; then the yellow star to its left",
])
def test_a_pronoun_after_a_new_step_with_two_singular_phrases_is_refused_naming_both(text):
    msg = refusal_of(text, MIXED)
    assert "the red heart" in msg and "the white bottle" in msg


@pytest.mark.parametrize("text,want", [
    # a parallel clause without a verb or "then": the parallel reference object (every tester read it so)
    ("put the red heart behind the white bottle and the yellow star in front of it",
     [["spatial", [12], ["behind"], 9], ["spatial", [13], ["front"], 9]]),
    ("put the red heart left of the white bottle and the yellow star to its right",
     [["spatial", [12], ["left"], 9], ["spatial", [13], ["right"], 9]]),
    # one phrase of the pronoun's number in the clause before: no rival
    ("put the cups behind the white bottle, then put the yellow star in front of it",
     [["spatial", [6, 7, 8], ["behind"], 9], ["spatial", [13], ["front"], 9]]),
    ("pick up the red heart and put it behind the white bottle", [["spatial", [12], ["behind"], 9]]),
    # nothing new moved: the second relation of the same object
    ("put the red heart behind the white bottle and to the left of it", [["spatial", [12], ["left", "behind"], 9]]),
])
def test_unambiguous_pronouns_still_resolve(text, want):
    agree(text, want)


def test_two_plural_phrases_before_a_new_step_are_refused_too():
    msg = refusal_of("put the cups behind the bowls, then put the phones in front of them", MIXED)
    assert "the cups" in msg and "the bowls" in msg


# -- "the only X" -------------------------------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("put the only heart behind the white bottle", [["spatial", [12], ["behind"], 9]]),
    ("Move the only black thing in front of the red bowl.", [["spatial", [10], ["front"], 4]]),
    ("put the only cup that isn't yellow or green left of the star", [["spatial", [8], ["left"], 13]]),
    ("put the only block that is not a cube behind the star", None),  # no such noun: refused below
    ("put the star in front of the only white bottle", [["spatial", [13], ["front"], 9]]),
])
def test_the_only_x_resolves_when_the_description_fits_one_object(text, want):
    if want is None:
        refusal_of(text, MIXED)
        return
    agree(text, want)


@pytest.mark.parametrize("text,fits", [
    ("put the only red thing behind the star", ["red block (id 0)", "red bowl (id 4)", "red heart (id 12)"]),
    ("put the only phone behind the star", ["black phone (id 10)", "white phone (id 11)"]),
    ("put the only purple thing behind the star", ["no object"]),
])
def test_the_only_x_is_refused_naming_what_it_fits_when_that_is_not_one(text, fits):
    msg = refusal_of(text, MIXED)
    assert "only" in msg and all(f in msg for f in fits)


# -- clauses run on without punctuation ---------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("put the cups in a line put the heart behind the star and dont move the phones",
     [["line", [6, 7, 8]], ["spatial", [12], ["behind"], 13], ["keep", [10, 11]]]),
    ("the heart goes behind the star the white bottle goes left of the red bowl and don't touch the blue bowl",
     [["spatial", [12], ["behind"], 13], ["spatial", [9], ["left"], 4], ["keep", [5]]]),
    ("the heart goes in front of the star and the blue bowl stays put",
     [["spatial", [12], ["front"], 13], ["keep", [5]]]),
    ("line up the cups put the heart on the red block dont move the phones",
     [["line", [6, 7, 8]], ["tower", [0, 12]], ["keep", [10, 11]]]),
])
def test_run_on_clauses_are_read_one_by_one_and_the_keep_clause_as_keep(text, want):
    agree(text, want)


def test_a_pronoun_inside_a_run_on_sentence_is_refused_naming_the_readings():
    msg = refusal_of("put the heart behind the star put it in front of the white bottle", MIXED)
    assert "the heart" in msg and "the star" in msg


def test_a_run_on_start_needs_whole_clauses_on_both_sides():
    # "stack" | "the cups ..." would leave a tower without objects: the comma split reads it
    agree("stack the blocks, and put the white cup behind the star", [["tower", [0, 1, 2, 3]],
                                                                        ["spatial", [8], ["behind"], 13]],
          any_order=True)
    refusal_of("put the heart behind the star the cups", MIXED)  # "the cups" alone is no clause
    # "put in a row" | "the cups ..." is no whole clause: the pattern goes with the cups after it
    agree("put in a row the cups and put the heart behind the star",
          [["line", [6, 7, 8]], ["spatial", [12], ["behind"], 13]])


# -- result openers, polite leads, text speak ----------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("By the end, the heart should be behind the star.", [["spatial", [12], ["behind"], 13]]),
    ("the final layout should have the cups in a circle", [["circle", [6, 7, 8]]]),
    ("What I'd like to see at the end: the heart lying on the red block.", [["tower", [0, 12]]]),
    ("the heart resting on the red block", [["tower", [0, 12]]]),
    ("Would you mind putting the heart behind the star?", [["spatial", [12], ["behind"], 13]]),
    ("If it's not too much trouble, put the heart behind the star.", [["spatial", [12], ["behind"], 13]]),
    ("would you mind not touching the phones while you line up the cups",
     [["keep", [10, 11]], ["line", [6, 7, 8]]]),
    ("cn u put the heart behind the star thx", [["spatial", [12], ["behind"], 13]]),
])
def test_result_openers_polite_leads_and_text_speak(text, want):
    agree(text, want)


def test_a_described_support_inside_a_longer_clause_stays_a_description():
    # "the heart lying on the red block" names which heart here, never a tower of its own
    msg = refusal_of("put the heart lying on the red block behind the star", MIXED)
    assert "lying on the red block" in msg


@pytest.mark.parametrize("text", ["If the heart is red, put it behind the star.",
                                  "if it is not red put the heart behind the star"])
def test_a_real_condition_is_still_refused(text):
    assert "condition" in refusal_of(text, MIXED)


# -- size words ------------------------------------------------------------------------------------------

PARCELS = SCENES["post_office_counter"]  # brown parcels 0 (24x18x14 cm) and 1 (14x12x9 cm), white parcel 2
PICNIC = SCENES["picnic"]  # sandwich boxes: blue 0 and red 1 (14x10x6 cm), green 2 (12x8x5 cm)


@pytest.mark.parametrize("text,want", [
    ("put the bell on the big brown parcel", [["tower", [0, 12]]]),
    ("put the bell on the small brown parcel", [["tower", [1, 12]]]),
    ("put the bell in front of the smallest parcel", [["spatial", [12], ["front"], 1]]),
    ("put the larger brown parcel behind the scale", [["spatial", [0], ["behind"], 6]]),
])
def test_a_size_word_picks_the_clearly_largest_or_smallest(text, want):
    agree(text, want, PARCELS)


def test_a_size_word_is_refused_when_the_sizes_do_not_clearly_differ():
    msg = refusal_of("put the big sandwich box behind the thermos", PICNIC)
    assert "blue sandwich box (id 0)" in msg and "red sandwich box (id 1)" in msg
    agree("put the small sandwich box behind the thermos", [["spatial", [2], ["behind"], 9]], PICNIC)
    assert "one object" in refusal_of("put the big parcels in a row", PARCELS)


def test_a_size_word_that_begins_a_scene_name_stays_the_name():
    from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

    objs = (SceneObject(0, "mini fridge", "white", Box((0.1, 0.1, 0.1)), Pose2D(0.4, 0.0, 0.0)),
            SceneObject(1, "fridge", "white", Box((0.2, 0.2, 0.2)), Pose2D(0.6, 0.2, 0.0)),
            SceneObject(2, "cup", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.6, -0.2, 0.0)))
    scene = Scene(Workspace(), objs)
    agree("put the cup behind the mini fridge", [["spatial", [2], ["behind"], 0]], scene)
    agree("put the cup behind the big fridge", [["spatial", [2], ["behind"], 1]], scene)


def test_two_object_names_in_a_row_are_refused_as_a_list_without_its_comma():
    # "knife fork" was read as a kind of fork, and the knife silently dropped from the row
    kitchen = SCENES["kitchen"]
    msg = refusal_of("put the knife fork and spoon in a row", kitchen)
    assert "'knife fork'" in msg and "comma" in msg
    agree("put the knife, fork and spoon in a row", [["line", [4, 5, 6]]], kitchen)
    # "plant" is no whole name in the garden ("plant label"): "the plant pots" stay the pots
    agree("put the plant pots in a row", [["line", [0, 1, 2]]], SCENES["garden"])
