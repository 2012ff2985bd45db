"""Unit tests of the tenth language round (issue 12, from the eighth outsider's misses): a pronoun that is
the reference object of a new step ("..., then put C behind it") after a clause with two phrases of its
number is refused naming both; "the only X"; a keep clause at the end of a run-on instruction; "stays
put"; result openers ("by the end", "the final layout should have"); polite leads ("would you mind",
"if it's not too much trouble"); text speak; size words between objects of one name.

The phrasings are new ones (tests/data/parse_cases_v10.jsonl has more), not the outsider's texts."""

from __future__ import annotations

import pytest

from language_testkit import goals_of, load_case_scenes, refusal_of

from lgmcts.bench.parse_eval import goals_agree

SCENES = load_case_scenes()
MIXED = SCENES["mixed"]
# mixed: red block 0, blue block 1, green block 2, yellow block 3, red bowl 4, blue bowl 5, yellow cup 6,
# green cup 7, white cup 8, white bottle 9, black phone 10, white phone 11, red heart 12, yellow star 13


def agree(text, want, scene=MIXED, *, any_order=False):
    got = goals_of(text, scene)
    assert goals_agree(got, want, any_order=any_order), [g.to_dict() for g in got]


# -- a pronoun as the reference object of a new step -----------------------------------------------------

@pytest.mark.parametrize("text", [
    "put the red heart behind the white bottle, then put the yellow star in front of it",
    "Put the red heart behind the white bottle and then place the yellow star left of it.",
    "put the red heart behind the white bottle. put the yellow star to the right of it",
    "put the red heart behind the white bottle and put the yellow star on it",
    "put the red heart behind the white bottle; then the yellow star to its left",
])
def test_a_pronoun_after_a_new_step_with_two_singular_phrases_is_refused_naming_both(text):
    msg = refusal_of(text, MIXED)
    assert "the red heart" in msg and "the white bottle" in msg


@pytest.mark.parametrize("text,want", [
    # a parallel clause without a verb or "then": the parallel reference object (every tester read it so)
    ("put the red heart behind the white bottle and the yellow star in front of it",
     [["spatial", [12], ["behind"], 9], ["spatial", [13], ["front"], 9]]),
    ("put the red heart left of the white bottle and the yellow star to its right",
     [["spatial", [12], ["left"], 9], ["spatial", [13], ["right"], 9]]),
    # one phrase of the pronoun's number in the clause before: no rival
    ("put the cups behind the white bottle, then put the yellow star in front of it",
     [["spatial", [6, 7, 8], ["behind"], 9], ["spatial", [13], ["front"], 9]]),
    ("pick up the red heart and put it behind the white bottle", [["spatial", [12], ["behind"], 9]]),
    # nothing new moved: the second relation of the same object
    ("put the red heart behind the white bottle and to the left of it", [["spatial", [12], ["left", "behind"], 9]]),
])
def test_unambiguous_pronouns_still_resolve(text, want):
    agree(text, want)


def test_two_plural_phrases_before_a_new_step_are_refused_too():
    msg = refusal_of("put the cups behind the bowls, then put the phones in front of them", MIXED)
    assert "the cups" in msg and "the bowls" in msg
