"""f_free masks on the workspace grid, and the exact checks they promise.

For an object ``obj_id`` at yaw ``yaw`` (rad), :func:`free_mask` marks the cells of a
:class:`~lgmcts.scene.grid.Grid` (shape ``(ny, nx)``, cell ``(i, j)`` centred at
``(grid.xs[j], grid.ys[i])``) where the object's footprint, centred at the cell centre,
lies inside the workspace and touches no other object's footprint (dilated by
``clearance_m``). The *obstacles* are every object except ``obj_id``, the objects stacked on
it (``scene.above(obj_id)``, they move with it) and ``ignore``.

f_free = (cells in which every position keeps the footprint's exact bounds at ``yaw``
inside the workspace) AND NOT (the obstacles' occupancy correlated with the footprint
kernel, see :mod:`lgmcts.freespace.raster`). The workspace test covers the whole cell so that
positions jittered inside a True cell stay on the table; the obstacle test is made for the
centre, and its rasterisation margin makes jittered positions free in practice.

``free_mask(..., exact=True)`` is exact at every cell centre: an *inner* raster decides the
cells that surely collide, and only the band between the two rasters is checked with
the exact overlap test (:func:`lgmcts.scene.geometry.overlapping`), vectorised.

:func:`exact_free` and :func:`colliders` are the exact checks for one pose, by
:func:`lgmcts.scene.geometry.overlaps` (the one overlap primitive and its tolerances).
"""

from __future__ import annotations


import numpy as np
import shapely

from lgmcts.freespace.raster import (_correlate, _correlate_at, _grid_key, _inner_obstacle_cells,
                                     _obstacle_cells, footprint_kernel, inner_footprint_kernel, yaw_bin)
from lgmcts.scene.geometry import (CLEARANCE_TOL_M, CONTAINMENT_TOL, SURE_HIT_SLACK_M, footprint_at, footprint_inside,
                                   inner_radius, overlapping, overlaps)
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Shape, footprint_vertices

_GATHER_MAX_CELLS = 512  # exact masks over at most this many cells skip the full-grid FFTs


def obstacle_ids(scene: Scene, obj_id: int, ignore=()) -> tuple[int, ...]:
    """Ids that ``obj_id`` must not overlap: all but itself, ``scene.above(obj_id)`` and ``ignore``."""
    skip = {obj_id, *scene.above(obj_id), *ignore}
    return tuple(o.id for o in scene.objects if o.id not in skip)


def _workspace_erosion(shape: Shape, yaw: float, grid: Grid) -> np.ndarray:
    """Cells anywhere inside which the footprint at ``yaw`` stays in the workspace (exact)."""
    pts = Pose2D(0.0, 0.0, yaw).transform_points(footprint_vertices(shape))
    (fminx, fminy), (fmaxx, fmaxy) = pts.min(axis=0), pts.max(axis=0)
    ws, t = grid.workspace, CONTAINMENT_TOL
    hx, hy = grid.dx / 2.0, grid.dy / 2.0
    ok_x = (grid.xs - hx + fminx >= ws.x[0] - t) & (grid.xs + hx + fmaxx <= ws.x[1] + t)
    ok_y = (grid.ys - hy + fminy >= ws.y[0] - t) & (grid.ys + hy + fmaxy <= ws.y[1] + t)
    return ok_y[:, None] & ok_x[None, :]


def occupancy(scene: Scene, obstacles, grid: Grid, *, clearance_m: float = 0.0) -> np.ndarray:
    """Bool array ``grid.shape``: cells meeting any of the ``obstacles`` (ids), grown by the clearance."""
    occ = np.zeros(grid.shape, dtype=bool)
    gkey = _grid_key(grid)
    for oid in obstacles:
        o = scene.obj(oid)
        rows, cols = _obstacle_cells(o.shape, (o.pose.x, o.pose.y, o.pose.yaw), float(clearance_m), gkey)
        occ[rows, cols] = True
    return occ


def free_mask(scene: Scene, obj_id: int, yaw: float, grid: Grid, *, ignore=(), clearance_m: float = 0.0,
              exact: bool = False) -> np.ndarray:
    """f_free of ``obj_id`` at ``yaw``: bool array of shape ``grid.shape`` (ny, nx).

    Args:
        scene: the current scene.
        obj_id: the object to place (its current pose does not matter).
        yaw: yaw (rad, world frame) the object would have.
        grid: cells over the workspace.
        ignore: ids that do not count as obstacles (e.g. objects about to be relocated).
        clearance_m: required gap (m) to every obstacle (not to the workspace border).
        exact: decide the cells the rasters cannot by the exact polygon check (slower, see below).

    Returns:
        Default (fast, conservative): ``mask[i, j]`` True when the footprint centred at
        ``(grid.xs[j], grid.ys[i])`` meets no obstacle and, centred anywhere in the cell, lies
        in the workspace; a True centre is guaranteed free, and a centre whose footprint keeps
        more than one cell diagonal from every obstacle is True.
        ``exact=True``: ``mask[i, j] == exact_free(scene, obj_id, Pose2D(xs[j], ys[i], yaw))``
        for every cell; cells between the outer and an inner (surely colliding) raster are
        checked with shapely, vectorised.
    """
    obstacles = obstacle_ids(scene, obj_id, ignore)
    if exact:
        return _exact_mask(scene, obj_id, obstacles, yaw, grid, clearance_m)
    return _fast_mask(scene, obj_id, yaw, grid, occupancy(scene, obstacles, grid, clearance_m=clearance_m))


def _fast_mask(scene: Scene, obj_id: int, yaw: float, grid: Grid, occ: np.ndarray,
               where: np.ndarray | None = None) -> np.ndarray:
    """The conservative :func:`free_mask` for the obstacle occupancy ``occ``, only where ``where``
    is True (if given; False elsewhere). Few cells are tested directly instead of by a full-grid FFT
    (the same values: the FFT's correlation is thresholded at 0.5 of whole counts)."""
    shape = scene.obj(obj_id).shape
    mask = _workspace_erosion(shape, yaw, grid)
    if where is not None:
        mask &= where
    if not occ.any():
        return mask
    kernel = footprint_kernel(shape, yaw_bin(yaw), grid.dx, grid.dy)
    if where is not None:
        ii, jj = np.nonzero(mask)
        if len(ii) <= _GATHER_MAX_CELLS:
            hit = _correlate_at(occ, kernel, ii, jj)
            out = np.zeros(grid.shape, dtype=bool)
            out[ii[~hit], jj[~hit]] = True
            return out
    return mask & ~_correlate(occ, kernel)


def obstacles_near(scene: Scene, obj_id: int, obstacles, yaw: float, grid: Grid, clearance_m: float,
                   where: np.ndarray) -> tuple[int, ...]:
    """The ``obstacles`` that can decide a mask cell of ``obj_id`` at ``yaw`` inside ``where``.

    A mask cell reads the occupancy only at offsets of the footprint kernel, so an obstacle
    whose clearance-grown bounds (plus one cell of rounding) stay outside the bounding box of
    ``where`` dilated by the kernel's half-size never changes a cell there: the fast and exact
    masks restricted to ``where`` are the same without it (and so is the exact check, since
    anything within the clearance of the footprint meets the kernel).
    """
    rows, cols = np.nonzero(where)
    if len(rows) == 0:
        return ()
    k = footprint_kernel(scene.obj(obj_id).shape, yaw_bin(yaw), grid.dx, grid.dy)
    a, b = k.shape[0] // 2, k.shape[1] // 2
    x0, y0 = grid.workspace.x[0], grid.workspace.y[0]
    lo_x, hi_x = x0 + (cols.min() - b - 1) * grid.dx, x0 + (cols.max() + b + 2) * grid.dx
    lo_y, hi_y = y0 + (rows.min() - a - 1) * grid.dy, y0 + (rows.max() + a + 2) * grid.dy
    grow = 2.0 * max(float(clearance_m), 0.0) + grid.dx + grid.dy  # > clearance x _BUFFER_INFLATE, + a cell
    out = []
    for oid in obstacles:
        minx, miny, maxx, maxy = scene.obj(oid).footprint.bounds
        if minx - grow <= hi_x and maxx + grow >= lo_x and miny - grow <= hi_y and maxy + grow >= lo_y:
            out.append(oid)
    return tuple(out)


def _exact_mask(scene: Scene, obj_id: int, obstacles, yaw: float, grid: Grid, clearance_m: float,
                where: np.ndarray | None = None, occ: np.ndarray | None = None) -> np.ndarray:
    """``exact_free`` at every cell centre (only where ``where`` is True, if given; False
    elsewhere): sure cells from the rasters, the undecided band from shapely. ``occ``: the
    obstacles' :func:`occupancy` at ``clearance_m``, when the caller has it already."""
    shape = scene.obj(obj_id).shape
    pts, inside = _centred_footprint(shape, yaw, grid, where)
    if occ is None:
        occ = occupancy(scene, obstacles, grid, clearance_m=clearance_m)
    if not occ.any() or not inside.any():
        return inside
    bin_index = yaw_bin(yaw)
    gkey = _grid_key(grid)
    inner = np.zeros(grid.shape, dtype=bool)
    for oid in obstacles:
        o = scene.obj(oid)
        rows, cols = _inner_obstacle_cells(o.shape, (o.pose.x, o.pose.y, o.pose.yaw), float(clearance_m), gkey)
        inner[rows, cols] = True
    outer_k = footprint_kernel(shape, bin_index, grid.dx, grid.dy)
    inner_k = inner_footprint_kernel(shape, bin_index, grid.dx, grid.dy)
    ii, jj = np.nonzero(inside)
    if len(ii) <= _GATHER_MAX_CELLS:  # few cells (a concentrated density): test them directly
        maybe = _correlate_at(occ, outer_k, ii, jj)
        todo = maybe & ~_correlate_at(inner, inner_k, ii, jj)
        mask = np.zeros(grid.shape, dtype=bool)
        mask[ii[~maybe], jj[~maybe]] = True
        ii, jj = ii[todo], jj[todo]
    else:
        maybe = _correlate(occ, outer_k)
        sure = _correlate(inner, inner_k) if inner.any() else np.zeros(grid.shape, dtype=bool)
        mask = inside & ~maybe
        ii, jj = np.nonzero(inside & maybe & ~sure)
    if len(ii) == 0:
        return mask
    free = _free_by_shapely(scene, pts, grid, ii, jj, obstacles, clearance_m)
    mask[ii[free], jj[free]] = True
    return mask


def _centred_footprint(shape: Shape, yaw: float, grid: Grid, where: np.ndarray | None):
    """``(pts, inside)``: the footprint's vertices at ``yaw`` about the origin ``(k, 2)``, and the
    bool grid of cell centres (inside ``where``, if given) where it lies in the workspace."""
    pts = Pose2D(0.0, 0.0, yaw).transform_points(footprint_vertices(shape))
    ws, t = grid.workspace, CONTAINMENT_TOL
    ok_x = (grid.xs + pts[:, 0].min() >= ws.x[0] - t) & (grid.xs + pts[:, 0].max() <= ws.x[1] + t)
    ok_y = (grid.ys + pts[:, 1].min() >= ws.y[0] - t) & (grid.ys + pts[:, 1].max() <= ws.y[1] + t)
    inside = ok_y[:, None] & ok_x[None, :]
    if where is not None:
        inside &= where
    return pts, inside


def _free_by_shapely(scene: Scene, pts: np.ndarray, grid: Grid, ii: np.ndarray, jj: np.ndarray, obstacles,
                     clearance_m: float) -> np.ndarray:
    """Bool array over the cells ``(ii, jj)``: the footprint ``pts`` centred there meets none of
    ``obstacles`` (the exact overlap test, vectorised with an STRtree)."""
    if len(obstacles) == 0:
        return np.ones(len(ii), dtype=bool)
    centres = np.c_[grid.xs[jj], grid.ys[ii]]
    polys = shapely.polygons(pts[None, :, :] + centres[:, None, :])
    others = np.array([scene.obj(i).footprint for i in obstacles], dtype=object)
    tree = shapely.STRtree(others)
    if clearance_m > 0.0:
        a, b = tree.query(polys, predicate="dwithin", distance=clearance_m)
    else:
        a, b = tree.query(polys, predicate="intersects")
    bad = overlapping(polys[a], others[b], clearance_m=clearance_m)
    free = np.ones(len(ii), dtype=bool)
    free[a[bad]] = False
    return free


def exact_cells(scene: Scene, obj_id: int, obstacles, yaw: float, grid: Grid, clearance_m: float,
                where: np.ndarray) -> np.ndarray:
    """The exact mask (``free_mask(..., exact=True)`` restricted to ``where``) by the exact test at
    every cell centre of ``where``, without rasters: cheaper than :func:`_exact_mask` for a few
    cells whose rasters are not cached (a concentrated density at a new pose). Same values, since
    the rasters of :func:`_exact_mask` only decide cells the exact test decides the same way.

    Args:
        obstacles: ids the footprint must keep clear of (as from :func:`obstacle_ids`).
        where: bool grid ``(ny, nx)``: the cells to decide (False elsewhere in the result).
    """
    shape = scene.obj(obj_id).shape
    pts, inside = _centred_footprint(shape, yaw, grid, where)
    ii, jj = np.nonzero(inside)
    mask = np.zeros(grid.shape, dtype=bool)
    if clearance_m > CLEARANCE_TOL_M and len(ii) and len(obstacles):
        # a centre whose inner disc comes too close to an obstacle's collides for sure (the
        # footprints contain both discs): no polygon for it (the usual case: a prior under an object)
        obs = [scene.obj(i) for i in obstacles]
        ox, oy = np.array([o.pose.x for o in obs]), np.array([o.pose.y for o in obs])
        reach = clearance_m - CLEARANCE_TOL_M - SURE_HIT_SLACK_M + inner_radius(shape)
        d = np.hypot(grid.xs[jj][:, None] - ox[None, :], grid.ys[ii][:, None] - oy[None, :])
        sure = (d - np.array([inner_radius(o.shape) for o in obs])[None, :] < reach).any(axis=1)
        ii, jj = ii[~sure], jj[~sure]
        if len(ii) == 0:
            return mask
    free = _free_by_shapely(scene, pts, grid, ii, jj, obstacles, clearance_m)
    mask[ii[free], jj[free]] = True
    return mask


def _obstacle_polys(scene: Scene, obj_id: int, ignore) -> tuple[tuple[int, ...], np.ndarray]:
    ids = obstacle_ids(scene, obj_id, ignore)
    return ids, np.array([scene.obj(i).footprint for i in ids], dtype=object)


def exact_free(scene: Scene, obj_id: int, pose: Pose2D, *, ignore=(), clearance_m: float = 0.0) -> bool:
    """Exact check: ``obj_id`` at ``pose`` is inside the workspace and clear of every obstacle.

    Clear means an intersection area of at most ``OVERLAP_AREA_TOL`` (m^2) with
    ``clearance_m == 0``, otherwise a distance of at least ``clearance_m`` (m).
    """
    poly = footprint_at(scene.obj(obj_id).shape, pose)
    if not footprint_inside(scene.workspace, poly):
        return False
    _, polys = _obstacle_polys(scene, obj_id, ignore)
    return not bool(overlaps(poly, polys, clearance_m=clearance_m).any())


def colliders(scene: Scene, obj_id: int, pose: Pose2D, *, ignore=()) -> tuple[int, ...]:
    """Ids (scene order) of obstacles that ``obj_id``'s footprint at ``pose`` overlaps.

    The overlap test is exact (area above ``OVERLAP_AREA_TOL``); ``obj_id``, the objects on
    it and ``ignore`` never count. Workspace containment is not checked here.
    """
    poly = footprint_at(scene.obj(obj_id).shape, pose)
    ids, polys = _obstacle_polys(scene, obj_id, ignore)
    hits = overlaps(poly, polys)
    return tuple(i for i, h in zip(ids, hits) if h)
