"""Which segments are objects (perception without masks, realistic noise): the visible rim of a
bowl under a plate a little narrower than it is the bowl; pieces of one rim either side of what
rests on it are one object; a band of wall readings along a box's edge is no object; a small
object far from the camera is one. Stacks from the development split of the catalogue
(seeds 2, 3 and 6: benchmarks/perceive_accuracy.py), seen as the benchmark sees them."""

import math

import numpy as np
import pytest

from lgmcts.perception.catalogue import catalogue_scene, score_scene
from lgmcts.perception.evidence import (MIN_OBJECT_AREA_M2, MIN_OBJECT_WIDTH_M, footprint_width_m, join_if_it_fits,
                                        same_level_pairs, too_little)
from lgmcts.perception.fit import FootprintFit
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.perception.segment import CELL_M, Segment, TopView
from lgmcts.perception.stacks import rim_of
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.catalogue import kitting_shape


def _dev(seed: int, index: int):
    """(truth, frame) of catalogue scene ``index`` of development seed ``seed``, with the noise
    of benchmarks/perceive_accuracy.py."""
    scene = catalogue_scene(index, seed=seed)
    return scene, add_realistic_noise(render_frame(scene), seed=1000 * seed + index)


@pytest.fixture(scope="module")
def seen():
    """Perceived (without masks) and scored dev scenes, by (seed, index)."""
    out = {}
    for key in ((2, 7), (6, 23), (3, 49), (2, 55), (5, 55), (3, 55), (6, 78), (2, 30), (1, 67), (6, 27)):
        truth, frame = _dev(*key)
        res = perceive_frame(frame)
        out[key] = (truth, res, score_scene(truth, res.scene))
    return out


def _match(truth, seen_scene, true_id):
    o = truth.obj(true_id)
    top = truth.base_z(true_id) + o.height
    return min(seen_scene.objects, key=lambda q: q.footprint.centroid.distance(o.footprint.centroid)
               + abs(seen_scene.base_z(q.id) + q.height - top))


def test_a_bowl_seen_only_as_a_rim_around_the_plate_on_it_is_found(seen):
    truth, res, sc = seen[(2, 7)]  # a 152 mm bowl, a 144 mm plate on it, a box on the plate: 4 mm of rim
    assert (sc.missed, sc.invented) == ((), ())
    bowl, plate = _match(truth, res.scene, 3), _match(truth, res.scene, 4)
    assert bowl.on is None and plate.on == bowl.id
    assert abs(plate.height - truth.obj(4).height) < 0.004  # not a 69 mm bowl on the table
    assert abs(bowl.height - truth.obj(3).height) < 0.004
    assert bowl.shape.radius >= plate.shape.radius  # it holds what rests on it
    assert all(o.support_ok for o in sc.objects)


def test_pieces_of_one_rim_either_side_of_what_rests_on_it_are_one_object(seen):
    for key, lower in (((6, 23), 4), ((2, 55), 1), ((5, 55), 3)):  # a bowl under a box; a plate under a
        # plate; a 37 mm ring under a 25 mm square, its rim in two pieces of two shades
        truth, res, sc = seen[key]
        assert (sc.missed, sc.invented) == ((), ()), key
        got = _match(truth, res.scene, lower)
        above = [o for o in res.scene.objects if o.on == got.id]
        assert len(above) == 1, key  # one object rests on it, and nothing else sits at its level there


def test_a_rim_in_small_pieces_around_what_rests_on_it_is_the_support(seen):
    truth, res, sc = seen[(3, 55)]  # a 31 mm ring under a 23 mm hexagon: two flat pieces of 18 and 19 cells
    assert (sc.missed, sc.invented) == ((), ())
    ring, hexagon = _match(truth, res.scene, 4), _match(truth, res.scene, 5)
    assert hexagon.on == ring.id and abs(hexagon.height - 0.018) < 0.004  # not a 36 mm cup on the base
    assert not any("cannot see" in w for w in res.warnings)


def test_a_small_rim_piece_of_another_shade_joins_the_rest_of_its_rim(seen):
    truth, res, sc = seen[(1, 67)]  # a 39 mm disc under a 31 mm ring: a 12-cell piece, its colour blended
    assert (sc.missed, sc.invented) == ((), ())
    disc, ring = _match(truth, res.scene, 6), _match(truth, res.scene, 7)
    assert ring.on == disc.id and [o.id for o in res.scene.objects if o.on == disc.id] == [ring.id]


def test_a_rim_under_a_ring_of_its_own_colour_is_its_support(seen):
    truth, res, sc = seen[(6, 27)]  # a 21 mm ring under a 13 mm ring, both olive: a 22-cell rim piece
    assert (sc.missed, sc.invented) == ((), ())
    lower, upper = _match(truth, res.scene, 6), _match(truth, res.scene, 7)
    assert upper.on == lower.id and abs(upper.height - 0.018) < 0.004  # not one 36 mm object


def test_a_far_spoon_seen_in_two_pieces_either_side_of_a_shadow_is_one(seen):
    truth, res, sc = seen[(6, 78)]  # 0.77 m out: pieces fit 0.92 and 0.93, their union 0.918
    assert (sc.missed, sc.invented) == ((), ())


def test_a_piece_of_an_object_beside_unseen_cells_does_not_stand_free(seen):
    truth, res, sc = seen[(2, 30)]  # a letter T's 20-cell piece, the rest of it in a stereo shadow
    assert (sc.missed, sc.invented) == ((), ())


def test_a_band_of_wall_readings_is_reported_and_not_invented(seen):
    truth, res, sc = seen[(3, 49)]  # a 45 mm box whose edge left a 1 mm band of wall readings
    assert sc.invented == () and sc.missed == ()
    assert len(res.scene.objects) == len(truth.objects)
    assert any("too little evidence of an object" in w and w.startswith("segment ") for w in res.warnings)


def test_small_objects_far_from_the_camera_are_kept():
    # 12 mm pieces 0.66-0.68 m out: few pixels, but a real size
    scene = Scene(Workspace(), (
        SceneObject(0, "square", "red", kitting_shape("square", 0.012), Pose2D(0.68, 0.25, 0.4)),
        SceneObject(1, "disc", "blue", kitting_shape("disc", 0.012), Pose2D(0.67, -0.25)),
        SceneObject(2, "square", "green", kitting_shape("square", 0.045), Pose2D(0.66, 0.0, 0.2)),
    ))
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=5))
    sc = score_scene(scene, res.scene)
    assert (sc.missed, sc.invented) == ((), ())
    assert not any("too little evidence" in w for w in res.warnings)


def _fit(shape, pose=Pose2D(0.5, 0.0, 0.3)):
    return FootprintFit(shape, pose, shape.type, 0.9, {})


@pytest.mark.parametrize("shape, why", [
    (Box((0.001, 0.103, 1.0)), "wide"),  # a wall band
    (Box((0.0025, 0.03, 1.0)), "wide"),
    (Cylinder(0.0012, 1.0), "wide"),
    (Box((0.0032, 0.0032, 1.0)), "mm^2"),  # wide enough, too small
    (Box((0.004, 0.004, 1.0)), None),  # the smallest tower top of the catalogue (dev seed 2, scene 103)
    (Box((0.018, 0.2, 1.0)), None),  # a knife
    (Cylinder(0.0065, 1.0), None),  # the 13 mm ring atop a tower
])
def test_minimum_evidence_is_a_physical_size(shape, why):
    got = too_little(_fit(shape))
    assert (got is None) == (why is None), got
    if why is not None:
        assert why in got


def test_footprint_width_is_the_narrowest_side():
    assert math.isclose(footprint_width_m(_fit(Box((0.02, 0.05, 1.0)), Pose2D(0.4, 0.1, 0.7))), 0.02, abs_tol=1e-9)
    assert math.isclose(footprint_width_m(_fit(Cylinder(0.01, 1.0))), 0.02, rel_tol=0.01)
    assert MIN_OBJECT_WIDTH_M ** 2 < MIN_OBJECT_AREA_M2 < 0.004 ** 2


def _top_view(ny=80, nx=80):
    return TopView(np.zeros((ny, nx), np.float32), np.zeros((ny, nx, 3), np.float32), np.full((ny, nx), -1),
                   0.0, 0.0)


def _seg(sid, tv, disc_xy_r, top_m, lab, ring=None):
    """A segment of the cells within a disc (or a ring ``(r_in, r_out)``) of the top view."""
    cx, cy, r = disc_xy_r
    rows, cols = np.mgrid[0:tv.height.shape[0], 0:tv.height.shape[1]]
    d = np.hypot((cols + 0.5) * CELL_M - cx, (rows + 0.5) * CELL_M - cy)
    sel = (d <= r) if ring is None else ((d >= ring[0]) & (d <= ring[1]))
    tv.height[sel], tv.lab[sel] = top_m, lab
    cells = np.argwhere(sel)
    return Segment(sid, np.arange(len(cells)), cells, top_m)


def test_same_level_pairs_need_the_place_the_level_and_the_colour():
    from shapely.geometry import Point

    tv = _top_view()
    green = np.array([70.0, -60.0, 50.0], np.float32)
    whole = _seg(1, tv, (0.1, 0.1, 0.05), 0.05, green, ring=(0.035, 0.05))  # a rim around what is on it
    piece = Segment(2, np.arange(4), np.array([[39, 47], [40, 47], [39, 48], [40, 48]]), 0.05)  # in the hole
    tv.height[piece.cells[:, 0], piece.cells[:, 1]] = 0.05
    tv.lab[piece.cells[:, 0], piece.cells[:, 1]] = green
    fits = {1: _fit(Cylinder(0.05, 1.0), Pose2D(0.1, 0.1, 0.0)), 2: _fit(Box((0.005, 0.005, 1.0)),
                                                                          Pose2D(0.12, 0.1, 0.0))}
    regions = {1: Point(0.1, 0.1).buffer(0.05).difference(Point(0.1, 0.1).buffer(0.035)),
               2: Point(0.12, 0.1).buffer(0.0025, cap_style="square")}
    assert same_level_pairs([whole, piece], fits, regions, tv) == [(2, 1)]
    higher = Segment(2, piece.pixels, piece.cells, 0.05 + 0.004)  # another level
    assert same_level_pairs([whole, higher], fits, regions, tv) == []
    tv.lab[piece.cells[:, 0], piece.cells[:, 1]] = (50.0, 70.0, 40.0)  # another colour
    assert same_level_pairs([whole, piece], fits, regions, tv) == []
    tv.lab[piece.cells[:, 0], piece.cells[:, 1]] = green
    regions[2] = Point(0.16, 0.1).buffer(0.0025, cap_style="square")  # beside it, not inside
    assert same_level_pairs([whole, piece], fits, regions, tv) == []


def test_rim_of_needs_the_region_to_hug_what_is_higher():
    from shapely.geometry import Point

    plate = Point(0, 0).buffer(0.072)
    arc = Point(0, 0).buffer(0.076).difference(plate).intersection(Point(-0.07, 0).buffer(0.03))
    assert rim_of(arc, [plate]) == [plate]
    beside = Point(-0.09, 0).buffer(0.012)  # a disc next to the plate, its far side 30 mm off
    assert rim_of(beside, [plate]) == []
    assert rim_of(arc, []) == []


def test_a_flat_top_has_little_spread_a_wall_band_much():
    from lgmcts.perception.evidence import FLAT_TOP_SPREAD_M, top_spread_m

    rng = np.random.default_rng(0)
    tv = _top_view()
    cells = np.argwhere(np.ones((6, 10), bool)) + (10, 10)
    tv.height[cells[:, 0], cells[:, 1]] = 0.05 + rng.normal(0, 0.0012, len(cells))  # a rim, 1.2 mm of noise
    flat = Segment(1, np.arange(len(cells)), cells, 0.05)
    band = cells + (20, 0)
    tv.height[band[:, 0], band[:, 1]] = rng.uniform(0.02, 0.044, len(band))  # the highest wall reading per cell
    wall = Segment(2, np.arange(len(band)), band, 0.038)
    assert top_spread_m(flat, tv) < FLAT_TOP_SPREAD_M < top_spread_m(wall, tv)


def test_two_pieces_are_joined_only_when_their_union_fits_about_as_well_as_the_worse():
    """join_if_it_fits: the union keeps the first id and its refit; one fitting worse than the worse
    piece by more than the slack (or under the minimum) leaves everything as it was; ``hull`` makes
    the union's region its convex hull."""
    from types import SimpleNamespace

    from shapely.geometry import MultiPoint, Polygon

    tv = SimpleNamespace(height=np.full((10, 10), 0.03))

    def state():
        segs = {1: Segment(id=1, pixels=np.array([0, 1]), cells=np.array([[0, 0], [0, 1]]), top_m=0.03),
                2: Segment(id=2, pixels=np.array([5]), cells=np.array([[3, 3]]), top_m=0.03)}
        fits = {1: SimpleNamespace(iou=0.90), 2: SimpleNamespace(iou=0.80)}
        return segs, fits, {1: Polygon([(0, 0), (1, 0), (1, 1)]), 2: Polygon([(3, 3), (4, 3), (4, 4)])}

    def region(cells, _tv):
        return MultiPoint([tuple(c) for c in cells.tolist()]).buffer(0.5)

    for union_iou, joined in ((0.79, True), (0.77, False), (0.60, False)):  # the worse piece: 0.80
        segs, fits, regions = state()
        before = regions[1]
        ok = join_if_it_fits(segs, fits, regions, 1, 2, tv, lambda seg: SimpleNamespace(iou=union_iou, seg=seg),
                             region, min_iou=0.7, slack=0.02)
        assert ok is joined
        if joined:
            assert set(segs) == set(fits) == {1} and fits[1].iou == union_iou
            assert segs[1].id == 1 and len(segs[1].cells) == 3 and list(segs[1].pixels) == [0, 1, 5]
            assert regions[1].equals(region(segs[1].cells, tv))
        else:
            assert set(segs) == set(fits) == {1, 2} and fits[1].iou == 0.90 and regions[1] is before
    segs, fits, regions = state()
    assert join_if_it_fits(segs, fits, regions, 1, 2, tv, lambda seg: SimpleNamespace(iou=0.85), region,
                           min_iou=0.7, slack=0.02, hull=True)
    assert regions[1].equals(region(segs[1].cells, tv).convex_hull)
    segs, fits, regions = state()
    assert not join_if_it_fits(segs, fits, regions, 1, 2, tv, lambda seg: None, region, min_iou=0.7, slack=0.02)
