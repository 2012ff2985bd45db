"""sample_pose never returns a colliding pose; exact checks agree with lgmcts.scene geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freespace_scenes import BLOCK, CATALOGUE, WS, full_scene, nearly_full_scene, obj, stacked_scene
from lgmcts.scene import Box
from lgmcts.freespace import colliders, exact_free, free_mask, obstacle_ids, sample_pose
from lgmcts.scene import Pose2D, Scene, collides_with, find_overlaps, footprint_inside, object_footprint_at
from lgmcts.scene.grid import Grid

GRID = Grid(WS)


def _independent_free(scene, oid, pose, ignore=(), clearance_m=0.0):
    """The same question answered with lgmcts.scene's own functions."""
    fp = object_footprint_at(scene.obj(oid), pose)
    if not footprint_inside(scene.workspace, fp):
        return False
    skip = (oid, *scene.above(oid), *ignore)
    if clearance_m > 0:
        return all(fp.distance(scene.obj(i).footprint) >= clearance_m - 1e-9
                   for i in scene.ids if i not in skip)
    return not collides_with(scene, fp, ignore=skip)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_sampled_poses_never_collide(name):
    scene = CATALOGUE[name]()
    rng = np.random.default_rng(5)
    n_ok = 0
    for k in range(60):
        oid = scene.objects[k % min(4, len(scene.objects))].id
        yaw = float(rng.uniform(-math.pi, math.pi))
        pose = sample_pose(scene, oid, GRID, rng, yaw=yaw)
        if pose is None:
            assert not free_mask(scene, oid, yaw, GRID).any() or name == "nearly_full"
            continue
        n_ok += 1
        assert pose.yaw == yaw
        assert _independent_free(scene, oid, pose), f"{name}: sampled pose {pose} of object {oid} collides"
        moved = scene.with_pose(oid, pose)
        assert not [p for p in find_overlaps(moved) if oid in p[:2] and not set(p[:2]) & set(scene.above(oid))]
    assert n_ok >= 10


def test_same_seed_same_pose():
    scene = CATALOGUE["crowded"]()
    a = [sample_pose(scene, 2, GRID, np.random.default_rng(42), yaw=0.5) for _ in range(3)]
    assert a[0] == a[1] == a[2] and a[0] is not None
    b = sample_pose(scene, 2, GRID, np.random.default_rng(43), yaw=0.5)
    assert b != a[0]


def test_none_on_a_full_table():
    assert sample_pose(full_scene(), 0, GRID, np.random.default_rng(0), yaw=0.0) is None


def test_nearly_full_table_finds_the_last_slot():
    scene = nearly_full_scene()
    rng = np.random.default_rng(0)
    for _ in range(10):
        pose = sample_pose(scene, 0, GRID, rng, yaw=float(rng.uniform(-math.pi, math.pi)))
        assert pose is not None
        assert abs(pose.x - 0.55) < 0.04 and abs(pose.y - 0.15) < 0.04


def test_density_is_respected():
    scene = CATALOGUE["sparse"]()
    mask = free_mask(scene, 0, 0.0, GRID)
    i, j = np.argwhere(mask)[len(np.argwhere(mask)) // 2]
    density = np.zeros(GRID.shape)
    density[i, j] = 1.0
    pose = sample_pose(scene, 0, GRID, np.random.default_rng(0), yaw=0.0, density=density)
    assert GRID.index_of(pose.x, pose.y) == (i, j)
    # Density only where the object cannot go: nothing to sample.
    blocked = np.where(free_mask(scene, 0, 0.0, GRID, exact=True), 0.0, 1.0)
    assert sample_pose(scene, 0, GRID, np.random.default_rng(0), yaw=0.0, density=blocked) is None
    with pytest.raises(ValueError, match="grid shape"):
        sample_pose(scene, 0, GRID, np.random.default_rng(0), yaw=0.0, density=np.ones((3, 3)))


def test_density_shapes_the_distribution():
    scene = CATALOGUE["empty"]()
    X, _ = GRID.mesh
    density = np.where(X > 0.6, 1.0, 0.0) + np.where(X < 0.4, 3.0, 0.0)
    rng = np.random.default_rng(1)
    xs = np.array([sample_pose(scene, 0, GRID, rng, yaw=0.0, density=density).x for _ in range(400)])
    assert ((xs > 0.6) | (xs < 0.4)).all()
    assert 0.65 < (xs < 0.4).mean() < 0.85  # 3:1 weights on equal areas -> 0.75


def test_ignore_and_colliders():
    scene = stacked_scene()
    at_stack = Pose2D(0.45, 0.10, 0.0)
    assert colliders(scene, 3, at_stack) == (0, 1, 2)
    assert colliders(scene, 3, at_stack, ignore=(1,)) == (0, 2)
    assert not exact_free(scene, 3, at_stack)
    assert exact_free(scene, 3, at_stack, ignore=(0, 1, 2))
    # Moving the base carries its stack: the stack never collides with the base.
    assert colliders(scene, 0, at_stack) == ()
    assert exact_free(scene, 0, at_stack)
    # The cup's support (0) and the block on the cup (2, moves with it) differ.
    assert colliders(scene, 1, at_stack) == (0,)
    assert obstacle_ids(scene, 1) == (0, 3, 4)


def test_exact_free_agrees_with_scene_geometry():
    scene = CATALOGUE["crowded"]()
    rng = np.random.default_rng(9)
    for _ in range(300):
        oid = int(rng.integers(len(scene.objects)))
        pose = Pose2D(rng.uniform(0.3, 0.7), rng.uniform(-0.4, 0.4), rng.uniform(-math.pi, math.pi))
        assert exact_free(scene, oid, pose) == _independent_free(scene, oid, pose)
        fp = object_footprint_at(scene.obj(oid), pose)
        assert list(colliders(scene, oid, pose)) == collides_with(scene, fp, ignore=(oid,))


def test_touching_is_free_and_workspace_edge_is_inside():
    scene = Scene(WS, (obj(0, BLOCK, 0.5, 0.0), obj(1, BLOCK, 0.4, 0.0)))
    assert exact_free(scene, 0, Pose2D(0.45, 0.0, 0.0))  # edges touch at x = 0.425
    assert not exact_free(scene, 0, Pose2D(0.449, 0.0, 0.0))
    assert exact_free(scene, 0, Pose2D(0.675, 0.375, 0.0))
    assert not exact_free(scene, 0, Pose2D(0.676, 0.0, 0.0))


def test_clearance_semantics():
    scene = CATALOGUE["sparse"]()
    rng = np.random.default_rng(2)
    for _ in range(30):
        pose = sample_pose(scene, 0, GRID, rng, yaw=0.3, clearance_m=0.02)
        assert pose is not None
        fp = object_footprint_at(scene.obj(0), pose)
        gaps = [fp.distance(scene.obj(i).footprint) for i in obstacle_ids(scene, 0)]
        assert min(gaps) >= 0.02 - 1e-9
    two = Scene(WS, (obj(0, BLOCK, 0.5, 0.0), obj(1, BLOCK, 0.4, 0.0)))
    assert exact_free(two, 0, Pose2D(0.46, 0.0, 0.0), clearance_m=0.01)
    assert not exact_free(two, 0, Pose2D(0.45, 0.0, 0.0), clearance_m=0.01)


def _channel_scene() -> Scene:
    """Two slabs leave a 5.6 cm channel along x for a 5 cm block: 3 mm each side."""
    left = obj(1, Box((0.4, 0.372, 0.01)), 0.5, 0.214)
    right = obj(2, Box((0.4, 0.372, 0.01)), 0.5, -0.214)
    return Scene(WS, (obj(0, BLOCK, 0.5, 0.0, on=1), left, right))


def test_exact_fallback_finds_gaps_the_rasters_miss():
    scene = _channel_scene()
    assert not free_mask(scene, 0, 0.0, GRID).any()
    exact = free_mask(scene, 0, 0.0, GRID, exact=True)
    assert exact.any()
    assert sample_pose(scene, 0, GRID, np.random.default_rng(0), yaw=0.0, exact_fallback=False) is None
    rng = np.random.default_rng(0)
    for _ in range(20):
        pose = sample_pose(scene, 0, GRID, rng, yaw=0.0)
        assert pose is not None and _independent_free(scene, 0, pose)
        assert abs(pose.y) <= 0.003 + 1e-9


def test_exact_fallback_with_a_concentrated_density():
    scene = _channel_scene()
    density = np.zeros(GRID.shape)
    i, j = GRID.index_of(0.5, 0.0025)
    density[i - 1:i + 2, j - 1:j + 2] = 1.0  # 3 x 3 cells around the channel's only free centres
    pose = sample_pose(scene, 0, GRID, np.random.default_rng(0), yaw=0.0, density=density)
    assert pose is not None and _independent_free(scene, 0, pose)
    assert abs(pose.x - 0.5) < 0.01


def test_a_blocked_concentrated_density_returns_none_without_drawing():
    """A density on a few cells that all collide: None, and the generator is not consumed (the
    exact look at the few cells decides it before any raster or draw)."""
    scene = CATALOGUE["crowded"]()
    other = scene.objects[1]
    density = np.zeros(GRID.shape)
    i, j = GRID.index_of(other.pose.x, other.pose.y)
    density[i - 1:i + 2, j - 1:j + 2] = 1.0  # 9 cells right on top of another object
    rng = np.random.default_rng(4)
    before = rng.bit_generator.state
    assert sample_pose(scene, scene.objects[0].id, GRID, rng, yaw=0.2, density=density, clearance_m=0.003) is None
    assert rng.bit_generator.state == before


def test_a_free_concentrated_density_samples_as_the_rasters_do():
    """With the shortcut's threshold at 0 (never taken), the same seed gives the same pose."""
    import lgmcts.freespace.sampling as sampling

    scene = CATALOGUE["crowded"]()
    oid = scene.objects[0].id
    hits = 0
    for k, (x, y) in enumerate(((0.36, -0.34), (0.64, 0.34), (0.5, 0.0), (0.42, 0.22))):
        density = np.zeros(GRID.shape)  # 49 cells (under the threshold) of random weights
        i, j = GRID.index_of(x, y)
        density[i - 3:i + 4, j - 3:j + 4] = np.random.default_rng(k).random((7, 7))
        got = sample_pose(scene, oid, GRID, np.random.default_rng(k), yaw=0.4, density=density, clearance_m=0.003)
        saved = sampling.EXACT_FIRST_MAX_CELLS
        sampling.EXACT_FIRST_MAX_CELLS = 0
        try:
            want = sample_pose(scene, oid, GRID, np.random.default_rng(k), yaw=0.4, density=density, clearance_m=0.003)
        finally:
            sampling.EXACT_FIRST_MAX_CELLS = saved
        assert got == want
        hits += got is not None
    assert hits  # at least one density had room
