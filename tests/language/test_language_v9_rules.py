"""Unit tests of the ninth language round (issue 12, from the three elgr-v2 template misses): a request
lead after "and" ("..., and I'd like the cups in a line") starts a second goal of the same pattern;
"closer to the robot than X" after a relation of an earlier clause is its own relation (never a restated
side); "form an orderly ring with X" in a scene with a ring object reads the ring as the pattern, also when
a second pattern clause follows.

The phrasings are new ones, not the template texts; the three benchmark tasks are regression cases."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.bench.judge import goals_match
from lgmcts.bench.parse_eval import goals_agree
from lgmcts.bench.registry import get_suite
from lgmcts.language import parse

MIXED = load_case_scenes()["mixed"]
# mixed: red block 0, blue block 1, green block 2, yellow block 3, red bowl 4, blue bowl 5, yellow cup 6,
# green cup 7, white cup 8, white bottle 9, black phone 10, white phone 11, red heart 12, yellow star 13


def agree(text, want, scene=MIXED, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


@pytest.mark.parametrize("index", [857, 559, 1001])
def test_the_elgr_v2_template_misses_now_match_the_ground_truth(index):
    t = get_suite("elgr-v2").generate(index)
    got = parse(t.instruction, t.scene)
    assert goals_match(got.goals, t.goals, t.anchor_choices), (t.instruction, got.goals, t.goals)


# -- a request lead after "and": a second goal, never one goal of both groups --------------------------

@pytest.mark.parametrize("text,pattern", [
    ("form a circle with the blocks and I would like the cups in a circle", "circle"),
    ("make a line with the cups, and could you put the blocks in a line", "line"),
    ("form a line with the blocks, and I'd like all three cups arranged in a line", "line"),
    ("make a circle with the blocks and we need the cups in a circle", "circle"),
])
def test_a_request_lead_after_and_starts_a_second_goal(text, pattern):
    blocks, cups = [0, 1, 2, 3], [6, 7, 8]
    first, second = (cups, blocks) if "with the cups" in text else (blocks, cups)
    agree(text, [[pattern, first], [pattern, second]])


@pytest.mark.parametrize("text,want", [
    ("stack the red block and the blue block into one tower", [["tower", [0, 1]]]),
    ("line the cups up in a row", [["line", [6, 7, 8]]]),
    ("please stack the blocks into a tower", [["tower", [0, 1, 2, 3]]]),
])
def test_one_pattern_verb_with_its_complement_stays_one_goal(text, want):
    agree(text, want)


# -- "closer to the robot than X": its own relation, also after a relation before it ---------------------

@pytest.mark.parametrize("text,want", [
    ("put the red block left of the blue bowl while putting the green block closer to the robot than the white cup",
     [["spatial", [0], ["left"], 5], ["spatial", [2], ["front"], 8]]),
    ("place the heart to the right of the star while the star goes closer to the robot than the bottle",
     [["spatial", [12], ["right"], 13], ["spatial", [13], ["front"], 9]]),
    ("put the star behind the red bowl while putting the heart farther from the robot than the black phone",
     [["spatial", [13], ["behind"], 4], ["spatial", [12], ["behind"], 10]]),
    ("put the red block behind the red bowl and move the yellow cup nearer to me than the black phone",
     [["spatial", [0], ["behind"], 4], ["spatial", [6], ["front"], 10]]),
])
def test_a_comparative_with_than_is_its_own_relation(text, want):
    agree(text, want)


def test_a_restated_side_without_than_is_still_dropped():
    agree("put the red block in front of the blue bowl, closer to the robot", [["spatial", [0], ["front"], 5]])


def test_a_restated_side_that_contradicts_is_still_refused():
    assert "says front" in refusal_of("put the red block left of the blue bowl, closer to the robot", MIXED)


# -- "form an orderly ring with X, and ..." in a scene with a ring object --------------------------------

RINGS = get_suite("elgr-v2").generate(1001).scene
# blue letter T 1, blue letter V 2, blue flower 5, blue ring 6, blue letter Z 9; squares 0 3 7 (cyan) 8


@pytest.mark.parametrize("text", [
    "form an orderly ring with the blue pieces, and form a line with the squares",
    "form a neat ring with the blue pieces, and put the squares in a line",
    "make a tidy ring with all blue objects, and line up the squares",
    "form a ring with the blue pieces and put the squares in a row",
])
def test_a_ring_pattern_is_no_member_before_with(text):
    agree(text, [["circle", [1, 2, 5, 6, 9]], ["line", [0, 3, 7, 8]]], RINGS)


def test_the_ring_object_still_joins_a_line_with_it():
    agree("put the squares in a line with the ring, and form a circle with the letters", [["line", [0, 3, 6, 7, 8]],
          ["circle", [1, 2, 4, 9]]], RINGS)  # purple letter Z 4
