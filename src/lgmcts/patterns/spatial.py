"""The ``spatial`` pattern: objects left of / right of / in front of / behind an anchor.

World frame: +y is left, -x is front (towards the robot), +x is behind. A goal names one or
two non-contradictory labels; two labels mean the diagonal between them.

Prior: for each moved object, uniform over the annular sector around the anchor's centre
within ``SPATIAL_PRIOR_HALF_ANGLE_RAD`` of the direction (a margin inside the check's 45 deg)
at centre distances from ``r_anchor + r_obj + SPATIAL_CLEARANCE_M`` (never overlapping) to
``max(SPATIAL_PRIOR_MAX_CENTRE_M, that + SPATIAL_PRIOR_MIN_SPAN_M)``, inside the workspace.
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

from lgmcts.errors import GoalError
from lgmcts.goals.model import RELATION_DIRECTIONS, RELATIONS, Goal
from lgmcts.patterns.base import CheckResult, PatternSpec, PriorContext
from lgmcts.patterns.curve import DENSITY_CACHE_SIZE, frozen, sample_from_density
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

SPATIAL_MAX_ANGLE_RAD = math.pi / 4.0  # rad: largest angle between anchor->object and the direction
SPATIAL_MAX_GAP_M = 0.15  # m: largest distance between the two footprints
SPATIAL_PRIOR_HALF_ANGLE_RAD = math.radians(35.0)  # rad: half-angle of the prior's sector
SPATIAL_CLEARANCE_M = 0.01  # m: gap between bounding circles at the prior's nearest distance
SPATIAL_PRIOR_MAX_CENTRE_M = 0.13  # m: the prior's farthest centre distance (below SPATIAL_MAX_GAP_M)
SPATIAL_PRIOR_MIN_SPAN_M = 0.03  # m: the sector is at least this deep, even for large objects
_SAMPLE_BATCH = 256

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
    """Unit direction (world frame, shape (2,)) of one label or the diagonal of two."""
    v = np.sum([RELATION_DIRECTIONS[r] for r in canonical_relation(relation)], axis=0)
    norm = float(np.hypot(*v))
    if norm == 0.0:
        raise GoalError(f"spatial relation {list(relation)} is contradictory.",
                        remedy="Do not combine left with right or front with behind.")
    return v / norm


class SpatialPattern(PatternSpec):
    """Each moved object in a sector next to the anchor, in the named direction."""

    name = "spatial"
    key_phrases = tuple(p for phrases in RELATION_PHRASES.values() for p in phrases)
    min_objects = 1
    ordered = True
    anchored = True

    def _band(self, ctx: PriorContext) -> tuple[float, float]:
        r = ctx.scene.obj(ctx.goal.anchor).radius + ctx.scene.obj(ctx.obj_id).radius
        lo = r + SPATIAL_CLEARANCE_M
        return lo, max(SPATIAL_PRIOR_MAX_CENTRE_M, lo + SPATIAL_PRIOR_MIN_SPAN_M)

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        a = ctx.scene.pose(ctx.goal.anchor)
        lo, hi = self._band(ctx)
        return _sector_density((a.x, a.y), canonical_relation(ctx.goal.relation), lo, hi,
                               ctx.scene.obj(ctx.obj_id).radius, grid)

    def sample(self, ctx: PriorContext, rng: np.random.Generator) -> Pose2D:
        a = ctx.scene.pose(ctx.goal.anchor)
        lo, hi = self._band(ctx)
        d = relation_direction(ctx.goal.relation)
        base = math.atan2(d[1], d[0])
        rho = np.sqrt(rng.uniform(lo * lo, hi * hi, _SAMPLE_BATCH))
        phi = base + rng.uniform(-SPATIAL_PRIOR_HALF_ANGLE_RAD, SPATIAL_PRIOR_HALF_ANGLE_RAD, _SAMPLE_BATCH)
        x, y = a.x + rho * np.cos(phi), a.y + rho * np.sin(phi)
        ws, r = ctx.scene.workspace, ctx.scene.obj(ctx.obj_id).radius
        ok = (x >= ws.x[0] + r) & (x <= ws.x[1] - r) & (y >= ws.y[0] + r) & (y <= ws.y[1] - r)
        if ok.any():
            k = int(np.argmax(ok))
            px, py = float(x[k]), float(y[k])
        else:  # little room inside the workspace: the grid finds it; none: the sector alone
            grid = Grid(ws)
            xy = sample_from_density(self.density(ctx, grid), grid, rng)
            px, py = xy if xy is not None else (float(x[0]), float(y[0]))
        return Pose2D(px, py, self.yaw(ctx, px, py, rng))

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_spatial(goal, scene)


@lru_cache(maxsize=DENSITY_CACHE_SIZE)
def _sector_density(anchor_xy, relation, lo, hi, radius_m, grid: Grid) -> np.ndarray:
    """1 on cells inside the sector (distance margins hold for the whole cell) and the workspace."""
    d = relation_direction(relation)
    X, Y = grid.mesh
    vx, vy = X - anchor_xy[0], Y - anchor_xy[1]
    rho = np.hypot(vx, vy)
    half = 0.5 * math.hypot(grid.dx, grid.dy)
    cos_ang = (vx * d[0] + vy * d[1]) / np.maximum(rho, 1e-12)
    ws = grid.workspace
    m = radius_m + half
    ok = ((rho - half >= lo) & (rho + half <= hi) & (cos_ang >= math.cos(SPATIAL_PRIOR_HALF_ANGLE_RAD))
          & (X >= ws.x[0] + m) & (X <= ws.x[1] - m) & (Y >= ws.y[0] + m) & (Y <= ws.y[1] - m))
    return frozen(ok.astype(float))


def check_spatial(goal: Goal, scene: Scene) -> CheckResult:
    """Every moved object within 45 deg of the direction from the anchor and at most 0.15 m from it."""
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
