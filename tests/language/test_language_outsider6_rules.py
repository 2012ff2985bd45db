"""Unit tests of the rules made after the sixth outsider set, in phrasings of their own: the anchor
named among the moved objects is refused ("itself"), never silently dropped from them."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.goals import Goal

SCENES = load_case_scenes()
PICNIC, BATH, PHARMACY, DINNER = SCENES["picnic"], SCENES["bathroom"], SCENES["pharmacy"], SCENES["dinner"]
# picnic: sandwich boxes blue 0, red 1, green 2 (on 0), apples red 3, green 4, red 5, cups red 6, blue 7,
#   white 8, white 13 (on plate 11), thermos 9, plates white 10, blue 11, banana 12
# bathroom: soap bars white 0, green 1, pink 2 (on 0), toothbrush cups blue 3, white 4, bottles blue 5,
#   white 6, green 7, jars white 8, yellow 9, towels blue 10, white 11, green 12 (on 11), razor 13, sponge 14
# pharmacy: pill bottles orange 0, 1, white 2, green 14 (on 3), boxes white 3, blue 4, red 5 (on 4),
#   tubes white 6, red 7, jars blue 8, white 9, inhaler 10, paper bag 11, spray bottle 12, bell 13


def spatial(objects, rel, anchor):
    return Goal("spatial", tuple(objects), relation=(rel,), anchor=anchor)


@pytest.mark.parametrize("text, scene", [
    ("move the razor, the sponge and the white jar behind the sponge", BATH),
    ("could you put the white jar and the green bottle to the right of the green bottle?", BATH),
    ("set the red tube and the white tube in front of the red one", PHARMACY),
    ("put the inhaler and the bell on top of the bell", PHARMACY),
    ("the thermos and the banana go to the left of the banana", PICNIC),
])
def test_an_anchor_named_among_the_moved_objects_is_refused(text, scene):
    assert "itself" in refusal_of(text, scene)


@pytest.mark.parametrize("text", [
    "put the towels behind the blue towel",
    "put the jars and the sponge in front of the yellow jar",
    "could u move all the soap bars to the left of the green soap bar",
])
def test_a_group_word_that_includes_a_definite_anchor_is_refused_naming_the_others(text):
    # the seventh outsider labelled "put the mugs in front of the red mug" a refusal ("itself"); no blind
    # tester expected "the other mugs"; the refusal names that reading
    message = refusal_of(text, BATH)
    assert "itself" in message and "the others" in message


def test_a_group_word_with_the_anchor_taken_out_or_chosen_moves_the_others():
    assert goals_of("put the towels except the blue one behind the blue towel", BATH) == [spatial([11, 12], "behind", 10)]
    # "one cup" as the anchor of the cups: the one the goal does not move is the parser's pick
    assert goals_of("put the cups to the left of one cup", DINNER) == [spatial([11], "left", 10)]


def test_order_words_that_run_over_the_listed_objects_again_follow_the_later_mention():
    # the listed order (soap bar, bottle, razor) is not the tower's: the order words' run is
    assert goals_of("stack the green soap bar, the blue bottle and the razor: bottle at the bottom, then the soap "
                    "bar, razor on top", BATH) == [Goal("tower", (5, 1, 13))]
    # the two free levels take the second run's order (jar, bag), not the listing's (bag, jar)
    assert goals_of("stack the paper bag, the blue jar, the bell and the red tube: tube at the bottom, then the jar, "
                    "then the bag, and the bell on top", PHARMACY) == [Goal("tower", (7, 8, 11, 13))]
    # a spaced dash is a pause; an order sentence after ';' orders the tower before it ("sits" of a position)
    assert goals_of("stack the blue bottle and the razor - razor at the bottom", BATH) == [Goal("tower", (13, 5))]
    assert goals_of("stack the blue bottle and the razor; the razor sits at the bottom", BATH) == [Goal("tower", (13, 5))]


@pytest.mark.parametrize("text", [
    "stack the red cup, the blue cup and the thermos: thermos at the bottom, then the cup, then the banana",
    "stack the red cup, the blue cup and the thermos: cup at the bottom, then the thermos, then the cup",
])
def test_a_repeated_head_noun_that_fits_two_listed_objects_is_refused(text):
    assert "will not pick" in refusal_of(text, PICNIC)


@pytest.mark.parametrize("text, scene, goal", [
    ("the end result: the razor resting in front of the white towel", BATH, spatial([13], "front", 11)),
    ("what i would like is the sponge situated behind the razor", BATH, spatial([14], "behind", 13)),
    ("result should be the bell standing to the right of the inhaler", PHARMACY, spatial([13], "right", 10)),
    ("i want to see the thermos sitting to the left of the banana", PICNIC, spatial([9], "left", 12)),
    ("Final result - the apples lying in a row", PICNIC, Goal("line", (3, 4, 5))),
])
def test_a_result_description_with_an_opener_and_a_participle_is_the_goal(text, scene, goal):
    assert goals_of(text, scene) == [goal]


@pytest.mark.parametrize("text, scene", [
    ("the end result should be the banana sitting next to the thermos", PICNIC),  # no side named
    ("put the red cup sitting behind the blue plate in front of the thermos", PICNIC),  # two relations
    ("line up the cups. the result should look like a circle", PICNIC),  # which objects?
])
def test_result_words_never_make_a_reading_of_their_own(text, scene):
    refusal_of(text, scene)


def test_colours_joined_over_one_noun_name_one_object_each():
    assert goals_of("line up the yellow and the white jar", BATH) == [Goal("line", (8, 9))]
    assert goals_of("put the blue and white towel behind the razor", BATH) == [spatial([10, 11], "behind", 13)]
    # "or" is a choice, never both; a colour with none or several such objects is refused
    assert "ambiguous" in refusal_of("put the yellow or the white jar behind the razor", BATH)
    assert "no pink jar" in refusal_of("put the pink and the white jar behind the razor", BATH)
    assert "2 orange pill bottles" in refusal_of("line up the orange and the white pill bottle", PHARMACY)


def test_a_tie_before_the_second_word_of_a_scene_name_is_that_name():
    # 'pil' is 'pill' or 'pile' (one letter left out of each): only "pill bottle(s)" names objects
    assert goals_of("put the white pil bottle behind the bell", PHARMACY) == [spatial([2], "behind", 13)]
    # alone it stays a tie, refused naming the word; a 3-letter substitution is never corrected ("cap" is no "cup")
    assert "pil" in refusal_of("put the pil behind the bell", PHARMACY)
    assert "cap" in refusal_of("put the red cap behind the thermos", PICNIC)


@pytest.mark.parametrize("text, scene, goal", [
    ("line up all the things that are the colour green", BATH, Goal("line", (1, 7, 12))),
    ("put the towels that are not the color blue in front of the sponge", BATH, spatial([11, 12], "front", 14)),
    ("put the boxes that are white in colour behind the bell", PHARMACY, spatial([3], "behind", 13)),
    ("everything which is of the colour yellow goes in a row", BATH, Goal("line", (9, 14))),
])
def test_that_is_the_colour_x_is_that_is_x(text, scene, goal):
    assert goals_of(text, scene) == [goal]
