"""Generators: determinism, independence of indices, validity of every sampled task."""

import json

import pytest

from lgmcts.bench import get_suite, read_task, suite_ids, write_task
from lgmcts.bench.objects import ELGR_ACROSS_M, KITTING, kitting_shape
from lgmcts.bench.judge import goals_match
from lgmcts.bench.templates import RELATIONS_12, denotation
from lgmcts.bench.verify import task_problems
from lgmcts.goals import goals_to_dict
from lgmcts.patterns import check_goals
from lgmcts.scene import Prism, arrangement_problems, scene_from_dict, scene_to_dict
from lgmcts.scene.shapes import is_valid_polygon

ELGR_SAMPLE = list(range(0, 1600, 40)) + [1599]
SF_SAMPLE = [0, 1, 4294, 4295, 4296, 7710, 7711, 7712, 9045, 9046, 9047, 11485]


def test_suites_registered_with_paper_sizes():
    assert {"elgr-v1", "structformer-v1"} <= set(suite_ids())
    assert get_suite("elgr-v1").size >= 1600
    sf = get_suite("structformer-v1")
    counts = {}
    for i in (0, 4294, 4295, 7710, 7711, 9045, 9046, 11485):
        counts.setdefault(sf.family_of(i), []).append(i)
    assert sf.size == 4295 + 3416 + 1335 + 2440
    assert [sf.family_of(i) for i in (4294, 4295, 7710, 7711, 9045, 9046)] == [
        "line", "circle", "circle", "tower", "tower", "dinner"]


def test_kitting_catalogue():
    assert len(KITTING) >= 13
    for name in KITTING:
        for across in ELGR_ACROSS_M:
            shape = kitting_shape(name, across)
            minx, miny, maxx, maxy = shape.footprint.bounds
            assert max(maxx - minx, maxy - miny) == pytest.approx(across, rel=0.03)
            if isinstance(shape, Prism):
                assert is_valid_polygon(shape.polygon)
                assert shape.footprint.exterior.is_ccw
            from shapely.geometry import Point
            assert shape.footprint.contains(Point(0.0, 0.0)), name


def _task_key(task):
    return (json.dumps(scene_to_dict(task.scene)), json.dumps(goals_to_dict(task.goals)),
            json.dumps(scene_to_dict(task.target)), task.instruction, json.dumps(task.meta, sort_keys=True))


@pytest.mark.parametrize("suite_id,index", [("elgr-v1", 7), ("elgr-v1", 1234), ("structformer-v1", 9100)])
def test_generation_is_deterministic_and_index_independent(suite_id, index):
    suite = get_suite(suite_id)
    a = suite.generate(index)
    suite.generate(index + 1)  # generating other tasks in between changes nothing
    suite.generate(3)
    b = suite.generate(index)
    assert _task_key(a) == _task_key(b)
    assert _task_key(a) != _task_key(suite.generate(index + 1))


@pytest.mark.parametrize("suite_id,sample", [("elgr-v1", ELGR_SAMPLE), ("structformer-v1", SF_SAMPLE)])
def test_sampled_tasks_are_valid(suite_id, sample):
    suite = get_suite(suite_id)
    for i in sample:
        task = suite.generate(i)
        scene_from_dict(scene_to_dict(task.scene))  # full validation, overlaps included
        assert task_problems(task) == [], (task.id, task_problems(task))
        assert arrangement_problems(task.target) == []
        assert check_goals(task.goals, task.target).ok
        assert not check_goals(task.goals, task.scene).ok
        assert len(task.scene.objects) <= (10 if suite_id == "elgr-v1" else 12)
        assert task.family == suite.family_of(i)


def test_elgr_references_denote_exactly_the_goal_objects():
    from lgmcts.bench import elgr

    seen_relations, seen_refs, n_stacked, n_crowded = set(), set(), 0, 0
    for i in range(0, 1600, 16):
        task = elgr.generate(i)
        n_stacked += task.meta["stacked"]
        n_crowded += task.meta["crowded"]
        seen_refs.update(task.meta["references"])
        for k, g in enumerate(task.goals):
            if g.pattern == "spatial":
                seen_relations.add(frozenset(g.relation))
                assert g.anchor in task.anchor_choices.get(k, (g.anchor,))
        assert goals_match(task.goals, task.goals, task.anchor_choices)
        if task.meta["stacked"]:
            assert any(o.on is not None for o in task.scene.objects)
    assert len(seen_relations) == 8  # 4 single labels + 4 diagonals (12 phrasings with word orders)
    assert len(RELATIONS_12) == 12
    assert {"color_all", "all_name", "same_color", "except", "unique"} <= seen_refs
    assert 0.2 < n_stacked / 100 < 0.5 and 0.3 < n_crowded / 100 < 0.7


def test_denotation_of_same_color_excludes_the_reference():
    from lgmcts.bench.templates import ObjectRef
    from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

    box = Box((0.04, 0.04, 0.02))
    objs = [SceneObject(0, "heart", "red", box, Pose2D(0.35, 0.0)), SceneObject(1, "star", "red", box, Pose2D(0.45, 0.0)),
            SceneObject(2, "star", "blue", box, Pose2D(0.55, 0.0)), SceneObject(3, "cross", "red", box, Pose2D(0.65, 0.0))]
    scene = Scene(Workspace(), tuple(objs))
    assert denotation(ObjectRef("same_color", name="heart"), scene) == (1, 3)
    assert denotation(ObjectRef("except", name="star", plural="stars", color="blue"), scene) == (1,)
    assert denotation(ObjectRef("unique", name="star", color="red"), scene) == (1,)
    assert denotation(ObjectRef("unique", name="star", color="green"), scene) == ()
    assert denotation(ObjectRef("any_name", name="star"), scene, exclude=(1,)) == (2,)


def test_generate_cli_writes_loadable_task_files(tmp_path):
    from lgmcts.cli import main

    assert main(["bench", "generate", "elgr-v1", "--limit", "3", "--out", str(tmp_path)]) == 0
    dirs = sorted(p for p in tmp_path.iterdir() if p.is_dir())
    assert [d.name for d in dirs] == ["elgr-v1-000000", "elgr-v1-000001", "elgr-v1-000002"]
    for d in dirs:
        assert {p.name for p in d.iterdir()} >= {"scene.json", "goal.json", "instruction.txt", "target.scene.json"}
        task = read_task(d)
        assert _task_key(task) == _task_key(get_suite("elgr-v1").generate(task.index))
    write_task(get_suite("structformer-v1").generate(7711), tmp_path)
    assert read_task(tmp_path / "structformer-v1-007711").family == "tower"


def test_dinner_tasks_are_table_settings():
    suite = get_suite("structformer-v1")
    for i in range(9046, 11486, 61):
        task = suite.generate(i)
        patterns = [g.pattern for g in task.goals]
        assert patterns[:2] == ["tower", "line"] and set(patterns[2:]) == {"spatial"}
        line = task.goals.goals[1]
        assert 2 <= len(line.objects) <= 3
        names = {task.scene.obj(o).name for o in line.objects}
        assert names <= {"fork", "knife", "spoon"}
        assert len(patterns) == 2 + len(line.objects)
