"""A ring has a hole through its middle; a disc has none: perception tells them apart by it.
Hexagons and pentagons are nearly as round: their corners tell them from discs."""

import pytest

from lgmcts.bench.objects import ELGR_ACROSS_M, kitting_shape
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace

SMALL, LARGE = ELGR_ACROSS_M


def _scene():
    objs = []
    # rings and discs, small to large, near the camera (x = 0.36) to far from it (x = 0.66), left to right
    for k, (x, y) in enumerate([(0.36, -0.3), (0.36, 0.1), (0.5, -0.1), (0.5, 0.3), (0.66, -0.3), (0.66, 0.1)]):
        across = (SMALL, (SMALL + LARGE) / 2, LARGE)[k % 3]
        for j, name in enumerate(("ring", "disc")):
            objs.append(SceneObject(len(objs), name, ("red", "green", "blue")[k % 3],
                                    kitting_shape(name, across), Pose2D(x, y + 0.09 * j)))
    # a ring on a square (the hole shows the square), and a square on a ring (the hole is covered)
    objs.append(SceneObject(12, "square", "yellow", kitting_shape("square", LARGE), Pose2D(0.45, -0.32)))
    objs.append(SceneObject(13, "ring", "purple", kitting_shape("ring", SMALL), Pose2D(0.45, -0.32), on=12))
    objs.append(SceneObject(14, "ring", "cyan", kitting_shape("ring", LARGE), Pose2D(0.6, 0.32)))
    objs.append(SceneObject(15, "square", "orange", kitting_shape("square", SMALL), Pose2D(0.6, 0.32), on=14))
    # outlines as round as a disc: the corners, not the overlap, tell them apart
    for k, (name, x, y) in enumerate([("hexagon", 0.43, 0.0), ("pentagon", 0.43, 0.2), ("hexagon", 0.58, -0.2),
                                      ("pentagon", 0.58, 0.1)]):
        objs.append(SceneObject(16 + k, name, "white", kitting_shape(name, (SMALL, LARGE)[k // 2]),
                                Pose2D(x, y, 0.4 * k)))
    return Scene(Workspace(), tuple(objs))


@pytest.fixture(scope="module")
def perceived():
    scene = _scene()
    frame = add_realistic_noise(render_frame(scene), seed=4)
    return scene, perceive_frame(frame, masks=frame.segmentation), perceive_frame(frame)


def _names(scene, seen):
    """True name -> perceived name, by the nearest perceived centre."""
    out = {}
    for o in scene.objects:
        p = min(seen.objects, key=lambda q: q.pose.distance_to(o.pose) + 1.0 * (q.color != o.color))
        out[o.id] = (o.name, p.name)
    return out


@pytest.mark.parametrize("masks", [False, True], ids=["no-masks", "masks"])
def test_rings_and_discs_named_by_their_hole(perceived, masks):
    scene, with_masks, without = perceived
    res = with_masks if masks else without
    assert len(res.scene.objects) == len(scene.objects)
    names = _names(scene, res.scene)
    seen_ids = [i for i in names if i != 14]  # the large ring's middle is under a square
    assert {i: names[i] for i in seen_ids} == {i: (scene.obj(i).name,) * 2 for i in seen_ids}


def test_a_covered_hole_is_reported_not_guessed(perceived):
    _, res, _ = perceived
    assert res.scene.obj(14).name == "disc"  # what the camera can see: a flat cylinder
    assert any(w.startswith("object 14:") and "hole" in w for w in res.warnings)
