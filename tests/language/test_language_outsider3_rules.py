"""Unit tests of the fifth round of parser rules (issue 12, from the misses of the third outsider set):
words and categories as data (aliases, plural-only nouns, kind words, fillers, user word files), noun
compounds and set phrases ("the plant pots", "the pots of paint", "on the far side of"), count words
("both"), pronouns after "take X off Y", "the other one", possessives of stacked pairs, references by
what stands on what, keep tails before an exclusion, and ordered towers inside longer instructions.

The phrasings are new ones, not the texts of the case files; each family has cases that must still be
refused."""

from __future__ import annotations

import json

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.errors import ParseError
from lgmcts.goals import Goal
from lgmcts.language import taxonomy, wordbook
from lgmcts.language.typos import correct_tokens

SCENES = load_case_scenes()
GARDEN, CRAFT, VANITY, LETTERS = SCENES["garden"], SCENES["craft"], SCENES["vanity"], SCENES["letters"]
# garden: orange flower pots 0, 1, blue flower pot 2, black seed tray 3, green trowel 4, green hand fork 5,
#   red secateurs 6, yellow 7 / purple 8 / white 9 seed packets (9 on the tray), brown gloves 10, 11,
#   brown twine 12, white plant label 13, blue trowel 14
# craft: crayons red 0, blue 1, yellow 2, green 3, white glue stick 4, blue scissors 5, paint pots red 6,
#   yellow 7, blue 8, paintbrushes brown 9, black 10, pink sketchbook 11, orange sticker sheet 12 (on the
#   sketchbook), grey water jar 13, yellow pencil 14
# vanity: toothbrushes blue 0, pink 1, toothpaste 2, green soap 3 (on the soap dish 4), black hairbrush 5,
#   black comb 6, perfume bottle 7, lotion bottle 8, shampoo bottle 9, white cup 10, grey razor 11,
#   grey towel 12, pink jar 13, yellow rubber duck 14


def spatial(objects, rel, anchor):
    return Goal("spatial", tuple(objects), relation=(rel,), anchor=anchor)


# -- words as data ---------------------------------------------------------------------------

@pytest.mark.parametrize("text,scene,want", [
    ("set the clippers left of the twine", GARDEN, [spatial([6], "left", 12)]),
    ("put the beaker behind the razor", VANITY, [spatial([10], "behind", 11)]),
    ("move the string in front of the blue trowel", GARDEN, [spatial([12], "front", 14)]),
    ("put the black brush left of the jar", CRAFT, [spatial([10], "left", 13)]),
    ("put the brush behind the towel", VANITY, [spatial([5], "behind", 12)]),  # the hairbrush, no toothbrush
    ("uh, pop the comb behind the cup, ta", VANITY, [spatial([6], "behind", 10)]),
    ("put the drawing pencil left of the jar", CRAFT, [spatial([14], "left", 13)]),
    ("erm put the bath towel behind the razor", VANITY, [spatial([12], "behind", 11)]),
])
def test_aliases_kind_words_and_fillers_from_the_data_file(text, scene, want):
    assert goals_of(text, scene) == want


def test_a_plural_only_noun_naming_one_object_agrees_with_it_and_them():
    for pronoun in ("it", "them"):
        assert goals_of(f"grab the scissors and put {pronoun} behind the jar", CRAFT) == [spatial([5], "behind", 13)]
    # a real plural still needs "them": one object of two gloves cannot be "it"
    assert "cannot refer" in refused_any("pick up the gloves and put it behind the tray", GARDEN)


def test_the_tool_category_and_its_modifiers():
    assert goals_of("put the garden tools in a circle", GARDEN) == [Goal("circle", (4, 5, 6, 14))]
    assert goals_of("line up each tool but the trowels", GARDEN) == [Goal("line", (5, 6))]
    assert goals_of("put the tools which are not red behind the twine", GARDEN) == [spatial([4, 5, 14], "behind", 12)]
    assert "no object" in refused_any("put the blue tools and the yellow tools in a line", CRAFT)


def test_a_user_word_file_extends_the_aliases(tmp_path):
    path = tmp_path / "words.json"
    path.write_text(json.dumps({"format": "lgmcts.words/1", "aliases": {"trowel": ["dibber"]}}))
    assert "dibber" in refused_any("put the blue dibber behind the tray", GARDEN)
    try:
        wordbook.load_words(path)
        assert goals_of("put the blue dibber behind the tray", GARDEN) == [spatial([14], "behind", 3)]
    finally:
        wordbook.unload_user_words()
    assert "dibber" in refused_any("put the blue dibber behind the tray", GARDEN)


def test_a_malformed_word_file_is_a_parse_error_with_a_remedy(tmp_path):
    path = tmp_path / "words.json"
    path.write_text(json.dumps({"format": "lgmcts.words/1", "synonymz": {}}))
    with pytest.raises(ParseError) as info:
        wordbook.load_words(path)
    assert "synonymz" in info.value.message and info.value.remedy


def test_the_builtin_taxonomy_is_a_data_file_in_the_user_format(tmp_path):
    raw = json.loads(taxonomy.BUILTIN_PATH.read_text())
    assert {c["name"] for c in raw["categories"]} >= {"utensil", "tool", "toiletry", "stationery"}
    path = tmp_path / "cats.json"
    path.write_text(json.dumps({"categories": [{"name": "bedding", "words": ["bedding item"], "members": ["towel"]}]}))
    try:
        assert taxonomy.load_categories(path) == 1
        assert goals_of("put the bedding items behind the jar", VANITY) == [spatial([12], "behind", 13)]
    finally:
        taxonomy.unregister_user_categories()


# -- compounds and set phrases -----------------------------------------------------------------

@pytest.mark.parametrize("text,scene,want", [
    ("put the pot label behind the twine", GARDEN, [spatial([13], "behind", 12)]),  # one object, not two
    ("put the hand trowels in a line", GARDEN, [Goal("line", (4, 14))]),
    ("line up the paint crayons", CRAFT, [Goal("line", (0, 1, 2, 3))]),
    ("put the flowerpot that is blue behind the tray", GARDEN, [spatial([2], "behind", 3)]),
    ("put the paint brushes in a line", CRAFT, [Goal("line", (9, 10))]),
    ("put the hair brush left of the cup", VANITY, [spatial([5], "left", 10)]),
    ("move the sheet of stickers in front of the pencil", CRAFT, [spatial([12], "front", 14)]),
    ("put the bottle of shampoo behind the cup", VANITY, [spatial([9], "behind", 10)]),
    ("put the bar of soap behind the towel", VANITY, [spatial([3], "behind", 12)]),
    ("put the roll of twine left of the tray", GARDEN, [spatial([12], "left", 3)]),
    ("put the blue coloured trowel behind the twine", GARDEN, [spatial([14], "behind", 12)]),
])
def test_noun_compounds_and_set_phrases(text, scene, want):
    assert goals_of(text, scene) == want


def test_letters_side_by_side_stay_separate_objects():
    assert len(goals_of("put b c in a line", LETTERS)[0].objects) == 2


@pytest.mark.parametrize("text,scene,want", [
    ("put the comb on the far side of the cup", VANITY, [spatial([6], "behind", 10)]),
    ("put the comb on the near side of the cup", VANITY, [spatial([6], "front", 10)]),
    ("put the glue stick on the robot's side of the jar", CRAFT, [spatial([4], "front", 13)]),
    ("put the comb behind the cup, further from the robot", VANITY, [spatial([6], "behind", 10)]),
    ("put the razor in front of the towel, towards the robot", VANITY, [spatial([11], "front", 12)]),
])
def test_relation_paraphrases(text, scene, want):
    assert goals_of(text, scene) == want


def test_a_restated_direction_that_disagrees_is_refused():
    assert "says behind" in refused_any("put the comb in front of the cup, away from the robot", VANITY)
    assert "says front" in refused_any("put the comb to the left of the cup, towards the robot", VANITY)


def test_both_after_two_objects_and_a_count_that_disagrees():
    assert goals_of("I want the comb and the razor both left of the cup", VANITY) == [spatial([6, 11], "left", 10)]
    assert goals_of("the toothbrushes both go behind the towel", VANITY) == [spatial([0, 1], "behind", 12)]
    assert "name 3" in refused_any("put the comb, the razor and the jar both behind the cup", VANITY)
    assert "3 objects" in refused_any("put the three brushes behind the pencil", CRAFT)


# -- pronouns, "the other one", possessives ----------------------------------------------------

def test_it_after_taking_x_off_y_is_x():
    assert goals_of("lift the soap off the soap dish and set it behind the razor", VANITY) == \
        [spatial([3], "behind", 11)]
    assert goals_of("remove the sticker sheet from the sketchbook, then place it left of the pencil", CRAFT) == \
        [spatial([12], "left", 14)]
    # without a take verb both phrases stay rivals
    assert "could refer" in refused_any("put the soap behind the dish, then move it left of the cup", VANITY)


def test_the_other_one_is_the_most_recent_noun_with_another_member():
    assert goals_of("put the pink toothbrush behind the comb and the other one behind the cup", VANITY) == \
        [spatial([1], "behind", 6), spatial([0], "behind", 10)]
    # no noun before it has a member left: refused
    assert "other" in refused_any("put the comb behind the cup and the other one behind the jar", VANITY)


def test_its_noun_is_the_object_stacked_with_the_antecedent():
    assert goals_of("keep the soap and its dish in place", VANITY) == [Goal("keep", (3, 4))]
    assert goals_of("keep the sketchbook and its sticker sheet where they are", CRAFT) == [Goal("keep", (11, 12))]
    assert "stands on it" in refused_any("put the comb and its dish behind the jar", VANITY)


# -- references by what stands on what -------------------------------------------------------

def test_relational_references_use_the_scene_stacking():
    assert goals_of("move the packet which is sitting on the tray behind the twine", GARDEN) == \
        [spatial([9], "behind", 12)]
    assert goals_of("line up the packets that are not on the tray", GARDEN) == [Goal("line", (7, 8))]
    assert goals_of("put the dish that is under the soap behind the jar", VANITY) == [spatial([4], "behind", 13)]
    assert "no object" in refused_any("put the packet that is on the twine behind the tray", GARDEN)


def test_x_on_y_among_kept_objects_names_x():
    assert goals_of("leave the sketchbook and the sheet on it where they are", CRAFT) == [Goal("keep", (11, 12))]


def test_a_keep_tail_before_an_exclusion():
    got = goals_of("leave everything where it is apart from the twine, and put the twine behind the tray", GARDEN)
    assert got == [Goal("keep", tuple(i for i in range(15) if i != 12)), spatial([12], "behind", 3)]


# -- ordered towers --------------------------------------------------------------------------

def test_a_bare_colour_in_an_ordered_tower_takes_the_tower_noun():
    assert goals_of("build a tower: yellow packet at the bottom, then white, purple on top", GARDEN) == \
        [Goal("tower", (7, 9, 8))]
    assert "not one object" in refused_any("make a tower: purple packet at the bottom, then the blue pot, white on top",
                                           GARDEN)


def test_an_ordered_tower_ends_before_a_clause_of_its_own():
    got = goals_of("stack the crayons with green at the bottom then red, and put the pencil behind the jar", CRAFT)
    assert Goal("tower", (3, 0, 1, 2)) in got and spatial([14], "behind", 13) in got and len(got) == 2


def test_a_swap_typo_keeps_the_form_with_all_its_letters():
    assert correct_tokens(["the", "bowsl"], frozenset({"bowl", "bowls"}))[0] == ["the", "bowls"]
    assert correct_tokens(["the", "bwol"], frozenset({"bowl", "bowls"}))[0] == ["the", "bowl"]


def refused_any(text, scene) -> str:
    return refusal_of(text, scene)


# -- more of the same families (second pass over new phrasings) ---------------------------------

@pytest.mark.parametrize("text,scene,want", [
    ("put the pair of brushes behind the jar", CRAFT, [spatial([9, 10], "behind", 13)]),
    ("put the pot of yellow paint behind the jar", CRAFT, [spatial([7], "behind", 13)]),
    ("put the coloured pencil left of the jar", CRAFT, [spatial([14], "left", 13)]),
    ("put the plant label on the side of the tray away from the robot", GARDEN, [spatial([13], "behind", 3)]),
    ("put the label at the side of the twine that is closest to the robot", GARDEN, [spatial([13], "front", 12)]),
])
def test_count_nouns_coloured_names_and_sides_named_by_the_robot(text, scene, want):
    assert goals_of(text, scene) == want


def test_a_count_noun_that_disagrees_and_a_side_without_a_direction_are_refused():
    assert "ambiguous" in refused_any("put the pair of crayons behind the jar", CRAFT)  # four crayons
    assert "names no side" in refused_any("put the label on the side of the tray", GARDEN)  # was read as right


def test_a_compound_name_is_a_kind_of_its_last_word():
    # the soap dish is a dish, not a toiletry (its first word is "soap"); the soap is one
    got = goals_of("put the toiletries in a circle", VANITY)
    assert got[0].pattern == "circle" and 3 in got[0].objects and 4 not in got[0].objects


def test_leave_everything_alone_except_one_object():
    assert goals_of("leave everything alone except the duck", VANITY) == [Goal("keep", tuple(range(14)))]


def test_a_possessive_far_or_near_side_and_aliases_through_synonyms():
    kitchen, breakfast = SCENES["kitchen"], SCENES["breakfast"]
    assert goals_of("put the pink cup on the grey plate's far side", breakfast) == [spatial([6], "behind", 2)]
    assert goals_of("put the pink cup on the grey plate's near side", breakfast) == [spatial([6], "front", 2)]
    # "tumbler" is an alias of cup, and a mug is a cup: the kitchen's mugs
    assert goals_of("put the tumblers behind the box", kitchen) == [spatial([7, 8], "behind", 12)]


def test_x_on_y_next_to_a_relation_is_never_two_moved_objects():
    # the soap stands on the dish: "the soap on the dish" is the soap (it moved the dish too)
    assert goals_of("put the soap on the dish behind the cup", VANITY) == [spatial([3], "behind", 10)]
    # the comb does not: stack it, or move both? refused
    assert "will not pick" in refused_any("put the comb on the dish behind the cup", VANITY)
    # "A on B and C behind D" is a tower and a relation (it was one relation moving A, B and C)
    assert goals_of("put the yellow packet on the tray and the purple packet behind the twine", GARDEN) == \
        [Goal("tower", (3, 7)), spatial([8], "behind", 12)]


def test_on_a_possessive_direction_is_a_relation_not_a_stack():
    mixed = SCENES["mixed"]  # the heart 12, the star 13
    assert goals_of("Place the heart on the star's left", mixed) == [spatial([12], "left", 13)]
    assert goals_of("put the heart on the star's right side", mixed) == [spatial([12], "right", 13)]
    # "on the star left of ..." still asks to stack the heart on the star or move both: refused
    assert "will not pick" in refused_any("put the heart on the star left of the white cup", mixed)
