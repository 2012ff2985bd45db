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
four corners. :func:`fit_rectangle` looks for the rectangle minimising the worst of those
distances (the score) with a bounded, vectorised search, on the centres rotated about their
centroid: bounding boxes at candidate orientations (every pair of centres, the principal axis);
unless that settles it (a clear pass or failure, or a lower bound above the tolerance), a scan of
orientations with per-side minimax offsets gives six starts and a batched Gauss-Newton polish of
the minimax score moves them (each iteration: exact gradients of every term, the least-squares
steps that equalise the 2 to 8 largest terms, whole and damped; at most
``NEWTON_ITERATIONS`` iterations, giving up early when far above the tolerance; all in
:mod:`lgmcts.patterns.rectangle_polish`). A pass is always witnessed by the rectangle returned.
Against the evolution strategy it replaced: no pass lost on the 360 stored cases, the 234
``check_speed`` cases and 4,000 constructed hard sets; 22 of those failures now pass (tests/data/rectangle_fit_changed_verdicts.json, each witness checked with shapely).
Speed: ``benchmarks/check_speed.py`` and its ``--hard`` option (docs/results.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.patterns.base import CheckResult
from lgmcts.patterns import rectangle_polish as rp
from lgmcts.patterns.curve import SPACING_CLEARANCE_M, CurvePattern, member_centres
from lgmcts.scene.model import Scene

RECT_TOL_M = 0.02  # m: centres to the boundary, and corners to their nearest centre
RECT_MIN_SIDE_M = 0.05  # m: shortest side of a rectangle (> 2 * RECT_TOL_M: no centre serves two corners)
RECT_ASPECT = 2.0 / 3.0  # prior: second side length as a fraction of |p1 - p0|
RECT_PRIOR_SIDE_MARGIN_M = 0.01  # m: the prior's short side stays this far above RECT_MIN_SIDE_M
RECT_SIDE_SPAN_M = 0.08  # m: width of the prior's band on |p1 - p0|
_POLISH_FACTOR = 3.0  # fits worse than this many tolerances are not refined (clear failures)
_BOUND_ANGLES = 360  # orientations of the lower bound over [0, pi/2)
_BOUND_COARSE = 4  # the bound at every 4th of them first (:func:`_bound_exceeds`)
_BOUND_ROUNDING_M = 1e-12  # m: rounding margin of the comparisons of the bounds (coarse, full, the box's)
_BOUND_BOX_RATIO = 2.0  # the lower bound is at most half the best box's score (:func:`_lower_bound`)
_SCAN_ANGLES = 45  # orientations of the coarse scan over [0, pi/2) (2 deg apart)
_SCAN_THETAS = np.arange(_SCAN_ANGLES) * (math.pi / 2.0 / _SCAN_ANGLES)
_OFFSET_PASSES = 1  # member/side alternations of the per-side fit
_SCAN_KEEP = 4  # orientations of the scan that start the polish
_BOX_KEEP = 2  # best bounding boxes that also start the polish
_BOUND_COS = np.cos(np.arange(_BOUND_ANGLES) * (math.pi / 2.0 / _BOUND_ANGLES))  # the lower bound's orientations
_BOUND_SIN = np.sin(np.arange(_BOUND_ANGLES) * (math.pi / 2.0 / _BOUND_ANGLES))
_NEAR_COARSE = np.arange(1 - _BOUND_COARSE, _BOUND_COARSE)  # the full bound's orientations round a coarse one
_MIN, _MAX, _SUM = np.minimum.reduce, np.maximum.reduce, np.add.reduce  # without the Python wrappers of min/max/sum
_CORNER_U, _CORNER_V = rp.CORNER_U, rp.CORNER_V
_CORNER_U_COL, _CORNER_V_COL = _CORNER_U[:, None], _CORNER_V[:, None]
_AXIS_OF_SIDE = np.array([0, 0, 1, 1])  # the coordinate (pu, pv) each side bounds
_KEPT = np.arange(_BOX_KEEP)  # the kept boxes lead the starts of the polish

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
    """Boundary distance of each centre (n,), each corner's gap to its nearest centre (4,), that
    centre's index (4,) and the corners in the frame of ``params = (theta, u0, u1, v0, v1)``."""
    theta, u0, u1, v0, v1 = (float(v) for v in params)
    c, s = math.cos(theta), math.sin(theta)
    x, y = pts[:, 0], pts[:, 1]
    p = np.empty((2, len(pts)))  # (pu, pv)
    np.add(x * c, y * s, out=p[0])
    np.add(-x * s, y * c, out=p[1])
    sides = np.array([[[u0], [v0]], [[u1], [v1]]])
    ab = np.empty((2, 2, len(pts)))  # (pu - u0, pv - v0), (u1 - pu, v1 - pv): depths below the sides
    np.subtract(p, sides[0], out=ab[0])
    np.subtract(sides[1], p, out=ab[1])
    m = np.minimum(ab[0], ab[1])  # (u/v, centre): below the nearer side of each axis, < 0 outside its slab
    d_in = np.minimum(m[0], m[1])
    out = np.minimum(m, 0.0)  # minus the offsets outside (hypot takes either sign)
    boundary = np.where(d_in >= 0.0, d_in, np.hypot(out[0], out[1]))
    d = np.hypot(ab[_CORNER_U, 0], ab[_CORNER_V - 2, 1])  # (4, n): each corner's offsets (up to sign)
    return boundary, _MIN(d, axis=1), d.argmin(axis=1), sides[_CORNER_U, 0, 0], sides[_CORNER_V - 2, 1, 0]


def _boxes_at(thetas: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounding boxes ``(theta, u0, u1, v0, v1)`` (A, 5) of the centres of frame ``q``
    (:func:`~lgmcts.patterns.rectangle_polish.frame`) at each of ``thetas`` and their scores (A,)
    (every centre inside); short
    sides are penalised by ``10 * (RECT_MIN_SIDE_M - side)``."""
    p = rp.rotate(q, thetas)  # (u/v, centre, A): reductions over the centres
    lo, hi = _MIN(p, axis=1), _MAX(p, axis=1)  # (u/v, A)
    boxes = np.empty((len(thetas), 5))
    boxes[:, 0], boxes[:, 1::2], boxes[:, 2::2] = thetas, lo.T, hi.T
    off = np.empty((2,) + p.shape)  # (lo/hi, u/v, centre, A)
    np.subtract(p, lo[:, None], out=off[0])
    np.subtract(hi[:, None], p, out=off[1])
    d = np.minimum(off[0], off[1])  # (u/v, centre, A)
    boundary = _MAX(np.minimum(d[0], d[1]), axis=0)  # deepest centre
    off *= off
    gap2 = _MAX(_MIN(off[:, None, 0] + off[None, :, 1], axis=2).reshape(4, len(thetas)), axis=0)  # worst corner
    short = np.maximum(0.0, RECT_MIN_SIDE_M - (hi - lo))
    return boxes, np.maximum(boundary, np.sqrt(gap2)) + 10.0 * (short[0] + short[1])


def _mean(pts: np.ndarray) -> np.ndarray:
    """``pts.mean(axis=0)`` (the same sum and division) without its Python wrapper."""
    return _SUM(pts, axis=0) / len(pts)


@lru_cache(maxsize=64)
def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    """``numpy.triu_indices(n, k=1)``, cached (it costs more than the rest of a small fit's set-up)."""
    i, j = np.triu_indices(n, k=1)
    i.setflags(write=False)
    j.setflags(write=False)
    return i, j


def _candidate_angles(pts: np.ndarray) -> np.ndarray:
    """Orientations (rad, in [0, pi/2)) worth a bounding box: every pair of distinct centres,
    the principal axis, and 0; sorted, duplicates (to 1e-12) removed."""
    i, j = _pairs(len(pts))
    d = pts.take(j, axis=0) - pts.take(i, axis=0)
    d = d[_SUM(d * d, axis=1) > 1e-12]
    a = np.empty(len(d) + 2)  # the pairs, the principal axis (or a second 0) and 0
    np.remainder(np.arctan2(d[:, 1], d[:, 0], out=a[:-2]), math.pi / 2.0, out=a[:-2])
    a[-2:] = 0.0
    centred = pts - _mean(pts)
    if centred.any():  # the principal axis, in closed form (as lgmcts.patterns.fitting.fit_line)
        x, y = centred[:, 0], centred[:, 1]
        a[-2] = 0.5 * math.atan2(2.0 * float(x @ y), float(x @ x) - float(y @ y)) % (math.pi / 2.0)
    a = a.round(12)
    a.sort()
    keep = np.empty(len(a), dtype=bool)  # np.unique without its first-call import of numpy.ma
    keep[0] = True
    np.not_equal(a[1:], a[:-1], out=keep[1:])
    return a[keep]


def _lower_bound(pts: np.ndarray, centre: np.ndarray | None = None, step: int = 1) -> float:
    """A lower bound (m) on the score of every rectangle with sides of any length.

    At an orientation ``theta`` let ``[a_min, a_max] x [b_min, b_max]`` be the bounding box of
    the centres. A rectangle scoring ``t`` has ``|u0 - a_min| <= t`` (every centre is within
    ``t`` of it, and a centre within ``t`` of its corners), and likewise for the other sides; so
    a centre deeper than ``2 t`` inside the box is farther than ``t`` from every side, and each
    box corner needs a centre within ``2 t`` in both coordinates. That gives a bound at each of
    ``_BOUND_ANGLES`` orientations (every ``step``-th of them); a rectangle at an orientation
    between two of them scores at least the smaller bound minus how far a centre moves in half
    a step (``R h / 2``).

    It is never above half the score of a bounding box (:func:`_boxes_at`) at any orientation
    ``theta``: at the nearest of its orientations (at most ``h / 2`` away, the box's sides
    taken in turn every ``pi / 2``) every depth below a side moves by at most ``2 R h / 2``,
    the box's deepest centre is that bound's depth and its corner gaps (Euclidean) are at least
    their largest coordinate offsets, so the bound there is at most half the box's score plus
    ``R h / 2``, which its correction takes off. So :func:`fit_rectangle` skips it when the best
    box scores within ``_BOUND_BOX_RATIO * tol_m``: it could not exceed ``tol_m``.
    """
    return _bound_and_radius(pts, centre, step)[0]


def _bound_and_radius(pts: np.ndarray, centre: np.ndarray | None, step: int) -> tuple[float, float]:
    """:func:`_lower_bound` and ``R``, the largest distance of a centre from ``centre`` (m)."""
    h = math.pi / 2.0 / _BOUND_ANGLES
    if step != 1:
        h *= step
    centred = pts - (_mean(pts) if centre is None else centre)  # centre: the mean (of all centres)
    worst = _bound_terms(rp.frame(centred), _BOUND_COS[::step], _BOUND_SIN[::step])
    radius = math.sqrt(float(_MAX(_SUM(centred * centred, axis=1))))
    return float(0.5 * _MIN(worst) - radius * h / 2.0), radius


def _bound_terms(q: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """Twice the bound of :func:`_lower_bound` at each orientation ``(cos, sin)`` (A,), before its
    correction: the deeper of the deepest centre and the worst box corner (A,); ``q``: the
    centres (about ``centre``) as :func:`~lgmcts.patterns.rectangle_polish.frame` lays them out."""
    p = q[0] * cos + q[1] * sin  # (u/v, centre, A)
    off = np.empty((2,) + p.shape)  # (lo/hi, u/v, centre, A): depths below the box's sides
    np.subtract(p, _MIN(p, axis=1, keepdims=True), out=off[0])
    np.subtract(_MAX(p, axis=1, keepdims=True), p, out=off[1])
    d = np.minimum(off[0], off[1])  # (u/v, centre, A)
    depth = _MAX(np.minimum(d[0], d[1]), axis=0)
    corner = _MAX(_MIN(np.maximum(off[:, None, 0], off[None, :, 1]), axis=2).reshape(4, p.shape[2]), axis=0)
    return np.maximum(depth, corner)


def _bound_exceeds(pts: np.ndarray, centre: np.ndarray, tol_m: float) -> bool:
    """``_lower_bound(pts, centre) > tol_m``, the full bound computed only when needed.

    The bound at every ``_BOUND_COARSE``-th orientation comes first (a quarter of the work). The
    full bound's orientations include those, so its smallest per-orientation bound is no larger,
    and its correction is smaller by ``(_BOUND_COARSE - 1) R h / 2``: when the coarse bound plus
    that (and a rounding margin) is within ``tol_m``, so is the full bound, and the answer is no.
    Otherwise the full bound's orientations next to the coarse bound's smallest come next (a
    fiftieth of the work): the full bound is the smallest over its orientations, each computed
    as there, and the bound is monotone in it, so one of them within ``tol_m`` also says no.
    Only then the full bound.
    """
    centred = pts - centre
    q = rp.frame(centred)
    coarse = _bound_terms(q, _BOUND_COS[::_BOUND_COARSE], _BOUND_SIN[::_BOUND_COARSE])
    radius = math.sqrt(float(_MAX(_SUM(centred * centred, axis=1))))
    h = math.pi / 2.0 / _BOUND_ANGLES
    coarse_bound = float(0.5 * _MIN(coarse) - radius * (h * _BOUND_COARSE) / 2.0)  # as _bound_and_radius's
    if coarse_bound + (_BOUND_COARSE - 1) * radius * h / 2.0 + _BOUND_ROUNDING_M <= tol_m:
        return False
    near = _NEAR_COARSE + int(coarse.argmin()) * _BOUND_COARSE  # (mod _BOUND_ANGLES: any full orientations will do)
    if float(0.5 * _MIN(_bound_terms(q, _BOUND_COS.take(near, mode="wrap"), _BOUND_SIN.take(near, mode="wrap")))
             - radius * h / 2.0) <= tol_m:
        return False
    return _lower_bound(pts, centre) > tol_m


def _offsets_at(thetas: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rectangles ``(theta, u0, u1, v0, v1)`` (A, 5) at fixed angles, each side put midway
    between the extreme coordinates of its members: the centres nearest to it (from the
    bounding box) and the centres nearest to its two corners (a minimax fit per side); and the
    centres of frame ``q`` (:func:`~lgmcts.patterns.rectangle_polish.frame`) at those angles (2, n, A)."""
    p = rp.rotate(q, thetas)  # (u/v, centre, A)
    pu = p[0]
    vals = p.take(_AXIS_OF_SIDE, axis=0)  # (side, centre, A)
    lo, hi = _MIN(p, axis=1), _MAX(p, axis=1)
    off = np.empty((4, 1, len(thetas)))  # (side, 1, A): u0 u1 v0 v1
    off[0::2, 0], off[1::2, 0] = lo, hi
    cols = np.arange(len(thetas))
    for _ in range(_OFFSET_PASSES):  # members from the current sides, then the sides from the members
        dist = np.abs(vals - off)
        member = dist == _MIN(dist, axis=0, keepdims=True)
        # (corner, A): the centre nearest to each corner (squared offsets from its u side plus its v side)
        sq = dist * dist
        near = (sq[:2, None] + sq[None, 2:]).reshape(4, len(pu), len(thetas)).argmin(axis=1).take(rp.UV_CORNER, axis=0)
        member[_CORNER_U_COL, near, cols] = True
        member[_CORNER_V_COL, near, cols] = True
        off = 0.5 * (_MAX(np.where(member, vals, -np.inf), axis=1, keepdims=True)
                     + _MIN(np.where(member, vals, np.inf), axis=1, keepdims=True))
    x = np.empty((len(thetas), 5))
    x[:, 0], x[:, 1:] = thetas, off[:, 0].T
    return x, p


def _refine(boxes: np.ndarray, order: np.ndarray, pts: np.ndarray, tol_m: float,
            q: np.ndarray | None = None) -> tuple[float, np.ndarray]:
    """The best rectangle found by a bounded search: :func:`~lgmcts.patterns.rectangle_polish.polish`
    from the ``_BOX_KEEP``
    best bounding boxes and the ``_SCAN_KEEP`` best rectangles with per-side minimax offsets
    (:func:`_offsets_at`) at those boxes' orientations and ``_SCAN_ANGLES`` evenly spaced ones;
    ``q``: ``rectangle_polish.frame(pts)``, if the caller has it."""
    if q is None:
        q = rp.frame(pts)
    kept = boxes[order[:_BOX_KEEP]]
    thetas = np.concatenate((kept[:, 0], _SCAN_THETAS))
    scan, p = _offsets_at(thetas, q)
    x = np.concatenate((kept, scan))
    p = np.concatenate((p[:, :, :len(kept)], p), axis=2)  # the kept boxes' frames lead the scan's
    f = rp.scores(x, pts, p, min_side_m=RECT_MIN_SIDE_M)  # the kept boxes and the scan in one batch
    top = len(kept) + f[len(kept):].argsort(kind="stable")[:_SCAN_KEEP]
    starts = np.concatenate((_KEPT[:len(kept)], top))
    return rp.polish(x.take(starts, axis=0), f.take(starts), pts, tol_m, p.take(starts, axis=2),
                     min_side_m=RECT_MIN_SIDE_M, q=q)


def _distinct(pts: np.ndarray) -> np.ndarray:
    """``pts`` without rows equal to an earlier row (stacked members share a centre), in order."""
    rows = pts.tolist()
    keep = [i for i, r in enumerate(rows) if r not in rows[:i]]
    return pts if len(keep) == len(rows) else pts[keep]


def fit_rectangle(points, tol_m: float = RECT_TOL_M) -> RectangleFit:
    """The rectangle minimising (approximately) the worst boundary/corner distance of ``points`` (n, 2), n >= 1.

    Bounded and deterministic: bounding boxes at the candidate orientations first; a best box
    within ``tol_m`` or worse than ``_POLISH_FACTOR * tol_m`` is the answer (a clear pass or a
    clear failure); so is the box when :func:`_lower_bound` (:func:`_bound_exceeds`) shows that no rectangle can score
    within ``tol_m`` (asked only when the box scores above ``_BOUND_BOX_RATIO * tol_m``; below, the
    bound, at most half the box's score, cannot). Otherwise :func:`_refine` searches; its
    result replaces the box if it scores lower. Every returned score is measured on the
    returned rectangle, so a passing fit is a witness.

    >>> fit = fit_rectangle([[0.4, -0.1], [0.6, -0.1], [0.6, 0.1], [0.4, 0.1]])
    >>> [round(v, 6) for v in fit.sides], round(fit.score, 9)
    ([0.2, 0.2], 0.0)
    """
    world = np.asarray(points, dtype=float).reshape(-1, 2)
    origin = _mean(world)
    pts = world - origin  # rotations about the centroid: the orientation does not move the rectangle
    distinct = _distinct(pts)  # the scores take maxima and minima over centres: a repeated centre changes none
    q = rp.frame(distinct)
    boxes, scores = _boxes_at(_candidate_angles(pts), q)
    order = scores.argsort(kind="stable")
    best_f, best = float(scores[order[0]]), boxes[order[0]]
    if tol_m < best_f <= _POLISH_FACTOR * tol_m and not (
            best_f > _BOUND_BOX_RATIO * tol_m - _BOUND_ROUNDING_M and _bound_exceeds(distinct, _mean(pts), tol_m)):
        f, x = _refine(boxes, order, distinct, tol_m, q)
        if f < best_f:
            best_f, best = f, x
    boundary, gaps, nearest, _, _ = _measure(best, pts)
    theta, u0, u1, v0, v1 = best.tolist()
    c, s = math.cos(theta), math.sin(theta)
    ox, oy = origin.tolist()
    corners = np.array([[u * c - v * s + ox, u * s + v * c + oy] for u, v in ((u0, v0), (u1, v0), (u1, v1), (u0, v1))])
    return RectangleFit(corners, theta, (u1 - u0, v1 - v0), boundary, gaps, nearest,
                        max(float(_MAX(boundary)), float(_MAX(gaps))))


def check_rectangle(goal: Goal, scene: Scene, tol_m: float = RECT_TOL_M) -> CheckResult:
    """Centres on a rectangle's boundary (within ``tol_m``) with a centre at each corner."""
    pts = member_centres(goal, scene)
    if len(pts) < 4:
        return CheckResult(False, f"a rectangle needs at least 4 objects, the goal has {len(pts)}", {})
    fit = fit_rectangle(pts, tol_m)
    metrics = {"score_m": fit.score, "sides_m": list(fit.sides), "angle_rad": fit.angle,
               "max_boundary_m": float(_MAX(fit.boundary)), "max_corner_gap_m": float(_MAX(fit.corner_gaps))}
    if min(fit.sides) < RECT_MIN_SIDE_M - 1e-9:
        return CheckResult(False, f"the centres span only {min(fit.sides):.4f} m across; a rectangle needs sides "
                                  f"of at least {RECT_MIN_SIDE_M:.3f} m", metrics)
    worst = int(fit.boundary.argmax())
    corner = int(fit.corner_gaps.argmax())
    if fit.boundary[worst] > tol_m and fit.boundary[worst] >= fit.corner_gaps[corner]:
        return CheckResult(False, f"object {goal.objects[worst]} is {fit.boundary[worst]:.4f} m from the boundary "
                                  f"of the best-fitting rectangle (tolerance {tol_m:.3f} m)", metrics)
    if fit.corner_gaps[corner] > tol_m:
        cx, cy = fit.corners[corner]
        return CheckResult(False, f"no object is within {tol_m:.3f} m of the rectangle corner at "
                                  f"({cx:.3f}, {cy:.3f}); the nearest, object {goal.objects[int(fit.nearest[corner])]}, "
                                  f"is {fit.corner_gaps[corner]:.4f} m away", metrics)
    return CheckResult(True, "", metrics)
