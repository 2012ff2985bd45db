"""Split a simple polygon into few convex pieces (for MuJoCo's convex collision meshes).

MuJoCo collides each mesh geom through its convex hull, so a non-convex prism footprint
(an L, a star, a letter) is split into convex pieces and each piece becomes one extruded
mesh geom of the same body. The split is a constrained Delaunay triangulation followed by
Hertel-Mehlhorn greedy merging: neighbouring pieces are merged whenever their union stays
convex. The result covers the polygon exactly (no gaps, no overlaps) with at most four
times the optimal number of pieces.

>>> pieces = convex_pieces([(-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01),
...                         (-0.01, 0.02), (-0.02, 0.02)])
>>> len(pieces)
2
"""

from __future__ import annotations

import shapely
from shapely.geometry import Polygon

CONVEX_AREA_RTOL = 1e-9  # relative: a piece is convex when hull area - area < this * area
MIN_PIECE_AREA_M2 = 1e-10  # slivers smaller than this (0.0001 mm^2) are dropped


def is_convex(poly: Polygon) -> bool:
    """True when ``poly`` equals its convex hull (up to ``CONVEX_AREA_RTOL``)."""
    area = poly.area
    return poly.convex_hull.area - area <= CONVEX_AREA_RTOL * max(area, 1e-30)


def _ring(poly: Polygon) -> list[tuple[float, float]]:
    """Counter-clockwise vertices of ``poly`` without the closing repeat, collinear points removed."""
    poly = shapely.set_precision(poly, 0.0).simplify(0.0)
    poly = shapely.geometry.polygon.orient(poly, sign=1.0)
    return [(float(x), float(y)) for x, y in list(poly.exterior.coords)[:-1]]


def convex_pieces(polygon) -> list[list[tuple[float, float]]]:
    """Convex pieces covering a simple polygon, each as counter-clockwise ``(x, y)`` vertices.

    Args:
        polygon: vertices of a simple polygon (any orientation), or a shapely Polygon; metres
            in whatever frame the caller uses (the pieces are in the same frame).

    Returns:
        A list of pieces; a convex input comes back as a single piece.
    """
    poly = polygon if isinstance(polygon, Polygon) else Polygon(polygon)
    if is_convex(poly):
        return [_ring(poly)]
    tris = [t for t in shapely.get_parts(shapely.constrained_delaunay_triangles(poly))
            if t.area > MIN_PIECE_AREA_M2]
    pieces: list[Polygon] = list(tris)
    merged = True
    while merged:
        merged = False
        # Largest pieces first, so the greedy merge grows big convex regions.
        pieces.sort(key=lambda p: -p.area)
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                a, b = pieces[i], pieces[j]
                shared = a.boundary.intersection(b.boundary)
                if shared.length <= 1e-12:
                    continue  # they meet at a point at most: not neighbours
                union = shapely.union(a, b)
                if union.geom_type == "Polygon" and is_convex(union):
                    pieces[i] = union
                    del pieces[j]
                    merged = True
                    break
            if merged:
                break
    return [_ring(p) for p in pieces]
