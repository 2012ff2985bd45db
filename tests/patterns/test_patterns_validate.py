import pytest

from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import validate_goals

from pattern_scenes import scene_at

SCENE = scene_at([(0.35 + 0.06 * (k % 6), -0.3 + 0.1 * (k // 6)) for k in range(12)])


def gs(*goals):
    return GoalSet(tuple(goals))


def sp(obj, rel, anchor):
    return Goal("spatial", (obj,) if isinstance(obj, int) else tuple(obj), tuple(rel), anchor=anchor)


def fails(goals, *fragments, remedy=None):
    with pytest.raises(GoalError) as exc:
        validate_goals(goals, SCENE)
    for f in fragments:
        assert f in exc.value.message, exc.value.message
    assert exc.value.remedy, "every validation error carries a remedy"
    if remedy:
        assert remedy in exc.value.remedy, exc.value.remedy
    return exc.value


def test_valid_multi_pattern_goals_pass():
    validate_goals(gs(Goal("line", (0, 1, 2)), Goal("circle", (3, 4, 5, 6)), Goal("rectangle", (7, 8, 9, 10)),
                      Goal("tower", (0, 11)), sp(1, ["left", "behind"], 3)), SCENE)


def test_anchor_moved_by_another_goal_is_legal():
    validate_goals(gs(Goal("circle", (0, 1, 2, 3)), sp(5, ["behind"], 1)), SCENE)


def test_chains_and_compatible_relations_are_legal():
    validate_goals(gs(sp(0, ["left"], 1), sp(1, ["left"], 2), sp(0, ["left", "front"], 2)), SCENE)
    validate_goals(gs(sp(0, ["left"], 1), sp(0, ["behind"], 1)), SCENE)  # the 45 deg ray satisfies both
    validate_goals(gs(Goal("tower", (0, 1)), Goal("tower", (0, 1, 2))), SCENE)  # same supports


def test_empty_goal_set():
    fails(gs(), "the goal set is empty")


def test_unknown_pattern():
    e = fails(gs(Goal("zigzag", (0, 1))), "goal #1", "unknown pattern 'zigzag'", "line, circle, rectangle")
    assert "register_pattern" in e.remedy


def test_unknown_object_ids_list_the_scene_ids():
    fails(gs(Goal("line", (0, 1)), Goal("line", (2, 42))), "goal #2", "unknown object id(s) [42]",
          "the scene has ids [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]")


@pytest.mark.parametrize("pattern,n", [("line", 2), ("circle", 3), ("rectangle", 4), ("tower", 2)])
def test_too_few_objects(pattern, n):
    validate_goals(gs(Goal(pattern, tuple(range(n)))), SCENE)
    fails(gs(Goal(pattern, tuple(range(n - 1)))), f"a {pattern} needs at least {n} objects, got {n - 1}")


def test_duplicates_within_a_goal():
    fails(gs(Goal("line", (0, 1, 0))), "object(s) [0] appear more than once")


def test_spatial_needs_relation_and_anchor():
    fails(gs(Goal("spatial", (0,), (), anchor=1)), "needs a 'relation'")
    fails(gs(Goal("spatial", (0,), ("left",))), "needs an 'anchor'")


def test_relation_or_anchor_on_a_non_spatial_goal():
    fails(gs(Goal("line", (0, 1), ("left",))), "only apply to spatial goals", remedy="pattern 'spatial'")
    fails(gs(Goal("line", (0, 1), (), anchor=3)), "only apply to spatial goals")


@pytest.mark.parametrize("rel", [["left", "right"], ["behind", "front"]])
def test_contradictory_relation_pair(rel):
    fails(gs(sp(0, rel, 1)), "is contradictory")


def test_malformed_relations():
    fails(gs(sp(0, ["up"], 1)), "unknown relation 'up'")
    fails(gs(sp(0, ["left", "left"], 1)), "one label or two different labels")
    fails(gs(sp(0, ["left", "front", "behind"], 1)), "one label or two different labels")


def test_anchor_must_not_be_moved_by_the_same_goal():
    fails(gs(sp([0, 1], ["left"], 1)), "object 1 is both the anchor and a moved object")


def test_unknown_anchor():
    fails(gs(sp(0, ["left"], 99)), "unknown anchor id 99")


def test_object_in_two_towers_with_different_supports():
    fails(gs(Goal("tower", (0, 1, 2)), Goal("tower", (3, 2))), "puts object 2 on object 1",
          "puts it on object 3")
    fails(gs(Goal("tower", (0, 1)), Goal("tower", (1, 0))), "object 0", "on the table")


def test_two_objects_stacked_on_the_same_object():
    fails(gs(Goal("tower", (0, 1)), Goal("tower", (0, 2))), "objects 1 and 2 are both stacked directly on object 0")


def test_stacked_object_in_a_planar_pattern():
    e = fails(gs(Goal("tower", (0, 1)), Goal("line", (1, 2, 3))), "object 1 is stacked on object 0",
              "placed on the table by goal #2")
    assert "bottom of the tower" in e.remedy
    validate_goals(gs(Goal("tower", (0, 1)), Goal("line", (0, 2, 3))), SCENE)  # the bottom may be in a line
    validate_goals(gs(Goal("tower", (0, 1)), sp(1, ["left"], 5)), SCENE)  # a stacked object may be left of one


def test_spatial_two_cycle():
    fails(gs(sp(0, ["left"], 1), sp(1, ["left"], 0)), "spatial goals contradict", "object 0 left of object 1",
          "object 1 left of object 0")


def test_spatial_opposite_relations_between_the_same_pair():
    fails(gs(sp(0, ["left"], 1), sp(0, ["right"], 1)), "object 0 left of object 1 (goal #1)",
          "object 0 right of object 1 (goal #2)")


def test_spatial_three_cycle_reports_only_the_cycle():
    e = fails(gs(sp(4, ["front"], 5), sp(0, ["left"], 1), sp(1, ["left"], 2), sp(2, ["left"], 0)),
              "object 0 left of object 1", "object 1 left of object 2", "object 2 left of object 0")
    assert "object 4" not in e.message


def test_spatial_diagonal_contradiction():
    # 0 is left-behind of 1 (x and y both larger), 1 is behind 0 (x larger): no positions
    fails(gs(sp(0, ["left", "behind"], 1), sp(1, ["behind"], 0)), "spatial goals contradict")


def test_multi_object_spatial_goal_contradiction():
    fails(gs(sp([0, 2], ["right"], 1), sp(1, ["right"], 2)), "object 2 right of object 1", "object 1 right of object 2")
