"""Exact placement bookkeeping for the generators: footprints at poses, free-pose sampling, stacks that stand.

A :class:`Layout` is the set of footprints already placed on one table (a start or a
target arrangement); generators ask it whether a footprint fits and for random free poses.
Checks are exact (shapely polygons, the same tolerances as the scene validation).
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import Point, Polygon

from lgmcts.errors import BenchmarkError
from lgmcts.scene.geometry import footprint_at, footprint_inside, overlaps
from lgmcts.scene.model import Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Shape, bounding_radius

FREE_POSE_TRIES = 300  # random draws before a free-pose search gives up
CIRCLE_MIN_RADIUS_M = 0.06  # ground-truth circles are at least this large (the check needs 0.04 m)


class Layout:
    """Footprints placed on one table, keyed by draft object index.

    Mutable bookkeeping used only inside a generator call (never shared).
    """

    def __init__(self, workspace: Workspace) -> None:
        self.workspace = workspace
        self.polys: dict[int, Polygon] = {}

    def fits(self, poly: Polygon, ignore: tuple[int, ...] = ()) -> bool:
        """Inside the workspace and overlapping no placed footprint (except ``ignore``)."""
        if not footprint_inside(self.workspace, poly):
            return False
        others = [other for k, other in self.polys.items() if k not in ignore]
        return not overlaps(poly, others).any()

    def hits(self, poly: Polygon) -> list[int]:
        """Keys of placed footprints that ``poly`` overlaps."""
        keys = list(self.polys)
        return [k for k, h in zip(keys, overlaps(poly, [self.polys[k] for k in keys])) if h]

    def add(self, key: int, poly: Polygon) -> None:
        self.polys[key] = poly

    def random_free_pose(self, shape: Shape, rng: np.random.Generator, *, margin_m: float = 0.0) -> Pose2D | None:
        """A uniformly random pose where ``shape`` fits, or None after ``FREE_POSE_TRIES`` draws.

        ``margin_m`` keeps the footprint's bounding circle this far from every placed footprint.
        """
        ws, r = self.workspace, bounding_radius(shape)
        for _ in range(FREE_POSE_TRIES):
            pose = Pose2D(float(rng.uniform(ws.x[0] + r, ws.x[1] - r)), float(rng.uniform(ws.y[0] + r, ws.y[1] - r)),
                          float(rng.uniform(-math.pi, math.pi)))
            poly = footprint_at(shape, pose)
            if margin_m > 0.0:
                poly_test = poly.buffer(margin_m)
                if not footprint_inside(ws, poly) or self.hits(poly_test):
                    continue
                return pose
            if self.fits(poly):
                return pose
        return None


def pattern_offsets(pattern: str, radii: list[float], rng: np.random.Generator,
                    gap_m: tuple[float, float]) -> list[tuple[float, float, float]]:
    """Member positions ``(dx, dy)`` (m) and tangent yaw (rad) relative to the pattern centre.

    Neighbours are spaced by their bounding radii plus a gap drawn from ``gap_m``, so
    members never overlap at any yaw. Lines run along +x; circles are centred on the origin
    with at least ``CIRCLE_MIN_RADIUS_M``; rectangles put the corners first, then (n = 5, 6)
    midpoints of the long sides.
    """
    n = len(radii)
    gaps = rng.uniform(*gap_m, size=n + 1)
    if pattern == "line":
        s = [0.0]
        for k in range(1, n):
            s.append(s[-1] + radii[k - 1] + radii[k] + gaps[k])
        mid = (s[0] + s[-1]) / 2.0
        return [(v - mid, 0.0, 0.0) for v in s]
    if pattern == "circle":
        need = max((radii[k] + radii[(k + 1) % n] + gaps[k]) / (2.0 * math.sin(math.pi / n)) for k in range(n))
        radius = max(need, CIRCLE_MIN_RADIUS_M) * float(rng.uniform(1.0, 1.25))
        return [(radius * math.cos(2 * math.pi * k / n), radius * math.sin(2 * math.pi * k / n),
                 2 * math.pi * k / n + math.pi / 2) for k in range(n)]
    if pattern != "rectangle":
        raise BenchmarkError(f"no ground-truth layout for pattern {pattern!r}.",
                             remedy="Generators lay out only line, circle and rectangle goals; place others explicitly.")
    r = max(radii)
    short = 2 * r + float(rng.uniform(*gap_m))
    long_min = (4 * r + 2 * float(rng.uniform(*gap_m))) if n > 4 else short
    w = max(long_min, short) * float(rng.uniform(1.0, 1.4))
    h = short * float(rng.uniform(1.0, 1.3))
    pts = [(-w / 2, -h / 2, 0.0), (w / 2, -h / 2, 0.0), (w / 2, h / 2, 0.0), (-w / 2, h / 2, 0.0)]
    mids = [(0.0, -h / 2, 0.0), (0.0, h / 2, 0.0)]
    if rng.random() < 0.5:
        mids = mids[::-1]
    return (pts + mids)[:n]


def place_pattern(pattern: str, shapes: list[Shape], keys: list[int], layout: Layout, rng: np.random.Generator, *,
                  gap_m: tuple[float, float], tries: int) -> list[Pose2D] | None:
    """Place a line, circle or rectangle of ``shapes`` at a random spot, rotation and size.

    On success the footprints are added to ``layout`` under ``keys`` and the poses returned;
    None when ``tries`` random placements all left the table or hit placed footprints.
    """
    radii = [bounding_radius(s) for s in shapes]
    ws = layout.workspace
    for _ in range(tries):
        offsets = pattern_offsets(pattern, radii, rng, gap_m)
        theta = float(rng.uniform(-math.pi, math.pi))
        c, s = math.cos(theta), math.sin(theta)
        cx, cy = float(rng.uniform(*ws.x)), float(rng.uniform(*ws.y))
        poses = [Pose2D(float(cx + c * dx - s * dy), float(cy + s * dx + c * dy), float(theta + yaw))
                 for dx, dy, yaw in offsets]
        polys = [footprint_at(shape, p) for shape, p in zip(shapes, poses)]
        if all(layout.fits(p) for p in polys) and not _mutual_overlap(polys):
            for k, poly in zip(keys, polys):
                layout.add(k, poly)
            return poses
    return None


def _mutual_overlap(polys: list[Polygon]) -> bool:
    return any(overlaps(polys[a], polys[a + 1:]).any() for a in range(len(polys) - 1))


# ---- stacks that stand ------------------------------------------------------------------------

def centred_on(shape: Shape, base_poly: Polygon, rng: np.random.Generator, *, offset_m: float) -> Pose2D:
    """A random-yaw pose of ``shape`` whose footprint centroid (a prism's centre of mass) sits over
    the centroid of ``base_poly``, within ``offset_m`` (m) in x and y. Draws the yaw, then the offsets.

    >>> from shapely.geometry import box
    >>> from lgmcts.scene.shapes import Box
    >>> p = centred_on(Box((0.02, 0.02, 0.02)), box(0.4, 0.0, 0.44, 0.04), np.random.default_rng(0), offset_m=0.0)
    >>> round(p.x, 6), round(p.y, 6)
    (0.42, 0.02)
    """
    yaw = float(rng.uniform(-math.pi, math.pi))
    c_local = shape.footprint.centroid
    c, s = math.cos(yaw), math.sin(yaw)
    gx = base_poly.centroid.x + float(rng.uniform(-offset_m, offset_m))
    gy = base_poly.centroid.y + float(rng.uniform(-offset_m, offset_m))
    return Pose2D(gx - (c * c_local.x - s * c_local.y), gy - (s * c_local.x + c * c_local.y), yaw)


def supported(top_poly: Polygon, base_poly: Polygon, com: Point, *, margin_m: float) -> bool:
    """The centre of mass ``com`` lies inside the convex hull of the contact region of ``top_poly``
    on ``base_poly``, at least ``margin_m`` (m) inside it."""
    contact = top_poly.intersection(base_poly).convex_hull.buffer(-margin_m)
    return contact.contains(com)


def stack_stands(polys: list[Polygon], *, margin_m: float) -> bool:
    """Whether a stack of equal-height, equal-density footprints stands: ``polys`` bottom first;
    at every contact the centre of mass of everything above it (area-weighted centroids) is
    :func:`supported` by the footprint below, checked from the top down.

    >>> from shapely.geometry import box
    >>> base = box(0.0, 0.0, 0.04, 0.04)
    >>> stack_stands([base, box(0.005, 0.005, 0.035, 0.035)], margin_m=0.004)
    True
    >>> stack_stands([base, box(0.03, 0.0, 0.07, 0.04)], margin_m=0.004)  # its centre is off the base
    False
    """
    for i in range(len(polys) - 1, 0, -1):
        upper = polys[i:]
        if len(upper) == 1:
            com = upper[0].centroid
        else:
            area = sum(p.area for p in upper)
            com = Point(sum(p.centroid.x * p.area for p in upper) / area, sum(p.centroid.y * p.area for p in upper) / area)
        if not supported(polys[i], polys[i - 1], com, margin_m=margin_m):
            return False
    return True
