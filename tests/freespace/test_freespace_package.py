"""The freespace package: every former name still imports, and its exact checks are the one overlap test."""

from __future__ import annotations

import numpy as np
import pytest

from freespace_scenes import BLOCK, CATALOGUE, WS, obj
from lgmcts import freespace
from lgmcts.freespace import colliders, exact_free, free_mask, obstacle_ids
from lgmcts.scene import Pose2D, Scene
from lgmcts.scene import geometry
from lgmcts.scene.grid import Grid

GRID = Grid(WS)
FORMER_NAMES = (  # every top-level name of the one-module lgmcts.freespace (before the split)
    "YAW_BINS", "DEFAULT_MAX_TRIES", "CLEARANCE_TOL", "_BUFFER_SEGS", "_BUFFER_INFLATE", "_RASTER_EPS",
    "_GATHER_MAX_CELLS", "obstacle_ids", "_conservative_buffer", "_convex_pieces", "_raster_cells",
    "_raster_pieces", "_grid_key", "_shape_pieces", "_obstacle_cells", "yaw_bin", "footprint_kernel",
    "_workspace_erosion", "occupancy", "_correlate", "free_mask", "_inner_obstacle_cells",
    "inner_footprint_kernel", "_correlate_at", "_exact_mask", "_obstacle_polys", "exact_free", "colliders",
    "sample_pose", "_draw", "footprint_at",
)


@pytest.mark.parametrize("name", FORMER_NAMES)
def test_every_former_name_imports_from_the_package(name):
    assert hasattr(freespace, name)


def test_one_tolerance_and_one_footprint_at():
    assert freespace.CLEARANCE_TOL == geometry.CLEARANCE_TOL_M
    assert freespace.footprint_at is geometry.footprint_at


@pytest.mark.parametrize("clearance", [0.0, 1e-10, 0.004])
@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_exact_free_is_the_geometry_overlap_test(name, clearance):
    """exact_free and colliders answer what scene.geometry.overlaps says, on every catalogue scene."""
    scene = CATALOGUE[name]()
    rng = np.random.default_rng(3)
    for k in range(40):
        oid = scene.objects[k % len(scene.objects)].id
        pose = Pose2D(float(rng.uniform(*WS.x)), float(rng.uniform(*WS.y)), float(rng.uniform(-3, 3)))
        poly = geometry.footprint_at(scene.obj(oid).shape, pose)
        ids = obstacle_ids(scene, oid)
        hit = geometry.overlaps(poly, [scene.obj(i).footprint for i in ids], clearance_m=clearance)
        want = geometry.footprint_inside(WS, poly) and not hit.any()
        assert exact_free(scene, oid, pose, clearance_m=clearance) == want
        if clearance == 0.0:
            assert colliders(scene, oid, pose) == tuple(i for i, h in zip(ids, hit) if h)


def test_a_clearance_below_the_tolerance_still_forbids_overlaps():
    """A clearance of 0.1 nm is no licence to overlap (the former freespace test let it)."""
    scene = Scene(WS, (obj(0, BLOCK, 0.45, 0.0), obj(1, BLOCK, 0.6, 0.2)))
    on_top = Pose2D(0.46, 0.0)
    assert not exact_free(scene, 1, on_top, clearance_m=1e-10)
    mask = free_mask(scene, 1, 0.0, GRID, clearance_m=1e-10, exact=True)
    assert not mask[GRID.index_of(0.46, 0.0)]
    assert mask[GRID.index_of(0.6, -0.2)]
