"""White, silver and gray objects seen through ``realistic`` noise, without masks (as
``lgmcts bench run --perceive realistic`` sees them): a white object where the model's light
is brighter than the table's reference (its clean render is clipped to 255 there, so the
table-based balance over-corrects it) must stay white, not silver; silver and gray keep
their names beside it."""

import pytest

from lgmcts.bench.objects import kitting_shape
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace

SCENE = Scene(Workspace(), (
    # where dev task 110's white disc was seen as silver (noise seed 110): the clean table
    # around it is ~5 % brighter than TABLE_REFERENCE_RGB, the camera's blue gain is > 1
    SceneObject(0, "disc", "white", kitting_shape("disc", 0.05), Pose2D(0.435, -0.123)),
    SceneObject(1, "cross", "white", kitting_shape("cross", 0.05), Pose2D(0.5, 0.05, 0.4)),
    SceneObject(2, "disc", "silver", kitting_shape("disc", 0.05), Pose2D(0.6, -0.2)),
    SceneObject(3, "diamond", "silver", kitting_shape("diamond", 0.05), Pose2D(0.45, 0.2, 0.3)),
    SceneObject(4, "square", "gray", kitting_shape("square", 0.045), Pose2D(0.62, 0.15, 0.2)),
))


# where dev task 54's white letter T was seen as silver (noise seed 54): the clean table there
# is ~11 % brighter than usual, so the balance divides a clipped white down to L 90
BRIGHT = Scene(Workspace(), (
    SceneObject(0, "letter T", "white", kitting_shape("letter T", 0.045), Pose2D(0.379, 0.033, 0.104)),
    SceneObject(1, "disc", "silver", kitting_shape("disc", 0.045), Pose2D(0.38, 0.12)),
    SceneObject(2, "disc", "gray", kitting_shape("disc", 0.045), Pose2D(0.38, -0.06)),
))


@pytest.fixture(scope="module")
def bright_seen():
    return perceive_frame(add_realistic_noise(render_frame(BRIGHT), seed=54), workspace=BRIGHT.workspace).scene


@pytest.mark.parametrize("obj_id", [0, 1, 2])
def test_white_where_the_light_is_bright_stays_white(bright_seen, obj_id):
    obj = BRIGHT.obj(obj_id)
    assert _colour_at(bright_seen, obj) == obj.color


@pytest.fixture(scope="module")
def seen():
    return perceive_frame(add_realistic_noise(render_frame(SCENE), seed=110), workspace=SCENE.workspace).scene


def _colour_at(seen_scene, obj):
    c = obj.footprint.centroid
    near = min(seen_scene.objects, key=lambda o: o.footprint.centroid.distance(c))
    assert near.footprint.centroid.distance(c) < 0.01, f"{obj.describe()} not found"
    return near.color


@pytest.mark.parametrize("obj_id", [0, 1, 2, 3, 4])
def test_white_silver_gray_keep_their_names(seen, obj_id):
    obj = SCENE.obj(obj_id)
    assert _colour_at(seen, obj) == obj.color


def test_a_colour_between_white_and_silver_names_its_rival():
    import numpy as np

    from lgmcts.perception.naming import color_name, color_rival

    # the blue-tinted white the old clipping rule made of dev task 110's white disc
    lab = np.array([95.1, 3.1, -7.3])
    assert color_name(lab) == "silver" and color_rival(lab)[0] == "white"
    assert color_rival(np.array([100.0, 0.0, 0.0])) is None
    assert color_rival(np.array([57.3, 0.0, 0.0])) is None  # gray itself
