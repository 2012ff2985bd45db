"""An object fully hidden under a wider one cannot be seen; the one on top says so, and the
benchmark's robot moves it aside and looks again."""

import pytest

from lgmcts.bench.objects import kitting_shape
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

SCENE = Scene(Workspace(), (
    SceneObject(0, "disc", "yellow", kitting_shape("disc", 0.038), Pose2D(0.45, -0.2)),
    SceneObject(1, "square", "red", kitting_shape("square", 0.055), Pose2D(0.451, -0.199, 0.3), on=0),  # hides 0
    SceneObject(2, "block", "blue", Box((0.05, 0.05, 0.036)), Pose2D(0.45, 0.1)),  # as tall, on the table
    SceneObject(3, "square", "green", kitting_shape("square", 0.058), Pose2D(0.6, -0.1)),
    SceneObject(4, "disc", "white", kitting_shape("disc", 0.04), Pose2D(0.6, -0.1), on=3),  # a visible stack
    SceneObject(5, "heart", "orange", kitting_shape("heart", 0.056), Pose2D(0.6, 0.2)),
    SceneObject(6, "pentagon", "purple", kitting_shape("pentagon", 0.04), Pose2D(0.6, 0.2, 0.5), on=5),  # hides 5's middle
))


@pytest.fixture(scope="module")
def result():
    return perceive_frame(add_realistic_noise(render_frame(SCENE), seed=2))


def _at(res, obj_id):
    p = SCENE.obj(obj_id).pose
    return min(res.scene.objects, key=lambda o: o.pose.distance_to(p) + (o.color != SCENE.obj(obj_id).color))


def test_an_object_on_a_hidden_support_is_named_and_nothing_is_invented(result):
    assert len(result.scene.objects) == 6  # the yellow disc is not seen, and not made up
    top = _at(result, 1)
    assert top.color == "red" and result.hidden_under == (top.id,)
    assert any(w.startswith(f"object {top.id} ") and "cannot see" in w for w in result.warnings)


def test_tall_objects_and_visible_stacks_are_not_flagged(result):
    assert _at(result, 2).on is None and _at(result, 4).on == _at(result, 3).id and _at(result, 6).on == _at(result, 5).id
    assert {_at(result, i).id for i in (2, 3, 4, 5, 6)}.isdisjoint(result.hidden_under)


def test_the_benchmark_robot_moves_the_tops_aside_and_sees_what_was_under_them():
    from dataclasses import dataclass

    from lgmcts.bench.perceived import perceive_task

    @dataclass(frozen=True)
    class _Task:
        scene: Scene

    look = perceive_task(_Task(SCENE), "realistic", seed=5)
    # every object on top of a stack, seen or hidden, is moved aside before planning
    assert sorted(a.object for a in look.prelude) == [1, 4, 6]
    assert all(a.purpose == "unstack" and a.on is None for a in look.prelude)
    red = next(a for a in look.prelude if a.object == 1)
    assert red.from_pose.distance_to(SCENE.pose(1)) < 1e-9
    assert look.truth.pose(1) == red.to_pose and look.truth.obj(1).on is None
    seen = look.task.scene
    assert seen.has(0) and seen.obj(0).color == "yellow" and seen.obj(0).name == "disc"
    assert seen.obj(0).pose.distance_to(SCENE.pose(0)) < 0.005
    assert sorted(seen.ids) == sorted(SCENE.ids)
    assert seen.obj(5).name == "heart" and all(o.on is None for o in seen.objects)
