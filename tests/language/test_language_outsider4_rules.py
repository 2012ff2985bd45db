"""Unit tests of the sixth round of parser rules (issue 12, from the misses of the fourth outsider set):
objects after "in a line with" / "lined up with" / "line X up with" join the line, a relation between two
members of one tower is a contradiction, words as data (British and US names, fillers).

The phrasings are new ones, not the texts of the case files; each family has cases that must still be
refused."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.goals import Goal

SCENES = load_case_scenes()
DINNER, BOARD, BAKERY = SCENES["dinner"], SCENES["boardgame"], SCENES["bakery"]
# dinner: plates white 0, 1, blue 2, white bowl 3 (on plate 0), red bowl 4, silver forks 5, 6, silver knife 7,
#   black knife 8, silver spoon 9, red cup 10, white cup 11, yellow candle 12, red napkin 13, white salt
#   shaker 14, black pepper shaker 15
# boardgame: pawns red 0, 1, blue 2, 3, green 4, yellow 5, dice white 6, 7, red 8, blue card deck 9, gold coin
#   10, silver coin 11, gold coin 12 (on the deck), orange hourglass 13, black dice cup 14, yellow score pad 15
# bakery: croissants 0, 1, muffins brown 2, purple 3, yellow 4, donuts pink 5, 6, white 7, silver tray 8,
#   pink cupcake 9 (on the tray), brown loaf 10, jars red 11, orange 12, white box 13, brown cookie 14 (on
#   the box), brown paper bag 15


def line(*ids):
    return Goal("line", tuple(ids))


# -- "in a line with X": X joins the line ---------------------------------------------------------
@pytest.mark.parametrize("text", ["set the muffins in a row with the loaf", "the muffins should be lined up with the loaf",
                                  "line the muffins up with the loaf", "could you put the muffins in a line with the loaf"])
def test_objects_after_a_line_with_join_the_line(text):
    assert goals_of(text, BAKERY) == [line(2, 3, 4, 10)]


def test_line_with_joins_several_objects_and_keeps_exclusions():
    assert goals_of("put the jars in a line with the box and the loaf", BAKERY) == [line(10, 11, 12, 13)]
    assert goals_of("put every donut but the white one in a row with the tray", BAKERY) == [line(5, 6, 8)]


@pytest.mark.parametrize("text", ["put the jars in a circle with the loaf", "put the jars in a line on the tray",
                                  "stack the jars up with the loaf"])
def test_other_patterns_with_objects_on_both_sides_stay_refused(text):
    refusal_of(text, BAKERY)  # the loaf may be the circle's centre; the tray may say where the line goes


# -- a relation between two objects of one tower is a contradiction ------------------------------
@pytest.mark.parametrize("text", ["pile up the jars, then set the red jar behind the orange jar",
                                  "stack the muffins, and put the purple muffin to the right of the yellow one",
                                  "make a tower of the box and the loaf; the loaf goes in front of the box"])
def test_a_side_relation_inside_one_tower_is_refused_naming_both_goals(text):
    message = refusal_of(text, BAKERY)
    assert "goal #1" in message and "goal #2" in message and "tower" in message


def test_a_relation_to_a_tower_member_from_outside_the_tower_stays():
    assert goals_of("stack the jars and put the loaf left of the red jar", BAKERY) == [
        Goal("tower", (11, 12)), Goal("spatial", (10,), ("left",), 11)]


# -- words as data: British and US names, fillers, opinions, "stays put" -----------------------------
@pytest.mark.parametrize("text, scene, want", [
    ("put the biscuit left of the loaf", "bakery", Goal("spatial", (14,), ("left",), 10)),
    ("set the bread in front of the white box", "bakery", Goal("spatial", (10,), ("front",), 13)),
    ("stack the doughnuts", "bakery", Goal("tower", (5, 6, 7))),
    ("the egg timer goes behind the dice cup", "boardgame", Goal("spatial", (13,), ("behind",), 14)),
    ("move the serviette to the right of the candle", "dinner", Goal("spatial", (13,), ("right",), 12))])
def test_british_and_us_names_are_aliases(text, scene, want):
    assert goals_of(text, SCENES[scene]) == [want]


def test_an_alias_needs_its_object_in_the_scene():
    refusal_of("put the biscuit left of the candle", DINNER)  # the dinner table has no cookie


@pytest.mark.parametrize("text", ["perhaps stack the jars", "i reckon you could stack the jars, if that is ok",
                                  "hmm, i suppose the jars would look good stacked", "maybe, stack the jars?"])
def test_hedging_openers_and_looks_ask_for_the_pattern_itself(text):
    assert goals_of(text, BAKERY) == [Goal("tower", (11, 12))]


def test_a_condition_after_a_hedge_is_still_refused():
    refusal_of("i think you should stack the jars if the tray is empty", BAKERY)


def test_stays_put_is_a_keep_goal():
    assert goals_of("stack the jars and the loaf stays put", BAKERY) == [Goal("tower", (11, 12)), Goal("keep", (10,))]


# -- smaller forms: "one X on the other", a topic before a colon, "diagonally" -------------------------
@pytest.mark.parametrize("text", ["pile one croissant on top of the other", "put one croissant onto the other one"])
def test_one_x_on_the_other_is_a_tower_of_exactly_two(text):
    assert goals_of(text, BAKERY) == [Goal("tower", (0, 1))]


def test_one_x_on_the_other_needs_exactly_two():
    refusal_of("stack one muffin on the other", BAKERY)  # three muffins: which two?


@pytest.mark.parametrize("text", ["The loaf: move it behind the paper bag.", "the loaf : put it behind the paper bag please"])
def test_a_noun_phrase_before_a_colon_is_the_antecedent_of_it(text):
    assert goals_of(text, BAKERY) == [Goal("spatial", (10,), ("behind",), 15)]


def test_a_colon_without_a_pronoun_after_it_is_not_a_topic():
    refusal_of("the loaf: put the box behind the paper bag", BAKERY)


@pytest.mark.parametrize("text", ["set the loaf diagonally in front of and to the right of the box",
                                  "put the loaf diagonally right of and behind the box"])
def test_diagonally_before_two_directions_is_dropped(text):
    (goal,) = goals_of(text, BAKERY)
    assert goal.pattern == "spatial" and goal.objects == (10,) and goal.anchor == 13 and len(goal.relation) == 2


def test_diagonally_with_one_direction_stays_refused():
    refusal_of("put the loaf diagonally behind the box", BAKERY)  # which diagonal?


# -- "the other one" keeps the colour of its antecedent when that leaves one object -------------------
def test_the_other_one_after_a_coloured_reference_is_the_other_of_that_colour():
    assert goals_of("move the gold coin that is on the card deck behind the score pad, and the other one in front "
                    "of the score pad", BOARD) == [Goal("spatial", (12,), ("behind",), 15),
                                                   Goal("spatial", (10,), ("front",), 15)]


def test_the_other_one_is_still_refused_when_the_colour_leaves_none():
    assert "could be any of" in refusal_of("put the silver coin behind the score pad and the other one in front of "
                                           "the score pad", BOARD)  # two gold coins left: which?


# -- towers said in two steps: "then C on top", an order sentence after a stack sentence ------------------
def test_then_c_on_top_goes_on_the_object_stacked_before():
    assert goals_of("put the hourglass onto the score pad, then the silver coin on top", BOARD) == [
        Goal("tower", (15, 13, 11))]


def test_an_order_sentence_after_a_stack_sentence_orders_that_tower():
    assert goals_of("Pile up the jars and the box. The box at the bottom, the red jar on top.", BAKERY) == [
        Goal("tower", (13, 12, 11))]


def test_a_request_after_a_stack_sentence_is_its_own_goal():
    assert goals_of("Stack the jars. Put the loaf on top of the box.", BAKERY) == [
        Goal("tower", (11, 12)), Goal("tower", (13, 10))]
