"""The table stage of perception (lgmcts.perception.tabletop and .cloud): the fast whole-image
versions must give what the plain definitions give, on noisy synthetic frames."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from lgmcts.errors import PerceptionError
from lgmcts.perception.camera import default_camera
from lgmcts.perception.cloud import back_project, finite_points, fit_table_plane, fit_table_plane_image
from lgmcts.perception.tabletop import find_table_top, table_workspace, unseen_cells
from lgmcts.scene.model import Workspace


def _table_frame(seed: int, *, cam=None, tilt=(0.004, -0.003), hole=True, extent=(0.28, 0.72, -0.42, 0.42)):
    """Depth of a slightly tilted table top (z = a x + b y) under ``cam`` with 1.5 mm noise, a box
    standing on it, a few dropped readings (0, NaN, inf, negative) and, with ``hole``, the floor
    beyond the table's ``extent`` (x0, x1, y0, y1) so that it is in view."""
    cam = cam or default_camera()
    rng = np.random.default_rng(seed)
    rays, pos = cam.rays_world(), np.asarray(cam.position_m)
    a, b = tilt
    # ray p = pos + t r on the plane z = a x + b y: t = (a px + b py - pz) / (rz - a rx - b ry); depth = t (ray z = 1)
    t = (a * pos[0] + b * pos[1] - pos[2]) / (rays[..., 2] - a * rays[..., 0] - b * rays[..., 1])
    world = pos + t[..., None] * rays
    if hole:
        x0, x1, y0, y1 = extent
        off = (world[..., 0] < x0) | (world[..., 0] > x1) | (world[..., 1] < y0) | (world[..., 1] > y1)
        t = np.where(off, (-0.7 - pos[2]) / rays[..., 2], t)  # the floor, 0.7 m below the table
        world = pos + t[..., None] * rays
    box = (np.abs(world[..., 0] - 0.5) < 0.03) & (np.abs(world[..., 1] - 0.1) < 0.04)
    t = np.where(box, (0.05 - pos[2]) / rays[..., 2], t)  # its top 5 cm up (its walls are not modelled)
    depth = (t + rng.normal(0, 0.0015, t.shape)).astype(np.float32)
    drop = rng.random(depth.shape)
    depth[drop < 0.01] = 0.0
    depth[(drop >= 0.01) & (drop < 0.012)] = np.nan
    depth[(drop >= 0.012) & (drop < 0.013)] = np.inf
    depth[(drop >= 0.013) & (drop < 0.014)] = -0.5
    return depth, cam


def test_back_project_is_the_pinhole_model_and_keeps_the_input():
    cam = replace(default_camera(), distortion=(-0.05, 0.01, 0.001, -0.001, 0.0))
    depth, _ = _table_frame(0, cam=cam)
    before = depth.copy()
    pts = back_project(depth, cam)
    d = depth.astype(np.float64)
    ok = np.isfinite(d) & (d > 0)
    want = (cam.rays_camera() * np.where(ok, d, np.nan)[..., None]) @ cam.rotation.T + np.asarray(cam.position_m)
    assert np.array_equal(np.isnan(pts), np.isnan(want))
    assert np.nanmax(np.abs(pts - want)) < 1e-12
    assert np.array_equal(finite_points(pts), ok)
    assert np.array_equal(depth, before, equal_nan=True)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_image_plane_fit_is_the_point_list_fit(seed):
    depth, cam = _table_frame(seed)
    pts = back_project(depth, cam)
    valid = finite_points(pts)
    got = fit_table_plane_image(pts, valid, rng=np.random.default_rng(seed))
    want = fit_table_plane(pts[valid], rng=np.random.default_rng(seed))
    assert np.array_equal(got.normal, want.normal) and got.offset == want.offset
    assert got.inlier_fraction == want.inlier_fraction
    # and it is the table, tilt (a, b) = (0.004, -0.003) through the origin, to 0.2 mm across the table
    n = got.normal / got.normal[2]
    assert abs(n[0] + 0.004) < 5e-4 and abs(n[1] - 0.003) < 5e-4 and abs(got.offset) < 5e-4
    h = got.height(pts)
    assert np.nanmax(np.abs(h - (pts @ got.normal + got.offset))) < 1e-15


def test_the_workspace_is_the_table_tops_extent():
    depth, cam = _table_frame(3)
    top = find_table_top(depth, cam, workspace=None, seed=0)
    ws = top.workspace
    assert ws.x == pytest.approx((0.28, 0.72), abs=0.006) and ws.y == pytest.approx((-0.42, 0.42), abs=0.006)
    # the plain definition: the largest connected piece of plane inliers, its 0.05 / 99.95 percentiles
    assert table_workspace(top.points, top.plane, cam) == ws
    box_px = top.heights > 0.04
    assert box_px.sum() > 1000 and not (top.table_px & box_px).any()


@pytest.mark.parametrize("extent", [(-1.0, 0.72, -0.42, 0.42), (0.28, 2.0, -0.42, 0.42), (0.28, 0.72, -2.0, 0.42),
                                    (0.28, 0.72, -0.42, 2.0)], ids=["near", "far", "right", "left"])
def test_a_table_cut_by_one_image_border_is_refused(extent):
    depth, cam = _table_frame(6, extent=extent)
    with pytest.raises(PerceptionError, match="edge of the image"):
        find_table_top(depth, cam, workspace=None, seed=0)


def test_a_table_cut_by_the_image_border_and_a_missing_table_are_refused():
    depth, cam = _table_frame(4, hole=False)
    with pytest.raises(PerceptionError, match="edge of the image"):
        find_table_top(depth, cam, workspace=None, seed=0)
    assert find_table_top(depth, cam, workspace=Workspace(), seed=0).workspace == Workspace()
    with pytest.raises(PerceptionError, match="does not see the whole workspace"):
        find_table_top(depth, cam, workspace=Workspace((0.0, 1.6), (-0.5, 0.5)), seed=0)
    with pytest.raises(PerceptionError, match="no table in view"):
        find_table_top(depth + 0.3, cam, workspace=None, seed=0)


def test_unseen_cells_are_the_cells_without_any_reading():
    depth, cam = _table_frame(5)
    pts = back_project(depth, cam)
    valid = finite_points(pts)
    valid[200:260, 300:340] = False  # a shadow
    shape, x0, y0, cell = (100, 120), 0.4, -0.1, 0.0025  # a grid ending inside the table on every side
    got = unseen_cells(pts, valid, shape, x0, y0, cell)
    seen = np.zeros(shape, np.uint8)
    xy = pts[valid][:, :2]  # the definition: the cell of every reading, kept when inside the grid
    r, c = np.floor((xy[:, 1] - y0) / cell).astype(int), np.floor((xy[:, 0] - x0) / cell).astype(int)
    inside = (r >= 0) & (r < shape[0]) & (c >= 0) & (c < shape[1])
    seen[r[inside], c[inside]] = 1
    import cv2

    seen = cv2.morphologyEx(seen, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
    want = np.argwhere(seen == 0)
    assert len(want) > 50 and len(want) < 0.5 * shape[0] * shape[1]  # the shadow, and the box's
    assert np.array_equal(got, want)


def test_world_rays_are_the_turned_camera_rays_cached_per_camera():
    cam = replace(default_camera(), distortion=(-0.05, 0.01, 0.001, -0.001, 0.0))
    rays = cam.rays_world()
    assert rays is cam.rays_world() and not rays.flags.writeable
    assert np.abs(rays - cam.rays_camera() @ cam.rotation.T).max() < 1e-15
    moved = replace(cam, position_m=(0.2, 0.1, 0.7))  # same orientation: the same rays, another camera
    assert moved.rays_world() is not rays and np.array_equal(moved.rays_world(), rays)
    turned = replace(cam, quaternion_wxyz=(1.0, 0.0, 0.0, 0.0))  # looking along world +z: rays are camera rays
    assert np.array_equal(turned.rays_world(), cam.rays_camera())


def test_lens_maps_are_cached_per_camera_and_read_only():
    from lgmcts.perception.render import _lens_maps

    cam = replace(default_camera(), distortion=(-0.05, 0.01, 0.001, -0.001, 0.0))
    mx, my = _lens_maps(cam)
    assert _lens_maps(cam)[0] is mx and not mx.flags.writeable and not my.flags.writeable
    # the map takes each distorted pixel to where its ray meets the pinhole image: projecting
    # that pinhole point through the lens lands back on the pixel
    v, u = 100, 500
    x = np.array([[(mx[v, u] - cam.cx) / cam.fx, (my[v, u] - cam.cy) / cam.fy, 1.0]])
    uvz = cam.project_world(x @ cam.rotation.T + np.asarray(cam.position_m))
    assert np.hypot(uvz[0, 0] - u, uvz[0, 1] - v) < 0.01
    assert _lens_maps(replace(cam, distortion=(0.05, 0.0, 0.0, 0.0, 0.0)))[0][v, u] != mx[v, u]
