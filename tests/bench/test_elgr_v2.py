"""elgr-v2: elgr-v1's tasks worded as people type them, with keep goals."""

from collections import Counter

import pytest

from lgmcts.bench import get_suite
from lgmcts.bench import templates_v2 as W
from lgmcts.bench.suite import task_id

SAMPLE = range(0, 160, 2)


@pytest.fixture(scope="module")
def tasks():
    suite = get_suite("elgr-v2")
    return [suite.generate(i) for i in SAMPLE]


def test_generation_is_deterministic(tasks):
    suite = get_suite("elgr-v2")
    for t in tasks[:8]:
        again = suite.generate(t.index)
        assert (again.instruction, again.goals, again.scene, again.target) == (t.instruction, t.goals, t.scene,
                                                                               t.target)
        assert t.id == task_id("elgr-v2", t.index)


def test_keep_goals_name_objects_the_target_leaves_in_place(tasks):
    kept = [t for t in tasks if t.meta["keep"]]
    assert 0.15 * len(tasks) <= len(kept) <= 0.45 * len(tasks)
    for t in kept:
        goal = t.goals.goals[-1]
        assert goal.pattern == "keep" and len(goal.objects) == 1
        (oid,) = goal.objects
        assert t.target.pose(oid) == t.scene.pose(oid) and t.scene.obj(oid).on is None
        assert all(oid not in g.objects and g.anchor != oid for g in t.goals.goals[:-1])
    plain = [t for t in tasks if not t.meta["keep"]]
    assert all(all(g.pattern != "keep" for g in t.goals.goals) for t in plain)


def test_wording_is_varied_and_reaches_words_outside_the_exact_keys(tasks):
    text = " ".join(t.instruction.lower() for t in tasks)
    sbert_words = [w for words in W.PATTERN_WORDS.values() for w in words[3:]]
    assert sum(w in text for w in sbert_words) >= 6
    assert sum(t.meta["typo"] is not None for t in tasks) >= 1
    assert any(t.instruction.endswith("?") for t in tasks)
    forms = Counter(f for t in tasks for f in t.meta["forms"])
    assert len(forms) >= 15
    assert len({t.instruction for t in tasks}) == len(tasks)
    v1 = get_suite("elgr-v1")
    assert all(v1.generate(i).instruction != t.instruction for i, t in zip(SAMPLE, tasks[:5]))


def test_every_relation_set_has_several_phrasings():
    assert len(W.RELATION_WORDS) == 8
    assert all(len(v) >= 4 for v in W.RELATION_WORDS.values())
