"""Objects in stacks and partly hidden ones, without masks and with: the lower members of stacks,
seen only as a ring around what rests on them (often only its near half: the far side lies in the
shadow of the upper object), are found and sized from their visible edges; an object seen in two
pieces on both sides of the shadow of a taller one in front of it is one object."""

import math

import pytest

from lgmcts.bench.objects import kitting_shape
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace

SCENE = Scene(Workspace(), (
    # a plate under a plate a little narrower (a 4.5 mm rim) under a tall box
    SceneObject(0, "plate", "orange", Cylinder(0.09, 0.0177), Pose2D(0.5624, 0.2823)),
    SceneObject(1, "plate", "black", Cylinder(0.0856, 0.0187), Pose2D(0.5636, 0.2834), on=0),
    SceneObject(2, "box", "green", Box((0.0975, 0.0689, 0.0579)), Pose2D(0.5618, 0.2824, 1.188), on=1),
    # a wide plate under a bowl under a plate: only the near crescent of the lowest one is seen
    SceneObject(3, "plate", "red", Cylinder(0.104, 0.016), Pose2D(0.42, -0.1)),
    SceneObject(4, "bowl", "blue", Cylinder(0.077, 0.057), Pose2D(0.422, -0.102), on=3),
    SceneObject(5, "plate", "yellow", Cylinder(0.073, 0.016), Pose2D(0.421, -0.1), on=4),
    # a fork behind a tall can: seen as two pieces, one either side of the can's shadow
    SceneObject(6, "can", "white", Cylinder(0.032, 0.12), Pose2D(0.57, -0.06)),
    SceneObject(7, "fork", "gray", Box((0.188, 0.027, 0.013)), Pose2D(0.65, -0.05, math.pi / 2 + 0.1)),
    # a hexagon under a ring
    SceneObject(8, "hexagon", "cyan", kitting_shape("hexagon", 0.053), Pose2D(0.36, 0.2, 0.4)),
    SceneObject(9, "ring", "yellow", kitting_shape("ring", 0.038), Pose2D(0.36, 0.198), on=8),
    # a 3-high tower whose top is a 10 mm square (16 cells of the top view, edge cells included)
    SceneObject(10, "hexagon", "white", kitting_shape("hexagon", 0.046), Pose2D(0.47, 0.14, 0.2)),
    SceneObject(11, "disc", "green", kitting_shape("disc", 0.03), Pose2D(0.471, 0.14), on=10),
    SceneObject(12, "square", "olive", kitting_shape("square", 0.01), Pose2D(0.47, 0.141, 0.5), on=11),
))


@pytest.fixture(scope="module", params=[False, True], ids=["no-masks", "masks"])
def seen(request):
    frame = add_realistic_noise(render_frame(SCENE), seed=11)
    return perceive_frame(frame, masks=frame.segmentation if request.param else None)


def _match(res, obj_id):
    """The perceived object nearest the true one's centre and top."""
    o = SCENE.obj(obj_id)
    top = SCENE.base_z(obj_id) + o.height
    s = res.scene
    return min(s.objects, key=lambda q: q.pose.distance_to(o.pose) + abs(s.base_z(q.id) + q.height - top))


def test_every_member_of_every_stack_is_found_and_nothing_invented(seen):
    assert len(seen.scene.objects) == len(SCENE.objects), seen.warnings
    assert len({_match(seen, i).id for i in SCENE.ids}) == len(SCENE.objects)
    assert seen.hidden_under == ()  # nothing here is fully hidden


@pytest.mark.parametrize("obj_id", [0, 3, 4])
def test_lower_members_are_sized_from_their_visible_edges(seen, obj_id):
    got = _match(seen, obj_id)
    assert got.shape.type == "cylinder"
    assert abs(got.shape.radius - SCENE.obj(obj_id).shape.radius) <= 0.0025  # 5 mm across
    assert got.pose.distance_to(SCENE.pose(obj_id)) <= 0.004
    assert abs(got.height - SCENE.obj(obj_id).height) <= 0.005


@pytest.mark.parametrize("obj_id", [1, 2, 4, 5, 9, 11, 12])
def test_supports_follow_the_stack(seen, obj_id):
    assert _match(seen, obj_id).on == _match(seen, SCENE.obj(obj_id).on).id
    assert abs(_match(seen, obj_id).height - SCENE.obj(obj_id).height) <= 0.005


def test_the_small_top_of_a_tower_is_an_object(seen):
    top = _match(seen, 12)
    assert top.color == "olive" and top.pose.distance_to(SCENE.pose(12)) <= 0.004
    assert max(top.shape.footprint.bounds[2:]) <= 0.01


def test_an_object_cut_by_a_shadow_is_one_object(seen):
    fork = _match(seen, 7)
    assert fork.shape.type == "box" and fork.color == "gray"
    assert abs(max(fork.shape.size[:2]) - 0.188) <= 0.005 and abs(min(fork.shape.size[:2]) - 0.027) <= 0.005


def test_what_rests_on_what_rests_on_a_lower_member_is_found_too():
    """``resting_on`` on geometry alone: the visible near crescent of a plate (190 degrees of its
    rim), the black plate on it (its region has a notch where a box on it stands), and the box at the
    far side, outside the crescent's hull: the box rests on the plate that rests on the crescent's
    object; a can beside the stack rests on neither."""
    import numpy as np
    from shapely.geometry import Point, box

    from lgmcts.perception.stacks import resting_on

    ang, r = np.meshgrid(np.radians(np.linspace(85, 275, 120)), np.linspace(0.0862, 0.0898, 4))
    crescent = np.c_[(r * np.cos(ang)).ravel(), (r * np.sin(ang)).ravel()]
    top_box = box(0.01, -0.02, 0.07, 0.02)
    plate = Point(0, 0).buffer(0.0856).difference(top_box)
    can = Point(0.125, 0.0).buffer(0.032)
    found = resting_on(crescent, [can, top_box, plate], 0.006)
    assert len(found) == 2 and any(g is top_box for g in found) and any(g is plate for g in found)
    assert resting_on(crescent, [can], 0.006) == []
