"""Hard cases of perception without masks: a 3-high tower whose top is narrower than its edge
band, a thin far object touching one of another colour, hexagons and rings far from the camera
(sparse sample rows), an object nearly hidden under another; some on elgr-v1 development tasks,
seen as ``lgmcts bench run --perceive realistic`` sees them."""

import pytest
from shapely.geometry import Polygon

from lgmcts.bench.objects import kitting_shape
from lgmcts.bench.registry import get_suite
from lgmcts.perception.fit import _largest_polygon
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

SCENE = Scene(Workspace(), (
    # a tower: a 46 mm square, a 33 mm pentagon on it, a 13 mm square on top (54 mm up)
    SceneObject(0, "square", "gray", kitting_shape("square", 0.046), Pose2D(0.54, -0.22, 0.3)),
    SceneObject(1, "pentagon", "white", kitting_shape("pentagon", 0.033), Pose2D(0.539, -0.22, 1.0), on=0),
    SceneObject(2, "square", "yellow", kitting_shape("square", 0.013), Pose2D(0.541, -0.221, 0.1), on=1),
    # far from the camera, a cross touching another cross of another colour
    SceneObject(3, "cross", "cyan", kitting_shape("cross", 0.05), Pose2D(0.64, -0.093, 0.2)),
    SceneObject(4, "cross", "brown", kitting_shape("cross", 0.05), Pose2D(0.63, -0.141, 0.5)),
    # far hexagons and discs of the same sizes
    SceneObject(5, "hexagon", "purple", kitting_shape("hexagon", 0.05), Pose2D(0.655, 0.3, 0.3)),
    SceneObject(6, "hexagon", "orange", kitting_shape("hexagon", 0.042), Pose2D(0.665, 0.17, 0.1)),
    SceneObject(7, "disc", "purple", kitting_shape("disc", 0.05), Pose2D(0.655, 0.05)),
    SceneObject(8, "disc", "orange", kitting_shape("disc", 0.042), Pose2D(0.665, -0.3)),
))
# a disc on a disc only 1.5 mm wider each side: the lower one shows only as the lower half of the walls
TWO_TONE = Scene(Workspace(), (
    SceneObject(0, "disc", "white", kitting_shape("disc", 0.04), Pose2D(0.66, -0.088, 0.3)),
    SceneObject(1, "disc", "yellow", kitting_shape("disc", 0.037), Pose2D(0.66, -0.088), on=0),
    SceneObject(2, "block", "blue", Box((0.04, 0.04, 0.036)), Pose2D(0.6, 0.1)),  # as tall, one colour
    SceneObject(3, "cup", "red", kitting_shape("disc", 0.037, 0.036), Pose2D(0.45, -0.2)),
))


@pytest.fixture(scope="module")
def result():
    return perceive_frame(add_realistic_noise(render_frame(SCENE), seed=7))


@pytest.fixture(scope="module")
def seen(result):
    return result.scene


def _at(seen, obj_id):
    o = SCENE.obj(obj_id)
    top = SCENE.base_z(obj_id) + o.height
    return min(seen.objects, key=lambda q: q.pose.distance_to(o.pose) + abs(seen.base_z(q.id) + q.height - top))


def test_nothing_missed_or_invented(seen):
    assert len(seen.objects) == len(SCENE.objects)


def test_walls_of_two_colours_tell_of_an_object_nearly_hidden_under_the_top():
    res = perceive_frame(add_realistic_noise(render_frame(TWO_TONE), seed=3))
    assert len(res.scene.objects) == 3  # the lower disc is not seen, and not made up
    disc = min(res.scene.objects, key=lambda q: q.pose.distance_to(TWO_TONE.pose(1)))
    assert disc.color == "yellow" and res.hidden_under == (disc.id,)  # the one-colour block and cup are not
    assert any(w.startswith(f"object {disc.id} ") and "another colour" in w for w in res.warnings)


def test_a_flower_under_a_disc_is_found_by_its_petal_tips():
    # the petals reach 2.5 mm beyond the disc: small flat pieces at its foot (Segment.rim_only), the
    # rim of its support (it was left out before, with a warning that something was hidden under the disc)
    scene = Scene(Workspace(), TWO_TONE.objects[2:] + (
        SceneObject(0, "flower", "white", kitting_shape("flower", 0.042), Pose2D(0.66, -0.088, 0.3)),
        SceneObject(1, "disc", "yellow", kitting_shape("disc", 0.037), Pose2D(0.661, -0.088), on=0)))
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=3))
    assert len(res.scene.objects) == 4 and res.hidden_under == ()
    disc = min(res.scene.objects, key=lambda q: q.pose.distance_to(scene.pose(1)) + abs(q.height - 0.018)
               + (0 if q.color == "yellow" else 1))
    flower = res.scene.obj(disc.on)
    assert flower.footprint.centroid.distance(scene.obj(0).footprint.centroid) < 0.005
    assert abs(flower.height - 0.018) < 0.004 and abs(disc.height - 0.018) < 0.004


def test_a_three_high_tower_is_three_objects_each_on_the_one_below(seen):
    base, middle, top = (_at(seen, i) for i in (0, 1, 2))
    assert len({base.id, middle.id, top.id}) == 3
    assert (base.on, middle.on, top.on) == (None, base.id, middle.id)
    assert top.color == "yellow" and middle.color == "white"
    assert abs(seen.base_z(top.id) + top.height - 0.054) < 0.004


@pytest.fixture(scope="module")
def dev_tasks():
    """Development tasks of elgr-v1 (index: (true scene, perceived scene)), as the benchmark sees them."""
    suite, out = get_suite("elgr-v1"), {}
    for k in (26, 61, 98):
        scene = suite.generate(k).scene
        frame = add_realistic_noise(render_frame(scene), seed=k)
        out[k] = (scene, perceive_frame(frame, workspace=scene.workspace).scene)
    return out


def _nearest(truth, seen, obj_id):
    c = truth.obj(obj_id).footprint.centroid
    return min(seen.objects, key=lambda q: q.footprint.centroid.distance(c))


def test_a_thin_far_object_is_not_taken_over_by_a_touching_one_of_another_colour(dev_tasks):
    truth, seen = dev_tasks[61]  # a cyan cross touching a brown one, 0.63 m out
    for i in (3, 5):
        p, o = _nearest(truth, seen, i), truth.obj(i)
        assert (p.color, p.footprint.centroid.distance(o.footprint.centroid) < 0.008) == (o.color, True)


def test_far_rings_have_no_corners(dev_tasks):
    t26, s26 = dev_tasks[26]
    assert _nearest(t26, s26, 2).shape.type == "cylinder"  # a ring 0.68 m out


# Far hexagons (0.75 m out, 1.8 mm between samples): neither the IoU gain over the circle nor
# the corners alone tell them from discs there; their sum, each in units of its spread, does.
def test_far_hexagons_keep_their_corners(dev_tasks):
    t98, s98 = dev_tasks[98]
    assert [_nearest(t98, s98, i).name for i in (2, 8)] == ["hexagon", "hexagon"]


def test_a_self_crossing_outline_keeps_its_largest_piece():
    import shapely

    bow_tie = shapely.make_valid(Polygon([(0, 0), (2, 2), (2, 0), (0, 2)]))  # two triangles
    assert bow_tie.geom_type == "MultiPolygon"
    lopsided = shapely.make_valid(Polygon([(0, 0), (3, 3), (3, 0), (0, 1)]))
    piece = _largest_polygon(lopsided)
    assert piece.geom_type == "Polygon" and abs(piece.area - max(g.area for g in lopsided.geoms)) < 1e-12
    assert _largest_polygon(Polygon()) is None
