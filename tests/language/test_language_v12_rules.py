"""Unit tests of the twelfth language round (issue 12): a category's modifier words ("toy mouse" is a toy, where
"flower pot" is no flower), and the tenth and eleventh outsiders' kinds of wrong refusals.

Each rule is tested both ways: where it reads the words, and where reading them could pick something else.
The phrasings are new ones, not the texts of parse_cases_outsider10.jsonl or parse_cases_outsider11.jsonl.
"""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.language import taxonomy
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

SCENES = load_case_scenes()
PETSHOP = SCENES["petshop"]
# petshop: red bowl 0, blue bowl 1, red bowl 2, green can 3, green can 4, yellow can 5, yellow ball 6, blue ball 7,
# red collar 8, black leash 9, orange treat box 10, blue treat box 11, black brush 12, grey toy mouse 13,
# white toy mouse 14, red can 15


def scene_of(*objects: tuple[str, str]) -> Scene:
    return Scene(Workspace(), tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.07 * i, 0.0, 0.0))
                                    for i, (n, c) in enumerate(objects)))


def ids(goal) -> list[int]:
    return sorted(goal.objects)


# --- a category's modifier words: "toy X" is a toy ------------------------------------------------------------

def test_toy_modifier_makes_any_toy_name_a_toy():
    scene = scene_of(("toy giraffe", "yellow"), ("ball", "red"), ("toy rocket", "blue"), ("cup", "white"))
    (goal,) = goals_of("line the toys up", scene)
    assert goal.pattern == "line" and ids(goal) == [0, 1, 2]


def test_toy_modifier_in_the_petshop_joins_mice_and_balls():
    (goal,) = goals_of("arrange every toy in a circle", PETSHOP)
    assert goal.pattern == "circle" and ids(goal) == [6, 7, 13, 14]


def test_toy_modifier_excluded_by_apart_from():
    (goal,) = goals_of("move the toys except for the balls behind the leash", PETSHOP)
    assert goal.pattern == "spatial" and ids(goal) == [13, 14] and goal.anchor == 9


def test_first_word_of_a_name_without_modifier_stays_no_member():
    # "flower pot" is no flower: the category word at the start of a name is no modifier of its category
    scene = scene_of(("flower pot", "red"), ("rose", "red"), ("tulip", "yellow"))
    (goal,) = goals_of("put the flowers in a row", scene)
    assert ids(goal) == [1, 2]


def test_modifier_alone_is_no_member_and_needs_a_longer_name():
    toy = taxonomy.category_for_word("toy")
    assert taxonomy.is_member("toy mouse", toy)
    assert not taxonomy.is_member("mouse", toy)
    assert not taxonomy.is_member("toy", toy)  # a one-word name is judged by its kinds only
    assert not taxonomy.is_member("mouse toy box", taxonomy.category_for_word("flower"))


def test_user_category_modifiers_are_data():
    try:
        taxonomy.register_category(taxonomy.Category("gadget", ("gadget",), ("phone",), modifiers=("smart",)))
        scene = scene_of(("smart speaker", "black"), ("phone", "white"), ("cup", "grey"))
        (goal,) = goals_of("put the gadgets in a line", scene)
        assert ids(goal) == [0, 1]
    finally:
        taxonomy.unregister_user_categories()


def test_singular_toy_among_several_is_refused():
    assert "ambiguous" in refusal_of("put the toy behind the brush", PETSHOP)


# --- sign-offs after a request ("no rush", "ok") ----------------------------------------------------------------

@pytest.mark.parametrize("text", ["put the collar behind the leash, no rush", "put the collar behind the leash no hurry.",
                                  "put the collar behind the leash ok", "put the collar behind the leash, take your time"])
def test_sign_off_after_a_request_is_dropped(text):
    (goal,) = goals_of(text, PETSHOP)
    assert goal.pattern == "spatial" and ids(goal) == [8] and goal.anchor == 9


def test_sign_off_after_a_keep_clause_keeps_it():
    goals = goals_of("line up the balls and dont move the treat boxes ok", PETSHOP)
    assert [g.pattern for g in goals] == ["line", "keep"] and ids(goals[1]) == [10, 11]


def test_sign_off_words_are_no_typos_of_scene_words():
    # "rush" must not become "brush" (an object here), and "no rush" must not be read as a negation
    (goal,) = goals_of("put the leash in front of the collar no rush", PETSHOP)
    assert ids(goal) == [9] and goal.anchor == 8


def test_sign_off_alone_asks_for_nothing():
    refusal_of("no rush", PETSHOP)


def test_negation_before_an_object_is_no_sign_off():
    goals = goals_of("put the balls in a line, no moving the brush", PETSHOP)
    assert [g.pattern for g in goals] == ["line", "keep"] and ids(goals[1]) == [12]


# --- "side by side": a line -----------------------------------------------------------------------------------

def test_side_by_side_is_a_line():
    (goal,) = goals_of("set the treat boxes side by side", PETSHOP)
    assert goal.pattern == "line" and ids(goal) == [10, 11]


# --- a tower item whose name is also a filler ("the yellow can") -----------------------------------------------

def test_tower_item_named_can_is_the_object_not_the_modal():
    (goal,) = goals_of("stack the red can at the bottom, then the yellow can, and the white toy mouse on top", PETSHOP)
    assert goal.pattern == "tower" and list(goal.objects) == [15, 5, 14]


def test_tower_item_colour_alone_stays_ambiguous():
    assert "not one object" in refusal_of("stack the blue bowl at the bottom, then the yellow, then the brush on top",
                                          PETSHOP)


# --- a wish for the result is no condition ----------------------------------------------------------------------

@pytest.mark.parametrize("text", ["i'd love it if the collar ended up behind the leash",
                                  "It would be great if the collar was behind the leash.",
                                  "we would really like it if the collar were behind the leash, thanks"])
def test_wish_for_the_result_is_a_request(text):
    (goal,) = goals_of(text, PETSHOP)
    assert goal.pattern == "spatial" and ids(goal) == [8] and goal.anchor == 9


def test_real_condition_is_still_refused():
    assert "condition" in refusal_of("if the collar is red put it behind the leash", PETSHOP)
    assert "condition" in refusal_of("it would be great if the collar went behind the leash if the brush is black",
                                     PETSHOP)


def test_sign_off_inside_a_clause_stays_for_its_reader():
    # "if that is ok" is a polite "if" (read by colloquial), never a dangling "if that is"
    (goal,) = goals_of("put the collar behind the leash, if that is ok", PETSHOP)
    assert ids(goal) == [8] and goal.anchor == 9


# --- a list of names before a postposed tower phrase with order words ----------------------------------------

STATIONERY = SCENES["stationery"]
# stationery: blue notebook 0, red notebook 1, green notebook 2, blue pen 3, black pen 4, red pen 5, yellow pencil 6,
# pink eraser 7, black stapler 8, red scissors 9, white glue stick 10, green ruler 11, black pencil cup 12, ...


def test_comma_list_before_on_top_of_each_other_with_order_words():
    (goal,) = goals_of("set the pink eraser, the blue pen and the green ruler one on top of the other, "
                       "the ruler at the bottom and the eraser on top", STATIONERY)
    assert goal.pattern == "tower" and list(goal.objects) == [11, 3, 7]


def test_list_does_not_swallow_an_earlier_clause():
    goals = goals_of("put the stapler in front of the ruler, and the red pen and the pencil on top of each other, "
                     "the red pen on top", STATIONERY)
    assert [g.pattern for g in goals] == ["spatial", "tower"]
    assert ids(goals[0]) == [8] and goals[0].anchor == 11 and list(goals[1].objects) == [6, 5]


# --- "with" joining a pattern and a relation clause ------------------------------------------------------------

def test_with_after_a_pattern_before_a_relation_is_a_second_clause():
    goals = goals_of("i want the bowls in a row with the brush to the left of the leash", PETSHOP)
    assert [g.pattern for g in goals] == ["line", "spatial"]
    assert ids(goals[0]) == [0, 1, 2] and ids(goals[1]) == [12] and goals[1].anchor == 9


def test_with_before_a_pronoun_anchor_is_not_split():
    # "with the brush behind them": behind the bowls or behind the brush's own place? left to the pronoun reader
    assert "them" in refusal_of("put the bowls in a row with the brush behind them", PETSHOP)


def test_circle_with_more_objects_stays_refused():
    # "in a ring with the balls" may join the ring or say what it surrounds: refused, as before
    assert "cannot tell" in refusal_of("arrange the bowls in a ring with the balls", PETSHOP)


# --- "back" (again) before a pattern phrase ---------------------------------------------------------------------

def test_back_before_a_pattern_means_again():
    (goal,) = goals_of("could you put the bowls back into a neat row", PETSHOP)
    assert goal.pattern == "line" and ids(goal) == [0, 1, 2]


def test_back_as_a_side_is_kept():
    (goal,) = goals_of("put the balls in back of the brush", PETSHOP)
    assert goal.pattern == "spatial" and goal.anchor == 12 and goal.relation == ("behind",)
    refusal_of("put the brush at the back in a line", PETSHOP)


def test_modifier_before_a_container_word_is_no_member():
    # a "toy box" holds toys: the category's not_modified words keep it out
    scene = scene_of(("toy car", "red"), ("toy box", "blue"), ("doll", "pink"))
    (goal,) = goals_of("put the toys in a row", scene)
    assert ids(goal) == [0, 2]
    assert not taxonomy.is_member("toy boxes", taxonomy.category_for_word("toy"))
