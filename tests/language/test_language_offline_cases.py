"""The offline parser against the hand-written case set and the benchmark generator."""

from __future__ import annotations

import pytest

from language_testkit import goal_from_compact, load_case_scenes, load_cases

from lgmcts.errors import ParseError
from lgmcts.language import parse
from lgmcts.language.offline import OfflineParser

CASES = load_cases()
SCENES = load_case_scenes()


def test_case_set_is_large_and_covers_every_family():
    good = [c for c in CASES if "goals" in c]
    assert len(CASES) >= 200
    assert len(good) >= 200
    patterns = {g[0] for c in good for g in c["goals"]}
    assert {"line", "circle", "rectangle", "tower", "spatial"} <= patterns
    assert sum(len(c["goals"]) == 2 for c in good) >= 40
    assert sum(len(c["goals"]) == 3 for c in good) >= 8
    relations = {tuple(g[2]) for c in good for g in c["goals"] if g[0] == "spatial"}
    assert len(relations) == 8  # four sides and four diagonals
    assert {c["scene"] for c in CASES} <= set(SCENES)


@pytest.mark.parametrize("case", CASES, ids=[f"{k}:{c['text'][:40]}" for k, c in enumerate(CASES)])
def test_offline_parser_gets_the_case_right(case):
    scene = SCENES[case["scene"]]
    if "error" in case:
        with pytest.raises(ParseError) as info:
            parse(case["text"], scene)
        assert case["error"].lower() in str(info.value).lower()
        assert info.value.remedy
        return
    result = parse(case["text"], scene)
    assert list(result.goals.goals) == [goal_from_compact(g) for g in case["goals"]]
    assert len(result.evidence) == len(result.goals)
    assert result.backend == "offline"


def test_offline_parser_is_deterministic():
    p = OfflineParser()
    for case in CASES[::7]:
        if "goals" in case:
            a = p.parse(case["text"], SCENES[case["scene"]])
            b = p.parse(case["text"], SCENES[case["scene"]])
            assert a == b


def test_one_x_anchor_gives_the_planner_every_candidate():
    scene = SCENES["mixed"]
    r = parse("Put the white bottle behind one cup.", scene)
    g = r.goals.goals[0]
    assert g.anchor is None and g.anchors == (6, 7, 8)
    assert "the planner chooses" in " ".join(r.evidence[0].notes)
    # a cup that another goal moves is still a candidate: the planner places it first
    r = parse("Put objects 6 and 12 in a line; and put the bottle behind one cup.", scene)
    assert r.goals.goals[1].anchors == (6, 7, 8)


def test_anchor_among_the_moved_objects_is_taken_out_of_them():
    r = parse("Put all cups to the left of one cup.", SCENES["mixed"])
    g = r.goals.goals[0]
    assert g.anchor == 6 and g.objects == (7, 8)
    assert any("removed from its objects" in n for n in r.evidence[0].notes)


def test_errors_name_the_words_that_could_not_be_placed():
    with pytest.raises(ParseError) as info:
        parse("Put the cups in a line and juggle the flamingos.", SCENES["mixed"])
    assert "juggle" in str(info.value) or "flamingos" in str(info.value)


def test_benchmark_generator_phrasings_parse_to_the_generated_goals():
    elgr = pytest.importorskip("lgmcts.bench.elgr")
    bad = []
    for i in range(0, 200, 2):
        task = elgr.generate(i)
        got = parse(task.instruction, task.scene).goals.goals
        exp = task.goals.goals
        choices = task.anchor_choices
        ok = len(got) == len(exp)
        for k, (g, e) in enumerate(zip(got, exp)):
            ok &= (g.pattern, sorted(g.objects), set(g.relation)) == (e.pattern, sorted(e.objects), set(e.relation))
            if k in choices:  # "one X": the parser lists the acceptable anchors, the planner picks
                ok &= bool(g.anchor_choices) and set(g.anchor_choices) <= set(choices[k])
            else:
                ok &= g.anchor == e.anchor
        if not ok:
            bad.append((i, task.instruction, [x.to_dict() for x in got], [x.to_dict() for x in exp]))
    assert not bad, bad[:3]
