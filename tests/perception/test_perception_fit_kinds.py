"""Shape types of single footprint fits on constructed views (issue 14: shape type >= 98% right).

Each case is a kind of error seen on the development scenes (catalogue seeds 1-6, not the test
seeds 0, 4, 7), rebuilt from sample points on a lattice at the camera's spacing, so that it
needs no render:

* a tall cylinder whose surroundings the camera did not see (the table around a can lay in the
  dropouts along its edges, unknown to the fit): over the whole region its minimum-area box
  fitted as well as its circle and won as the simpler model; its top face has no corners
  (``fit.face_rejects_box``);
* a pentagon or hexagon at the bottom of a tower, seen as a ring around what rests on it with
  the far side in that one's shadow: the centroid of what is seen lies off the object's, and the
  outline placed there fitted worse than the circle (read as a disc); placed at the circle's
  centre as well, it fits (rendered dev scenes, realistic noise, no masks);
* a pentagon or hexagon with something resting on it is not a ring because its middle shows no
  readings: that is the shadow of what rests on it (``perceive``: only an outline that carries
  nothing becomes a ring through a hole in its middle);
* a round outline against a circle: the outline is placed by IoU, the least-squares circle was
  not, and the outline's IoU gain named discs in towers hexagons; the circle is moved by IoU too
  (``fit.refined_circle_iou``) and the gain weighed about its dev midpoint.
"""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Point

from lgmcts.perception.catalogue import catalogue_scene, score_scene
from lgmcts.perception.fit import fit_footprint
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame

SPACING_M = 0.0016  # the default camera's sample spacing at 0.62 m


def _lattice(geom, spacing_m=SPACING_M, phase=(0.3, 0.7)):
    x0, y0, x1, y1 = geom.bounds
    gx, gy = np.meshgrid(np.arange(x0 + phase[0] * spacing_m, x1, spacing_m),
                         np.arange(y0 + phase[1] * spacing_m, y1, spacing_m))
    pts = np.c_[gx.ravel(), gy.ravel()]
    return pts[shapely.contains_xy(geom, pts[:, 0], pts[:, 1])]


def test_a_tall_cylinder_with_unseen_surroundings_is_not_a_box():
    # dev seed 1 scene 2 (a 65 mm can) and seed 3 scene 9 (a 100 mm mug): fitted as boxes
    disc = Point(0.5, 0.1).buffer(0.0325, quad_segs=64)
    unseen = Point(0.5, 0.1).buffer(0.055).difference(disc)  # no reading around it, out past the box's corners
    xy = _lattice(disc)
    face = xy[np.hypot(xy[:, 0] - 0.5, xy[:, 1] - 0.1) < 0.0325 - 0.0008]
    whole = fit_footprint(xy, spacing_m=SPACING_M, unknown=unseen)
    assert whole.scores["box"] >= whole.scores["cylinder"] - 0.01  # the whole region cannot tell them apart
    fit = fit_footprint(xy, spacing_m=SPACING_M, unknown=unseen, face_xy=face)
    assert fit.kind == "cylinder"
    assert math.isclose(fit.shape.radius, 0.0325, abs_tol=0.002)


@pytest.mark.parametrize("seed, i, obj_id", [(1, 27, 0), (2, 35, 3), (6, 39, 1), (3, 11, 0), (5, 3, 0), (6, 19, 3)])
def test_a_round_outline_under_a_tower_is_not_read_as_a_disc(seed, i, obj_id):
    # a 38 mm pentagon under two parts, a 52 mm pentagon and a 37 mm hexagon under one; hexagons of
    # 45, 50 and 49 mm under two (these also need the local moves of the outline, as the circle has)
    scene = catalogue_scene(i, seed=seed)
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1000 * seed + i))
    o = {s.true_id: s for s in score_scene(scene, res.scene).objects}[obj_id]
    t = scene.obj(obj_id)
    assert t.name in ("pentagon", "hexagon") and scene.above(obj_id)
    assert o.shape_ok and res.scene.obj(o.perceived_id).name == t.name


@pytest.mark.parametrize("seed, i, obj_id", [(1, 27, 3), (2, 3, 3)])
def test_a_round_outline_carrying_another_is_not_a_ring_for_the_shadow_on_its_middle(seed, i, obj_id):
    # a 53 mm and a 57 mm hexagon, each under one part: fitted as hexagons, then named rings
    scene = catalogue_scene(i, seed=seed)
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1000 * seed + i))
    o = {s.true_id: s for s in score_scene(scene, res.scene).objects}[obj_id]
    assert scene.obj(obj_id).name == "hexagon" and scene.above(obj_id)
    assert o.shape_ok and res.scene.obj(o.perceived_id).name == "hexagon"


@pytest.mark.parametrize("seed, i, obj_id", [(1, 12, 5), (2, 15, 4), (5, 7, 4)])
def test_round_parts_are_named_by_the_gain_over_a_circle_placed_by_iou_too(seed, i, obj_id):
    # a 38 mm hexagon alone (read as a disc), a 35 mm ring and a 21 mm disc in towers (read as hexagons)
    scene = catalogue_scene(i, seed=seed)
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1000 * seed + i))
    o = {s.true_id: s for s in score_scene(scene, res.scene).objects}[obj_id]
    assert o.shape_ok  # (a ring under another may be named a disc: its hole is covered)
