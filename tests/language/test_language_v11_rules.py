"""Unit tests of the eleventh language round (issue 12): everyday categories with unclear members refused,
plural-form names of one object, "but not the X one" after a pattern, remarks that leave the goals free,
typos that swap two letters, and "put" misspelt.

Each rule is tested both ways: where it reads the words, and where reading them could pick something else
(there it must refuse, naming what it could not tell apart). The phrasings are new ones, not the texts of
parse_cases_v11.jsonl or parse_cases_outsider9.jsonl.
"""

from __future__ import annotations

import json

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.bench.parse_eval import goals_agree
from lgmcts.language import taxonomy
from lgmcts.language.typos import correct_word
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

SCENES = load_case_scenes()
DRESSER = SCENES["bedroom_dresser"]
# bedroom_dresser: blue jeans 0, black sock 1, white sock 2, red shirt 3, grey sweater 4, brown wallet 5, black watch 6,
# pink hairbrush 7, purple perfume bottle 8, green jewellery box 9, blue pyjamas 10, black glasses 11, white shorts 12,
# yellow dress 13, black phone 14
BEACH = SCENES["beach"]
# beach: red bucket 0, blue bucket 1, yellow spade 2, green spade 3, black sunglasses 4, white towel 5, orange sunscreen 6,
# white shell 7, pink shell 8, white shell 9, red beach ball 10, blue water bottle 11, yellow hat 12, black goggles 13,
# green book 14, purple flip-flops 15
FLORIST = SCENES["florists_bench"]  # red rose 11, yellow tulip 12, white vase 0, blue vase 1, ...
CLOTHES = [0, 1, 2, 3, 4, 10, 12, 13]


def scene_of(*objects: tuple[str, str]) -> Scene:
    return Scene(Workspace(), tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.07 * i, 0.0, 0.0))
                                    for i, (n, c) in enumerate(objects)))


def agree(text, want, scene=DRESSER, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


# -- everyday categories ---------------------------------------------------------------------------------

@pytest.mark.parametrize("text,want,scene", [
    ("arrange the clothes in a row", [["line", CLOTHES]], DRESSER),
    ("put every item of clothing in a line", [["line", CLOTHES]], DRESSER),
    ("line up the blooms", [["line", [11, 12]]], FLORIST),
    ("put the flowers to the right of the bucket", [["spatial", [11, 12], ["right"], 10]], FLORIST),
])
def test_new_categories_name_their_members(text, want, scene):
    agree(text, want, scene)


@pytest.mark.parametrize("objects,word,unclear", [
    ((("shirt", "red"), ("hat", "blue"), ("cup", "white")), "clothes", "hat"),
    ((("rose", "red"), ("cactus", "green")), "flowers", "cactus"),
    ((("teddy bear", "brown"), ("block", "red")), "toys", "block"),
    ((("phone", "black"), ("watch", "black")), "electronics", "watch"),
    ((("croissant", "brown"), ("muffin", "brown")), "pastries", "muffin"),
])
def test_a_category_with_an_object_of_unclear_membership_is_refused_naming_it(objects, word, unclear):
    msg = refusal_of(f"put the {word} in a line", scene_of(*objects))
    assert "unclear" in msg and unclear in msg


def test_a_colour_that_leaves_out_the_unclear_object_reads_the_category():
    scene = scene_of(("shirt", "red"), ("sock", "red"), ("hat", "blue"))
    agree("put the red clothes in a line", [["line", [0, 1]]], scene)
    assert "hat" in refusal_of("put the clothes in a line", scene)


def test_an_object_named_like_the_category_still_wins():
    scene = scene_of(("flower", "yellow"), ("flower", "red"), ("rose", "red"))  # kitting pieces named "flower"
    agree("put the flowers in a line", [["line", [0, 1]]], scene)


def test_users_give_unclear_members_in_a_category_file(tmp_path):
    f = tmp_path / "cats.json"
    f.write_text(json.dumps([{"name": "snack", "words": ["snack"], "members": ["crisps", "pretzel"],
                              "unclear": ["apple"]}]))
    try:
        assert taxonomy.load_categories(f) == 1
        scene = scene_of(("pretzel", "brown"), ("crisps", "yellow"), ("apple", "red"))
        assert "apple" in refusal_of("put the snacks in a line", scene)
        agree("put the snacks in a line", [["line", [0, 1]]], scene_of(("pretzel", "brown"), ("crisps", "yellow")))
    finally:
        taxonomy.unregister_user_categories()


def test_every_builtin_unclear_kind_is_no_member_of_its_own_category():
    for c in taxonomy.BUILTIN_CATEGORIES:
        assert not set(c.unclear) & set(c.members), c.name


# -- plural-form names of one object ----------------------------------------------------------------------

@pytest.mark.parametrize("text,want,scene", [
    ("take the jeans and put them behind the sweater", [["spatial", [0], ["behind"], 4]], DRESSER),
    ("grab the pyjamas and stack them on the shirt", [["tower", [3, 10]]], DRESSER),
    ("pick up the sunglasses and put them left of the book", [["spatial", [4], ["left"], 14]], BEACH),
    # an alias ("pajamas" for the pyjamas): the word list says it is plural-only
    ("take the pajamas and put them behind the dress", [["spatial", [10], ["behind"], 13]], DRESSER),
    # no word list knows "flip flops": the scene names one object so
    ("take the flip flops and put them in front of the book", [["spatial", [15], ["front"], 14]], BEACH),
])
def test_them_refers_to_one_object_with_a_plural_name(text, want, scene):
    agree(text, want, scene)


def test_it_between_a_plural_named_object_and_a_plain_singular_is_refused_naming_both():
    msg = refusal_of("put the sweater behind the jeans and the socks in front of it", DRESSER)
    assert "'the jeans'" in msg and "'the sweater'" in msg
    # the closest phrase of the pronoun's own number stays the reading
    agree("put the jeans behind the sweater and the socks in front of it",
          [["spatial", [0], ["behind"], 4], ["spatial", [1, 2], ["front"], 4]])


def test_them_for_one_object_with_a_singular_name_is_still_refused():
    assert "them" in refusal_of("take the sweater and put them behind the wallet", DRESSER)


# -- "but not the X one" after a pattern -------------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("arrange the shells in a row but not the pink one", [["line", [7, 9]]]),
    ("stack the buckets and line up the shells but not the pink shell", [["tower", [0, 1]], ["line", [7, 9]]]),
])
def test_but_not_after_a_pattern_takes_the_objects_out_of_the_group(text, want):
    agree(text, want, BEACH, any_order=True)


@pytest.mark.parametrize("text,word", [
    ("line up the shells but not the red one", "red"),           # no red shell: excludes nothing
    ("put the hat behind the towel but not too far", "not"),      # no object: still a negation
])
def test_but_not_that_takes_nothing_out_is_refused(text, word):
    assert word in refusal_of(text, BEACH)


@pytest.mark.parametrize("text,want,scene", [
    ("put the shells and the buckets in a circle but not the pink shell", [["circle", [0, 1, 7, 9]]], BEACH),
    ("put the shells and the buckets in a line except the white ones", [["line", [0, 1, 8]]], BEACH),
    ("put the mugs and the pots in a row except the black one", [["line", [1, 2, 3, 6]]], SCENES["camping"]),
])
def test_an_exclusion_after_joined_groups_takes_from_the_one_group_holding_it(text, want, scene):
    agree(text, want, scene)


@pytest.mark.parametrize("text", [
    "put the mugs and the pots in a line except the red ones",  # the red mug too? (a red mug and a red pot)
    "put the mugs and the pots in a row except the red pot",    # said of the pots, but a mug is red as well
])
def test_an_exclusion_after_joined_groups_whose_colour_is_in_another_group_is_refused(text):
    assert "except" in refusal_of(text, SCENES["camping"])


def test_but_do_not_move_is_still_a_keep_goal():
    agree("line up the shells but do not move the book", [["line", [7, 8, 9]], ["keep", [14]]], BEACH)


# -- remarks that leave the goals free ---------------------------------------------------------------------

@pytest.mark.parametrize("text,want", [
    ("line up the shells, the colour order does not matter", [["line", [7, 8, 9]]]),
    ("line up the shells, the order of the colours doesn't matter", [["line", [7, 8, 9]]]),
    ("put the shells in a row in any colour order", [["line", [7, 8, 9]]]),
    ("put the hat behind the towel, the exact spot doesn't matter", [["spatial", [12], ["behind"], 5]]),
    ("put the hat behind the towel, doesn't matter where", [["spatial", [12], ["behind"], 5]]),
    ("put the hat behind the towel, anywhere is fine", [["spatial", [12], ["behind"], 5]]),
    ("stack the buckets, either one on top", [["tower", [0, 1]]]),
])
def test_a_remark_that_leaves_order_or_spot_free_is_dropped(text, want):
    agree(text, want, BEACH, any_order=True)


def test_a_remark_with_a_constraint_is_not_dropped():
    assert refusal_of("put the hat behind the towel, but not too close", BEACH)


# -- typos ----------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("token,targets,want", [
    ("pnes", {"pens", "phones"}, "pens"),      # a swap of neighbours beats two added letters
    ("plaets", {"plates", "plants"}, "plates"),  # ... and a changed letter
    ("botl", {"bowl", "bottle"}, None),          # no swap: still a tie
    ("balck", {"black", "back"}, None),          # a swap, but a direction word against a colour: a tie
])
def test_a_swap_of_neighbouring_letters_wins_unless_the_stakes_differ(token, targets, want):
    assert correct_word(token, frozenset(targets))[0] == want


@pytest.mark.parametrize("text,want", [
    ("Lnie up the shlels", [["line", [7, 8, 9]]]),
    ("pput the hat behind the towel", [["spatial", [12], ["behind"], 5]]),
])
def test_typos_in_the_verb_and_the_noun_of_one_short_sentence(text, want):
    agree(text, want, BEACH)


def test_hart_is_heart_again_now_that_art_supplies_are_a_category():
    agree("put the hart behind the star", [["spatial", [12], ["behind"], 13]], SCENES["mixed"])


# -- "n" / "&" for "and"; "the pieces" among game pieces ----------------------------------------------------

def test_text_speak_n_and_ampersand_join_like_and():
    agree("line up the shells n stack the buckets", [["line", [7, 8, 9]], ["tower", [0, 1]]], BEACH, any_order=True)
    agree("put the shells & the buckets in a line", [["line", [0, 1, 7, 8, 9]]], BEACH)


def test_n_stays_a_letter_in_a_scene_with_a_letter_n():
    agree("put m n in a line", [["line", [9, 10]]], SCENES["workshop"])  # letters M and N


def test_the_pieces_among_game_pieces_and_other_objects_is_refused_naming_both():
    msg = refusal_of("put the pieces in a line", SCENES["boardgame"])
    assert "game pieces" in msg and "pawn" in msg
    agree("put the red pieces in a line", [["line", [0, 4, 10, 13]]], SCENES["kitting"])  # a kit: any object


def test_a_category_word_that_is_the_first_word_of_a_name_names_the_category_members():
    scene = scene_of(("flower pot", "red"), ("flower pot", "blue"), ("rose", "red"), ("tulip", "yellow"))
    agree("put the flowers in a line", [["line", [2, 3]]], scene)
    agree("put the flower pots in a line", [["line", [0, 1]]], scene)
    agree("put the flowers in a line", [["line", [0, 1, 2]]], SCENES["garden"])  # no flowers: the flower pots


# -- ", not B" that turns down what the sentence asks for ------------------------------------------------------

BAR = SCENES["cocktail_bar"]  # silver shaker 0, ..., blue/green/white glass 5-7, yellow lemon 9, red jar 15


@pytest.mark.parametrize("text", [
    "line up the glasses, but not in a straight line",   # was read as the line it turns down
    "put the glasses in a line, not in a row",
    "stack the coasters, not in a pile",
    "put the lemon behind the jar, not behind it",
])
def test_a_turned_down_alternative_that_is_the_goal_itself_is_refused(text):
    assert "turns down" in refusal_of(text, BAR)


@pytest.mark.parametrize("text,want", [
    ("put the glasses in a line, not in a circle", [["line", [5, 6, 7]]]),
    ("put the lemon behind the jar, not behind the shaker", [["spatial", [9], ["behind"], 15]]),
    ("put the lemon behind the jar, not in front of it", [["spatial", [9], ["behind"], 15]]),
])
def test_a_turned_down_alternative_that_differs_is_still_dropped(text, want):
    agree(text, want, BAR)


# -- "in the box" with no box in the scene --------------------------------------------------------------------

@pytest.mark.parametrize("text", ["put the shells in a box", "put the shells in the bin", "put the hat into the bag"])
def test_inside_a_container_the_scene_lacks_is_refused_not_read_as_a_rectangle(text):
    assert "inside" in refusal_of(text, BEACH)


@pytest.mark.parametrize("text", ["put the shells and the buckets in a box shape",
                                  "arrange the shells and the buckets into a box shape"])
def test_a_box_shape_is_still_a_rectangle(text):
    agree(text, [["rectangle", [0, 1, 7, 8, 9]]], BEACH)
