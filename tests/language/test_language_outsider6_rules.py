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


def test_a_group_word_that_includes_the_anchor_moves_the_others():
    assert goals_of("put the towels behind the blue towel", BATH) == [spatial([11, 12], "behind", 10)]
    assert goals_of("put the jars and the sponge in front of the yellow jar", BATH) == [spatial([8, 14], "front", 9)]
    # "one cup" as the anchor of the cups: the one the goal does not move is the parser's pick
    assert goals_of("put the cups to the left of one cup", DINNER) == [spatial([11], "left", 10)]
