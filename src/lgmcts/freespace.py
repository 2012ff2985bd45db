"""Free space f_free on the workspace grid, and sampling from ``density x f_free``.

For an object ``obj_id`` at yaw ``yaw`` (rad), :func:`free_mask` marks the cells of a
:class:`~lgmcts.scene.grid.Grid` (shape ``(ny, nx)``, cell ``(i, j)`` centred at
``(grid.xs[j], grid.ys[i])``) where the object's footprint, centred at the cell centre,
lies inside the workspace and touches no other object's footprint (dilated by
``clearance_m``). The *obstacles* are every object except ``obj_id``, the objects stacked on
it (``scene.above(obj_id)``, they move with it) and ``ignore``.

How the mask is computed (all rasters are conservative, so a True centre is guaranteed free
up to floating-point rounding; the price is a margin of about one cell around obstacles):

* occupancy: every grid cell whose closed square meets an obstacle's footprint (buffered by
  the clearance) is occupied. Footprints are split into convex pieces and each piece's
  edges are clipped to every row strip at once (numpy), which gives the exact run of cells.
* kernel: the cell offsets whose square meets the moved object's footprint at the yaw. Yaws
  are binned (``YAW_BINS``); the kernel of a bin is the footprint at the bin centre buffered
  by the largest displacement a rotation within the bin can cause, so it covers every yaw
  in the bin. Kernels are cached per (shape, yaw bin, cell size).
* f_free = (cells in which every position keeps the footprint's exact bounds at ``yaw``
  inside the workspace) AND NOT (occupancy correlated with the kernel), the correlation by
  FFT. The workspace test covers the whole cell so that positions jittered inside a True
  cell stay on the table; the obstacle test is made for the centre, and its rasterisation
  margin makes jittered positions free in practice (>99%, see the tests).

``free_mask(..., exact=True)`` is exact at every cell centre: an *inner* raster (obstacle
cells whose centre is surely covered, kernel offsets surely inside the footprint) decides the
cells that surely collide, and only the band between the two rasters is checked with
shapely, vectorised.

Sampling (:func:`sample_pose`) draws a cell with probability proportional to
``density * f_free``, a continuous position uniformly inside it, and returns a pose only
after the exact polygon check (:func:`exact_free`) passes. :func:`colliders` lists the
objects a pose overlaps (Algorithm 1 relocates them).

Units: metres, radians, world frame. Measured speed: ``benchmarks/freespace_speed.py``.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> from lgmcts.scene.grid import Grid
>>> import numpy as np
>>> s = Scene(Workspace((0.3, 0.7), (-0.4, 0.4)),
...           (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.5, 0.0)),
...            SceneObject(1, "block", "blue", Box((0.05, 0.05, 0.05)), Pose2D(0.4, 0.2))))
>>> g = Grid(s.workspace)
>>> m = free_mask(s, 0, 0.0, g)
>>> bool(m[g.index_of(0.4, 0.2)]), bool(m[g.index_of(0.6, -0.2)])
(False, True)
>>> p = sample_pose(s, 0, g, np.random.default_rng(0), yaw=0.0)
>>> exact_free(s, 0, p)
True
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from lgmcts.scene.geometry import CONTAINMENT_TOL, OVERLAP_AREA_TOL, footprint_inside
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D, wrap_angle
from lgmcts.scene.shapes import Cylinder, Shape, bounding_radius, footprint_at, footprint_vertices

YAW_BINS = 360  # kernel cache resolution: 1 degree bins
DEFAULT_MAX_TRIES = 32  # cells drawn by sample_pose before it gives up
CLEARANCE_TOL = 1e-9  # m: with a clearance, distances this much below it still count as clear
_BUFFER_SEGS = 8  # quarter-circle segments of shapely buffers
_BUFFER_INFLATE = 1.0 / math.cos(math.pi / (4 * _BUFFER_SEGS))  # chords of the buffer stay outside the arc
_RASTER_EPS = 1e-9  # cells: rounding slack that keeps rasters conservative
_GATHER_MAX_CELLS = 512  # exact masks over at most this many cells skip the full-grid FFTs


# ----------------------------------------------------------------------------- obstacles


def obstacle_ids(scene: Scene, obj_id: int, ignore=()) -> tuple[int, ...]:
    """Ids that ``obj_id`` must not overlap: all but itself, ``scene.above(obj_id)`` and ``ignore``."""
    skip = {obj_id, *scene.above(obj_id), *ignore}
    return tuple(o.id for o in scene.objects if o.id not in skip)


def _conservative_buffer(poly: Polygon, distance_m: float) -> Polygon:
    """``poly`` grown by at least ``distance_m`` everywhere (the polygonal arcs circumscribe)."""
    if distance_m <= 0.0:
        return poly
    return poly.buffer(distance_m * _BUFFER_INFLATE, quad_segs=_BUFFER_SEGS)


# ----------------------------------------------------------------------------- rasters


def _convex_pieces(poly: Polygon) -> list[np.ndarray]:
    """Vertex arrays ``(k, 2)`` of convex polygons whose union is ``poly`` (triangles if non-convex)."""
    if poly.area >= poly.convex_hull.area * (1.0 - 1e-12):
        return [np.asarray(poly.exterior.coords)[:-1]]
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(poly))
    return [np.asarray(shapely.get_coordinates(tris)).reshape(len(tris), 4, 2)[:, :3]]


def _raster_cells(poly: Polygon, x0: float, y0: float, dx: float, dy: float) -> tuple[np.ndarray, np.ndarray]:
    """``(rows, cols)`` of every cell whose closed square meets ``poly`` (conservative).

    Cells are ``[x0 + j dx, x0 + (j+1) dx] x [y0 + i dy, y0 + (i+1) dy]``; indices are not
    clipped (may be negative). ``poly`` is split into convex pieces; within the strip of
    row ``i`` a convex piece is one connected set whose x-extent (found by clipping its edges
    to the strip) is exactly the run of cells it meets.
    """
    return _raster_pieces(_convex_pieces(poly), x0, y0, dx, dy)


def _raster_pieces(pieces, x0: float, y0: float, dx: float, dy: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_raster_cells` for convex pieces given as vertex arrays ``(k, 2)`` or ``(P, k, 2)``."""
    rows_out, cols_out = [], []
    for verts in pieces:
        v = verts.reshape(-1, verts.shape[-2], 2)  # (P, k, 2): P pieces of k vertices
        p1, p2 = v, np.roll(v, -1, axis=1)
        miny, maxy = float(v[..., 1].min()), float(v[..., 1].max())
        i_lo = math.floor((miny - y0) / dy - _RASTER_EPS)
        i_hi = math.floor((maxy - y0) / dy + _RASTER_EPS)
        rows = np.arange(i_lo, i_hi + 1)
        pad = _RASTER_EPS * dy
        lo = (y0 + rows * dy - pad)[None, :, None]  # (1, R, 1)
        hi = (y0 + (rows + 1) * dy + pad)[None, :, None]
        y1, ey = p1[:, None, :, 1], (p2 - p1)[:, None, :, 1]  # (P, 1, k)
        x1, ex = p1[:, None, :, 0], (p2 - p1)[:, None, :, 0]
        flat = ey == 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            ta_, tb_ = (lo - y1) / ey, (hi - y1) / ey
        ta = np.where(flat, 0.0, np.maximum(0.0, np.minimum(ta_, tb_)))
        tb = np.where(flat, 1.0, np.minimum(1.0, np.maximum(ta_, tb_)))
        ok = np.where(flat, (y1 >= lo) & (y1 <= hi), ta <= tb)  # (P, R, k)
        xa, xb = x1 + ta * ex, x1 + tb * ex
        xmin = np.where(ok, np.minimum(xa, xb), np.inf).min(axis=2)  # (P, R)
        xmax = np.where(ok, np.maximum(xa, xb), -np.inf).max(axis=2)
        hit = np.isfinite(xmin)
        j_lo = np.floor((xmin[hit] - x0) / dx - _RASTER_EPS).astype(int)
        j_hi = np.floor((xmax[hit] - x0) / dx + _RASTER_EPS).astype(int)
        counts = j_hi - j_lo + 1
        offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        rows_out.append(np.repeat(np.broadcast_to(rows, hit.shape)[hit], counts))
        cols_out.append(np.repeat(j_lo, counts) + offsets)
    return np.concatenate(rows_out), np.concatenate(cols_out)


def _grid_key(grid: Grid) -> tuple:
    ws = grid.workspace
    return (ws.x[0], ws.y[0], grid.dx, grid.dy, grid.nx, grid.ny)


@lru_cache(maxsize=1024)
def _shape_pieces(shape: Shape) -> tuple[np.ndarray, ...]:
    """Convex pieces of the footprint in the object frame (pose-invariant, cached)."""
    return tuple(_convex_pieces(shape.footprint))


@lru_cache(maxsize=16384)
def _obstacle_cells(shape: Shape, pose_xyyaw: tuple, clearance_m: float, gkey: tuple):
    """Grid cells (clipped) occupied by ``shape`` at pose, grown by the clearance. Pure, cached."""
    x0, y0, dx, dy, nx, ny = gkey
    pose = Pose2D(*pose_xyyaw)
    if clearance_m > 0.0:
        poly = _conservative_buffer(footprint_at(shape, pose), clearance_m)
        pieces = _convex_pieces(poly)
    else:
        pieces = [pose.transform_points(v).reshape(v.shape) for v in _shape_pieces(shape)]
    rows, cols = _raster_pieces(pieces, x0, y0, dx, dy)
    keep = (rows >= 0) & (rows < ny) & (cols >= 0) & (cols < nx)
    return rows[keep], cols[keep]


def yaw_bin(yaw_rad: float) -> int:
    """Index in ``[0, YAW_BINS)`` of the kernel bin holding ``yaw_rad``."""
    w = 2.0 * math.pi / YAW_BINS
    return int(math.floor((wrap_angle(yaw_rad) + math.pi) / w)) % YAW_BINS


@lru_cache(maxsize=8192)
def footprint_kernel(shape: Shape, bin_index: int, dx: float, dy: float) -> np.ndarray:
    """Bool kernel of shape ``(2a+1, 2b+1)``: offset ``(di, dj)`` is ``K[a+di, b+dj]``.

    ``K[a+di, b+dj]`` is True when the cell of side ``(dx, dy)`` centred at
    ``(dj dx, di dy)`` meets the footprint of ``shape`` centred at the origin at any yaw of
    bin ``bin_index``. Cylinders use one rotation-invariant disc for every bin. Pure, cached.
    """
    if isinstance(shape, Cylinder):
        r = bounding_radius(shape)
        poly = Point(0.0, 0.0).buffer(r * _BUFFER_INFLATE, quad_segs=_BUFFER_SEGS)
    else:
        w = 2.0 * math.pi / YAW_BINS
        centre = -math.pi + (bin_index + 0.5) * w
        coords = np.asarray(shape.footprint.exterior.coords)[:-1]
        rotated = Polygon(Pose2D(0.0, 0.0, centre).transform_points(coords))
        # A rotation by |d| <= w/2 moves a point at radius r by 2 r sin(|d|/2) <= r w / 2.
        poly = _conservative_buffer(rotated, bounding_radius(shape) * w / 2.0)
    rows, cols = _raster_cells(poly, -0.5 * dx, -0.5 * dy, dx, dy)
    a = int(np.max(np.abs(rows)))
    b = int(np.max(np.abs(cols)))
    kernel = np.zeros((2 * a + 1, 2 * b + 1), dtype=bool)
    kernel[rows + a, cols + b] = True
    kernel.setflags(write=False)
    return kernel


def _workspace_erosion(shape: Shape, yaw: float, grid: Grid) -> np.ndarray:
    """Cells anywhere inside which the footprint at ``yaw`` stays in the workspace (exact)."""
    pts = Pose2D(0.0, 0.0, yaw).transform_points(footprint_vertices(shape))
    (fminx, fminy), (fmaxx, fmaxy) = pts.min(axis=0), pts.max(axis=0)
    ws, t = grid.workspace, CONTAINMENT_TOL
    hx, hy = grid.dx / 2.0, grid.dy / 2.0
    ok_x = (grid.xs - hx + fminx >= ws.x[0] - t) & (grid.xs + hx + fmaxx <= ws.x[1] + t)
    ok_y = (grid.ys - hy + fminy >= ws.y[0] - t) & (grid.ys + hy + fmaxy <= ws.y[1] + t)
    return ok_y[:, None] & ok_x[None, :]


# ----------------------------------------------------------------------------- f_free


def occupancy(scene: Scene, obstacles, grid: Grid, *, clearance_m: float = 0.0) -> np.ndarray:
    """Bool array ``grid.shape``: cells meeting any of the ``obstacles`` (ids), grown by the clearance."""
    occ = np.zeros(grid.shape, dtype=bool)
    gkey = _grid_key(grid)
    for oid in obstacles:
        o = scene.obj(oid)
        rows, cols = _obstacle_cells(o.shape, (o.pose.x, o.pose.y, o.pose.yaw), float(clearance_m), gkey)
        occ[rows, cols] = True
    return occ


def _correlate(occ: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """``out[i, j] = any_{(di, dj) in K} occ[i + di, j + dj]`` (K centred), by FFT; shape ``occ.shape``."""
    a, b = kernel.shape[0] // 2, kernel.shape[1] // 2
    # Full linear convolution with the flipped kernel, by real FFTs of a common padded size.
    # (numpy.fft rather than scipy.signal: the latter costs 0.4-1.3 s to import.)
    shape = (occ.shape[0] + kernel.shape[0] - 1, occ.shape[1] + kernel.shape[1] - 1)
    spec = np.fft.rfft2(occ.astype(np.float64), shape) * np.fft.rfft2(kernel[::-1, ::-1].astype(np.float64), shape)
    corr = np.fft.irfft2(spec, shape)
    return corr[a:a + occ.shape[0], b:b + occ.shape[1]] > 0.5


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
    obj = scene.obj(obj_id)
    obstacles = obstacle_ids(scene, obj_id, ignore)
    if exact:
        return _exact_mask(scene, obj_id, obstacles, yaw, grid, clearance_m)
    mask = _workspace_erosion(obj.shape, yaw, grid)
    occ = occupancy(scene, obstacles, grid, clearance_m=clearance_m)
    if not occ.any():
        return mask
    return mask & ~_correlate(occ, footprint_kernel(obj.shape, yaw_bin(yaw), grid.dx, grid.dy))


# ----------------------------------------------------------------------------- exact masks


@lru_cache(maxsize=16384)
def _inner_obstacle_cells(shape: Shape, pose_xyyaw: tuple, clearance_m: float, gkey: tuple):
    """Grid cells whose centre lies in the interior of ``shape`` at pose grown by (strictly less
    than) the clearance: a footprint covering such a centre surely collides. Cached."""
    x0, y0, dx, dy, nx, ny = gkey
    poly = footprint_at(shape, Pose2D(*pose_xyyaw))
    if clearance_m > 0.0:
        poly = poly.buffer(clearance_m, quad_segs=_BUFFER_SEGS)  # arc vertices on the true offset: inside it
    minx, miny, maxx, maxy = poly.bounds
    j = np.arange(max(0, math.floor((minx - x0) / dx)), min(nx, math.ceil((maxx - x0) / dx) + 1))
    i = np.arange(max(0, math.floor((miny - y0) / dy)), min(ny, math.ceil((maxy - y0) / dy) + 1))
    if len(i) == 0 or len(j) == 0:
        return np.zeros(0, int), np.zeros(0, int)
    jj, ii = np.meshgrid(j, i)
    inside = shapely.contains_xy(poly, x0 + (jj + 0.5) * dx, y0 + (ii + 0.5) * dy)
    return ii[inside], jj[inside]


@lru_cache(maxsize=8192)
def inner_footprint_kernel(shape: Shape, bin_index: int, dx: float, dy: float) -> np.ndarray:
    """Like :func:`footprint_kernel`, but True only for offsets whose cell centre lies in the
    interior of the footprint at every yaw of the bin (the footprint surely covers it)."""
    if isinstance(shape, Cylinder):
        poly = Point(0.0, 0.0).buffer(shape.radius, quad_segs=_BUFFER_SEGS)  # vertices on the inscribed circle
    else:
        w = 2.0 * math.pi / YAW_BINS
        rotated = footprint_at(shape, Pose2D(0.0, 0.0, -math.pi + (bin_index + 0.5) * w))
        shrink = bounding_radius(shape) * w / 2.0 * _BUFFER_INFLATE
        poly = rotated.buffer(-shrink, quad_segs=_BUFFER_SEGS)
    outer = footprint_kernel(shape, bin_index, dx, dy)
    a, b = outer.shape[0] // 2, outer.shape[1] // 2
    jj, ii = np.meshgrid(np.arange(-b, b + 1), np.arange(-a, a + 1))
    kernel = np.zeros(outer.shape, dtype=bool)
    if not poly.is_empty:
        kernel = shapely.contains_xy(poly, jj * dx, ii * dy) & outer
    kernel.setflags(write=False)
    return kernel


def _correlate_at(occ: np.ndarray, kernel: np.ndarray, ii: np.ndarray, jj: np.ndarray) -> np.ndarray:
    """:func:`_correlate` evaluated only at cells ``(ii[n], jj[n])``; bool array of their length."""
    a, b = kernel.shape[0] // 2, kernel.shape[1] // 2
    off = np.argwhere(kernel) - (a, b)  # (K, 2)
    rows, cols = ii[:, None] + off[None, :, 0], jj[:, None] + off[None, :, 1]
    valid = (rows >= 0) & (rows < occ.shape[0]) & (cols >= 0) & (cols < occ.shape[1])
    hit = occ[np.clip(rows, 0, occ.shape[0] - 1), np.clip(cols, 0, occ.shape[1] - 1)] & valid
    return hit.any(axis=1)


def _exact_mask(scene: Scene, obj_id: int, obstacles, yaw: float, grid: Grid, clearance_m: float,
                where: np.ndarray | None = None) -> np.ndarray:
    """``exact_free`` at every cell centre (only where ``where`` is True, if given; False
    elsewhere): sure cells from the rasters, the undecided band from shapely."""
    shape = scene.obj(obj_id).shape
    pts = Pose2D(0.0, 0.0, yaw).transform_points(footprint_vertices(shape))
    ws, t = grid.workspace, CONTAINMENT_TOL
    ok_x = (grid.xs + pts[:, 0].min() >= ws.x[0] - t) & (grid.xs + pts[:, 0].max() <= ws.x[1] + t)
    ok_y = (grid.ys + pts[:, 1].min() >= ws.y[0] - t) & (grid.ys + pts[:, 1].max() <= ws.y[1] + t)
    inside = ok_y[:, None] & ok_x[None, :]
    if where is not None:
        inside &= where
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
    centres = np.c_[grid.xs[jj], grid.ys[ii]]
    polys = shapely.polygons(pts[None, :, :] + centres[:, None, :])
    others = np.array([scene.obj(i).footprint for i in obstacles], dtype=object)
    tree = shapely.STRtree(others)
    if clearance_m > 0.0:
        a, b = tree.query(polys, predicate="dwithin", distance=clearance_m)
        bad = shapely.distance(polys[a], others[b]) < clearance_m - CLEARANCE_TOL
    else:
        a, b = tree.query(polys, predicate="intersects")
        bad = shapely.area(shapely.intersection(polys[a], others[b])) > OVERLAP_AREA_TOL
    colliding = np.zeros(len(ii), dtype=bool)
    colliding[a[bad]] = True
    mask[ii[~colliding], jj[~colliding]] = True
    return mask


# ----------------------------------------------------------------------------- exact checks


def _obstacle_polys(scene: Scene, obj_id: int, ignore) -> tuple[tuple[int, ...], np.ndarray]:
    ids = obstacle_ids(scene, obj_id, ignore)
    return ids, np.array([scene.obj(i).footprint for i in ids], dtype=object)


def _hits(poly: Polygon, polys: np.ndarray, clearance_m: float) -> np.ndarray:
    """Bool per obstacle polygon: overlaps ``poly`` (area) or comes closer than the clearance."""
    out = np.zeros(len(polys), dtype=bool)
    if len(polys) == 0:
        return out
    minx, miny, maxx, maxy = poly.bounds
    b = shapely.bounds(polys)
    c = max(clearance_m, 0.0)
    near = (b[:, 0] <= maxx + c) & (b[:, 2] >= minx - c) & (b[:, 1] <= maxy + c) & (b[:, 3] >= miny - c)
    idx = np.flatnonzero(near)
    if len(idx) == 0:
        return out
    cand = polys[idx]
    if c > 0.0:
        out[idx] = shapely.distance(poly, cand) < c - CLEARANCE_TOL
    else:
        touching = shapely.intersects(poly, cand)
        sub = idx[touching]
        if len(sub):
            out[sub] = shapely.area(shapely.intersection(poly, polys[sub])) > OVERLAP_AREA_TOL
    return out


def exact_free(scene: Scene, obj_id: int, pose: Pose2D, *, ignore=(), clearance_m: float = 0.0) -> bool:
    """Exact check: ``obj_id`` at ``pose`` is inside the workspace and clear of every obstacle.

    Clear means an intersection area of at most ``OVERLAP_AREA_TOL`` (m^2) with
    ``clearance_m == 0``, otherwise a distance of at least ``clearance_m`` (m).
    """
    poly = footprint_at(scene.obj(obj_id).shape, pose)
    if not footprint_inside(scene.workspace, poly):
        return False
    _, polys = _obstacle_polys(scene, obj_id, ignore)
    return not bool(_hits(poly, polys, clearance_m).any())


def colliders(scene: Scene, obj_id: int, pose: Pose2D, *, ignore=()) -> tuple[int, ...]:
    """Ids (scene order) of obstacles that ``obj_id``'s footprint at ``pose`` overlaps.

    The overlap test is exact (area above ``OVERLAP_AREA_TOL``); ``obj_id``, the objects on
    it and ``ignore`` never count. Workspace containment is not checked here.
    """
    poly = footprint_at(scene.obj(obj_id).shape, pose)
    ids, polys = _obstacle_polys(scene, obj_id, ignore)
    hits = _hits(poly, polys, 0.0)
    return tuple(i for i, h in zip(ids, hits) if h)


# ----------------------------------------------------------------------------- sampling


def sample_pose(
    scene: Scene,
    obj_id: int,
    grid: Grid,
    rng: np.random.Generator,
    *,
    yaw: float,
    density: np.ndarray | None = None,
    ignore=(),
    clearance_m: float = 0.0,
    max_tries: int = DEFAULT_MAX_TRIES,
    exact_fallback: bool = True,
) -> Pose2D | None:
    """Draw a collision-free pose for ``obj_id`` from ``density x f_free``.

    Each try draws a cell with probability proportional to ``density * free_mask`` and a
    position uniformly inside it; if that position fails the exact check, the cell centre
    (free by construction of the mask) is tried. When the product with the fast,
    conservative mask is zero everywhere and ``exact_fallback`` is set, the exact mask
    (``free_mask(..., exact=True)``) restricted to the density's support is tried once, so
    that narrow gaps the rasters miss are still found (about 1 ms for a concentrated
    density, 10-30 ms for a uniform one). Every returned pose passes :func:`exact_free` with the
    same ``ignore`` and ``clearance_m``.

    Args:
        density: non-negative array of shape ``grid.shape`` (unnormalised), or None (uniform).
        yaw: yaw (rad) of the returned pose.
        max_tries: cells drawn before giving up.
        exact_fallback: retry with the exact mask when the conservative product is empty.

    Returns:
        A :class:`Pose2D`, or None when the product is zero everywhere or every try failed.
        Consumes ``rng`` (same state, same result).
    """
    d = None
    if density is not None:
        d = np.asarray(density, dtype=np.float64)
        if d.shape != grid.shape:
            raise ValueError(f"density has shape {d.shape}, expected the grid shape {grid.shape}")
        d = np.where(np.isfinite(d) & (d > 0.0), d, 0.0)
        if not d.any():
            return None
    for exact in (False, True) if exact_fallback else (False,):
        if exact:  # only where the density lives: cheap for the concentrated priors of k >= 2
            mask = _exact_mask(scene, obj_id, obstacle_ids(scene, obj_id, ignore), yaw, grid, clearance_m,
                               where=None if d is None else d > 0.0)
        else:
            mask = free_mask(scene, obj_id, yaw, grid, ignore=ignore, clearance_m=clearance_m)
        weights = mask.astype(np.float64) if d is None else mask * d
        cdf = np.cumsum(weights.ravel())
        if cdf[-1] > 0.0:
            return _draw(scene, obj_id, grid, rng, yaw, cdf, ignore, clearance_m, max_tries)
    return None


def _draw(scene, obj_id, grid, rng, yaw, cdf, ignore, clearance_m, max_tries) -> Pose2D | None:
    """Up to ``max_tries`` cells from the cumulative weights ``cdf``; the first exactly free pose."""
    cells = np.searchsorted(cdf, rng.random(max_tries) * cdf[-1], side="right")
    jitter = rng.random((max_tries, 2))
    x0, y0 = grid.workspace.x[0], grid.workspace.y[0]
    for flat, (u, v) in zip(np.minimum(cells, len(cdf) - 1), jitter):
        i, j = divmod(int(flat), grid.nx)
        for fx, fy in ((u, v), (0.5, 0.5)):
            pose = Pose2D(float(x0 + (j + fx) * grid.dx), float(y0 + (i + fy) * grid.dy), float(yaw))
            if exact_free(scene, obj_id, pose, ignore=ignore, clearance_m=clearance_m):
                return pose
    return None
