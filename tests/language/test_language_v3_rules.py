"""Unit tests of the third round of parser rules: letters, rephrasings, exclusions after the
pattern, structural words, subject negation, towers named one by one, pronoun and "one" ambiguity,
typo stakes and the embedding guard for relations no pattern has."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.errors import ParseError
from lgmcts.goals import Goal
from lgmcts.language import parse
from lgmcts.language.priors_db import prior_database
from lgmcts.language.typos import correct_word
from lgmcts.language.vocabulary import SceneVocabulary

SCENES = load_case_scenes()
MIXED, KITCHEN, LETTERS, KITTING = SCENES["mixed"], SCENES["kitchen"], SCENES["letters"], SCENES["kitting"]


def goals(text, scene=MIXED):
    return goals_of(text, scene)


def refused(text, scene=MIXED) -> str:
    return refusal_of(text, scene)


# -- letters -------------------------------------------------------------------------------

@pytest.mark.parametrize("text, want", [
    ("B on A", [Goal("tower", (0, 1))]),
    ("put A left of C", [Goal("spatial", (0,), ("left",), 2)]),
    ("line up A, B and C", [Goal("line", (0, 1, 2))]),
    ("put A B and C in a line", [Goal("line", (0, 1, 2))]),
    ("put a heart to the left of A", [Goal("spatial", (3,), ("left",), 0)]),
    ("put the red A behind the ring", [Goal("spatial", (0,), ("behind",), 7)]),
    ("put A left of a block", [Goal("spatial", (0,), ("left",), 9)]),
])
def test_bare_letters_name_the_letters(text, want):
    assert goals(text, LETTERS) == want


def test_an_article_before_a_letter_is_refused_when_it_could_be_the_letter_a():
    assert "letters A and B" in refused("put a B behind the ring", LETTERS)


def test_a_letter_with_a_noun_names_its_object_alone():
    assert goals("put the blue L behind the flower", KITTING) == [Goal("spatial", (2,), ("behind",), 14)]
    assert goals("put the L-shaped blocks in a line", KITTING) == [Goal("line", (2, 3))]
    assert "ambiguous" in refused("put L left of T", KITTING)  # two L-blocks


def test_bare_letters_only_in_scenes_with_letters():
    v = SceneVocabulary(MIXED)
    assert v.match_noun(["b"], 0) is None and not v.word_letter("a")
    assert SceneVocabulary(LETTERS).word_letter("a") == frozenset({0})


# -- rephrasings ---------------------------------------------------------------------------

def test_timing_chatter_and_kind_words_are_dropped():
    assert goals("When you're done the cups should be in a ring. Thanks!") == [Goal("circle", (6, 7, 8))]
    assert goals("put the soda can behind the green bottle", SCENES["synonyms"]) == \
        [Goal("spatial", (10,), ("behind",), 9)]


def test_a_condition_is_not_chatter():
    refused("when the cup is behind the bowl, stack the blocks")


def test_a_pattern_verb_with_the_same_pattern_as_complement_is_one_goal():
    assert goals("stack the blocks into a tower") == [Goal("tower", (0, 1, 2, 3))]
    assert goals("line the cups up in a straight row") == [Goal("line", (6, 7, 8))]
    assert goals("Stack all the blocks on top of each other.") == [Goal("tower", (0, 1, 2, 3))]
    # a second verb is a second goal
    assert goals("stack the cups and stack the blocks") == [Goal("tower", (6, 7, 8)), Goal("tower", (0, 1, 2, 3))]


def test_a_chain_of_on_is_one_tower():
    assert goals("stack C on B on A", LETTERS) == [Goal("tower", (0, 1, 2))]


def test_descriptions_of_a_stack_read_top_object_first():
    for text in ("the red block goes on top of the blue block", "the red block should be stacked on the blue block",
                 "i want the red block stacked on the blue block"):
        assert goals(text) == [Goal("tower", (1, 0))], text


def test_a_tower_named_one_by_one_is_in_the_order_written():
    assert goals("stack C, B and A", LETTERS) == [Goal("tower", (2, 1, 0))]
    assert goals("stack the blocks") == [Goal("tower", (0, 1, 2, 3))]  # no order given: id order


# -- exclusions and structural words ---------------------------------------------------------

def test_an_exclusion_after_the_pattern_removes_from_the_objects_before_it():
    assert goals("put all the cups in a line except the white one") == [Goal("line", (6, 7))]
    assert goals("stack the blocks, except for the red one") == [Goal("tower", (1, 2, 3))]
    assert goals("put everything in a line except the phones") == \
        [Goal("line", tuple(i for i in range(14) if i not in (10, 11)))]


@pytest.mark.parametrize("text, word", [("put the cups in a line only", "only"),
                                        ("put the cups in a rwo except the bowl", "except"),
                                        ("put the phones on either side of the banana", "either")])
def test_structural_words_left_unread_are_refused(text, word):
    scene = SCENES["fig5"] if "banana" in text else MIXED
    assert f"'{word}'" in refused(text, scene)


def test_everything_with_a_colour():
    assert goals("put everything red in a row") == [Goal("line", (0, 4, 12))]
    assert goals("stack everything that's blue") == [Goal("tower", (1, 5))]


# -- negation ------------------------------------------------------------------------------

@pytest.mark.parametrize("text", ["the phones must not move", "make sure the phones don't move",
                                  "the phones shouldn't be touched", "the phones can't move"])
def test_a_negated_subject_with_a_move_verb_is_a_keep_goal(text):
    assert goals(text) == [Goal("keep", (10, 11))]


@pytest.mark.parametrize("text", ["the heart must not be behind the star", "the heart does not go behind the star"])
def test_a_negated_subject_with_another_verb_is_refused(text):
    assert "negated" in refused(text)


# -- pronouns and "one" --------------------------------------------------------------------

def test_a_pronoun_object_is_refused_when_the_clause_before_names_two_candidates():
    msg = refused("put the white cup on the red bowl and then put it left of the star")
    assert "the white cup" in msg and "the red bowl" in msg
    assert goals("take the red heart and place it to the left of the star") == [Goal("spatial", (12,), ("left",), 13)]
    # the reference object of a new step is refused too (the third and eighth outsiders read it as either;
    # tests/language/test_language_outsider8_rules.py): the heart or the star?
    msg = refused("put the heart behind the star and then put the bottle behind it")
    assert "the heart" in msg and "the star" in msg


def test_the_colour_one_is_refused_when_two_earlier_nouns_have_that_colour():
    assert "the blue block or the blue bowl" in refused(
        "put the red block left of the red bowl and the blue one behind the star")
    assert goals("line up the phones and then put the star in front of the black one") == \
        [Goal("line", (10, 11)), Goal("spatial", (13,), ("front",), 10)]
    assert goals("put all cups except the white one in a line") == [Goal("line", (6, 7))]


# -- relations -----------------------------------------------------------------------------

@pytest.mark.parametrize("text", ["put the blocks next to each other", "put the cups near each other"])
def test_next_to_each_other_is_no_tower(text):
    refused(text)  # the embedding's nearest key is "on top of each other"


def test_next_to_is_never_dropped_as_filler():
    assert "next to" in refused("put the cutlery in a row next to the basket", KITCHEN)


def test_right_before_a_direction_is_refused_with_both_readings():
    msg = refused("put the heart right behind the star")
    assert "directly behind" in msg and "to the right" in msg
    assert goals("put the heart back right of the star") == [Goal("spatial", (12,), ("right", "behind"), 13)]


@pytest.mark.parametrize("phrase, word", [("next to each other", "next"), ("near each other", "near"),
                                          ("beside one another", "beside")])
def test_embedding_matches_may_not_drop_proximity_words(phrase, word):
    with pytest.raises(ParseError, match=f"say '{word}'"):
        prior_database().match(phrase)


# -- typos ---------------------------------------------------------------------------------

def test_a_typo_between_a_direction_and_another_word_is_not_corrected():
    fix, note = correct_word("balck", frozenset({"back", "black", "block"}))
    assert fix is None and "'back'" in note and "'black'" in note
    assert correct_word("behnd", frozenset({"behind", "blend"}))[0] == "behind"


def test_done_is_no_typo_of_one():
    assert correct_word("done", frozenset({"one", "done"}))[0] in (None, "done")
    assert goals("once you are done, stack the bowls") == [Goal("tower", (4, 5))]


@pytest.mark.parametrize("text", ["put the red block infrontof the blue bowl", "stack the bowls on top of eachother",
                                  "do'nt move the cups"])
def test_words_typed_without_their_spaces(text):
    assert goals(text)


@pytest.mark.parametrize("text", ["put the cups in two rows", "stack the blocks in 2 towers",
                                  "put the blocks in a circle around the star", "put the light green cup in a line"])
def test_numbers_relations_and_adjectives_next_to_a_pattern_are_never_swallowed(text):
    refused(text)  # each was read as one line / one circle (of the blocks and the star) / a "right" relation


def test_another_pattern_phrase_is_a_second_goal():
    got = goals("Form a circle with the cups, and I'd like the blocks arranged in another circle.")
    assert got == [Goal("circle", (6, 7, 8)), Goal("circle", (0, 1, 2, 3))]


@pytest.mark.parametrize("index", [240, 434, 464, *range(1, 120, 3)])
def test_elgr_v2_phrasings_parse_to_their_goals(index):
    """elgr-v2's templates ("... in another evenly spaced circle", "all squares but the red one"),
    which the rules of this round must not break (three indices did break while they were written)."""
    from lgmcts.bench import get_suite

    task = get_suite("elgr-v2").generate(index)
    got, exp = parse(task.instruction, task.scene).goals.goals, task.goals.goals
    assert len(got) == len(exp)
    for k, (g, e) in enumerate(zip(got, exp)):
        assert (g.pattern, set(g.objects), set(g.relation)) == (e.pattern, set(e.objects), set(e.relation))
        if str(k) in task.anchor_choices or k in task.anchor_choices:
            assert set(g.anchor_choices) <= set(task.anchor_choices.get(k, task.anchor_choices.get(str(k))))
        else:
            assert g.anchor == e.anchor


def test_a_compound_of_a_pattern_noun_is_not_that_pattern():
    assert "semicircle" in refused("put the cups in a semicircle")  # its nearest key is "circle" (cos 0.71)


@pytest.mark.parametrize("text", ["Task: stack the bowls", "The goal is to stack the bowls.",
                                  "end state: the bowls stacked", "assemble the bowls into a tower"])
def test_labels_and_more_verbs(text):
    assert goals(text) == [Goal("tower", (4, 5))]


def test_the_rest_of_the_x_is_the_x_not_named_before():
    assert goals("put the red block behind the star and the rest of the blocks in a row") == \
        [Goal("spatial", (0,), ("behind",), 13), Goal("line", (1, 2, 3))]
    assert goals("stack the red and blue blocks, and put the remaining blocks in a line") == \
        [Goal("tower", (0, 1)), Goal("line", (2, 3))]


def test_vague_quantities_and_shared_arrangements_are_refused():
    assert "'some'" in refused("put some cups in a line")  # "some" was a filler: every cup
    assert "both in a line" in refused("put the cups in a line and the cups in a circle")


@pytest.mark.parametrize("text", ["put the things that are the colour of the heart in a line",
                                  "put the objects in the colour of the heart in a row",
                                  "put the objects that are coloured the same as the heart in a line"])
def test_more_of_the_same_colour_family(text):
    assert goals(text) == [Goal("line", (0, 4))]


def test_each_of_and_every_single():
    assert goals("put each of the cups behind the red bowl") == [Goal("spatial", (6, 7, 8), ("behind",), 4)]
    assert goals("put every single block in a row") == [Goal("line", (0, 1, 2, 3))]


@pytest.mark.parametrize("text", ["stack the bowls and leave the cups", "stack the bowls, leaving the cups",
                                  "stack the bowls and keep the cups", "leave the cups in a row"])
def test_leave_and_keep_are_no_rearranging_verbs(text):
    assert "'lea" in refused(text) or "'kee" in refused(text)  # the cups were stacked with the bowls
    assert goals("stack the bowls, leaving the cups where they are") == [Goal("tower", (4, 5)), Goal("keep", (6, 7, 8))]


@pytest.mark.parametrize("text", ["put the cups in a line on the red bowl", "put the cups in a circle with the heart",
                                  "put the cups in a line from the heart to the star", "put the heart in a circle of cups"])
def test_objects_on_both_sides_of_a_pattern_phrase_are_refused(text):
    assert "before and after" in refused(text)  # each joined the later objects to the arrangement


@pytest.mark.parametrize("text", ["First, stack the cups. Then, line up the bowls.", "1. stack the cups\n2. line up the bowls",
                                  "- stack the cups\n- line up the bowls", "To start, stack the cups; then line up the bowls",
                                  "hi robot! stack the cups, then line up the bowls, thank you very much"])
def test_openers_lists_and_thanks(text):
    assert goals(text) == [Goal("tower", (6, 7, 8)), Goal("line", (4, 5))]  # "first" was a tower order word


def test_first_is_still_a_tower_order_word_inside_a_tower():
    assert goals("make a tower: first the green block, then the red block") == [Goal("tower", (2, 0))]


def test_the_shapes_are_not_the_letters():
    assert goals("put the letters in a line and the shapes in a circle", LETTERS) == \
        [Goal("line", (0, 1, 2)), Goal("circle", (3, 4, 5, 6, 7, 8))]


def test_ordered_towers_of_bare_letters():
    assert goals("put B at the bottom, A in the middle and C on top", LETTERS) == [Goal("tower", (1, 0, 2))]
    assert goals("make a tower with B at the bottom and A on top", LETTERS) == [Goal("tower", (1, 0))]


@pytest.mark.parametrize("text, want", [
    ("put the heart in fromt of the star", [Goal("spatial", (12,), ("front",), 13)]),  # tied with "from"
    ("put the cups in a circlr", [Goal("circle", (6, 7, 8))]),  # tied with "circular", the same pattern
    ("put the heart on the rightside of the star", [Goal("spatial", (12,), ("right",), 13)]),
])
def test_typos_against_function_words_and_forms_of_one_pattern_word(text, want):
    assert goals(text) == want


@pytest.mark.parametrize("text", ["stack the bowls as well as line up the cups", "stack the bowls, after which line up the cups"])
def test_joiners_between_clauses(text):
    assert goals(text) == [Goal("tower", (4, 5)), Goal("line", (6, 7, 8))]


def test_the_other_x_needs_an_x_named_before():
    assert "no block is named before" in refused("put the heart behind the star and the other blocks in a line")
    assert goals("put the red block behind the star and all other blocks in a line") == \
        [Goal("spatial", (0,), ("behind",), 13), Goal("line", (1, 2, 3))]


def test_a_colour_alone_names_the_one_object_of_that_colour():
    assert goals("put the black behind the star") == [Goal("spatial", (10,), ("behind",), 13)]
    assert "'blue'" in refused("put the blue behind the star")  # a blue block and a blue bowl
    assert goals("stack the red and blue blocks, and put the remaining blocks in a line") == \
        [Goal("tower", (0, 1)), Goal("line", (2, 3))]  # "stack the red" is no clause of its own


def test_a_relation_without_its_object_reuses_the_anchor_before():
    assert goals("put the fork on the left of the blue plate and the knife on the right", KITCHEN) == \
        [Goal("spatial", (4,), ("left",), 1), Goal("spatial", (6,), ("right",), 1)]
    refused("put the heart behind one block and the bottle in front")  # the same block? not chosen yet
    refused("put the cups in a line and the heart to the left")


def test_a_colour_before_an_unknown_noun_is_not_the_object_of_that_colour():
    assert "['purple', 'elephants']" in refused("put the purple elephants in a line", KITTING)
