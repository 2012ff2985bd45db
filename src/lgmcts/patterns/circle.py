"""The ``circle`` pattern: object centres evenly spread on a circle.

Curve: the first two members are neighbours on the circle, counter-clockwise, at the
angular step ``alpha = 2 pi / n``. So ``kappa(p0, p1)`` is the centre
``c = (p0 + p1) / 2 + cot(alpha / 2) / 2 * J (p1 - p0)`` (``J`` = rotation by +90 deg, the
centre lies left of ``p0 -> p1``) and the radius ``|p1 - p0| / (2 sin(alpha / 2))``;
``gamma(t_k) = c + Rot(2 pi t_k) (p0 - c)`` with ``t_k = k / n``. Yaw is the tangent.

Spacing band (on the chord ``|p1 - p0|``): radius from
``R_min = max(CIRCLE_MIN_RADIUS_M + CIRCLE_PRIOR_RADIUS_MARGIN_M, (2 r + SPACING_CLEARANCE_M) / (2 sin(pi / n)))``
(neighbours never overlap) to ``R_min + CIRCLE_RADIUS_SPAN_M``.

Success: an algebraic circle fit with every centre within ``CIRCLE_TOL_M``, radius at least
``CIRCLE_MIN_RADIUS_M`` and the largest angular gap between neighbours at most
``CIRCLE_MAX_GAP_FACTOR * 2 pi / n``; collinear centres fail with a clear reason.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult
from lgmcts.patterns.curve import SPACING_CLEARANCE_M, CurvePattern, member_centres
from lgmcts.patterns.fitting import fit_circle, max_angular_gap
from lgmcts.scene.model import Scene

CIRCLE_TOL_M = 0.02  # m: largest distance of a centre from the fitted circle
CIRCLE_MIN_RADIUS_M = 0.04  # m: smallest radius that counts as a circle
CIRCLE_MAX_GAP_FACTOR = 1.5  # largest angular gap, as a multiple of the even step 2 pi / n
CIRCLE_PRIOR_RADIUS_MARGIN_M = 0.01  # m: the prior's radius stays this far above the minimum
CIRCLE_RADIUS_SPAN_M = 0.08  # m: width of the prior's radius band

CIRCLE_PHRASES = (
    "circle", "a circle", "in a circle", "arrange them in a circle", "put the objects in a circle",
    "form a circle", "make a circle", "a ring", "in a ring", "arrange in a ring", "round", "in a round shape",
    "around in a circle", "a circular shape", "in a circular pattern", "place them around a circle",
    "form a ring", "a loop", "in a loop", "evenly around a circle", "a round formation",
)


@lru_cache(maxsize=64)
def _rotations(n: int) -> np.ndarray:
    """Rotations by ``2 pi k / n``, shape (n, 2, 2), read-only (cached)."""
    ang = 2.0 * math.pi * np.arange(n) / n
    c, s = np.cos(ang), np.sin(ang)
    rot = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (n, 2, 2)
    rot.setflags(write=False)
    return rot


class CirclePattern(CurvePattern):
    """Members evenly spread counter-clockwise on the circle through the first two."""

    name = "circle"
    key_phrases = CIRCLE_PHRASES
    min_objects = 3

    def centre(self, p0, p1, n):
        """Circle centre (m), shape ``broadcast(p0, p1)``."""
        p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
        u = p1 - p0
        half = math.pi / n
        ju = np.stack([-u[..., 1], u[..., 0]], axis=-1)
        return p0 + 0.5 * u + (0.5 * math.cos(half) / math.sin(half)) * ju

    def positions(self, p0, p1, n):
        p0 = np.asarray(p0, dtype=float)
        c = self.centre(p0, p1, n)
        rel0 = np.broadcast_to(p0 - c, c.shape)
        rot, r = _rotations(n), rel0[..., None, None, :]  # (n, 2, 2) and (..., 1, 1, 2)
        return c[..., None, :] + (rot[..., 0] * r[..., 0] + rot[..., 1] * r[..., 1])  # (..., n, 2)

    def tangents(self, p0, p1, n):
        u = np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float)
        chord = np.arctan2(u[..., 1], u[..., 0])
        alpha = 2.0 * math.pi / n
        return chord[..., None] + (np.arange(n) - 0.5) * alpha

    def spacing_band(self, n, radius_m):
        s = math.sin(math.pi / n)
        r_min = max(CIRCLE_MIN_RADIUS_M + CIRCLE_PRIOR_RADIUS_MARGIN_M, (2.0 * radius_m + SPACING_CLEARANCE_M) / (2.0 * s))
        return 2.0 * r_min * s, 2.0 * (r_min + CIRCLE_RADIUS_SPAN_M) * s

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_circle(goal, scene)


def check_circle(goal: Goal, scene: Scene, tol_m: float = CIRCLE_TOL_M) -> CheckResult:
    """Centres on a fitted circle (within ``tol_m``), radius large enough, evenly spread."""
    pts = member_centres(goal, scene)
    n = len(pts)
    if n < 3:
        return CheckResult(False, f"a circle needs at least 3 objects, the goal has {n}", {})
    fit = fit_circle(pts)
    if fit is None:
        return CheckResult(False, f"the centres of objects {list(goal.objects)} are collinear or coincide: "
                                  "no circle fits them", {})
    worst = int(np.argmax(fit.residuals))
    err = float(fit.residuals[worst])
    gap = max_angular_gap(fit.angles)
    max_gap = CIRCLE_MAX_GAP_FACTOR * 2.0 * math.pi / n
    metrics = {"max_residual_m": err, "radius_m": fit.radius, "centre": [float(v) for v in fit.centre],
               "max_gap_rad": gap}
    if err > tol_m:
        return CheckResult(False, f"object {goal.objects[worst]} is {err:.4f} m from the fitted circle "
                                  f"(radius {fit.radius:.4f} m, tolerance {tol_m:.3f} m)", metrics)
    if fit.radius < CIRCLE_MIN_RADIUS_M:
        return CheckResult(False, f"the fitted circle has radius {fit.radius:.4f} m, below the minimum "
                                  f"{CIRCLE_MIN_RADIUS_M:.3f} m", metrics)
    if gap > max_gap:
        return CheckResult(False, f"the objects are not spread around the circle: the largest angular gap "
                                  f"is {math.degrees(gap):.0f} deg (at most {math.degrees(max_gap):.0f} deg "
                                  f"for {n} objects)", metrics)
    return CheckResult(True, "", metrics)
