"""Planar patterns as parametric curves ``gamma(t_k, kappa(p0, p1))`` (paper IV-B).

A :class:`CurvePattern` subclass supplies three small pure functions and inherits the
sequentially conditioned prior:

* :meth:`CurvePattern.positions` ``(p0, p1, n) -> (..., n, 2)``: the nominal centres of all
  ``n`` members given the first two (this is ``gamma(t_k, kappa(p0, p1))`` for ``k = 0..n-1``;
  rows 0 and 1 are ``p0`` and ``p1`` themselves);
* :meth:`CurvePattern.tangents` ``(p0, p1, n) -> (..., n)``: the yaw (rad) of each member,
  the curve tangent there;
* :meth:`CurvePattern.spacing_band` ``(n, radius_m) -> (d_min, d_max)``: the band of
  ``|p1 - p0|`` (m) for which members never overlap and the pattern passes its check.

The prior of the next member, given ``k`` members already placed (``ctx.placed``):

* ``k == 0``: uniform over the positions from which a pattern of ``n`` members of this size
  can still fit inside the workspace (the paper's uniform, minus dead ends);
* ``k == 1``: uniform over ``d_min <= |p - p0| <= d_max`` restricted to the positions for
  which every nominal member lies inside the workspace; both tests hold for the whole cell,
  so any continuous point drawn in a positive cell satisfies them;
* ``k >= 2``: a Gaussian of standard deviation ``PRIOR_NOISE_SIGMA_M`` around
  ``positions(p0, p1, n)[k]``, truncated at ``PRIOR_NOISE_TRUNC`` sigmas.

Densities are cached (pure functions of the pattern, the member count, the largest member
radius, the placed positions and the grid) and returned read-only: multiply, do not modify.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from lgmcts.errors import GoalError
from lgmcts.patterns.base import PatternSpec, PriorContext
from lgmcts.scene.grid import Grid, cell_cdf, draw_cells
from lgmcts.scene.model import Workspace
from lgmcts.scene.pose import Pose2D, wrap_angle

PRIOR_NOISE_SIGMA_M = 0.002  # m: Gaussian noise around the curve for members k >= 2
PRIOR_NOISE_TRUNC = 3.0  # sigmas: the noise is truncated at this radius
SPACING_CLEARANCE_M = 0.012  # m: gap between bounding circles of neighbouring members
FIT_MARGIN_M = 0.01  # m: nominal members stay this far (plus their radius) inside the workspace
FIRST_FIT_DIRECTIONS = 72  # directions tried when deciding whether a first position can work
SECOND_SAMPLE_BATCH = 512  # candidates drawn at once when sampling the second member directly
# Entries per density cache; a density on the default 160 x 80 grid is 100 kB, so a full
# cache holds about 25 MB.
DENSITY_CACHE_SIZE = 256


def placed_without(ctx: PriorContext) -> tuple[tuple[int, Pose2D], ...]:
    """``ctx.placed`` without the member being placed (defensive: it should not be there)."""
    return tuple((i, p) for i, p in ctx.placed if i != ctx.obj_id)


def member_radius(ctx: PriorContext) -> float:
    """Largest bounding radius (m) among the goal's members, rounded to 0.1 mm for caching."""
    r = max(ctx.scene.obj(i).radius for i in ctx.goal.objects)
    return math.ceil(r * 1e4) / 1e4


@lru_cache(maxsize=64)
def sampling_grid(workspace) -> Grid:
    """The default :class:`Grid` of ``workspace`` the pattern samplers draw from: one shared
    instance per workspace, so its cell centres are computed once."""
    return Grid(workspace)


def box_union(lo_x, hi_x, lo_y, hi_y, grid: Grid) -> np.ndarray:
    """Bool ``grid.shape``: cells whose centre lies in some box ``[lo_x[f], hi_x[f]] x [lo_y[f], hi_y[f]]``
    (closed; m), i.e. ``any_f (xs >= lo_x[f]) & (xs <= hi_x[f]) & (ys >= lo_y[f]) & (ys <= hi_y[f])``.

    The centres are sorted, so each box is one block of cells (found by ``searchsorted``).

    >>> from lgmcts.scene import Workspace
    >>> g = Grid(Workspace((0.0, 0.04), (0.0, 0.02)), 0.01)  # centres 0.005 ... 0.035 by 0.005 ... 0.015
    >>> box_union([0.0, 0.03], [0.01, 0.04], [0.0, 0.01], [0.01, 0.02], g).astype(int).tolist()
    [[1, 0, 0, 0], [0, 0, 0, 1]]
    """
    j0 = np.searchsorted(grid.xs, lo_x, side="left")
    j1 = np.searchsorted(grid.xs, hi_x, side="right")
    i0 = np.searchsorted(grid.ys, lo_y, side="left")
    i1 = np.searchsorted(grid.ys, hi_y, side="right")
    out = np.zeros(grid.shape, dtype=bool)
    for a, b, c, d in zip(i0.tolist(), i1.tolist(), j0.tolist(), j1.tolist()):
        if a < b and c < d:
            out[a:b, c:d] = True
    return out


def frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def inside_box(pts: np.ndarray, ws: Workspace, margin: float) -> np.ndarray:
    """Boolean ``(...)``: every point along the second-to-last axis of ``pts (..., n, 2)``
    lies inside the workspace shrunk by ``margin`` (m)."""
    x, y = pts[..., 0], pts[..., 1]
    ok = (x >= ws.x[0] + margin) & (x <= ws.x[1] - margin) & (y >= ws.y[0] + margin) & (y <= ws.y[1] - margin)
    return ok.all(axis=-1)


def gaussian_density(grid: Grid, centre_xy: tuple[float, float], sigma: float, trunc: float) -> np.ndarray:
    """Truncated isotropic Gaussian on ``grid`` (evaluated at cell centres), shape ``grid.shape``.

    Only a window around the centre is evaluated. When no cell centre lies within the
    truncation radius (coarse grids), the cell containing the centre gets all the mass; when
    the centre is off the grid, the density is zero everywhere.
    """
    out = np.zeros(grid.shape)
    cx, cy = centre_xy
    ws = grid.workspace
    if not (ws.x[0] <= cx <= ws.x[1] and ws.y[0] <= cy <= ws.y[1]):
        return out
    reach = trunc * sigma
    j0 = max(0, int(math.floor((cx - reach - ws.x[0]) / grid.dx)))
    j1 = min(grid.nx, int(math.ceil((cx + reach - ws.x[0]) / grid.dx)) + 1)
    i0 = max(0, int(math.floor((cy - reach - ws.y[0]) / grid.dy)))
    i1 = min(grid.ny, int(math.ceil((cy + reach - ws.y[0]) / grid.dy)) + 1)
    dx = grid.xs[j0:j1][None, :] - cx
    dy = grid.ys[i0:i1][:, None] - cy
    d2 = dx * dx + dy * dy
    win = np.where(d2 <= reach * reach, np.exp(-0.5 * d2 / (sigma * sigma)), 0.0)
    out[i0:i1, j0:j1] = win
    if not win.any():
        i, j = grid.index_of(cx, cy)
        out[i, j] = 1.0
    return out


_CDF_CACHE: dict[int, tuple] = {}  # id(read-only density) -> (density, total, cumulative sums)


def _cumulative(density: np.ndarray) -> tuple[float, tuple | None]:
    """``(sum, (cells, cdf))``: the sum and the sparse cumulative sums (:func:`~lgmcts.scene.grid.cell_cdf`)
    of the flattened density (None when the sum is not positive).

    Cached by identity for the read-only densities the pattern caches hand out (they never
    change); an entry keeps its density alive, so an id is never reused while cached.
    """
    hit = _CDF_CACHE.get(id(density))
    if hit is not None and hit[0] is density:
        return hit[1], hit[2]
    flat = density.ravel()
    total = float(flat.sum())
    cdf = cell_cdf(flat) if total > 0.0 else None
    if not density.flags.writeable and density.base is None:
        if len(_CDF_CACHE) >= DENSITY_CACHE_SIZE:
            _CDF_CACHE.clear()
        _CDF_CACHE[id(density)] = (density, total, cdf)
    return total, cdf


def sample_from_density(density: np.ndarray, grid: Grid, rng: np.random.Generator) -> tuple[float, float] | None:
    """A continuous point drawn from a grid density: a cell by weight, then uniform inside it."""
    total, cdf = _cumulative(density)
    if cdf is None:
        return None
    idx = int(draw_cells(*cdf, rng.random() * total, density.size))
    i, j = divmod(idx, grid.nx)
    return grid.sample_in_cell(i, j, rng)


def truncated_noise(rng: np.random.Generator, sigma: float, trunc: float) -> np.ndarray:
    """A 2-D Gaussian offset of norm at most ``trunc * sigma`` (rejection), shape (2,)."""
    while True:
        e = rng.normal(0.0, sigma, size=2)
        if e @ e <= (trunc * sigma) ** 2:
            return e


class CurvePattern(PatternSpec):
    """Base class of planar patterns defined by ``gamma`` and ``kappa`` (see module docstring)."""

    def positions(self, p0: np.ndarray, p1: np.ndarray, n: int) -> np.ndarray:
        """Nominal centres of the ``n`` members, shape ``broadcast(p0, p1)[:-1] + (n, 2)`` (m)."""
        raise NotImplementedError

    def tangents(self, p0: np.ndarray, p1: np.ndarray, n: int) -> np.ndarray:
        """Yaw (rad) of each member, shape ``broadcast(p0, p1)[:-1] + (n,)``."""
        raise NotImplementedError

    def spacing_band(self, n: int, radius_m: float) -> tuple[float, float]:
        """``(d_min, d_max)`` (m) for ``|p1 - p0|`` given ``n`` members of bounding radius ``radius_m``."""
        raise NotImplementedError

    # -- the sequential prior -------------------------------------------------------------

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        placed = placed_without(ctx)
        n, r = ctx.n_total, member_radius(ctx)
        if len(placed) == 0:
            return _first_density(self, n, r, grid)
        p0 = placed[0][1]
        if len(placed) == 1:
            return _second_density(self, n, r, (p0.x, p0.y), grid)
        p1 = placed[1][1]
        return _curve_density(self, n, len(placed), (p0.x, p0.y), (p1.x, p1.y), grid)

    def nominal(self, ctx: PriorContext) -> np.ndarray | None:
        """Nominal centre (m, shape (2,)) of the next member when ``k >= 2``, else None."""
        placed = placed_without(ctx)
        k = len(placed)
        if k < 2 or k >= ctx.n_total:
            return None
        return self.positions(placed[0][1].xy, placed[1][1].xy, ctx.n_total)[k]

    def slot_poses(self, goal, placed, scene, obj_id) -> np.ndarray | None:
        """``positions(p0, p1, n)[k:]`` at ``tangents(p0, p1, n)[k:]`` once two members are placed, else None."""
        k = len(placed)
        if k < 2:
            return None
        p0, p1, n = placed[0][1].xy, placed[1][1].xy, len(goal.objects)
        return np.column_stack([self.positions(p0, p1, n)[k:], self.tangents(p0, p1, n)[k:]])

    def yaw_hint(self, ctx: PriorContext) -> float | None:
        placed = placed_without(ctx)
        k = len(placed)
        if k < 2 or k >= ctx.n_total:
            return None
        return float(wrap_angle(float(self.tangents(placed[0][1].xy, placed[1][1].xy, ctx.n_total)[k])))

    def yaw(self, ctx: PriorContext, x: float, y: float, rng: np.random.Generator) -> float:
        placed = placed_without(ctx)
        k = len(placed)
        if k == 0 or k >= ctx.n_total:
            return float(rng.uniform(-np.pi, np.pi))
        p0 = placed[0][1].xy
        p1 = np.array([x, y]) if k == 1 else placed[1][1].xy
        if k == 1 and np.allclose(p1, p0):
            return float(rng.uniform(-np.pi, np.pi))
        return float(wrap_angle(float(self.tangents(p0, p1, ctx.n_total)[k])))

    def sample(self, ctx: PriorContext, rng: np.random.Generator) -> Pose2D:
        placed = placed_without(ctx)
        k = len(placed)
        n, r = ctx.n_total, member_radius(ctx)
        grid = sampling_grid(ctx.scene.workspace)
        if k == 0:
            xy = sample_from_density(self.density(ctx, grid), grid, rng)
            if xy is None:  # the pattern cannot fit anywhere: any position is as bad
                xy = _uniform_xy(ctx.scene.workspace, r, rng)
        elif k == 1:
            xy = self._sample_second(placed[0][1].xy, n, r, ctx.scene.workspace, rng)
        else:
            nominal = self.positions(placed[0][1].xy, placed[1][1].xy, n)[min(k, n - 1)]
            xy = tuple(nominal + truncated_noise(rng, PRIOR_NOISE_SIGMA_M, PRIOR_NOISE_TRUNC))
        return Pose2D(float(xy[0]), float(xy[1]), self.yaw(ctx, xy[0], xy[1], rng))

    def _sample_second(self, p0, n, r, ws, rng) -> tuple[float, float]:
        d_min, d_max = self.spacing_band(n, r)
        d = np.sqrt(rng.uniform(d_min**2, d_max**2, SECOND_SAMPLE_BATCH))
        phi = rng.uniform(-np.pi, np.pi, SECOND_SAMPLE_BATCH)
        cand = p0 + np.c_[d * np.cos(phi), d * np.sin(phi)]
        ok = inside_box(self.positions(p0, cand, n), ws, r + FIT_MARGIN_M)
        if ok.any():
            pick = int(np.argmax(ok))
            return float(cand[pick, 0]), float(cand[pick, 1])
        grid = sampling_grid(ws)  # a small feasible region: the grid finds it
        xy = sample_from_density(_second_density(self, n, r, (float(p0[0]), float(p0[1])), grid), grid, rng)
        return xy if xy is not None else (float(cand[0, 0]), float(cand[0, 1]))  # no fit: the band alone


def _uniform_xy(ws: Workspace, r: float, rng: np.random.Generator) -> tuple[float, float]:
    lo_x, hi_x = ws.x[0] + r, max(ws.x[0] + r, ws.x[1] - r)
    lo_y, hi_y = ws.y[0] + r, max(ws.y[0] + r, ws.y[1] - r)
    return float(rng.uniform(lo_x, hi_x)), float(rng.uniform(lo_y, hi_y))


@lru_cache(maxsize=256)
def _affine_maps(pattern: CurvePattern, n: int) -> np.ndarray | None:
    """``M`` of shape (n, 2, 2) with ``positions(p0, p1)[k] = p0 + M[k] (p1 - p0)``, or None.

    Every built-in pattern is translation-equivariant and linear in ``p1 - p0`` (a similarity
    of a fixed template); user patterns that are not fall back to slower generic tests.
    """
    cols = pattern.positions(np.zeros((2, 2)), np.eye(2), n)  # (2, n, 2): M_k e_x and M_k e_y
    mats = np.transpose(cols, (1, 2, 0))
    probe_rng = np.random.default_rng(12345)  # a fixed probe: the answer is a pure function of the pattern
    t, u = probe_rng.uniform(-1.0, 1.0, size=(2, 3, 2))
    expect = t[:, None, :] + np.einsum("kij,mj->mki", mats, u)
    got = pattern.positions(t, t + u, n)
    if got.shape != expect.shape or not np.allclose(got, expect, atol=1e-9):
        return None
    return mats


def _amplification(pattern: CurvePattern, n: int) -> float:
    """Largest ``|p_k - p_k'|`` per metre that ``p1`` moves with ``p0`` fixed (``max_k ||M_k||``;
    estimated by probing when the pattern is not affine)."""
    mats = _affine_maps(pattern, n)
    if mats is None:
        cols = pattern.positions(np.zeros((2, 2)), np.eye(2), n)
        mats = np.transpose(cols, (1, 2, 0))
    return float(np.max(np.linalg.norm(mats, ord=2, axis=(1, 2))))


@lru_cache(maxsize=64)
def _first_density(pattern: CurvePattern, n: int, r: float, grid: Grid) -> np.ndarray:
    """1 where some direction keeps every member inside the workspace, robustly enough that
    the second member's density (cells wholly inside the band and the fit) is not empty.

    Tested at the spacing ``d_min + 2 h`` (``h`` the half cell diagonal: the nearest band whose
    cells pass the second-member test), which is the loosest test for convex curves that grow
    with the spacing (lines, circles and rectangles through p0 nest as they shrink), in
    ``FIRST_FIT_DIRECTIONS`` directions. The margin covers ``p0`` anywhere in its cell (``h``)
    and ``p1`` anywhere in its cell (``h`` times the pattern's amplification).
    """
    d_min, _ = pattern.spacing_band(n, r)
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    d = d_min + 2.0 * half
    margin = r + FIT_MARGIN_M + half * (1.0 + _amplification(pattern, n))
    phis = np.linspace(-np.pi, np.pi, FIRST_FIT_DIRECTIONS, endpoint=False)
    u = d * np.c_[np.cos(phis), np.sin(phis)]  # (F, 2)
    ws = grid.workspace
    mats = _affine_maps(pattern, n)
    if mats is not None:  # every member is p0 + offset(phi): p0 must lie in a box per direction
        offs = np.einsum("kij,fj->fki", mats, u)  # (F, n, 2)
        lo = np.array([ws.x[0], ws.y[0]]) + margin - offs.min(axis=1)  # (F, 2)
        hi = np.array([ws.x[1], ws.y[1]]) - margin - offs.max(axis=1)
        return frozen(box_union(lo[:, 0], hi[:, 0], lo[:, 1], hi[:, 1], grid).astype(float))
    X, Y = grid.mesh
    p0 = np.stack([X, Y], axis=-1)
    ok = np.zeros(grid.shape, dtype=bool)
    for uf in u:
        todo = ~ok
        if not todo.any():
            break
        q0 = p0[todo]
        ok[todo] = inside_box(pattern.positions(q0, q0 + uf, n), ws, margin)
    return frozen(ok.astype(float))


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _second_density(pattern: CurvePattern, n: int, r: float, p0: tuple[float, float], grid: Grid) -> np.ndarray:
    """1 on cells entirely inside the spacing band around ``p0`` (bands narrower than a cell:
    the cells nearest its middle) for which every point of the
    cell keeps all members inside the workspace (exact for affine patterns: the extreme of a
    linear map over a cell is its centre value plus the absolute coefficients times the
    half-widths; other patterns test the cell's four corners)."""
    d_min, d_max = pattern.spacing_band(n, r)
    ws = grid.workspace
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    out = np.zeros(grid.shape)
    i0, j0 = grid.index_of(p0[0] - d_max, p0[1] - d_max)
    i1, j1 = grid.index_of(p0[0] + d_max, p0[1] + d_max)
    ux = grid.xs[j0:j1 + 1][None, :] - p0[0]
    uy = grid.ys[i0:i1 + 1][:, None] - p0[1]
    dist = np.hypot(ux, uy)
    if d_max - d_min >= 2.0 * half:
        ok = (dist - half >= d_min) & (dist + half <= d_max)
    else:  # a band narrower than a cell: the ring of cells whose centres are nearest its middle
        ok = np.abs(dist - 0.5 * (d_min + d_max)) <= half
    m = r + FIT_MARGIN_M
    mats = _affine_maps(pattern, n)
    if mats is not None:
        hx, hy = 0.5 * grid.dx, 0.5 * grid.dy
        for (a, b), (c, d) in mats[2:] if n > 2 else ():
            px = p0[0] + a * ux + b * uy
            ex = abs(a) * hx + abs(b) * hy
            py = p0[1] + c * ux + d * uy
            ey = abs(c) * hx + abs(d) * hy
            ok &= (px >= ws.x[0] + m + ex) & (px <= ws.x[1] - m - ex) & (py >= ws.y[0] + m + ey) & (py <= ws.y[1] - m - ey)
        # members 0 (p0, placed) and 1 (the cell itself) need only their own footprint inside
        px, py = p0[0] + ux, p0[1] + uy
        ok &= (px >= ws.x[0] + m + hx) & (px <= ws.x[1] - m - hx) & (py >= ws.y[0] + m + hy) & (py <= ws.y[1] - m - hy)
        out[i0:i1 + 1, j0:j1 + 1] = ok
        return frozen(out)
    ii, jj = np.nonzero(ok)
    if len(ii) == 0:
        return frozen(out)
    centres = np.c_[grid.xs[j0 + jj], grid.ys[i0 + ii]]
    keep = np.ones(len(ii), dtype=bool)
    p0a = np.asarray(p0)
    for sx in (-0.5, 0.5):
        for sy in (-0.5, 0.5):
            corner = centres + np.array([sx * grid.dx, sy * grid.dy])
            keep &= inside_box(pattern.positions(p0a, corner, n), ws, m)
    out[i0 + ii[keep], j0 + jj[keep]] = 1.0
    return frozen(out)


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _curve_density(pattern: CurvePattern, n: int, k: int, p0: tuple[float, float], p1: tuple[float, float],
                   grid: Grid) -> np.ndarray:
    if k >= n:
        return frozen(np.zeros(grid.shape))
    nominal = pattern.positions(np.asarray(p0), np.asarray(p1), n)[k]
    return frozen(gaussian_density(grid, (float(nominal[0]), float(nominal[1])), PRIOR_NOISE_SIGMA_M,
                                   PRIOR_NOISE_TRUNC))


def member_centres(goal, scene) -> np.ndarray:
    """Centres (m) of the goal's objects in the scene, shape (n, 2), in goal order."""
    missing = [i for i in goal.objects if not scene.has(i)]
    if missing:
        raise GoalError(f"goal '{goal.describe()}' names objects {missing} that are not in the scene.",
                        remedy=f"Use ids of the scene: {list(scene.ids)}.")
    return np.array([[scene.pose(i).x, scene.pose(i).y] for i in goal.objects], dtype=float).reshape(-1, 2)
