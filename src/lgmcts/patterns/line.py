"""The ``line`` pattern: object centres on a straight line of any orientation, evenly gapped.

Curve: ``kappa(p0, p1) = (p0, u = (p1 - p0) / |p1 - p0|, g)`` and
``gamma(t_k) = p0 + s_k u`` for the ``k``-th member placed, with ``s_0 = 0``, ``s_1 = |p1 - p0|``
and ``s_k = s_{k-1} + e_{k-1} + e_k + g'`` for ``k >= 2``: members are *evenly gapped*, not
evenly spaced, so a plate among cups or a row of forks gets the room its own size needs.

* ``e_j`` is member ``j``'s half-extent along ``u`` (:func:`~lgmcts.patterns.extents.half_extent`
  of its footprint at its yaw), not its bounding radius;
* ``g = |p1 - p0| - e_0 - e_1`` is the gap between the first two footprints along the line,
  and ``g' = g`` the gap repeated between later neighbours when ``g`` lies in the usual band
  (``g <= LINE_REPEAT_GAP_MAX_M``); when the first two are farther apart (the band's tail: they
  straddle something, e.g. a fork and a knife on both sides of a plate) the rest follow at
  ``g' = LINE_TAIL_REPEAT_GAP_M``.
* Yaw: the first member's is random; every later member's is the direction of ``u`` plus a
  per-shape constant (:func:`~lgmcts.patterns.extents.side_by_side_offset`): ``pi / 2`` for
  elongated footprints (a fork, a knife: side by side, narrow side along the row), else 0.

The prior, given ``k`` members placed:

* ``k == 0``: 1 where, in some of ``FIRST_FIT_DIRECTIONS`` directions, the whole row fits at the
  smallest gap whatever the order of the rest: the first member (bounding radius ``r_0``) at
  the cell, and every other member ``j`` (side-by-side half-extent ``e_j``, bounding radius
  ``r_j``) anywhere from next to the first (``s = g + e_j``) to last
  (``s = r_0 + (n - 1) g + 2 sum e - e_j``), its bounding disc inside the workspace;
* ``k == 1``: 1 where ``SPACING_CLEARANCE_M <= g <= SPACING_CLEARANCE_M + LINE_SPACING_SPAN_M``
  (the usual band), ``LINE_TAIL_WEIGHT`` where the gap is wider, up to ``LINE_MAX_GAP_M`` (so
  a row can straddle another object), both only where the rest of the row still fits (the
  same segment test, with ``g'``); the band holds for the whole cell;
* ``k >= 2``: a Gaussian of ``PRIOR_NOISE_SIGMA_M`` around ``gamma(t_k)``, truncated.

:meth:`LinePattern.positions` (``p0 + k (p1 - p0)``, evenly spaced), :meth:`LinePattern.tangents`
and :meth:`LinePattern.spacing_band` (``2 r + SPACING_CLEARANCE_M`` for members of one bounding
radius ``r``) remain the generic :class:`~lgmcts.patterns.curve.CurvePattern` interface; the
prior above does not use them. For equal round members both give the same row.

Success: every centre within ``LINE_TOL_M`` of the total-least-squares line.

>>> from lgmcts.goals import Goal
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.5, -0.2 + 0.1 * i)) for i in range(3)))
>>> LinePattern().check(Goal("line", (0, 1, 2)), s).ok
True
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult, PriorContext
from lgmcts.patterns.curve import (DENSITY_CACHE_SIZE, FIRST_FIT_DIRECTIONS, FIT_MARGIN_M, PRIOR_NOISE_SIGMA_M,
                                   PRIOR_NOISE_TRUNC, SPACING_CLEARANCE_M, CurvePattern, box_union, frozen,
                                   gaussian_density, member_centres, placed_without, sample_from_density,
                                   sampling_grid, truncated_noise)
from lgmcts.patterns.extents import along_extent, half_extent, half_extents_at, side_by_side_offset
from lgmcts.patterns.fitting import fit_line
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene, Workspace
from lgmcts.scene.pose import Pose2D, wrap_angle

LINE_TOL_M = 0.02  # m: largest distance of a centre from the fitted line
LINE_SPACING_SPAN_M = 0.06  # m: width of the prior's usual gap band above SPACING_CLEARANCE_M
LINE_MAX_GAP_M = 0.40  # m: widest gap between the first two footprints (the band's tail)
LINE_TAIL_WEIGHT = 0.01  # prior density of the tail, relative to the usual band
LINE_REPEAT_GAP_MAX_M = SPACING_CLEARANCE_M + LINE_SPACING_SPAN_M  # m: the usual band's widest gap
LINE_TAIL_REPEAT_GAP_M = 0.02  # m: gap g' between later members when the first two straddle (tail gap)

_EXTENT_TABLE_SIZE = 720  # directions at which the first member's extent is tabulated for the band

LINE_PHRASES = (
    "line", "a line", "in a line", "put them in a line", "arrange the objects in a line",
    "line them up", "line up the objects", "a straight line", "in a straight line", "a row", "in a row",
    "put them in a row", "arrange in a row", "side by side in a row", "a column", "in a column",
    "a queue", "in a queue", "one after another", "align them", "align the objects in a line",
    "place them along a line", "form a line", "make a line", "a single file", "in single file",
)


def _r4(v: float) -> float:
    return math.ceil(v * 1e4) / 1e4


def _row_stats(scene: Scene, ids) -> tuple[float, tuple[tuple[float, float], ...]]:
    """``(sum e, ((e_j, r_j), ...))`` (m) of members ``ids``: half-extents along the row in their
    side-by-side yaw and bounding radii (distinct pairs, sorted: a cache key)."""
    pairs = [(along_extent(scene.obj(i).shape), scene.obj(i).radius) for i in ids]
    return _r4(sum(e for e, _ in pairs)), tuple(sorted({(math.floor(e * 1e4) / 1e4, _r4(r)) for e, r in pairs}))


class LinePattern(CurvePattern):
    """Members evenly gapped along a straight line through the first two (module docstring)."""

    name = "line"
    key_phrases = LINE_PHRASES
    min_objects = 2

    # -- equal-size members: the generic curve interface ----------------------------------

    def positions(self, p0, p1, n):
        p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
        u = p1 - p0
        ks = np.arange(n, dtype=float)[:, None]
        return p0[..., None, :] + ks * u[..., None, :]

    def tangents(self, p0, p1, n):
        u = np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float)
        ang = np.arctan2(u[..., 1], u[..., 0])
        return np.repeat(ang[..., None], n, axis=-1)

    def spacing_band(self, n, radius_m):
        d_min = 2.0 * radius_m + SPACING_CLEARANCE_M
        return d_min, d_min + LINE_SPACING_SPAN_M

    # -- the evenly gapped prior ------------------------------------------------------------

    def _direction(self, placed) -> tuple[np.ndarray, float, float]:
        """``(p0, angle of u, |p1 - p0|)`` of the first two placed members."""
        p0, p1 = placed[0][1], placed[1][1]
        dx, dy = p1.x - p0.x, p1.y - p0.y
        return np.array([p0.x, p0.y]), math.atan2(dy, dx), math.hypot(dx, dy)

    def nominal(self, ctx: PriorContext) -> np.ndarray | None:
        """``gamma(t_k)`` (m, shape (2,)) for the next member when ``k >= 2``, else None."""
        placed = placed_without(ctx)
        k = len(placed)
        if k < 2 or k >= ctx.n_total:
            return None
        return self._row(placed, ctx.scene, (ctx.obj_id,))[0]

    def slot_poses(self, goal, placed, scene, obj_id) -> np.ndarray | None:
        """The nominal centres of the members not yet placed, taken in goal order (their order shifts
        each centre by the differences of their extents), at ``obj_id``'s yaw in the row; None
        until two are placed."""
        if len(placed) < 2:
            return None
        done = {i for i, _ in placed}
        centres = self._row(placed, scene, tuple(i for i in goal.objects if i not in done))
        yaw = wrap_angle(self._direction(placed)[1] + side_by_side_offset(scene.obj(obj_id).shape))
        return np.column_stack([centres, np.full(len(centres), yaw)])

    def _row(self, placed, scene: Scene, rest: tuple[int, ...]) -> np.ndarray:
        """Centres (m, shape ``(len(rest), 2)``) of ``rest`` placed in that order after ``placed`` (k >= 2)."""
        p0, ang, dist = self._direction(placed)
        ext = [_placed_extent(scene.obj(i).shape, p.yaw, ang) for i, p in placed]
        gap = repeat_gap(dist - ext[0] - ext[1])
        ext.extend(along_extent(scene.obj(i).shape) for i in rest)
        u = np.array([math.cos(ang), math.sin(ang)])
        s, out = dist, []
        for j in range(2, len(ext)):
            s += ext[j - 1] + ext[j] + gap
            if j >= len(placed):
                out.append(p0 + s * u)
        return np.array(out, dtype=float).reshape(-1, 2)

    def _offset(self, ctx: PriorContext) -> float:
        return side_by_side_offset(ctx.scene.obj(ctx.obj_id).shape)

    def yaw_hint(self, ctx: PriorContext) -> float | None:
        placed = placed_without(ctx)
        k = len(placed)
        if k < 2 or k >= ctx.n_total:
            return None
        return float(wrap_angle(self._direction(placed)[1] + self._offset(ctx)))

    def yaw(self, ctx: PriorContext, x: float, y: float, rng: np.random.Generator) -> float:
        placed = placed_without(ctx)
        k = len(placed)
        if k == 0 or k >= ctx.n_total:
            return float(rng.uniform(-np.pi, np.pi))
        if k == 1:
            p0 = placed[0][1]
            if math.hypot(x - p0.x, y - p0.y) == 0.0:
                return float(rng.uniform(-np.pi, np.pi))
            return float(wrap_angle(math.atan2(y - p0.y, x - p0.x) + self._offset(ctx)))
        return self.yaw_hint(ctx)

    def _first_key(self, ctx: PriorContext) -> tuple:
        others = [i for i in ctx.goal.objects if i != ctx.obj_id]
        return (ctx.n_total, _r4(ctx.scene.obj(ctx.obj_id).radius)) + _row_stats(ctx.scene, others)

    def _second_key(self, ctx: PriorContext, placed) -> tuple:
        i0, p0 = placed[0]
        rest = [i for i in ctx.goal.objects if i not in (i0, ctx.obj_id)]
        shp = ctx.scene.obj(ctx.obj_id).shape
        return ((p0.x, p0.y, p0.yaw), ctx.scene.obj(i0).shape, _r4(ctx.scene.obj(i0).radius),
                along_extent(shp), _r4(ctx.scene.obj(ctx.obj_id).radius), len(rest)) + _row_stats(ctx.scene, rest)

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        placed = placed_without(ctx)
        k = len(placed)
        if k == 0:
            return _first_density(self._first_key(ctx), grid)
        if k == 1:
            return _second_density(self._second_key(ctx, placed), grid)
        if k >= ctx.n_total:
            return frozen(np.zeros(grid.shape))
        c = self.nominal(ctx)
        return _gaussian(float(c[0]), float(c[1]), grid)

    def sample(self, ctx: PriorContext, rng: np.random.Generator) -> Pose2D:
        placed = placed_without(ctx)
        k = len(placed)
        ws = ctx.scene.workspace
        if k >= 2 and k < ctx.n_total:
            xy = tuple(self.nominal(ctx) + truncated_noise(rng, PRIOR_NOISE_SIGMA_M, PRIOR_NOISE_TRUNC))
        else:
            grid = sampling_grid(ws)
            xy = sample_from_density(self.density(ctx, grid), grid, rng) if k < 2 else None
            if xy is None:  # the row cannot fit: any position is as bad
                r = ctx.scene.obj(ctx.obj_id).radius
                xy = (float(rng.uniform(ws.x[0] + r, max(ws.x[0] + r, ws.x[1] - r))),
                      float(rng.uniform(ws.y[0] + r, max(ws.y[0] + r, ws.y[1] - r))))
        return Pose2D(float(xy[0]), float(xy[1]), self.yaw(ctx, xy[0], xy[1], rng))

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_line(goal, scene)


# a placed member's extent along its row: the same (shape, yaw, direction) recurs for every state
# that extends the same placed members (the prior's nominal centre and the planner's open places)
_placed_extent = lru_cache(maxsize=4096)(half_extent)


def repeat_gap(gap):
    """``g'`` (m) for a gap ``g`` (m) between the first two footprints (scalar or array)."""
    g = np.maximum(gap, 0.0)
    out = np.where(g <= LINE_REPEAT_GAP_MAX_M, g, LINE_TAIL_REPEAT_GAP_M)
    return float(out) if np.ndim(out) == 0 else out


def _inside(x, y, ws: Workspace, m):
    return (x >= ws.x[0] + m) & (x <= ws.x[1] - m) & (y >= ws.y[0] + m) & (y <= ws.y[1] - m)


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _gaussian(cx: float, cy: float, grid: Grid) -> np.ndarray:
    return frozen(gaussian_density(grid, (cx, cy), PRIOR_NOISE_SIGMA_M, PRIOR_NOISE_TRUNC))


@lru_cache(maxsize=64)
def _first_density(key: tuple, grid: Grid) -> np.ndarray:
    """1 where some direction fits the whole row at the smallest gap (module docstring, ``k == 0``).

    The gap tested is ``SPACING_CLEARANCE_M + 2 h`` (``h`` the half cell diagonal: the nearest
    gap whose cells pass the second member's test); margins add ``h`` per cell the positions
    depend on."""
    n, r0, sum_e, pairs = key
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    g = SPACING_CLEARANCE_M + 2.0 * half
    full = r0 + (n - 1) * g + 2.0 * sum_e  # the row's far end along the line (the first member's extent <= r0)
    # member j's centre: next to the first (the first's extent may be 0 at its random yaw) up to last
    segs = [(g + e, full - e, r + FIT_MARGIN_M + half * (2.0 + full / max(g + e, 1e-6))) for e, r in pairs]
    ws = grid.workspace
    phis = np.linspace(-np.pi, np.pi, FIRST_FIT_DIRECTIONS, endpoint=False)
    c, s = np.cos(phis), np.sin(phis)
    # every test "p0 + t (c, s) inside the workspace shrunk by m" bounds p0 to a box per direction
    ts = np.array([0.0] + [t for lo, hi, _ in segs for t in (lo, hi)])
    ms = np.array([r0 + FIT_MARGIN_M + half] + [m for _, _, m in segs for _ in (0, 1)])
    ox, oy = ts[None, :] * c[:, None], ts[None, :] * s[:, None]  # (F, T)
    lo_x = (ws.x[0] + ms[None, :] - ox).max(axis=1)
    hi_x = (ws.x[1] - ms[None, :] - ox).min(axis=1)
    lo_y = (ws.y[0] + ms[None, :] - oy).max(axis=1)
    hi_y = (ws.y[1] - ms[None, :] - oy).min(axis=1)
    return frozen(box_union(lo_x, hi_x, lo_y, hi_y, grid).astype(float))


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _second_density(key: tuple, grid: Grid) -> np.ndarray:
    """The second member's band and fit (module docstring, ``k == 1``), shape ``grid.shape``."""
    (x0, y0, yaw0), shape0, r0, e1, r1, n_rest, sum_e, pairs = key
    ws = grid.workspace
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    reach = r0 + e1 + LINE_MAX_GAP_M + half
    out = np.zeros(grid.shape)
    i0, j0 = grid.index_of(x0 - reach, y0 - reach)
    i1, j1 = grid.index_of(x0 + reach, y0 + reach)
    # the second member's own workspace test is a box: crop the window to the columns and rows passing it
    m1 = r1 + FIT_MARGIN_M + half
    wx, wy = x0 + (grid.xs[j0:j1 + 1] - x0), y0 + (grid.ys[i0:i1 + 1] - y0)  # as the test below rounds them
    cols = np.flatnonzero((wx >= ws.x[0] + m1) & (wx <= ws.x[1] - m1))
    rows = np.flatnonzero((wy >= ws.y[0] + m1) & (wy <= ws.y[1] - m1))
    if len(cols) == 0 or len(rows) == 0:
        return frozen(out)
    i0, i1, j0, j1 = i0 + rows[0], i0 + rows[-1], j0 + cols[0], j0 + cols[-1]
    ux = grid.xs[j0:j1 + 1][None, :] - x0
    uy = grid.ys[i0:i1 + 1][:, None] - y0
    ux, uy = np.broadcast_arrays(ux, uy)
    dist = np.hypot(ux, uy)
    ang = np.arctan2(uy, ux)
    step = 2.0 * math.pi / _EXTENT_TABLE_SIZE  # e0 from a table of directions; it changes <= r0 per rad
    table = half_extents_at(shape0, yaw0, -math.pi + step * np.arange(_EXTENT_TABLE_SIZE + 1))
    e0 = np.take(table, np.rint((ang + math.pi) / step).astype(int))
    safe = np.maximum(dist, 1e-9)
    slack = half * (1.0 + r0 / safe) + 0.5 * step * r0  # the gap's change over the cell (position and direction)
    gap = dist - e0 - e1
    # (the member's own workspace test, _inside(x0 + ux, y0 + uy, ws, m1), holds on the whole
    # cropped window: x0 + (xs - x0) is monotone in the column, so the passing columns are contiguous)
    ok = (gap - slack >= SPACING_CLEARANCE_M) & (gap + slack <= LINE_MAX_GAP_M)
    if n_rest:  # the row tests, only at the cells still in (elementwise, so the same values)
        cells = np.flatnonzero(ok)
        dist_c, gap_c, safe_c, slack_c, ang_c = (np.take(a, cells) for a in (dist, gap, safe, slack, ang))
        rep = repeat_gap(gap_c)
        full = dist_c + e1 + n_rest * rep + 2.0 * sum_e
        c, s = np.cos(ang_c), np.sin(ang_c)
        fits = np.ones(len(cells), dtype=bool)
        for e, r in pairs:  # member j's centre: right after member 1 up to last
            lo, hi = dist_c + e1 + rep + e, full - e
            m = r + FIT_MARGIN_M + half * (1.0 + hi / safe_c) + slack_c
            fits &= _inside(x0 + lo * c, y0 + lo * s, ws, m) & _inside(x0 + hi * c, y0 + hi * s, ws, m)
        np.put(ok, cells[~fits], False)
    weight = np.where(gap <= LINE_REPEAT_GAP_MAX_M, 1.0, LINE_TAIL_WEIGHT)
    out[i0:i1 + 1, j0:j1 + 1] = np.where(ok, weight, 0.0)
    return frozen(out)


def check_line(goal: Goal, scene: Scene, tol_m: float = LINE_TOL_M) -> CheckResult:
    """Every centre within ``tol_m`` (m) of the total-least-squares line through the centres."""
    pts = member_centres(goal, scene)
    if len(pts) < 2:
        return CheckResult(False, f"a line needs at least 2 objects, the goal has {len(pts)}", {})
    fit = fit_line(pts)
    worst = int(np.argmax(fit.residuals))
    err = float(fit.residuals[worst])
    metrics = {"max_residual_m": err, "direction_rad": float(np.arctan2(fit.direction[1], fit.direction[0]))}
    if err > tol_m:
        return CheckResult(False, f"object {goal.objects[worst]} is {err:.4f} m from the fitted line "
                                  f"(tolerance {tol_m:.3f} m)", metrics)
    return CheckResult(True, "", metrics)
