"""Rasters of footprints on the workspace grid, and the kernels f_free correlates them with.

All rasters are conservative (a cell is marked when its closed square meets the footprint,
up to ``_RASTER_EPS`` of rounding) unless they are *inner* rasters, which mark only what a
footprint surely covers. Footprints are split into convex pieces and each piece's edges are
clipped to every row strip at once (numpy), which gives the exact run of cells per row.

* :func:`footprint_kernel`: the cell offsets whose square meets the moved object's footprint
  at any yaw of a bin (``YAW_BINS`` bins; the footprint at the bin centre buffered by the
  largest displacement a rotation within the bin can cause). Cached per (shape, bin, cell).
* :func:`inner_footprint_kernel`: offsets whose cell centre the footprint surely covers.
* ``_obstacle_cells`` / ``_inner_obstacle_cells``: the outer and inner raster of one
  obstacle at its pose, grown by a clearance (pure, cached on the pose).
* ``_correlate`` (numpy FFTs) and ``_correlate_at`` (a gather at a few cells):
  ``out[i, j] = any_{(di, dj) in K} occ[i + di, j + dj]``.

Units: metres, radians; grid cells ``(i, j)`` are (row, column), ``(ny, nx)``.

>>> from lgmcts.scene import Box
>>> k = footprint_kernel(Box((0.05, 0.05, 0.05)), yaw_bin(0.0), 0.005, 0.005)
>>> k.shape, bool(k[k.shape[0] // 2, k.shape[1] // 2])
((11, 11), True)
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from lgmcts.scene.geometry import footprint_at
from lgmcts.scene.grid import Grid
from lgmcts.scene.pose import Pose2D, wrap_angle
from lgmcts.scene.shapes import Cylinder, Shape, bounding_radius

YAW_BINS = 360  # kernel cache resolution: 1 degree bins
_BUFFER_SEGS = 8  # quarter-circle segments of shapely buffers
_BUFFER_INFLATE = 1.0 / math.cos(math.pi / (4 * _BUFFER_SEGS))  # chords of the buffer stay outside the arc
_RASTER_EPS = 1e-9  # cells: rounding slack that keeps rasters conservative


def _conservative_buffer(poly: Polygon, distance_m: float) -> Polygon:
    """``poly`` grown by at least ``distance_m`` everywhere (the polygonal arcs circumscribe)."""
    if distance_m <= 0.0:
        return poly
    return poly.buffer(distance_m * _BUFFER_INFLATE, quad_segs=_BUFFER_SEGS)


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


def _correlate(occ: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """``out[i, j] = any_{(di, dj) in K} occ[i + di, j + dj]`` (K centred), by FFT; shape ``occ.shape``."""
    a, b = kernel.shape[0] // 2, kernel.shape[1] // 2
    # Full linear convolution with the flipped kernel, by real FFTs of a common padded size.
    # (numpy.fft rather than scipy.signal: the latter costs 0.4-1.3 s to import.)
    shape = (occ.shape[0] + kernel.shape[0] - 1, occ.shape[1] + kernel.shape[1] - 1)
    spec = np.fft.rfft2(occ.astype(np.float64), shape) * _kernel_spectrum(kernel.shape, kernel.tobytes(), shape)
    corr = np.fft.irfft2(spec, shape)
    return corr[a:a + occ.shape[0], b:b + occ.shape[1]] > 0.5


@lru_cache(maxsize=1024)
def _kernel_spectrum(kshape: tuple[int, int], kbytes: bytes, shape: tuple[int, int]) -> np.ndarray:
    """``rfft2`` of the flipped bool kernel (given by its shape and bytes) padded to ``shape``; cached."""
    kernel = np.frombuffer(kbytes, dtype=bool).reshape(kshape)
    spec = np.fft.rfft2(kernel[::-1, ::-1].astype(np.float64), shape)
    spec.setflags(write=False)
    return spec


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
