"""Colour names from pixels, and object names from shape and size.

Colour: the paper's real system names colours with an HSV detector; we match in CIELAB, a
perceptual space where distances follow what people see, against the palette of the 14
colours our object catalogues use (``PALETTE_NAMES``: red, green, blue, yellow, purple, orange,
pink, cyan, brown, white, gray, olive, black, silver), each as the model renders it: its RGBA in
:data:`lgmcts.physics.model.COLOR_RGBA` (sRGB) brightened by
``RENDER_GAIN`` (the measured brightness of a top face under the model's lights) and clipped,
converted to CIELAB. Lightness counts half (``L_WEIGHT``): lighting changes it most. An
object's colour is the median CIELAB of its top-face pixels.

Names: a catalogue outline's name when the footprint matched one ("star"); otherwise from
the shape and size, by the nearest category of :data:`lgmcts.bench.objects.HOUSEHOLD`
(plate, bowl, cup, ..., fork, box) in log-size, or a kitting "disc" / "square" for flat
18 mm parts, or a "block" for a small box about as tall as it is wide. A flat kitting
cylinder with a hole through its middle (seen in the height map:
:func:`lgmcts.perception.segment.centre_hole`) is a "ring", without one a "disc"; when the
centre is covered by an object on top, the hole cannot be seen and the name is "disc" (the
perception result warns). Names in a labels file override all this.

>>> color_name(np.array([48.0, 65.0, 45.0]))
'red'
>>> shape_name(Cylinder(0.1, 0.018))
'plate'
>>> shape_name(Cylinder(0.02, 0.018)), shape_name(Cylinder(0.02, 0.018), hole=True)
('disc', 'ring')
"""

from __future__ import annotations

import math
from functools import lru_cache

import cv2
import numpy as np

from lgmcts.scene.catalogue import ELGR_COLORS, ELGR_HEIGHT_M, HOUSEHOLD, HOUSEHOLD_COLORS
from lgmcts.physics.model import COLOR_RGBA
from lgmcts.scene.shapes import Box, Cylinder, Shape

PALETTE_NAMES = tuple(dict.fromkeys(ELGR_COLORS + HOUSEHOLD_COLORS))  # 14 colours
RENDER_GAIN = 1.08  # measured: the rendered table top is 8 % brighter than its RGBA (226, 204, 166 vs 209, 189, 153)
L_WEIGHT = 0.5
LIGHT_RANGE = (0.8, 1.25)  # the local light relative to the table's typical one is taken within this
COLOR_MARGIN = 2.0  # weighted CIELAB: a second colour this close to the nearest is within the noise
KITTING_HEIGHT_TOL_M = 0.005  # flat parts: height within this of 18 mm
KITTING_MAX_ACROSS_M = 0.065
SQUARE_MIN_RATIO = 0.8  # a flat kitting box is a "square" when its short side is at least this share of its long one
BLOCK_MAX_SIDE_M = 0.065  # a small box about as tall as wide is a "block" (a toy cube)
BLOCK_MIN_RATIO = 0.6


def palette(light: float = 1.0) -> dict[str, np.ndarray]:
    """Colour name -> CIELAB (L 0..100) of its rendered appearance, for the colours of our
    object catalogues (``PALETTE_NAMES``), after colour balance, where the model's light is
    ``light`` times its typical brightness: the render clips at full scale *before* the balance
    divides the light out, so a colour clipped there (white: 0.95 x 1.08 > 1) looks darker by
    ``1 / light`` after it (dev task 54: a white letter T where the table is 11 % brighter than
    usual, balanced to L 90, nearer the plain palette's silver than its white)."""
    return _palette(round(min(max(float(light), LIGHT_RANGE[0]), LIGHT_RANGE[1]), 2))


@lru_cache(maxsize=64)
def _palette(light: float) -> dict[str, np.ndarray]:
    names = list(PALETTE_NAMES)
    rgb = np.array([[np.clip(np.asarray(COLOR_RGBA[n][:3]) * RENDER_GAIN * light, 0.0, 1.0) / light
                     for n in names]], np.float32)
    lab = cv2.cvtColor(np.clip(rgb, 0.0, 1.0), cv2.COLOR_RGB2Lab)[0]
    return dict(zip(names, lab))


def color_distances(lab: np.ndarray, *, light: float = 1.0) -> dict[str, float]:
    """Weighted CIELAB distance of ``lab`` (3,) to every palette colour (:func:`palette`)."""
    out = {}
    for name, ref in palette(light).items():
        d = np.asarray(lab, dtype=float) - ref
        out[name] = float(math.sqrt((L_WEIGHT * d[0]) ** 2 + d[1] ** 2 + d[2] ** 2))
    return out


def color_name(lab: np.ndarray, *, light: float = 1.0) -> str:
    """The nearest palette colour of a CIELAB colour (3,) seen where the light is ``light``
    times its typical brightness."""
    d = color_distances(lab, light=light)
    return min(d, key=d.get)


def color_rival(lab: np.ndarray, *, light: float = 1.0) -> tuple[str, float] | None:
    """The second-nearest palette colour and how much farther it is than the nearest, when
    that is under ``COLOR_MARGIN`` (the two lie within the noise of the light estimate), else
    None.

    >>> color_rival(np.array([100.0, 0.0, 0.0])) is None
    True
    """
    d = sorted(color_distances(lab, light=light).items(), key=lambda kv: kv[1])
    gap = d[1][1] - d[0][1]
    return (d[1][0], gap) if gap < COLOR_MARGIN else None


def _log_distance(value: float, lo: float, hi: float) -> float:
    """0 inside [lo, hi], else the log-ratio to the nearest end."""
    if value < lo:
        return math.log(lo / value)
    if value > hi:
        return math.log(value / hi)
    return 0.0


def box_has_name(shape: Box) -> bool:
    """Whether a box of this size is one of our categories: False for a flat part of kitting
    height and size (18 mm tall, at most 65 mm across) that is not square (its short side under
    0.8 of its long one): no kitting part is such a box (the kitting square is square, and blocks
    and household boxes are far taller), so it is a kitting outline (a diamond, a letter E) whose
    box happened to fit its noisy view about as well.

    >>> box_has_name(Box((0.04, 0.038, 0.018))), box_has_name(Box((0.04, 0.025, 0.018)))
    (True, False)
    >>> box_has_name(Box((0.05, 0.03, 0.04)))  # a block
    True
    """
    sx, sy = sorted(shape.size[:2], reverse=True)
    flat = abs(shape.height - ELGR_HEIGHT_M) <= KITTING_HEIGHT_TOL_M and sx <= KITTING_MAX_ACROSS_M
    return not flat or sy >= SQUARE_MIN_RATIO * sx


def shape_name(shape: Shape, *, hole: bool = False) -> str:
    """A category name from the shape and size alone (see the module docstring); ``hole``: a
    hole was seen through the middle of a cylinder."""
    h = shape.height
    if isinstance(shape, Cylinder):
        if abs(h - ELGR_HEIGHT_M) <= KITTING_HEIGHT_TOL_M and 2 * shape.radius <= KITTING_MAX_ACROSS_M:
            return "ring" if hole else "disc"
        dims = (shape.radius, h)
        kinds = [k for k in HOUSEHOLD.values() if k.kind == "cylinder"]
    elif isinstance(shape, Box):
        sx, sy = sorted(shape.size[:2], reverse=True)
        if (abs(h - ELGR_HEIGHT_M) <= KITTING_HEIGHT_TOL_M and sx <= KITTING_MAX_ACROSS_M
                and sy >= SQUARE_MIN_RATIO * sx):
            return "square"
        if sx <= BLOCK_MAX_SIDE_M and min(sy, h) >= BLOCK_MIN_RATIO * max(sx, h):
            return "block"
        dims = (sx, sy, h)
        kinds = [k for k in HOUSEHOLD.values() if k.kind == "box"]
    else:
        return "object"
    best, best_d = "object", float("inf")
    for k in kinds:
        d = sum(_log_distance(v, lo, hi) ** 2 + 1e-3 * math.log(v / math.sqrt(lo * hi)) ** 2
                for v, (lo, hi) in zip(dims, k.dims))  # overlapping ranges: the nearer centre
        if d < best_d:
            best, best_d = k.name, d
    return best
