"""The lower members of stacks: objects seen only around what rests on them.

An object with others on it shows the camera a ring (its top around the upper object's base,
and its side walls), often only the near half of it: the far side lies in the shadow of the
upper object. Fitted to that ring alone, the footprint is too small, off centre, or not fitted
at all (a thin rim scores under the fit threshold). What the camera tells is more than the
ring: the part under the upper object is certainly the lower object's (it rests on it), and
the part hidden behind it is unknown, neither object nor table.

:func:`resting_on` picks, of the higher segments near a segment, those that rest on it (most of
their region lies within the hull of its visible ring); :func:`fit_lower` fits the ring, with
the regions of what rests on it filled in as observed and the unseen cells next to it left
unknown, so the outline's size comes from the visible outer edges.

:func:`resting_place` names what an object rests on when the support found under its centre is
not the whole story: solids do not interpenetrate, so a lower object its footprint overlaps beyond
a fit error, reaching up to where its walls end, holds it (a middle member fitted off centre, or a
support seen only as a crescent in front of it).
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import shapely
from shapely.geometry import MultiPoint

from lgmcts.perception.fit import RASTER_M, FootprintFit, fit_footprint, observed_raster
from lgmcts.perception.segment import HEIGHT_STEP_M
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Cylinder

REST_SHARE = 0.5  # of a higher segment's region within the lower one's visible hull: it rests on it
REST_REACH_M = 0.003  # the hull is grown by this much (the ring's inner edge is the upper object's wall)
MIN_RING_POINTS = 10
EDGE_CLEAR_PX = 3  # outline pixels this close (1 mm raster) to the unknown part are not the object's edge
MIN_EDGE_SPAN_DEG = 110.0  # a circle through less of the visible edge is not trusted
MAX_GROW_M = 0.008  # the circle through the edges may be this much wider than the region fitted
IOU_GIVE_UP = 0.02
OUTER_BIN_DEG = 3.0  # sectors about the centre in which the outermost visible points are the edge
OUTER_PERCENTILE = 100  # of the radii in a sector: its outermost point (as the convex hull of a loose object)
OUTER_MIN_POINTS = 4
RIM_BAND_M = 0.01  # a lower member's visible rim lies within this of what rests on it (its inset is 4 mm or more)
RIM_MIN_SHARE = 0.8  # of a segment's region within RIM_BAND_M of higher ones: it is their support's rim
WALL_REST_TOL_M = 0.004  # an object's walls ending above the table rest on a lower one whose top is at most this below


def resting_on(xy: np.ndarray, higher: list, reach_m: float) -> list:
    """The regions among ``higher`` (shapely polygons of the segments higher than this one) that
    rest on the object whose visible points are ``xy`` (N, 2), directly or on one another: a
    region within ``reach_m`` of the object or of one already found, at least ``REST_SHARE``
    of which lies within the convex hull of ``xy`` and the regions found (grown by
    ``REST_REACH_M``)."""
    if len(xy) < 3 or not higher:
        return []
    near = MultiPoint(np.asarray(xy, dtype=np.float64)).convex_hull
    x0, y0, x1, y1 = near.bounds
    todo = [g for g in higher if g is not None and g.area > 0]
    found: list = []
    while todo:
        # regions whose bounds are off the hull's cannot have REST_SHARE of their area inside it
        cand = [g for g in todo if g.bounds[0] < x1 + REST_REACH_M and g.bounds[2] > x0 - REST_REACH_M
                and g.bounds[1] < y1 + REST_REACH_M and g.bounds[3] > y0 - REST_REACH_M]
        if not cand:
            break
        hull = shapely.union_all([near] + found).convex_hull.buffer(REST_REACH_M, quad_segs=2)
        reached = shapely.union_all([near] + found)
        new = [g for g in cand if g.distance(reached) < reach_m and g.intersection(hull).area >= REST_SHARE * g.area]
        if not new:
            break
        found += new
        todo = [g for g in todo if not any(g is n for n in new)]
        x0, y0, x1, y1 = hull.bounds
    return found


def rim_of(region, higher: list, band_m: float = RIM_BAND_M) -> list:
    """The regions among ``higher`` (shapely polygons of the segments higher than this one,
    touching it) whose support ``region`` may be when it is too little to fit on its own: the
    visible rim of a bowl under a plate a little narrower than it (4 mm wide, often only the
    arc on the camera's side), which :func:`resting_on` does not find because the arc's hull
    holds little of the plate. ``region`` hugs them: at least ``RIM_MIN_SHARE`` of its area
    lies within ``band_m`` of their union; they are returned, else ``[]``.

    >>> from shapely.geometry import Point
    >>> plate = Point(0, 0).buffer(0.072)
    >>> arc = Point(0, 0).buffer(0.076).difference(plate).intersection(Point(-0.07, 0).buffer(0.03))
    >>> len(rim_of(arc, [plate])), len(rim_of(Point(-0.1, 0).buffer(0.02), [plate]))
    (1, 0)
    """
    cand = [g for g in higher if g is not None and not g.is_empty]
    if region is None or region.is_empty or not cand or region.area <= 0:
        return []
    band = shapely.union_all(cand).buffer(band_m, quad_segs=4)
    return cand if region.intersection(band).area >= RIM_MIN_SHARE * region.area else []


def fit_lower(xy: np.ndarray, *, spacing_m: float, upper, unknown=None) -> FootprintFit | None:
    """The footprint of an object whose visible points are ``xy`` (N, 2, world m) with
    ``upper`` (a shapely geometry: what rests on it) on top: the region under ``upper`` counts
    as observed (it is the lower object's), ``unknown`` (the unseen cells near it) is not
    penalised; the outline next to ``upper`` is not the object's edge, so it does not judge
    corners (it is passed as ``covered``). A circle is then refitted through the visible edge
    (:func:`_circle_from_edges`). None when no model fits (see
    :func:`lgmcts.perception.fit.fit_footprint`).

    >>> from shapely.geometry import Point
    >>> ang, r = np.meshgrid(np.linspace(0, 2 * np.pi, 240), np.linspace(0.031, 0.0395, 6))
    >>> rim = np.c_[0.5 + (r * np.cos(ang)).ravel(), (r * np.sin(ang)).ravel()]  # a 4 cm disc around a 3 cm one
    >>> fit = fit_lower(rim, spacing_m=0.001, upper=Point(0.5, 0.0).buffer(0.03))
    >>> fit.kind, round(fit.shape.radius, 3)
    ('cylinder', 0.04)
    """
    if len(xy) < MIN_RING_POINTS:
        return None
    fill = _grid_points(upper)
    pts = np.vstack([np.asarray(xy, dtype=np.float64), fill]) if len(fill) else np.asarray(xy, dtype=np.float64)
    rest = unknown.difference(upper) if unknown is not None and not unknown.is_empty else None
    fit = fit_footprint(pts, spacing_m=spacing_m, unknown=rest, covered=upper)
    if fit is not None and fit.kind == "cylinder":
        fit = _circle_from_edges(fit, pts, spacing_m, rest, upper, seen=np.asarray(xy, dtype=np.float64))
    return fit


def supports_under(k: int, support: dict) -> list[int]:
    """The supports under object ``k`` (``support``: id -> id or None), nearest first."""
    out = []
    while (k := support.get(k)) is not None and k not in out:
        out.append(k)
    return out


def resting_place(i: int, base_m: float, order: list, top: dict, footprints: dict, min_overlap_m2: float) -> int | None:
    """The object ``i`` rests on when its base lies at least ``base_m`` above the table (where its
    side walls end, or above the support found for it): of ``order`` (ids), the highest one lower
    than ``i`` by ``HEIGHT_STEP_M`` (``top``: id -> top height, m) whose top reaches up to within
    ``WALL_REST_TOL_M`` of ``base_m`` and whose footprint (``footprints``: id -> shapely polygon)
    overlaps ``i``'s by more than ``min_overlap_m2`` (more than a fit error: two solids do not
    interpenetrate, so ``i`` lies on it). None: none.

    >>> from shapely.geometry import Point
    >>> fps = {0: Point(0, 0).buffer(0.02), 1: Point(0.012, 0).buffer(0.012), 2: Point(0.05, 0).buffer(0.01)}
    >>> resting_place(1, 0.015, [0, 1, 2], {0: 0.018, 1: 0.036, 2: 0.018}, fps, 60e-6)
    0
    >>> resting_place(1, 0.030, [0, 1, 2], {0: 0.018, 1: 0.036, 2: 0.018}, fps, 60e-6) is None
    True
    """
    fp = footprints[i]
    cand = [j for j in order if j != i and top[j] < top[i] - HEIGHT_STEP_M and top[j] >= base_m - WALL_REST_TOL_M
            and fp.intersects(footprints[j]) and fp.intersection(footprints[j]).area > min_overlap_m2]
    return max(cand, key=lambda j: top[j]) if cand else None


def _known_edge(r, upper) -> np.ndarray | None:
    """World points (K, 2) of the observed outline of raster ``r`` that border what the camera
    saw empty: not within ``EDGE_CLEAR_PX`` of the unknown part, nor of ``upper`` (the outline
    of what rests on the object is not the object's edge)."""
    cont = r.contour()
    if cont is None:
        return None
    px = cont[:, 0, :]
    k = 2 * EDGE_CLEAR_PX + 1
    blocked = r.unknown | r.rasterise(upper)
    near = cv2.dilate(blocked, np.ones((k, k), np.uint8))[px[:, 1], px[:, 0]] > 0
    return r.origin + (px[~near] + 0.5) * RASTER_M


def _circle_from_edges(fit: FootprintFit, pts: np.ndarray, spacing_m: float, unknown, upper,
                       seen: np.ndarray | None = None) -> FootprintFit:
    """The circle through the visible edge of a lower member (its far side, in the shadow of
    what rests on it, is not the edge): a least-squares circle through the known edge when it
    spans at least ``MIN_EDGE_SPAN_DEG`` around the fitted centre and the circle holds what was
    fitted (it only grows into the unknown part); else ``fit`` unchanged. With ``seen`` (the
    visible points, (N, 2)), the edge is that of the points themselves (:func:`_outer_points`:
    the raster's outline dips inside them where they thin out, next to the shadow)."""
    r = observed_raster(pts, spacing_m, unknown)
    edge = _known_edge(r, upper) if r is not None else None
    if edge is None or len(edge) < 12:
        return fit
    c0 = np.array([fit.pose.x, fit.pose.y])
    ang = np.sort(np.arctan2(edge[:, 1] - c0[1], edge[:, 0] - c0[0]))
    gaps = np.diff(np.r_[ang, ang[0] + 2 * math.pi])
    if math.degrees(2 * math.pi - gaps.max()) < MIN_EDGE_SPAN_DEG:
        return fit
    a = np.c_[2 * edge, np.ones(len(edge))]
    (cx, cy, c), *_ = np.linalg.lstsq(a, (edge ** 2).sum(axis=1), rcond=None)
    rad = math.sqrt(max(c + cx * cx + cy * cy, 1e-12)) + RASTER_M / 2
    if seen is not None:
        for _ in range(2):  # the outer points about the centre found, then about theirs
            outer = _outer_points(seen, np.array([cx, cy]), edge)
            if len(outer) < 12:
                break
            a = np.c_[2 * outer, np.ones(len(outer))]
            (cx, cy, c), *_ = np.linalg.lstsq(a, (outer ** 2).sum(axis=1), rcond=None)
            rad = math.sqrt(max(c + cx * cx + cy * cy, 1e-12)) + spacing_m / 2
    if not (fit.shape.radius - 0.5 * RASTER_M <= rad <= fit.shape.radius + MAX_GROW_M):
        return fit
    t = np.linspace(0, 2 * math.pi, 72, endpoint=False)
    iou = float(r.ious(r.fill([np.c_[cx + rad * np.cos(t), cy + rad * np.sin(t)]]))[0])
    if iou < fit.iou - IOU_GIVE_UP:
        return fit
    return FootprintFit(Cylinder(rad, 1.0), Pose2D(float(cx), float(cy), 0.0), "cylinder", iou, fit.scores)


def _outer_points(xy: np.ndarray, centre: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """Per ``OUTER_BIN_DEG`` sector about ``centre`` that holds a point of the known ``edge``,
    the point of ``xy`` at the ``OUTER_PERCENTILE`` of the radii in that sector (the outermost
    samples, a stray reading or two aside), placed at that radius along the sector's middle."""
    d = xy - centre
    rad = np.hypot(d[:, 0], d[:, 1])
    n_bins = int(round(360 / OUTER_BIN_DEG))
    b = (np.floor((np.arctan2(d[:, 1], d[:, 0]) + math.pi) / (2 * math.pi) * n_bins).astype(np.int64)) % n_bins
    e = edge - centre
    known = np.zeros(n_bins, bool)
    known[(np.floor((np.arctan2(e[:, 1], e[:, 0]) + math.pi) / (2 * math.pi) * n_bins).astype(np.int64)) % n_bins] = True
    order = np.lexsort((rad, b))
    b_s, r_s = b[order], rad[order]
    starts = np.searchsorted(b_s, np.arange(n_bins))
    ends = np.searchsorted(b_s, np.arange(n_bins), side="right")
    out = []
    for k in np.flatnonzero(known & (ends - starts >= OUTER_MIN_POINTS)):
        rk = r_s[starts[k] + int(OUTER_PERCENTILE / 100 * (ends[k] - starts[k] - 1))]
        t = -math.pi + (k + 0.5) * 2 * math.pi / n_bins
        out.append((centre[0] + rk * math.cos(t), centre[1] + rk * math.sin(t)))
    return np.asarray(out).reshape(-1, 2)


def _grid_points(geom) -> np.ndarray:
    """Points on a ``RASTER_M`` grid inside ``geom`` (its boundary included, sampled)."""
    if geom is None or geom.is_empty:
        return np.zeros((0, 2))
    x0, y0, x1, y1 = geom.bounds
    gx, gy = np.meshgrid(np.arange(x0, x1 + RASTER_M, RASTER_M), np.arange(y0, y1 + RASTER_M, RASTER_M))
    cand = np.c_[gx.ravel(), gy.ravel()]
    inside = shapely.contains_xy(geom, cand[:, 0], cand[:, 1])
    return cand[inside]


__all__ = ["WALL_REST_TOL_M", "fit_lower", "resting_on", "resting_place", "rim_of", "supports_under"]
