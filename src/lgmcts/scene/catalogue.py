"""Object catalogues: the shapes, sizes and colours of the benchmark suites' objects.

They sit in the scene layer because perception fits the same outlines to what it sees;
:mod:`lgmcts.bench.objects` re-exports them for the generators.

Two catalogues:

* ``KITTING``: the flat kitting shapes of ``elgr-v1`` (VIMA-like), 16 kinds, each
  ``ELGR_ACROSS_M`` = 3.6 to 5.8 cm across (largest extent of the footprint) and
  ``ELGR_HEIGHT_M`` = 1.8 cm tall. Non-convex kinds (letters, heart, star, cross, L-block,
  flower) are prisms over simple counter-clockwise polygons; ring and disc are cylinders
  (no hole); square is a box.
* ``HOUSEHOLD``: the categories of ``structformer-v1`` (plates, bowls, cups, mugs, bottles,
  cans, utensils, boxes) with size ranges of the real objects, in metres.

Names are unambiguous for the instruction templates: the kitting shape "round" is called
``disc`` so that it never collides with the circle paraphrase "round".

>>> import numpy as np
>>> shape = kitting_shape("star", 0.05)
>>> round(max(shape.footprint.bounds[2] - shape.footprint.bounds[0],
...           shape.footprint.bounds[3] - shape.footprint.bounds[1]), 3)
0.05
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.ops import polylabel
from shapely.affinity import translate
from shapely.geometry import Point, Polygon
from shapely.geometry.polygon import orient

from lgmcts.errors import BenchmarkError
from lgmcts.scene.shapes import Box, Cylinder, Prism, Shape

ELGR_ACROSS_M = (0.036, 0.058)  # footprint extent range (m)
ELGR_HEIGHT_M = 0.018  # prism / cylinder height (m)
_MIN_ORIGIN_DEPTH = 0.08  # object origin at least this fraction of across_m inside the outline

ELGR_COLORS = ("red", "green", "blue", "yellow", "purple", "orange", "pink", "cyan", "brown", "white",
               "gray", "olive")


def _regular(n: int, phase: float = math.pi / 2) -> list[tuple[float, float]]:
    return [(math.cos(phase + 2 * math.pi * k / n), math.sin(phase + 2 * math.pi * k / n)) for k in range(n)]


def _star(points: int = 5, inner: float = 0.42) -> list[tuple[float, float]]:
    out = []
    for k in range(2 * points):
        r = 1.0 if k % 2 == 0 else inner
        a = math.pi / 2 + math.pi * k / points
        out.append((r * math.cos(a), r * math.sin(a)))
    return out


def _heart(n: int = 36) -> list[tuple[float, float]]:
    t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    x = 16 * np.sin(t) ** 3
    y = 13 * np.cos(t) - 5 * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t)
    return list(zip(x.tolist(), y.tolist()))


def _flower(n: int = 40, petals: int = 5) -> list[tuple[float, float]]:
    t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    r = 0.72 + 0.28 * np.cos(petals * t)
    return list(zip((r * np.cos(t)).tolist(), (r * np.sin(t)).tolist()))


# Unit outlines (any scale; normalised by kitting_shape). None: not a prism.
_OUTLINES: dict[str, list[tuple[float, float]] | None] = {
    "letter T": [(-0.17, -0.5), (0.17, -0.5), (0.17, 0.2), (0.5, 0.2), (0.5, 0.5), (-0.5, 0.5), (-0.5, 0.2),
                 (-0.17, 0.2)],
    "letter E": [(-0.35, -0.5), (0.35, -0.5), (0.35, -0.28), (-0.13, -0.28), (-0.13, -0.11), (0.25, -0.11),
                 (0.25, 0.11), (-0.13, 0.11), (-0.13, 0.28), (0.35, 0.28), (0.35, 0.5), (-0.35, 0.5)],
    "letter V": [(-0.5, 0.5), (-0.25, 0.5), (0.0, -0.12), (0.25, 0.5), (0.5, 0.5), (0.12, -0.5), (-0.12, -0.5)],
    "letter Z": [(-0.4, 0.5), (0.4, 0.5), (0.4, 0.3), (-0.1, -0.3), (0.4, -0.3), (0.4, -0.5), (-0.4, -0.5),
                 (-0.4, -0.3), (0.1, 0.3), (-0.4, 0.3)],
    "heart": _heart(),
    "star": _star(),
    "cross": [(-0.17, -0.5), (0.17, -0.5), (0.17, -0.17), (0.5, -0.17), (0.5, 0.17), (0.17, 0.17), (0.17, 0.5),
              (-0.17, 0.5), (-0.17, 0.17), (-0.5, 0.17), (-0.5, -0.17), (-0.17, -0.17)],
    "triangle": _regular(3),
    "pentagon": _regular(5),
    "hexagon": _regular(6, 0.0),
    "L-block": [(-0.5, -0.5), (0.5, -0.5), (0.5, -0.15), (-0.15, -0.15), (-0.15, 0.5), (-0.5, 0.5)],
    "flower": _flower(),
    "diamond": [(0.0, -0.5), (0.32, 0.0), (0.0, 0.5), (-0.32, 0.0)],
    "ring": None,
    "disc": None,
    "square": None,
}

# name -> plural used by the templates (None: only referred to in the singular).
KITTING: dict[str, str | None] = {
    "letter T": None, "letter E": None, "letter V": None, "letter Z": None,
    "heart": "hearts", "star": "stars", "cross": "crosses", "triangle": "triangles", "pentagon": "pentagons",
    "hexagon": "hexagons", "L-block": "L-blocks", "flower": "flowers", "diamond": "diamonds", "ring": "rings",
    "disc": "discs", "square": "squares",
}


def kitting_shape(name: str, across_m: float, height_m: float = ELGR_HEIGHT_M) -> Shape:
    """The shape of a kitting object ``across_m`` across (largest footprint extent, m).

    The outline is centred on its bounding-box centre (or, when that lies outside or near the
    edge of the outline, on its pole of inaccessibility) and scaled so that its larger
    bounding-box side equals ``across_m``; prisms are counter-clockwise and simple.
    """
    if name not in _OUTLINES:
        raise BenchmarkError(f"unknown kitting shape {name!r}.", remedy=f"Use one of {sorted(_OUTLINES)}.")
    outline = _OUTLINES[name]
    if name in ("ring", "disc"):
        return Cylinder(across_m / 2.0, height_m)
    if name == "square":
        return Box((across_m, across_m, height_m))
    pts = np.asarray(outline, dtype=float)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pts = (pts - (lo + hi) / 2.0) * (across_m / float(np.max(hi - lo)))
    poly = orient(Polygon(pts), sign=1.0)
    if poly.exterior.distance(Point(0.0, 0.0)) < _MIN_ORIGIN_DEPTH * across_m or not poly.contains(Point(0.0, 0.0)):
        # The object frame (grasp point) must lie well inside the footprint: use the pole of
        # inaccessibility for shapes like V and L whose box centre falls outside.
        pole = polylabel(poly, tolerance=across_m * 1e-3)
        poly = translate(poly, -pole.x, -pole.y)
    coords = [(round(float(x), 6), round(float(y), 6)) for x, y in list(poly.exterior.coords)[:-1]]
    return Prism(tuple(coords), height_m)


@dataclass(frozen=True)
class HouseholdKind:
    """A StructFormer-style object category with real size ranges (m).

    ``kind`` is "cylinder" (radius, height) or "box" (length x, width y, height z).
    ``stackable``: may appear in towers (flat enough to carry another object).
    """

    name: str
    plural: str
    kind: str
    dims: tuple[tuple[float, float], ...]
    stackable: bool = False


HOUSEHOLD: dict[str, HouseholdKind] = {k.name: k for k in (
    HouseholdKind("plate", "plates", "cylinder", ((0.085, 0.11), (0.015, 0.02)), stackable=True),
    HouseholdKind("bowl", "bowls", "cylinder", ((0.06, 0.08), (0.045, 0.065)), stackable=True),
    HouseholdKind("cup", "cups", "cylinder", ((0.035, 0.045), (0.08, 0.10))),
    HouseholdKind("mug", "mugs", "cylinder", ((0.04, 0.05), (0.09, 0.105))),
    HouseholdKind("bottle", "bottles", "cylinder", ((0.03, 0.04), (0.18, 0.25))),
    HouseholdKind("can", "cans", "cylinder", ((0.032, 0.034), (0.11, 0.123))),
    HouseholdKind("fork", "forks", "box", ((0.18, 0.2), (0.022, 0.028), (0.012, 0.015))),
    HouseholdKind("knife", "knives", "box", ((0.2, 0.23), (0.018, 0.024), (0.012, 0.015))),
    HouseholdKind("spoon", "spoons", "box", ((0.16, 0.19), (0.034, 0.042), (0.012, 0.015))),
    HouseholdKind("box", "boxes", "box", ((0.08, 0.15), (0.06, 0.11), (0.03, 0.06)), stackable=True),
)}

HOUSEHOLD_COLORS = ("white", "black", "gray", "red", "blue", "green", "yellow", "brown", "orange", "silver")
UTENSILS = ("fork", "knife", "spoon")


def household_shape(name: str, rng: np.random.Generator) -> Shape:
    """A random instance of household category ``name`` within its real size ranges."""
    kind = HOUSEHOLD[name]
    vals = [float(rng.uniform(lo, hi)) for lo, hi in kind.dims]
    vals = [round(v, 4) for v in vals]
    if kind.kind == "cylinder":
        return Cylinder(vals[0], vals[1])
    return Box((vals[0], vals[1], vals[2]))
