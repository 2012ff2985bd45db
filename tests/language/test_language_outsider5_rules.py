"""Unit tests of the rules fixed after the fifth outsider set's silent wrong answers, in new phrasings:
"can you ..." is the modal (never an object called "can"), "far (away) from X" is a distance (refused,
never a side), and a colour word that is also a noun ("orange") before a noun is a colour."""

from __future__ import annotations

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.goals import Goal
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

SCENES = load_case_scenes()
SEWING, FRUIT = SCENES["sewing"], SCENES["fruitstall"]
# sewing: spools red 0, blue 1, red 2, pincushion 3, scissors 4, buttons 5-7, blue tin 8 (thimble 9 on it),
#   tape measure 10, needle case 11, pin box 12, bobbin 13
# fruitstall: apples 0-2, oranges 3, 4 (colour orange), lemon 5, banana 6, crate 7 (pear 8 on it), basket 9,
#   melon 10, plums 11, 13, scale 12, paper bag 14


def spatial(objects, rel, anchor):
    return Goal("spatial", tuple(objects), relation=(rel,), anchor=anchor)


def _with_a_can() -> Scene:
    objs = (SceneObject(0, "can", "red", Box((0.06, 0.06, 0.1)), Pose2D(0.5, 0.0, 0.0)),
            SceneObject(1, "cup", "blue", Box((0.06, 0.06, 0.08)), Pose2D(0.6, 0.2, 0.0)),
            SceneObject(2, "plate", "white", Box((0.1, 0.1, 0.02)), Pose2D(0.5, -0.2, 0.0)))
    return Scene(Workspace(), objs)


def test_can_before_a_pronoun_is_the_modal_not_the_can():
    assert goals_of("can you stack the needle case on the pin box?", SEWING) == [Goal("tower", (12, 11))]
    scene = _with_a_can()
    assert goals_of("can u put the cup behind the plate", scene) == [spatial([1], "behind", 2)]
    assert goals_of("Can we put the cup in front of the plate please", scene) == [spatial([1], "front", 2)]
    # the noun stays a noun
    assert goals_of("put the can behind the plate", scene) == [spatial([0], "behind", 2)]


def test_far_away_from_an_object_is_a_distance_and_refused():
    for text in ("Move the pincushion far away from the scissors", "put the bobbin far from the tin",
                 "keep the thimble away from the spools"):
        assert "how near" in refusal_of(text, SEWING), text
    # away from the robot restates a side
    assert goals_of("put the bobbin behind the tin, away from the robot", SEWING) == [spatial([13], "behind", 8)]


def test_oranges_are_fruit_and_orange_before_a_noun_is_a_colour():
    everything_but = [0, 1, 2, 3, 4, 5, 6, 11, 13]
    assert goals_of("line up all the fruit except the melon and the pear", FRUIT) == [Goal("line", tuple(everything_but))]
    assert goals_of("put the orange fruit in a row", FRUIT) == [Goal("line", (3, 4))]
    assert goals_of("put the green fruit in a row", FRUIT) == [Goal("line", (1, 8, 10))]


def test_citrus_is_a_category_and_thread_a_kind_word():
    assert goals_of("arrange the citrus in a circle", FRUIT) == [Goal("circle", (3, 4, 5))]
    assert goals_of("put the citrus fruits behind the scale", FRUIT) == [spatial([3, 4, 5], "behind", 12)]
    # a kind word says which spools, it names no object of its own
    assert goals_of("put the thread spools in a row", SEWING) == [Goal("line", (0, 1, 2))]
    assert goals_of("put the sewing scissors in front of the tin", SEWING) == [spatial([4], "front", 8)]
