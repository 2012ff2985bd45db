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
