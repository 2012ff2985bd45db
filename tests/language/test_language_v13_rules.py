"""Unit tests of the thirteenth language round (issue 12): the twelfth outsider's kinds of wrong refusals.

Each rule is tested both ways: where it reads the words, and where reading them could pick something else.
The phrasings are new ones, not the texts of parse_cases_outsider12.jsonl.
"""

from __future__ import annotations

from language_testkit import goals_of, refusal_of

from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace


def scene_of(*objects: tuple[str, str]) -> Scene:
    return Scene(Workspace(), tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.07 * i, 0.0, 0.0))
                                    for i, (n, c) in enumerate(objects)))


SHED = scene_of(("hammer", "red"), ("saw", "red"), ("mug", "blue"), ("plate", "green"), ("bowl", "green"),
                ("cup", "white"))


def ids(goal) -> list[int]:
    return sorted(goal.objects)


# --- a hedging adverb in a polite question ----------------------------------------------------------------------

def test_possibly_in_a_polite_question_is_a_hedge():
    (goal,) = goals_of("Would you possibly stack the mug on the plate?", SHED)
    assert goal.pattern == "tower" and goal.objects == (3, 2)


def test_possibly_does_not_hide_an_unknown_word():
    assert "zorble" in refusal_of("could you possibly zorble the mug and the cup in a line", SHED)


# --- a leading "<noun>-wise," remark ------------------------------------------------------------------------

def test_wise_remark_before_a_request_is_dropped():
    (goal,) = goals_of("Space-wise, put the hammer and the saw in a row.", SHED)
    assert goal.pattern == "line" and ids(goal) == [0, 1]


def test_wise_without_the_comma_is_not_dropped():
    assert "wise" in refusal_of("put the hammer and the saw wise in a row", SHED)


# --- a wish with a keep tail: "I'd like X left alone" -------------------------------------------------------

def test_wish_with_left_alone_is_a_keep_goal():
    keep, line = goals_of("I would like the red things left alone, and the green things in a line", SHED)
    assert keep.pattern == "keep" and ids(keep) == [0, 1]
    assert line.pattern == "line" and ids(line) == [3, 4]


def test_wish_with_kept_where_they_are_is_a_keep_goal():
    keep, circle = goals_of("we want the mug kept where it is and the plate, the bowl and the cup in a circle", SHED)
    assert keep.pattern == "keep" and ids(keep) == [2]
    assert circle.pattern == "circle" and ids(circle) == [3, 4, 5]


def test_wish_without_a_keep_tail_is_no_keep_goal():
    goals = goals_of("I want the red things in a line", SHED)
    assert [g.pattern for g in goals] == ["line"]


# --- a tower item resting on the item before it: "X at the bottom, Y on X" ------------------------------------

def test_tower_item_on_the_item_before_it():
    (goal,) = goals_of("the plate goes at the bottom, then the bowl on the plate, and the cup on the bowl", SHED)
    assert goal.pattern == "tower" and goal.objects == (3, 4, 5)


def test_tower_item_on_it_after_a_bottom_item():
    (goal,) = goals_of("make a pile with the plate at the bottom and the mug on it", SHED)
    assert goal.pattern == "tower" and goal.objects == (3, 2)


def test_tower_item_on_an_earlier_item_that_is_the_top_is_refused():
    refusal_of("stack them: the plate at the bottom, the cup on top, the bowl on the cup", SHED)


# --- "in that order from the bottom / top" after a tower list; "these" standing for a list after a colon ----------

def test_tower_list_in_that_order_from_the_bottom():
    (goal,) = goals_of("pile up the plate, the bowl and the cup in this order, from the bottom", SHED)
    assert goal.pattern == "tower" and goal.objects == (3, 4, 5)


def test_tower_list_from_the_top_is_read_downwards():
    (goal,) = goals_of("pile up the plate, the bowl and the cup in this order from the top", SHED)
    assert goal.pattern == "tower" and goal.objects == (5, 4, 3)


def test_pronoun_before_a_colon_stands_for_the_list():
    (goal,) = goals_of("stack those in order: the cup at the bottom, the bowl, the plate", SHED)
    assert goal.pattern == "tower" and goal.objects == (5, 4, 3)


def test_pronoun_without_a_list_is_still_refused():
    refusal_of("stack these with the cup at the bottom", SHED)


# --- a list after a colon: "in a ring: A, B, C" ------------------------------------------------------------------

def test_list_after_a_pattern_and_a_colon():
    (goal,) = goals_of("arrange in a ring: the plate, the bowl and the mug", SHED)
    assert goal.pattern == "circle" and ids(goal) == [2, 3, 4]


def test_colon_list_with_a_relation_after_it_is_not_joined():
    refusal_of("in a row: the plate, the bowl, the mug behind the cup", SHED)
