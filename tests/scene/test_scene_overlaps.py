"""The one overlap primitive (``overlaps``) and the one ``footprint_at``: a catalogue of fixture
geometries and the invariants every pair in it must satisfy."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon, box

from lgmcts.scene import (CLEARANCE_TOL_M, OVERLAP_AREA_TOL, Box, Cylinder, Pose2D, Prism, Scene, SceneObject,
                          Workspace, collides_with, find_overlaps, footprint_at, overlaps)
from lgmcts.scene.geometry import overlapping

from scene_catalogue import L_SHAPE, STAR

SHAPES = (Box((0.04, 0.04, 0.04)), Box((0.06, 0.02, 0.03)), Cylinder(0.025, 0.05), Prism(L_SHAPE, 0.02),
          Prism(STAR, 0.02))
CLEARANCES_M = (0.0, 1e-10, 1e-6, 0.001, 0.003, 0.01, 0.05)


def _fixtures() -> dict[str, Polygon]:
    """Named polygons: unit-ish boxes that overlap, touch along an edge or at a corner, nest,
    nearly touch, and footprints of every shape at several poses (m)."""
    f = {
        "sq": box(0.0, 0.0, 0.04, 0.04),
        "overlap_half": box(0.02, 0.0, 0.06, 0.04),
        "edge_touch": box(0.04, 0.0, 0.08, 0.04),
        "corner_touch": box(0.04, 0.04, 0.08, 0.08),
        "inside": box(0.01, 0.01, 0.03, 0.03),
        "sliver_overlap": box(0.04 - 1e-7, 0.0, 0.08, 0.04),  # 4e-9 m^2: below OVERLAP_AREA_TOL
        "gap_1mm": box(0.041, 0.0, 0.08, 0.04),
        "gap_5mm": box(0.045, 0.0, 0.08, 0.04),
        "far": box(0.3, 0.3, 0.34, 0.34),
        "rotated_diamond": shapely.affinity.rotate(box(0.05, 0.0, 0.09, 0.04), 45.0),
    }
    for k, (shape, (x, y, yaw)) in enumerate(itertools.product(SHAPES, ((0.02, 0.02, 0.0), (0.05, 0.03, 0.7),
                                                                        (0.1, 0.0, -2.0)))):
        f[f"{shape.type}{k}"] = footprint_at(shape, Pose2D(x, y, yaw))
    return f


FIXTURES = _fixtures()
NAMES = sorted(FIXTURES)


def _scalar(a: Polygon, b: Polygon, clearance_m: float) -> bool:
    """The definition, one pair at a time with shapely's scalar methods."""
    if clearance_m > CLEARANCE_TOL_M:
        return a.distance(b) < clearance_m - CLEARANCE_TOL_M
    return a.intersection(b).area > OVERLAP_AREA_TOL


@pytest.mark.parametrize("clearance_m", CLEARANCES_M)
def test_agrees_with_the_scalar_shapely_test_on_every_pair(clearance_m):
    polys = [FIXTURES[n] for n in NAMES]
    for name in NAMES:
        got = overlaps(FIXTURES[name], polys, clearance_m=clearance_m)
        want = [_scalar(FIXTURES[name], p, clearance_m) for p in polys]
        assert got.tolist() == want, name
        assert overlapping([FIXTURES[name]] * len(polys), polys, clearance_m=clearance_m).tolist() == want


def test_touching_is_not_overlapping():
    sq = FIXTURES["sq"]
    for name in ("edge_touch", "corner_touch", "sliver_overlap", "gap_1mm", "far"):
        assert not overlaps(sq, [FIXTURES[name]])[0], name
    for name in ("overlap_half", "inside", "sq"):
        assert overlaps(sq, [FIXTURES[name]])[0], name


def test_symmetric_and_every_polygon_overlaps_itself():
    for a, b in itertools.product(NAMES, repeat=2):
        for c in (0.0, 0.003):
            assert overlaps(FIXTURES[a], [FIXTURES[b]], clearance_m=c)[0] == overlaps(
                FIXTURES[b], [FIXTURES[a]], clearance_m=c)[0], (a, b, c)
    for name in NAMES:
        assert overlaps(FIXTURES[name], [FIXTURES[name]])[0], name


def test_a_larger_clearance_never_frees_a_polygon():
    polys = [FIXTURES[n] for n in NAMES]
    for name in NAMES:
        hits = [overlaps(FIXTURES[name], polys, clearance_m=c) for c in CLEARANCES_M]
        for small, large in zip(hits, hits[1:]):
            assert not np.any(small & ~large), name


def test_clearance_thresholds_at_the_gap():
    sq = FIXTURES["sq"]
    gap = [FIXTURES["gap_5mm"]]  # 5 mm away
    assert not overlaps(sq, gap, clearance_m=0.0049)[0]
    assert not overlaps(sq, gap, clearance_m=0.005)[0]  # exactly the clearance: clear
    assert overlaps(sq, gap, clearance_m=0.0051)[0]
    assert overlaps(sq, [FIXTURES["edge_touch"]], clearance_m=0.001)[0]  # touching is too close


def test_accepts_lists_arrays_and_empty_inputs():
    sq = FIXTURES["sq"]
    assert overlaps(sq, []).shape == (0,)
    arr = np.array([FIXTURES["overlap_half"], FIXTURES["far"]], dtype=object)
    assert overlaps(sq, arr).tolist() == [True, False]
    assert overlaps(sq, list(arr), clearance_m=0.5).tolist() == [True, True]


def test_footprint_at_is_one_function_everywhere():
    import lgmcts.bench.layout as layout
    import lgmcts.freespace as freespace
    import lgmcts.scene.shapes as shapes
    from lgmcts.scene import geometry

    assert layout.footprint_at is geometry.footprint_at
    assert shapes.footprint_at is geometry.footprint_at
    assert freespace.footprint_at is geometry.footprint_at


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: s.type)
def test_footprint_at_moves_the_object_frame_outline(shape):
    pose = Pose2D(0.5, -0.1, 0.9)
    fp = footprint_at(shape, pose)
    assert fp.area == pytest.approx(shape.footprint.area, rel=1e-12)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    v = np.asarray(shape.footprint.exterior.coords)[:-1]
    want = v @ np.array([[c, s], [-s, c]]) + (pose.x, pose.y)
    np.testing.assert_allclose(np.asarray(fp.exterior.coords)[:-1], want, atol=1e-15)


def test_find_overlaps_and_collides_with_use_the_same_test():
    ws = Workspace((0.0, 1.0), (-0.5, 0.5))
    rng = np.random.default_rng(3)
    objs = []
    for i in range(14):
        shape = SHAPES[i % len(SHAPES)]
        objs.append(SceneObject(i, "thing", "red", shape, Pose2D(float(rng.uniform(0.3, 0.5)),
                                                                 float(rng.uniform(-0.1, 0.1)),
                                                                 float(rng.uniform(-3, 3)))))
    scene = Scene(ws, tuple(objs))
    pairs = {(a, b) for a, b, _ in find_overlaps(scene)}
    want = {(a.id, b.id) for a, b in itertools.combinations(objs, 2) if _scalar(a.footprint, b.footprint, 0.0)}
    assert pairs == want and len(pairs) > 3
    for o in objs:
        assert collides_with(scene, o.footprint, ignore=(o.id,)) == sorted(
            b for a, b in itertools.chain(pairs, ((b, a) for a, b in pairs)) if a == o.id)


@pytest.mark.parametrize("clearance_m", (0.0, 0.003))
def test_given_bounds_give_the_same_answer(clearance_m):
    polys = np.array([FIXTURES[n] for n in NAMES], dtype=object)
    for name in NAMES:
        assert overlaps(FIXTURES[name], polys, clearance_m=clearance_m, bounds=shapely.bounds(polys)).tolist() == \
            overlaps(FIXTURES[name], polys, clearance_m=clearance_m).tolist()
