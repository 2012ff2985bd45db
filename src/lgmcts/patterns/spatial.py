"""The ``spatial`` pattern: objects left of / right of / in front of / behind an anchor.

World frame: +y is left, -x is front (towards the robot), +x is behind. A goal names one or
two non-contradictory labels; two labels mean the diagonal between them.

Prior: for each moved object, uniform over the cells lying wholly within ``SPATIAL_PRIOR_HALF_ANGLE_RAD``
of the direction seen from the anchor's centre (a margin inside the check's 45 deg) where the
gap between the two *footprints* lies between ``SPATIAL_CLEARANCE_M`` and
``SPATIAL_PRIOR_MAX_GAP_M`` (a margin under the check's ``SPATIAL_MAX_GAP_M``), inside the
workspace; both bounds hold for the whole cell. The gap is bounded from measured extents, not
centre distances, so a long object can lie right next to an anchor:

* below: the larger of ``dist(anchor footprint, centre) - r_obj`` and the distance from the
  anchor's bounding disc to the object's footprint box at its yaw;
* above: ``dist(anchor footprint, centre) + dist(centre, own footprint)``.

Yaw: elongated objects (:func:`~lgmcts.patterns.extents.is_elongated`) lie with their narrow
side towards the anchor (yaw = direction + ``side_by_side_offset``, known before the
position); other objects get a random yaw and are bounded by their bounding radius.
The prior reads the anchor's current pose, so the planner must place an anchor that other
goals move first (the pattern is ``ordered``).

Success: for every moved object, the vector anchor centre -> object centre is within
``SPATIAL_MAX_ANGLE_RAD`` of the direction and the footprints are at most
``SPATIAL_MAX_GAP_M`` apart.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import shapely
from shapely.geometry import Point

from lgmcts.errors import GoalError
from lgmcts.goals.model import RELATION_DIRECTIONS, RELATIONS, Goal
from lgmcts.patterns.base import CheckResult, PatternSpec, PriorContext
from lgmcts.patterns.curve import DENSITY_CACHE_SIZE, frozen, sample_from_density, sampling_grid
from lgmcts.patterns.extents import half_extent, is_elongated, side_by_side_offset
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D, wrap_angle
from lgmcts.scene.shapes import bounding_radius, footprint_at

SPATIAL_MAX_ANGLE_RAD = math.pi / 4.0  # rad: largest angle between anchor->object and the direction
SPATIAL_MAX_GAP_M = 0.15  # m: largest distance between the two footprints
SPATIAL_PRIOR_HALF_ANGLE_RAD = math.radians(42.0)  # rad: half-angle of the prior's sector (whole cells inside)
SPATIAL_CLEARANCE_M = 0.01  # m: smallest footprint gap the prior allows
SPATIAL_PRIOR_MAX_GAP_M = 0.13  # m: largest footprint gap the prior allows (below SPATIAL_MAX_GAP_M)
_BOUND_TOL_M = 1e-9  # m: rounding slack of the distance bounds that skip exact distances

RELATION_PHRASES: dict[tuple[str, ...], tuple[str, ...]] = {
    ("left",): ("left of", "to the left of", "on the left of", "on the left side of", "at the left of",
                "left side of", "leftward of"),
    ("right",): ("right of", "to the right of", "on the right of", "on the right side of", "at the right of",
                 "right side of", "rightward of"),
    ("front",): ("in front of", "before", "in front", "at the front of", "closer to me than", "nearer to the robot than",
                 "ahead of"),
    ("behind",): ("behind", "at the back of", "in back of", "farther away than", "beyond", "at the rear of",
                  "further from me than"),
    ("left", "front"): ("left of and in front of", "in front of and to the left of", "front left of",
                        "to the front left of", "diagonally in front and left of"),
    ("left", "behind"): ("left of and behind", "behind and to the left of", "back left of", "to the rear left of",
                         "diagonally behind and left of"),
    ("right", "front"): ("right of and in front of", "in front of and to the right of", "front right of",
                         "to the front right of", "diagonally in front and right of"),
    ("right", "behind"): ("right of and behind", "behind and to the right of", "back right of",
                          "to the rear right of", "diagonally behind and right of"),
}


def canonical_relation(relation) -> tuple[str, ...]:
    """Labels in the order of :data:`~lgmcts.goals.model.RELATIONS` (the keys of RELATION_PHRASES).

    >>> canonical_relation(["behind", "left"])
    ('left', 'behind')
    """
    bad = [r for r in relation if r not in RELATIONS]
    if bad:
        raise GoalError(f"unknown spatial relation {bad[0]!r}.", remedy=f"Use one or two of {list(RELATIONS)}.")
    return tuple(sorted(set(relation), key=RELATIONS.index))


def relation_direction(relation) -> np.ndarray:
    """Unit direction (world frame, shape (2,), read-only) of one label or the diagonal of two."""
    return _relation_direction(tuple(relation))


@lru_cache(maxsize=64)
def _relation_direction(relation: tuple) -> np.ndarray:
    v = np.sum([RELATION_DIRECTIONS[r] for r in canonical_relation(relation)], axis=0)
    norm = float(np.hypot(*v))
    if norm == 0.0:
        raise GoalError(f"spatial relation {list(relation)} is contradictory.",
                        remedy="Do not combine left with right or front with behind.")
    return frozen(v / norm)


class SpatialPattern(PatternSpec):
    """Each moved object in a sector next to the anchor, in the named direction."""

    name = "spatial"
    key_phrases = tuple(p for phrases in RELATION_PHRASES.values() for p in phrases)
    min_objects = 1
    ordered = True
    anchored = True

    def _geometry(self, ctx: PriorContext) -> tuple:
        """Hashable ``(anchor pose, anchor shape, object shape, object yaw or None)``."""
        a = ctx.scene.obj(ctx.goal.anchor)
        shp = ctx.scene.obj(ctx.obj_id).shape
        return (a.pose.x, a.pose.y, a.pose.yaw), a.shape, shp, self.yaw_hint(ctx)

    def yaw_hint(self, ctx: PriorContext) -> float | None:
        shp = ctx.scene.obj(ctx.obj_id).shape
        if not is_elongated(shp):
            return None
        d = relation_direction(ctx.goal.relation)
        return float(wrap_angle(math.atan2(d[1], d[0]) + side_by_side_offset(shp)))

    def yaw(self, ctx: PriorContext, x: float, y: float, rng: np.random.Generator) -> float:
        hint = self.yaw_hint(ctx)
        return hint if hint is not None else float(rng.uniform(-np.pi, np.pi))

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        return _sector_density(*self._geometry(ctx), canonical_relation(ctx.goal.relation), grid)

    def sample(self, ctx: PriorContext, rng: np.random.Generator) -> Pose2D:
        grid = sampling_grid(ctx.scene.workspace)
        xy = sample_from_density(self.density(ctx, grid), grid, rng)
        if xy is None:  # no room inside the workspace: the direction alone, just clear of the anchor
            a = ctx.scene.pose(ctx.goal.anchor)
            d = relation_direction(ctx.goal.relation)
            rho = ctx.scene.obj(ctx.goal.anchor).radius + ctx.scene.obj(ctx.obj_id).radius + SPATIAL_CLEARANCE_M
            xy = (a.x + rho * float(d[0]), a.y + rho * float(d[1]))
        return Pose2D(float(xy[0]), float(xy[1]), self.yaw(ctx, xy[0], xy[1], rng))

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_spatial(goal, scene)


@lru_cache(maxsize=1024)
def _origin_gap(shape) -> float:
    """Distance (m) from the object's origin to its footprint (0 when the origin is on it)."""
    return float(shape.footprint.distance(Point(0.0, 0.0)))


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _sector_density(anchor_pose, anchor_shape, obj_shape, obj_yaw, relation, grid: Grid) -> np.ndarray:
    """1 on cells inside the sector whose footprint gap bounds (module docstring) hold for the
    whole cell and whose object stays inside the workspace."""
    d = relation_direction(relation)
    ax, ay, ayaw = anchor_pose
    anchor_fp = footprint_at(anchor_shape, Pose2D(ax, ay, ayaw))
    r_a, r_o = bounding_radius(anchor_shape), bounding_radius(obj_shape)
    own = _origin_gap(obj_shape)  # 0 when the origin is on the footprint
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    reach = r_a + SPATIAL_PRIOR_MAX_GAP_M + half
    out = np.zeros(grid.shape)
    i0, j0 = grid.index_of(ax - reach, ay - reach)
    i1, j1 = grid.index_of(ax + reach, ay + reach)
    xs, ys = np.broadcast_arrays(grid.xs[j0:j1 + 1][None, :], grid.ys[i0:i1 + 1][:, None])
    vx, vy = xs - ax, ys - ay
    rho = np.hypot(vx, vy)
    cos_ang = (vx * d[0] + vy * d[1]) / np.maximum(rho, 1e-12)
    # Every point of the cell within the sector: the centre's angle plus the angle the cell's
    # half-diagonal subtends from the anchor centre.
    spread = np.arcsin(np.minimum(1.0, half / np.maximum(rho, 1e-12)))
    ok = np.arccos(np.clip(cos_ang, -1.0, 1.0)) + spread <= SPATIAL_PRIOR_HALF_ANGLE_RAD
    ok &= rho > 0.0
    # The gap to the anchor's footprint lies in [rho - r_a, rho + c_a] (c_a: from the anchor's
    # origin to its footprint); the exact distance is computed only where the bounds leave the
    # two gap tests below undecided (the same tests on the same values, fewer points).
    c_a = _origin_gap(anchor_shape)
    lo_b, hi_b = rho - r_a - _BOUND_TOL_M, rho + c_a + _BOUND_TOL_M
    ok &= lo_b + own + half <= SPATIAL_PRIOR_MAX_GAP_M  # else surely too far
    sure_far = hi_b + own + half <= SPATIAL_PRIOR_MAX_GAP_M  # the gap test passes whatever the exact distance
    sure = sure_far & (lo_b - r_o - half >= SPATIAL_CLEARANCE_M)  # ... and so does the clearance test
    ws = grid.workspace
    box_gap = None
    if obj_yaw is None:
        mx = my = r_o
    else:  # the footprint's box at its yaw: half-extents along and across the direction
        a_ext = half_extent(obj_shape, obj_yaw, math.atan2(d[1], d[0]))
        b_ext = half_extent(obj_shape, obj_yaw, math.atan2(d[0], -d[1]))
        qd = np.abs(-vx * d[0] - vy * d[1]) - a_ext
        qp = np.abs(vx * d[1] - vy * d[0]) - b_ext
        box_gap = np.hypot(np.maximum(qd, 0.0), np.maximum(qp, 0.0)) - r_a
        mx = min(r_o, half_extent(obj_shape, obj_yaw, 0.0))
        my = min(r_o, half_extent(obj_shape, obj_yaw, math.pi / 2.0))
    # the workspace test needs no distance: cells failing it are dropped before the exact distances
    ok &= ((xs >= ws.x[0] + mx + half) & (xs <= ws.x[1] - mx - half)
           & (ys >= ws.y[0] + my + half) & (ys <= ws.y[1] - my - half))
    # exact distances where the bounds leave a test undecided: the gap test unless sure_far, the
    # clearance test unless sure or the box gap alone passes it (lower >= box_gap below)
    decided = sure if box_gap is None else sure | (sure_far & (box_gap - half >= SPATIAL_CLEARANCE_M))
    exact = ok & ~decided
    to_fp = np.zeros(xs.shape)
    if exact.any():
        to_fp[exact] = shapely.distance(anchor_fp, shapely.points(xs[exact], ys[exact]))
    ok &= sure_far | (to_fp + own + half <= SPATIAL_PRIOR_MAX_GAP_M)
    lower = np.where(sure, np.inf, to_fp - r_o)  # sure cells pass the clearance test whatever their box gap
    if box_gap is not None:
        lower = np.maximum(lower, box_gap)
    ok &= lower - half >= SPATIAL_CLEARANCE_M
    out[i0:i1 + 1, j0:j1 + 1] = ok
    return frozen(out)


def check_spatial(goal: Goal, scene: Scene) -> CheckResult:
    """Every moved object within 45 deg of the direction from the anchor and at most 0.15 m from it.

    A goal with ``anchors`` holds when it holds for any one of them.
    """
    if goal.anchor is None and goal.anchors and goal.relation:
        results = [check_spatial(goal.with_anchor(a), scene) for a in goal.anchors]
        for a, r in zip(goal.anchors, results):
            if r.ok:
                return CheckResult(True, "", {**r.metrics, "anchor": a})
        return CheckResult(False, f"no anchor of {list(goal.anchors)} works: " + "; ".join(
            f"{a}: {r.reason}" for a, r in zip(goal.anchors, results)), results[0].metrics)
    if goal.anchor is None or not goal.relation:
        return CheckResult(False, "a spatial goal needs a relation and an anchor", {})
    for i in (*goal.objects, goal.anchor):
        if not scene.has(i):
            raise GoalError(f"goal '{goal.describe()}' names object {i}, which is not in the scene.",
                            remedy=f"Use ids of the scene: {list(scene.ids)}.")
    d = relation_direction(goal.relation)
    anchor = scene.obj(goal.anchor)
    label = " and ".join(canonical_relation(goal.relation))
    worst_angle, worst_gap = 0.0, 0.0
    failure = ""
    for oid in goal.objects:
        o = scene.obj(oid)
        v = np.array([o.pose.x - anchor.pose.x, o.pose.y - anchor.pose.y])
        norm = float(np.hypot(*v))
        angle = math.pi if norm == 0.0 else math.acos(max(-1.0, min(1.0, float(v @ d) / norm)))
        gap = float(anchor.footprint.distance(o.footprint))
        worst_angle, worst_gap = max(worst_angle, angle), max(worst_gap, gap)
        if failure:
            continue
        if norm == 0.0:
            failure = f"object {oid} is centred on its anchor, object {goal.anchor}, not {label} of it"
        elif angle > SPATIAL_MAX_ANGLE_RAD:
            failure = (f"object {oid} is {math.degrees(angle):.0f} deg off the direction '{label}' of object "
                       f"{goal.anchor} (at most {math.degrees(SPATIAL_MAX_ANGLE_RAD):.0f} deg)")
        elif gap > SPATIAL_MAX_GAP_M:
            failure = (f"object {oid} is {gap:.4f} m from object {goal.anchor} (footprint to footprint; "
                       f"at most {SPATIAL_MAX_GAP_M:.3f} m)")
    metrics = {"max_angle_rad": worst_angle, "max_gap_m": worst_gap}
    return CheckResult(not failure, failure, metrics)
