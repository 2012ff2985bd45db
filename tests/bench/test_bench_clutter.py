"""clutter-v1: feasible by construction (target first, validated witness), kinds in equal parts,
splits of every suite, and ``--split`` on the command line."""

import json

import pytest

from lgmcts.bench import get_suite, suite_ids
from lgmcts.bench.verify import task_problems
from lgmcts.cli import main
from lgmcts.patterns import check_goals
from lgmcts.planner import plan_from_dict, validate_plan
from lgmcts.planner.bounds import plan_lower_bound
from lgmcts.scene import arrangement_problems

SAMPLE = [0, 1, 2, 3, 4, 5, 301, 302, 599]  # every kind, both splits, the last index


@pytest.fixture(scope="module")
def suite():
    return get_suite("clutter-v1")


@pytest.fixture(scope="module")
def tasks(suite):
    return {i: suite.generate(i) for i in SAMPLE}


def test_registered_with_three_kinds_in_equal_parts(suite):
    assert "clutter-v1" in suite_ids() and suite.size >= 600
    kinds = [suite.family_of(i) for i in range(suite.size)]
    assert {k: kinds.count(k) for k in set(kinds)} == {"dense": 200, "compound": 200, "household": 200}
    for split in ("dev", "test"):
        part = [kinds[i] for i in suite.split(split)]
        assert part.count("dense") == part.count("compound") == part.count("household") == 100


def test_tasks_are_feasible_by_construction(tasks):
    for i, t in tasks.items():
        assert task_problems(t) == [], t.id
        assert check_goals(t.goals, t.target).ok and arrangement_problems(t.target) == []
        assert not check_goals(t.goals, t.scene).ok
        witness = plan_from_dict(t.meta["witness"], scene=t.scene)
        report = validate_plan(t.scene, t.goals, witness)
        assert report.ok, f"{t.id}: {report.describe()}"
        assert len(witness.actions) == t.meta["witness_length"]
        assert 1 <= t.meta["lower_bound"] == plan_lower_bound(t.scene, t.goals) <= t.meta["witness_length"]
        assert t.meta["kind"] == t.family and t.meta["n_objects"] == len(t.scene.objects)


def test_kinds_have_their_character(tasks):
    for t in tasks.values():
        n, goals = len(t.scene.objects), t.goals.goals
        if t.family == "dense":
            assert 15 <= n <= 25 and len(goals) == 2 and t.meta["free_fraction"] < 0.3
        elif t.family == "compound":
            assert len(goals) == 3
        else:
            assert any(g.pattern == "tower" for g in goals)
            base = next(g for g in goals if g.pattern == "tower").objects[0]
            assert any(g.anchor == base for g in goals)  # the plate is tower base and anchor
            assert max(o.radius for o in t.scene.objects) >= 0.085


def test_generation_is_deterministic_and_index_independent(suite, tasks):
    again = suite.generate(4)
    assert again.scene == tasks[4].scene and again.goals == tasks[4].goals and again.meta == tasks[4].meta


def test_every_suite_has_disjoint_dev_and_test_halves():
    for sid in suite_ids():
        s = get_suite(sid)
        dev, test = s.split("dev"), s.split("test")
        assert not set(dev) & set(test) and sorted(dev + test) == list(range(s.size)), sid
        assert abs(len(dev) - len(test)) <= len(s.families), sid
    sf = get_suite("structformer-v1")
    assert {sf.family_of(i) for i in sf.split("dev")} == set(sf.families)  # halves of each family
    assert get_suite("elgr-v1").split("test")[0] == 800
    with pytest.raises(Exception, match="unknown split"):
        sf.split("train")


def test_cli_generate_and_run_take_the_split(tmp_path, capsys):
    out = tmp_path / "tasks"
    assert main(["bench", "generate", "clutter-v1", "--split", "test", "--limit", "2", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["clutter-v1-000300", "clutter-v1-000301"]
    meta = json.loads((out / "clutter-v1-000300" / "meta.json").read_text())
    assert {"witness", "witness_length", "lower_bound", "kind"} <= set(meta)
    run = tmp_path / "run"
    assert main(["bench", "run", "elgr-v1", "--split", "test", "--limit", "1", "--workers", "1", "--execute",
                 "none", "--no-progress", "--out", str(run)]) == 0
    rec = json.loads((run / "results.jsonl").read_text().splitlines()[0])
    assert rec["task"] == "elgr-v1-000800"
    assert json.loads((run / "run.json").read_text())[-1]["split"] == "test"
