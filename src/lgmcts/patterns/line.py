"""The ``line`` pattern: object centres on a straight line of any orientation.

Curve: ``kappa(p0, p1) = (p0, u = p1 - p0)`` and ``gamma(t_k) = p0 + k u`` for member
``k = 0..n-1`` (``t_k = k / (n - 1)`` along the segment ``p0 -> p0 + (n - 1) u``), so members
are evenly spaced with the spacing of the first two; every member's yaw is the direction
of ``u``. Spacing band: ``2 r + SPACING_CLEARANCE_M <= |u| <= that + LINE_SPACING_SPAN_M``
where ``r`` is the largest bounding radius among the members.

Success: every centre within ``LINE_TOL_M`` of the total-least-squares line.

>>> from lgmcts.goals import Goal
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.5, -0.2 + 0.1 * i)) for i in range(3)))
>>> LinePattern().check(Goal("line", (0, 1, 2)), s).ok
True
"""

from __future__ import annotations

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult
from lgmcts.patterns.curve import SPACING_CLEARANCE_M, CurvePattern, member_centres
from lgmcts.patterns.fitting import fit_line
from lgmcts.scene.model import Scene

LINE_TOL_M = 0.02  # m: largest distance of a centre from the fitted line
LINE_SPACING_SPAN_M = 0.06  # m: width of the prior's spacing band above its minimum

LINE_PHRASES = (
    "line", "a line", "in a line", "put them in a line", "arrange the objects in a line",
    "line them up", "line up the objects", "a straight line", "in a straight line", "a row", "in a row",
    "put them in a row", "arrange in a row", "side by side in a row", "a column", "in a column",
    "a queue", "in a queue", "one after another", "align them", "align the objects in a line",
    "place them along a line", "form a line", "make a line", "a single file", "in single file",
)


class LinePattern(CurvePattern):
    """Members evenly spaced along a straight line through the first two."""

    name = "line"
    key_phrases = LINE_PHRASES
    min_objects = 2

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

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_line(goal, scene)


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
