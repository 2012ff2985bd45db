"""The lower members of stacks are sized from the outermost points of their visible edge: the
outline of the raster of what is seen dips inside the points where they thin out next to the
shadow of what rests on them, and a circle through it came out 5-6 mm too narrow across (three
stacks of the development splits, seeds 2 and 3, drawn here alone)."""

import pytest

from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace

SCENE = Scene(Workspace(), (
    # a wide plate under a tall bowl
    SceneObject(0, "plate", "red", Cylinder(0.104, 0.018), Pose2D(0.580, -0.222)),
    SceneObject(1, "bowl", "red", Cylinder(0.073, 0.061), Pose2D(0.578, -0.220), on=0),
    # three plates, each a little narrower than the one below
    SceneObject(2, "plate", "gray", Cylinder(0.107, 0.018), Pose2D(0.552, 0.143)),
    SceneObject(3, "plate", "green", Cylinder(0.0905, 0.015), Pose2D(0.549, 0.144), on=2),
    SceneObject(4, "plate", "blue", Cylinder(0.086, 0.019), Pose2D(0.550, 0.146), on=3),
    # a bowl under a plate under a bowl
    SceneObject(5, "bowl", "red", Cylinder(0.070, 0.047), Pose2D(0.372, 0.019)),
    SceneObject(6, "plate", "white", Cylinder(0.0655, 0.015), Pose2D(0.372, 0.022), on=5),
    SceneObject(7, "bowl", "black", Cylinder(0.0615, 0.058), Pose2D(0.371, 0.021), on=6),
))


@pytest.fixture(scope="module", params=[False, True], ids=["no-masks", "masks"])
def seen(request):
    frame = add_realistic_noise(render_frame(SCENE), seed=5)
    return perceive_frame(frame, masks=frame.segmentation if request.param else None)


def _match(res, obj_id, truth=SCENE):
    o = truth.obj(obj_id)
    top = truth.base_z(obj_id) + o.height
    s = res.scene
    return min(s.objects, key=lambda q: q.pose.distance_to(o.pose) + abs(s.base_z(q.id) + q.height - top))


def test_nothing_missed_nothing_invented(seen):
    assert len(seen.scene.objects) == len(SCENE.objects), seen.warnings


@pytest.mark.parametrize("obj_id", [0, 2, 5])
def test_the_lowest_member_is_sized_within_five_mm_across(seen, obj_id):
    got = _match(seen, obj_id)
    assert got.shape.type == "cylinder"
    assert abs(2 * got.shape.radius - 2 * SCENE.obj(obj_id).shape.radius) <= 0.005
    assert got.pose.distance_to(SCENE.pose(obj_id)) <= 0.004


# boxes on what they rest on: the top-view cells of a box's walls also hold readings of the
# surface beside its base, which stretched the box by 5-6 mm (development splits, seeds 1 and 2)
BOXES = Scene(Workspace(), (
    SceneObject(0, "plate", "silver", Cylinder(0.1015, 0.0182), Pose2D(0.416, -0.263, 2.914)),
    SceneObject(1, "box", "brown", Box((0.0939, 0.1018, 0.0483)), Pose2D(0.418, -0.260, -0.806), on=0),
    SceneObject(2, "bowl", "green", Cylinder(0.0729, 0.0519), Pose2D(0.514, 0.216)),
    SceneObject(3, "box", "brown", Box((0.0985, 0.0784, 0.0353)), Pose2D(0.516, 0.215, -1.077), on=2),
    SceneObject(4, "box", "brown", Box((0.0498, 0.0498, 0.0545)), Pose2D(0.518, 0.214, 0.961), on=3),
))


@pytest.fixture(scope="module")
def boxes_seen():
    return perceive_frame(add_realistic_noise(render_frame(BOXES), seed=7))


@pytest.mark.parametrize("obj_id", [1, 3, 4])
def test_a_box_on_another_object_is_not_stretched_by_the_surface_beside_it(boxes_seen, obj_id):
    assert len(boxes_seen.scene.objects) == len(BOXES.objects), boxes_seen.warnings
    got = _match(boxes_seen, obj_id, BOXES)
    assert got.shape.type == "box"
    want = sorted(BOXES.obj(obj_id).shape.size[:2])
    assert max(abs(a - b) for a, b in zip(sorted(got.shape.size[:2]), want)) <= 0.003  # was 4-5.4 mm
    assert got.on == _match(boxes_seen, BOXES.obj(obj_id).on, BOXES).id
