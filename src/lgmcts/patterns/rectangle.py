"""The ``rectangle`` pattern: object centres on the perimeter of a rectangle, corners taken.

Curve: ``p0`` and ``p1`` are adjacent corners. With ``a = p1 - p0`` and
``b = RECT_ASPECT * J a`` (``J`` = rotation by +90 deg, the rectangle lies left of
``p0 -> p1``), the corners are ``p0, p0 + a, p0 + a + b, p0 + b`` and are the members
``0..3`` (corners first). Members ``4..n-1`` go along the sides: each extra member is given
in turn to the side with the largest gap between its members (ties: lowest side), and the
members of a side are evenly spaced. Yaw is the direction of the member's side.

Spacing band (on ``|a|``): from the smallest length at which the smallest gap between
neighbours is ``2 r + SPACING_CLEARANCE_M`` and the short side is at least
``RECT_MIN_SIDE_M + RECT_PRIOR_SIDE_MARGIN_M``, to that plus ``RECT_SIDE_SPAN_M``.

Success: some rectangle (any orientation, both sides at least ``RECT_MIN_SIDE_M``) has every
centre within ``RECT_TOL_M`` of its boundary and a centre within ``RECT_TOL_M`` of each of its
four corners. :func:`fit_rectangle` finds the rectangle minimising the worst of those
distances: candidate orientations from every pair of centres, the principal axis and the
edges of the convex hull (bounding box in each), then Nelder-Mead polishing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult
from lgmcts.patterns.curve import SPACING_CLEARANCE_M, CurvePattern, member_centres
from lgmcts.scene.model import Scene

RECT_TOL_M = 0.02  # m: centres to the boundary, and corners to their nearest centre
RECT_MIN_SIDE_M = 0.05  # m: shortest side of a rectangle (> 2 * RECT_TOL_M: no centre serves two corners)
RECT_ASPECT = 2.0 / 3.0  # prior: second side length as a fraction of |p1 - p0|
RECT_PRIOR_SIDE_MARGIN_M = 0.01  # m: the prior's short side stays this far above RECT_MIN_SIDE_M
RECT_SIDE_SPAN_M = 0.08  # m: width of the prior's band on |p1 - p0|
_POLISH_FACTOR = 3.0  # fits worse than this many tolerances are not polished (clear failures)

RECTANGLE_PHRASES = (
    "rectangle", "a rectangle", "in a rectangle", "arrange them in a rectangle", "form a rectangle",
    "make a rectangle", "a rectangular shape", "in a rectangular pattern", "a square", "in a square",
    "form a square", "a box shape", "in a box shape", "a frame", "like a frame", "around the edges of a rectangle",
    "along the border of a rectangle", "the four corners", "at the corners of a rectangle", "a rectangular frame",
)


@lru_cache(maxsize=64)
def _layout(n: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Coefficients ``(ca, cb)`` of member ``k`` = ``p0 + ca[k] a + cb[k] b`` (each (n,)), the
    side index of each member (n,), and the smallest neighbour gap as a multiple of ``|a|``."""
    lengths = [1.0, RECT_ASPECT, 1.0, RECT_ASPECT]
    extras = [0, 0, 0, 0]
    for _ in range(max(0, n - 4)):
        gaps = [lengths[s] / (extras[s] + 1) for s in range(4)]
        extras[int(np.argmax(gaps))] += 1
    start = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    step = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
    coef = list(start)
    side = [0, 1, 2, 3]
    for s in range(4):
        for j in range(1, extras[s] + 1):
            f = j / (extras[s] + 1)
            coef.append((start[s][0] + f * step[s][0], start[s][1] + f * step[s][1]))
            side.append(s)
    coef, side = coef[:n], side[:n]
    min_gap = min(lengths[s] / (extras[s] + 1) for s in range(4))
    arr = np.array(coef, dtype=float).reshape(-1, 2)
    return arr, np.array(side, dtype=float), min_gap


class RectanglePattern(CurvePattern):
    """Members on a rectangle's perimeter with ``p0 -> p1`` as its first side; corners first."""

    name = "rectangle"
    key_phrases = RECTANGLE_PHRASES
    min_objects = 4

    def positions(self, p0, p1, n):
        p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
        a = p1 - p0
        b = RECT_ASPECT * np.stack([-a[..., 1], a[..., 0]], axis=-1)
        coef, _, _ = _layout(n)
        return p0[..., None, :] + coef[:, :1] * a[..., None, :] + coef[:, 1:] * b[..., None, :]

    def tangents(self, p0, p1, n):
        a = np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float)
        _, side, _ = _layout(n)
        return np.arctan2(a[..., 1], a[..., 0])[..., None] + side * (math.pi / 2.0)

    def spacing_band(self, n, radius_m):
        _, _, min_gap = _layout(n)
        d_min = max((2.0 * radius_m + SPACING_CLEARANCE_M) / min_gap,
                    (RECT_MIN_SIDE_M + RECT_PRIOR_SIDE_MARGIN_M) / RECT_ASPECT)
        return d_min, d_min + RECT_SIDE_SPAN_M

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        return check_rectangle(goal, scene)


@dataclass(frozen=True)
class RectangleFit:
    """The best rectangle for a set of centres (world frame, m, rad).

    Attributes:
        corners: shape (4, 2), counter-clockwise.
        angle: direction of the first side (rad).
        sides: ``(length, width)`` (m).
        boundary: distance of each centre to the boundary, shape (n,).
        corner_gaps: distance from each corner to its nearest centre, shape (4,).
        nearest: index of the nearest centre of each corner, shape (4,).
        score: ``max(boundary.max(), corner_gaps.max())`` (m).
    """

    corners: np.ndarray
    angle: float
    sides: tuple[float, float]
    boundary: np.ndarray
    corner_gaps: np.ndarray
    nearest: np.ndarray
    score: float


def _measure(params: np.ndarray, pts: np.ndarray):
    theta, u0, u1, v0, v1 = params
    c, s = math.cos(theta), math.sin(theta)
    pu = pts[:, 0] * c + pts[:, 1] * s
    pv = -pts[:, 0] * s + pts[:, 1] * c
    out_u = np.maximum.reduce([u0 - pu, pu - u1, np.zeros_like(pu)])
    out_v = np.maximum.reduce([v0 - pv, pv - v1, np.zeros_like(pv)])
    inside = (out_u == 0.0) & (out_v == 0.0)
    d_in = np.minimum.reduce([pu - u0, u1 - pu, pv - v0, v1 - pv])
    boundary = np.where(inside, d_in, np.hypot(out_u, out_v))
    cu = np.array([u0, u1, u1, u0])
    cv = np.array([v0, v0, v1, v1])
    d = np.hypot(pu[None, :] - cu[:, None], pv[None, :] - cv[:, None])  # (4, n)
    return boundary, d.min(axis=1), d.argmin(axis=1), cu, cv


def _objective(params: np.ndarray, pts: np.ndarray) -> float:
    boundary, gaps, _, _, _ = _measure(params, pts)
    short = max(0.0, RECT_MIN_SIDE_M - (params[2] - params[1])) + max(0.0, RECT_MIN_SIDE_M - (params[4] - params[3]))
    return float(max(boundary.max(), gaps.max()) + 10.0 * short)


def _boxes_at(thetas: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Bounding boxes ``(theta, u0, u1, v0, v1)`` of ``pts`` in each frame, shape (A, 5)."""
    c, s = np.cos(thetas)[:, None], np.sin(thetas)[:, None]
    pu = pts[None, :, 0] * c + pts[None, :, 1] * s
    pv = -pts[None, :, 0] * s + pts[None, :, 1] * c
    return np.c_[thetas, pu.min(axis=1), pu.max(axis=1), pv.min(axis=1), pv.max(axis=1)]


def _objectives(boxes: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """:func:`_objective` of bounding boxes (every centre inside), vectorised, shape (A,)."""
    theta, u0, u1, v0, v1 = (boxes[:, i:i + 1] for i in range(5))
    c, s = np.cos(theta), np.sin(theta)
    pu = pts[None, :, 0] * c + pts[None, :, 1] * s
    pv = -pts[None, :, 0] * s + pts[None, :, 1] * c
    boundary = np.minimum(np.minimum(pu - u0, u1 - pu), np.minimum(pv - v0, v1 - pv)).max(axis=1)
    cu = np.concatenate([u0, u1, u1, u0], axis=1)[:, :, None]  # (A, 4, 1)
    cv = np.concatenate([v0, v0, v1, v1], axis=1)[:, :, None]
    gaps = np.hypot(pu[:, None, :] - cu, pv[:, None, :] - cv).min(axis=2).max(axis=1)
    short = (np.maximum(0.0, RECT_MIN_SIDE_M - (u1 - u0)) + np.maximum(0.0, RECT_MIN_SIDE_M - (v1 - v0)))[:, 0]
    return np.maximum(boundary, gaps) + 10.0 * short


def _candidate_angles(pts: np.ndarray) -> list[float]:
    angles = []
    n = len(pts)
    for i in range(n):
        for j in range(i + 1, n):
            d = pts[j] - pts[i]
            if d @ d > 1e-12:
                angles.append(math.atan2(d[1], d[0]) % (math.pi / 2.0))
    centred = pts - pts.mean(axis=0)
    if np.any(centred):
        _, _, vt = np.linalg.svd(centred, full_matrices=False)
        angles.append(math.atan2(vt[0, 1], vt[0, 0]) % (math.pi / 2.0))
    angles.append(0.0)
    return sorted({round(a, 12) for a in angles})


class _GoodEnough(Exception):
    def __init__(self, x: np.ndarray) -> None:
        self.x = x


def _polish(start: np.ndarray, pts: np.ndarray, tol_m: float) -> tuple[float, np.ndarray]:
    """Nelder-Mead from ``start``, stopping as soon as the objective is within ``tol_m``."""

    def fun(x):
        f = _objective(x, pts)
        if f <= tol_m:
            raise _GoodEnough(np.array(x))
        return f

    x = np.asarray(start, dtype=float)
    try:
        for _ in range(2):  # a restart escapes premature simplex collapse on the max objective
            simplex = np.vstack([x, x + np.diag([0.05, 0.01, 0.01, 0.01, 0.01])])
            from scipy.optimize import minimize  # deferred: scipy.optimize is slow to import
            res = minimize(fun, x, method="Nelder-Mead",
                           options={"initial_simplex": simplex, "xatol": 1e-6, "fatol": 1e-7, "maxiter": 400})
            x = res.x
    except _GoodEnough as done:
        x = done.x
    return _objective(x, pts), x


def fit_rectangle(points, tol_m: float = RECT_TOL_M) -> RectangleFit:
    """The rectangle minimising the worst boundary/corner distance of ``points`` (n, 2), n >= 1.

    Deterministic. Polishing stops as soon as the score is within ``tol_m`` (so the returned
    score of a passing set is not the minimum, only small enough); fits worse than
    ``_POLISH_FACTOR * tol_m`` are clear failures and are not polished.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    boxes = _boxes_at(np.array(_candidate_angles(pts)), pts)
    scores = _objectives(boxes, pts)
    order = np.argsort(scores, kind="stable")
    best_f, best = float(scores[order[0]]), boxes[order[0]]
    if tol_m < best_f <= _POLISH_FACTOR * tol_m:
        for start in boxes[order[:2]]:
            f, x = _polish(start, pts, tol_m)
            if f < best_f:
                best_f, best = f, x
            if best_f <= tol_m:
                break
    boundary, gaps, nearest, cu, cv = _measure(best, pts)
    theta = float(best[0])
    c, s = math.cos(theta), math.sin(theta)
    corners = np.c_[cu * c - cv * s, cu * s + cv * c]
    return RectangleFit(corners, theta, (float(best[2] - best[1]), float(best[4] - best[3])), boundary, gaps,
                        nearest, float(max(boundary.max(), gaps.max())))


def check_rectangle(goal: Goal, scene: Scene, tol_m: float = RECT_TOL_M) -> CheckResult:
    """Centres on a rectangle's boundary (within ``tol_m``) with a centre at each corner."""
    pts = member_centres(goal, scene)
    if len(pts) < 4:
        return CheckResult(False, f"a rectangle needs at least 4 objects, the goal has {len(pts)}", {})
    fit = fit_rectangle(pts, tol_m)
    metrics = {"score_m": fit.score, "sides_m": list(fit.sides), "angle_rad": fit.angle,
               "max_boundary_m": float(fit.boundary.max()), "max_corner_gap_m": float(fit.corner_gaps.max())}
    if min(fit.sides) < RECT_MIN_SIDE_M - 1e-9:
        return CheckResult(False, f"the centres span only {min(fit.sides):.4f} m across; a rectangle needs sides "
                                  f"of at least {RECT_MIN_SIDE_M:.3f} m", metrics)
    worst = int(np.argmax(fit.boundary))
    corner = int(np.argmax(fit.corner_gaps))
    if fit.boundary[worst] > tol_m and fit.boundary[worst] >= fit.corner_gaps[corner]:
        return CheckResult(False, f"object {goal.objects[worst]} is {fit.boundary[worst]:.4f} m from the boundary "
                                  f"of the best-fitting rectangle (tolerance {tol_m:.3f} m)", metrics)
    if fit.corner_gaps[corner] > tol_m:
        cx, cy = fit.corners[corner]
        return CheckResult(False, f"no object is within {tol_m:.3f} m of the rectangle corner at "
                                  f"({cx:.3f}, {cy:.3f}); the nearest, object {goal.objects[int(fit.nearest[corner])]}, "
                                  f"is {fit.corner_gaps[corner]:.4f} m away", metrics)
    return CheckResult(True, "", metrics)
