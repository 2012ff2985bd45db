"""f_free masks agree with the exact polygon checks across a catalogue of scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from freespace_scenes import BIG_L, BLOCK, CATALOGUE, CUP, L_SHAPE, WS, concave_scene, obj, stacked_scene
from lgmcts.freespace import (
    YAW_BINS,
    _raster_cells,
    exact_free,
    footprint_kernel,
    free_mask,
    obstacle_ids,
    occupancy,
    yaw_bin,
)
from lgmcts.scene import Box, Pose2D, Scene
from lgmcts.scene.grid import Grid

GRID = Grid(WS)
YAWS = (0.0, 0.37, -1.9, math.pi / 2)


def _cells_meeting(poly, x0, y0, dx, dy):
    """Brute force: every cell of a window whose closed square meets ``poly``."""
    minx, miny, maxx, maxy = poly.bounds
    out = set()
    for i in range(math.floor((miny - y0) / dy) - 1, math.floor((maxy - y0) / dy) + 2):
        for j in range(math.floor((minx - x0) / dx) - 1, math.floor((maxx - x0) / dx) + 2):
            cell = shapely.box(x0 + j * dx, y0 + i * dy, x0 + (j + 1) * dx, y0 + (i + 1) * dy)
            if cell.intersects(poly):
                out.add((i, j))
    return out


@pytest.mark.parametrize("poly", [
    Polygon([(0.0, 0.0), (0.05, 0.01), (0.03, 0.06)]),
    Polygon(Pose2D(0.2, 0.1, 0.7).transform_points(np.asarray(L_SHAPE.footprint.exterior.coords)[:-1])),
    Polygon(Pose2D(-0.1, 0.03, 2.2).transform_points(np.asarray(BIG_L.footprint.exterior.coords)[:-1])),
    Polygon(Pose2D(0.0131, -0.0277, 0.0).transform_points(np.asarray(CUP.footprint.exterior.coords)[:-1])),
    shapely.box(0.0, 0.0, 0.02, 0.03),  # edges exactly on cell boundaries
])
def test_raster_is_exactly_the_cells_the_polygon_meets(poly):
    rows, cols = _raster_cells(poly, 0.0, 0.0, 0.005, 0.005)
    got = set(zip(rows.tolist(), cols.tolist()))
    want = _cells_meeting(poly, 0.0, 0.0, 0.005, 0.005)
    assert want <= got, "raster misses cells the polygon meets (not conservative)"
    # Only cells touched within rounding slack may be extra.
    for i, j in got - want:
        cell = shapely.box(j * 0.005, i * 0.005, (j + 1) * 0.005, (i + 1) * 0.005)
        assert cell.distance(poly) < 1e-9


@pytest.mark.parametrize("shape", [BLOCK, CUP, L_SHAPE, BIG_L])
def test_kernel_covers_the_footprint_at_every_yaw_in_its_bin(shape):
    rng = np.random.default_rng(1)
    coords = np.asarray(shape.footprint.exterior.coords)[:-1]
    for yaw in rng.uniform(-math.pi, math.pi, 12):
        k = footprint_kernel(shape, yaw_bin(yaw), GRID.dx, GRID.dy)
        a, b = k.shape[0] // 2, k.shape[1] // 2
        poly = Polygon(Pose2D(0.0, 0.0, yaw).transform_points(coords))
        for i, j in _cells_meeting(poly, -GRID.dx / 2, -GRID.dy / 2, GRID.dx, GRID.dy):
            assert k[a + i, b + j], f"kernel of bin {yaw_bin(yaw)} misses offset {(i, j)} at yaw {yaw}"


def test_yaw_bins_wrap():
    assert yaw_bin(-math.pi) == 0 and yaw_bin(math.pi - 1e-9) == YAW_BINS - 1
    assert yaw_bin(0.3) == yaw_bin(0.3 + 2 * math.pi)


def test_fft_correlation_matches_direct_dilation():
    scene = CATALOGUE["crowded"]()
    yaw = 0.37
    mask = free_mask(scene, 0, yaw, GRID)
    occ = occupancy(scene, obstacle_ids(scene, 0), GRID)
    k = footprint_kernel(scene.obj(0).shape, yaw_bin(yaw), GRID.dx, GRID.dy)
    a, b = k.shape[0] // 2, k.shape[1] // 2
    forbidden = np.zeros(GRID.shape, bool)
    padded = np.pad(occ, ((a, a), (b, b)))
    for di, dj in np.argwhere(k):
        forbidden |= padded[di:di + GRID.ny, dj:dj + GRID.nx]
    coords = np.asarray(scene.obj(0).shape.footprint.exterior.coords)[:-1]
    pts = Pose2D(0, 0, yaw).transform_points(coords)
    X, Y = GRID.mesh
    h = GRID.cell / 2
    inside = ((X - h + pts[:, 0].min() >= WS.x[0] - 1e-6) & (X + h + pts[:, 0].max() <= WS.x[1] + 1e-6)
              & (Y - h + pts[:, 1].min() >= WS.y[0] - 1e-6) & (Y + h + pts[:, 1].max() <= WS.y[1] + 1e-6))
    np.testing.assert_array_equal(mask, inside & ~forbidden)


def _exact_at(scene, oid, yaw, cells, jitter=None, clearance_m=0.0):
    out = []
    for n, (i, j) in enumerate(cells):
        fx, fy = (0.5, 0.5) if jitter is None else jitter[n]
        x = WS.x[0] + (j + fx) * GRID.dx
        y = WS.y[0] + (i + fy) * GRID.dy
        out.append(exact_free(scene, oid, Pose2D(x, y, yaw), clearance_m=clearance_m))
    return np.array(out)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_true_cells_are_exactly_free(name):
    scene = CATALOGUE[name]()
    rng = np.random.default_rng(7)
    movers = [o.id for o in scene.objects][:4]
    for oid, yaw in zip(movers * 2, YAWS * 2):
        mask = free_mask(scene, oid, yaw, GRID)
        cells = np.argwhere(mask)
        if len(cells) == 0:
            continue
        pick = cells[rng.choice(len(cells), size=min(150, len(cells)), replace=False)]
        # Cell centres: free by construction.
        assert _exact_at(scene, oid, yaw, pick).all(), f"{name}: a True centre collides (object {oid})"
        # Anywhere inside a True cell: free in at least 99% of draws.
        rate = _exact_at(scene, oid, yaw, pick, jitter=rng.random((len(pick), 2))).mean()
        assert rate >= 0.99 or len(pick) < 100, f"{name}: only {rate:.1%} of in-cell points are free"


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_mask_margin_is_at_most_one_cell_diagonal(name):
    """A centre whose footprint keeps more than one cell diagonal (+ the yaw-bin slack) from
    every obstacle, and whose cell keeps it on the table, is marked free."""
    scene = CATALOGUE[name]()
    rng = np.random.default_rng(3)
    yaw = 0.37
    o = scene.obj(0)
    mask = free_mask(scene, 0, yaw, GRID)
    margin = math.hypot(GRID.dx, GRID.dy) + o.radius * math.pi / YAW_BINS + 1e-6
    others = [scene.obj(i).footprint for i in obstacle_ids(scene, 0)]
    cells = np.argwhere(np.ones(GRID.shape, bool))[rng.choice(GRID.ny * GRID.nx, 800, replace=False)]
    checked = 0
    for i, j in cells:
        pose = Pose2D(GRID.xs[j], GRID.ys[i], yaw)
        fp = Polygon(pose.transform_points(np.asarray(o.shape.footprint.exterior.coords)[:-1]))
        far = all(fp.distance(q) > margin for q in others)
        h = GRID.cell / 2
        inside = (fp.bounds[0] - h >= WS.x[0] and fp.bounds[2] + h <= WS.x[1]
                  and fp.bounds[1] - h >= WS.y[0] and fp.bounds[3] + h <= WS.y[1])
        if far and inside:
            checked += 1
            assert mask[i, j], f"{name}: free centre {(i, j)} more than {margin * 1e3:.1f} mm from all obstacles is False"
    assert checked > 0 or name == "nearly_full"


def test_mask_finds_most_free_space_in_a_sparse_scene():
    scene = CATALOGUE["sparse"]()
    rng = np.random.default_rng(3)
    mask = free_mask(scene, 0, 0.37, GRID)
    cells = np.argwhere(np.ones(GRID.shape, bool))[rng.choice(GRID.ny * GRID.nx, 600, replace=False)]
    exact = _exact_at(scene, 0, 0.37, cells)
    marked = mask[cells[:, 0], cells[:, 1]]
    assert exact.sum() > 300
    assert marked[exact].mean() >= 0.85, f"mask marks only {marked[exact].mean():.0%} of free centres"
    assert not marked[~exact].any()


def test_empty_table_mask_is_the_eroded_workspace():
    scene = CATALOGUE["empty"]()
    mask = free_mask(scene, 0, 0.0, GRID)  # 5 cm block: whole cells 2.5 cm from each edge
    X, Y = GRID.mesh
    h = GRID.cell / 2
    want = ((X - h >= 0.325 - 1e-6) & (X + h <= 0.675 + 1e-6)
            & (Y - h >= -0.375 - 1e-6) & (Y + h <= 0.375 + 1e-6))
    np.testing.assert_array_equal(mask, want)


def test_concave_corner_of_an_l_is_usable():
    scene = concave_scene()
    mask = free_mask(scene, 0, 0.0, GRID)
    # The big L occupies x 0.40-0.52, y -0.10..-0.08 and x 0.40-0.42, y -0.10..0.02; its inner
    # corner (x 0.42-0.52, y -0.08..0.02) has room for a 3 cm block.
    assert mask[GRID.index_of(0.47, -0.03)]
    assert not mask[GRID.index_of(0.41, -0.03)]
    assert not mask[GRID.index_of(0.47, -0.09)]


def test_stack_moves_with_its_base_and_blocks_others():
    scene = stacked_scene()
    at_stack = GRID.index_of(0.45, 0.10)
    assert free_mask(scene, 0, 0.0, GRID)[at_stack], "the base's own stack must not block it"
    assert not free_mask(scene, 3, 0.0, GRID)[at_stack]
    assert not free_mask(scene, 1, 0.0, GRID)[at_stack], "the cup's support and the block on it block the cup"


def test_ignore_removes_an_obstacle():
    scene = stacked_scene()
    at_bar = GRID.index_of(0.60, -0.20)
    assert not free_mask(scene, 4, 0.0, GRID)[at_bar]
    assert free_mask(scene, 4, 0.0, GRID, ignore=(3,))[at_bar]


def test_clearance_shrinks_the_mask_and_keeps_distance():
    scene = CATALOGUE["sparse"]()
    plain = free_mask(scene, 0, 0.2, GRID)
    wide = free_mask(scene, 0, 0.2, GRID, clearance_m=0.03)
    assert wide.sum() < plain.sum() and not (wide & ~plain).any()
    rng = np.random.default_rng(0)
    cells = np.argwhere(wide)
    pick = cells[rng.choice(len(cells), 100, replace=False)]
    assert _exact_at(scene, 0, 0.2, pick, clearance_m=0.03).all()


def test_full_table_has_no_free_cell():
    scene = CATALOGUE["nearly_full"]()
    big = Scene(WS, scene.objects[1:] + (obj(99, Box((0.12, 0.12, 0.05)), 0.55, 0.15),))
    assert not free_mask(big, 99, 0.0, GRID).any()
    assert free_mask(scene, 0, 0.0, GRID).any()



@pytest.mark.parametrize("name", sorted(CATALOGUE))
@pytest.mark.parametrize("clearance", [0.0, 0.015])
def test_exact_mask_is_exact_free_at_every_centre(name, clearance):
    scene = CATALOGUE[name]()
    rng = np.random.default_rng(11)
    for oid, yaw in ((scene.objects[0].id, 0.37), (scene.objects[-1].id, -2.0)):
        mask = free_mask(scene, oid, yaw, GRID, exact=True, clearance_m=clearance)
        fast = free_mask(scene, oid, yaw, GRID, clearance_m=clearance)
        assert not (fast & ~mask).any(), "the fast mask must be a subset of the exact one"
        # every cell the rasters could not decide, plus a random sample of the rest
        undecided = np.argwhere(mask != fast)
        sample = np.argwhere(np.ones(GRID.shape, bool))[rng.choice(GRID.ny * GRID.nx, 400, replace=False)]
        cells = np.concatenate([undecided[:600], sample])
        want = []
        for i, j in cells:
            want.append(exact_free(scene, oid, Pose2D(GRID.xs[j], GRID.ys[i], yaw), clearance_m=clearance))
        np.testing.assert_array_equal(mask[cells[:, 0], cells[:, 1]], np.array(want))


@pytest.mark.parametrize("name", ["crowded", "stacked", "concave", "nearly_full"])
def test_exact_mask_on_a_few_cells_matches_the_full_grid(name):
    """The direct-gather path (few cells, used for concentrated densities) equals the FFT path."""
    from lgmcts.freespace import _exact_mask

    scene = CATALOGUE[name]()
    rng = np.random.default_rng(2)
    oid, yaw = scene.objects[0].id, 0.9
    full = free_mask(scene, oid, yaw, GRID, exact=True)
    obstacles = obstacle_ids(scene, oid)
    for _ in range(5):
        where = np.zeros(GRID.shape, bool)
        i, j = rng.integers(0, GRID.ny - 12), rng.integers(0, GRID.nx - 12)
        where[i:i + 12, j:j + 12] = True
        part = _exact_mask(scene, oid, obstacles, yaw, GRID, 0.0, where=where)
        np.testing.assert_array_equal(part, full & where)


@pytest.mark.parametrize("name", ["crowded", "stacked", "concave", "nearly_full"])
@pytest.mark.parametrize("clearance", [0.0, 0.003])
def test_fast_mask_on_a_few_cells_matches_the_full_grid(name, clearance):
    """sample_pose's conservative mask on a density's support (direct gather for few cells, FFT
    for many) is free_mask restricted to that support, cell for cell."""
    from lgmcts.freespace.masks import _fast_mask

    scene = CATALOGUE[name]()
    rng = np.random.default_rng(3)
    for oid in scene.ids[:3]:
        yaw = float(rng.uniform(-math.pi, math.pi))
        full = free_mask(scene, oid, yaw, GRID, clearance_m=clearance)
        occ = occupancy(scene, obstacle_ids(scene, oid), GRID, clearance_m=clearance)
        for side in (6, 20, 40):  # 36 and 400 cells gather, 1,600 use the FFT
            where = np.zeros(GRID.shape, bool)
            i, j = rng.integers(0, GRID.ny - side), rng.integers(0, GRID.nx - side)
            where[i:i + side, j:j + side] = True
            np.testing.assert_array_equal(_fast_mask(scene, oid, yaw, GRID, occ, where=where), full & where)


@pytest.mark.parametrize("name", ["crowded", "stacked", "concave", "nearly_full"])
@pytest.mark.parametrize("clearance", [0.0, 0.003])
def test_obstacles_far_from_a_support_decide_none_of_its_cells(name, clearance):
    """sample_pose rasterises only obstacles_near the density's support: the fast and the exact
    masks on the support are the same as with every obstacle."""
    from lgmcts.freespace import _exact_mask
    from lgmcts.freespace.masks import _fast_mask, obstacles_near

    scene = CATALOGUE[name]()
    rng = np.random.default_rng(5)
    dropped = 0
    for oid in scene.ids[:3]:
        yaw = float(rng.uniform(-math.pi, math.pi))
        every = obstacle_ids(scene, oid)
        for side in (3, 8, 30):
            where = np.zeros(GRID.shape, bool)
            i, j = rng.integers(0, GRID.ny - side), rng.integers(0, GRID.nx - side)
            where[i:i + side, j:j + side] = True
            near = obstacles_near(scene, oid, every, yaw, GRID, clearance, where)
            dropped += len(every) - len(near)
            for obs in (every, near):
                occ = occupancy(scene, obs, GRID, clearance_m=clearance)
                fast = _fast_mask(scene, oid, yaw, GRID, occ, where=where)
                exact = _exact_mask(scene, oid, obs, yaw, GRID, clearance, where=where, occ=occ)
                if obs is every:
                    want_fast, want_exact = fast, exact
            np.testing.assert_array_equal(fast, want_fast)
            np.testing.assert_array_equal(exact, want_exact)
    assert dropped > 0


@pytest.mark.parametrize("clearance", [0.0, 0.003])
def test_exact_cells_without_rasters_match_the_exact_mask(clearance):
    """exact_cells (the exact test at every centre of a few cells, no rasters; sample_pose's
    first look at a concentrated density) equals the raster-assisted exact mask on them."""
    from lgmcts.freespace import _exact_mask
    from lgmcts.freespace.masks import exact_cells

    rng = np.random.default_rng(8)
    some_free = some_blocked = 0
    for name in ("crowded", "stacked", "concave", "nearly_full"):
        scene = CATALOGUE[name]()
        for oid in scene.ids[:3]:
            yaw = float(rng.uniform(-math.pi, math.pi))
            obstacles = obstacle_ids(scene, oid)
            for side in (2, 5, 8):
                for _ in range(4):
                    where = np.zeros(GRID.shape, bool)
                    i, j = rng.integers(0, GRID.ny - side), rng.integers(0, GRID.nx - side)
                    where[i:i + side, j:j + side] = True
                    got = exact_cells(scene, oid, obstacles, yaw, GRID, clearance, where)
                    want = _exact_mask(scene, oid, obstacles, yaw, GRID, clearance, where=where)
                    np.testing.assert_array_equal(got, want, err_msg=f"{name}, object {oid}")
                    some_free += bool(got.any())
                    some_blocked += bool((where & ~got).any())
    assert some_free and some_blocked  # both outcomes were exercised
