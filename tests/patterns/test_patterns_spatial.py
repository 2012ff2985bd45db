import math

import numpy as np
import pytest

from lgmcts.goals import Goal
from lgmcts.patterns import RELATION_PHRASES, SPATIAL_MAX_GAP_M, PriorContext, check_spatial, get_pattern
from lgmcts.patterns.spatial import canonical_relation, relation_direction
from lgmcts.scene import Box
from lgmcts.scene.grid import Grid

from pattern_scenes import WS, scene_at

BLK = Box((0.04, 0.04, 0.04))


def two(rel, dx, dy):
    """Object 0 at anchor 1 + (dx, dy)."""
    return Goal("spatial", (0,), tuple(rel), anchor=1), scene_at([(0.5 + dx, 0.0 + dy), (0.5, 0.0)], BLK)


@pytest.mark.parametrize("rel,vec", [(["left"], (0, 1)), (["right"], (0, -1)), (["front"], (-1, 0)),
                                     (["behind"], (1, 0)), (["left", "behind"], (1, 1)), (["front", "right"], (-1, -1))])
def test_each_direction_passes_and_its_opposite_fails(rel, vec):
    v = np.array(vec, dtype=float) / np.hypot(*vec) * 0.1
    assert check_spatial(*two(rel, *v)).ok
    r = check_spatial(*two(rel, *(-v)))
    assert not r.ok and "deg off the direction" in r.reason


def test_angle_boundary():
    for deg, ok in ((44.5, True), (45.5, False)):
        a = math.radians(90 - deg)  # left is +y; rotate towards +x by deg
        r = check_spatial(*two(["left"], 0.1 * math.cos(a), 0.1 * math.sin(a)))
        assert r.ok is ok, r.reason


def test_gap_boundary_is_footprint_to_footprint():
    # two 4 cm blocks side by side along y: gap = centre distance - 0.04
    for gap, ok in ((SPATIAL_MAX_GAP_M - 0.001, True), (SPATIAL_MAX_GAP_M + 0.001, False)):
        r = check_spatial(*two(["left"], 0.0, gap + 0.04))
        assert r.ok is ok, r.reason
    assert "0.1510 m from object 1" in r.reason


def test_relation_phrases_cover_all_eight_relations():
    assert len(RELATION_PHRASES) == 8
    for key, phrases in RELATION_PHRASES.items():
        assert key == canonical_relation(key) and phrases
        assert np.hypot(*relation_direction(key)) == pytest.approx(1.0)


@pytest.mark.parametrize("rel", list(RELATION_PHRASES))
def test_prior_density_is_a_sector_that_passes_the_check(rel):
    spec = get_pattern("spatial")
    goal = Goal("spatial", (0,), rel, anchor=1)
    s = scene_at([(0.5, 0.0), (0.5, 0.05)], BLK)
    grid = Grid(WS)
    d = spec.density(PriorContext(goal, 0, (), s), grid)
    assert d.shape == grid.shape and d.sum() > 50
    X, Y = grid.mesh
    rng = np.random.default_rng(1)
    for i, j in zip(*np.nonzero(d)):
        x, y = grid.sample_in_cell(i, j, rng)
        assert check_spatial(goal, s.with_pose(0, s.pose(0).with_xy(x, y))).ok


def _sector_exact(anchor_pose, anchor_shape, obj_shape, obj_yaw, relation, grid):
    """The spatial prior's cell tests with the exact footprint distance at every cell (no bounds)."""
    import shapely

    from lgmcts.patterns.extents import half_extent
    from lgmcts.patterns.spatial import (SPATIAL_CLEARANCE_M, SPATIAL_PRIOR_HALF_ANGLE_RAD, SPATIAL_PRIOR_MAX_GAP_M,
                                         _origin_gap)
    from lgmcts.scene import Pose2D
    from lgmcts.scene.geometry import footprint_at
    from lgmcts.scene.shapes import bounding_radius

    d = relation_direction(relation)
    ax, ay, _ = anchor_pose
    fp = footprint_at(anchor_shape, Pose2D(*anchor_pose))
    r_a, r_o, own = bounding_radius(anchor_shape), bounding_radius(obj_shape), _origin_gap(obj_shape)
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    xs, ys = grid.mesh
    vx, vy = xs - ax, ys - ay
    rho = np.hypot(vx, vy)
    cos_ang = (vx * d[0] + vy * d[1]) / np.maximum(rho, 1e-12)
    spread = np.arcsin(np.minimum(1.0, half / np.maximum(rho, 1e-12)))
    ok = (np.arccos(np.clip(cos_ang, -1.0, 1.0)) + spread <= SPATIAL_PRIOR_HALF_ANGLE_RAD) & (rho > 0.0)
    to_fp = shapely.distance(fp, shapely.points(xs, ys))
    ok &= to_fp + own + half <= SPATIAL_PRIOR_MAX_GAP_M
    lower = to_fp - r_o
    mx = my = r_o
    if obj_yaw is not None:
        a_ext = half_extent(obj_shape, obj_yaw, math.atan2(d[1], d[0]))
        b_ext = half_extent(obj_shape, obj_yaw, math.atan2(d[0], -d[1]))
        qd = np.abs(-vx * d[0] - vy * d[1]) - a_ext
        qp = np.abs(vx * d[1] - vy * d[0]) - b_ext
        lower = np.maximum(lower, np.hypot(np.maximum(qd, 0.0), np.maximum(qp, 0.0)) - r_a)
        mx, my = min(r_o, half_extent(obj_shape, obj_yaw, 0.0)), min(r_o, half_extent(obj_shape, obj_yaw, math.pi / 2))
    ok &= lower - half >= SPATIAL_CLEARANCE_M
    ws = grid.workspace
    ok &= (xs >= ws.x[0] + mx + half) & (xs <= ws.x[1] - mx - half) & (ys >= ws.y[0] + my + half) & (ys <= ws.y[1] - my - half)
    return ok


def test_sector_density_equals_the_exact_distance_tests_at_every_cell():
    """The distance bounds (and the box gap) that skip exact distances decide no cell differently."""
    from lgmcts.patterns.spatial import _sector_density
    from lgmcts.scene import Cylinder, Prism

    shapes = (BLK, Box((0.06, 0.02, 0.03)), Cylinder(0.03, 0.04),
              Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02)), 0.02))
    grid = Grid(WS)
    rng = np.random.default_rng(8)
    rels = [canonical_relation(r) for r in RELATION_PHRASES]
    for k in range(24):
        pose = (float(rng.uniform(*WS.x)), float(rng.uniform(*WS.y)), float(rng.uniform(-3, 3)))
        a_shape, o_shape = shapes[k % 4], shapes[(k // 4) % 4]
        yaw = None if k % 3 == 0 else float(rng.uniform(-3, 3))
        rel = rels[k % len(rels)]
        got = _sector_density.__wrapped__(pose, a_shape, o_shape, yaw, rel, grid) > 0
        np.testing.assert_array_equal(got, _sector_exact(pose, a_shape, o_shape, yaw, rel, grid))
