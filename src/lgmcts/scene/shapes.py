"""Object shapes and their footprints in the object frame.

A footprint is the shape's outline projected on the table, as a shapely polygon in the
object frame (metres). Shapes are immutable values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Union

import numpy as np
import shapely
from shapely.geometry import Polygon

CYLINDER_SEGMENTS = 32  # polygon sides used for a cylinder's footprint


@dataclass(frozen=True)
class Box:
    """A box with full extents ``size = (sx, sy, sz)`` (m) along the object axes."""

    size: tuple[float, float, float]
    type: str = "box"

    @property
    def height(self) -> float:
        return self.size[2]

    @cached_property
    def footprint(self) -> Polygon:
        hx, hy = self.size[0] / 2.0, self.size[1] / 2.0
        return Polygon([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)])

    def to_dict(self) -> dict:
        return {"type": "box", "size": list(self.size)}


@dataclass(frozen=True)
class Cylinder:
    """An upright cylinder of ``radius`` and ``height`` (m)."""

    radius: float
    height: float
    type: str = "cylinder"

    @cached_property
    def footprint(self) -> Polygon:
        ang = np.linspace(0.0, 2.0 * math.pi, CYLINDER_SEGMENTS, endpoint=False)
        # Circumscribe the true circle so the polygon never under-reports contact.
        r = self.radius / math.cos(math.pi / CYLINDER_SEGMENTS)
        return Polygon(np.c_[r * np.cos(ang), r * np.sin(ang)])

    def to_dict(self) -> dict:
        return {"type": "cylinder", "radius": self.radius, "height": self.height}


@dataclass(frozen=True)
class Prism:
    """A vertical extrusion of ``polygon`` (counter-clockwise, object frame, m) by ``height``.

    The polygon may be non-convex but must be simple (no self-intersections).
    """

    polygon: tuple[tuple[float, float], ...]
    height: float
    type: str = "prism"

    @cached_property
    def footprint(self) -> Polygon:
        return Polygon(self.polygon)

    def to_dict(self) -> dict:
        return {"type": "prism", "polygon": [list(p) for p in self.polygon], "height": self.height}


Shape = Union[Box, Cylinder, Prism]


@lru_cache(maxsize=4096)
def footprint_vertices(shape: Shape) -> np.ndarray:
    """Footprint vertices ``(k, 2)`` in the object frame (m), without the closing repeat (read-only)."""
    v = np.asarray(shape.footprint.exterior.coords)[:-1]
    v.setflags(write=False)
    return v


@lru_cache(maxsize=4096)
def bounding_radius(shape: Shape) -> float:
    """Radius (m) of the smallest origin-centred circle containing the footprint (cached per shape)."""
    coords = np.asarray(shape.footprint.exterior.coords)
    return float(np.max(np.hypot(coords[:, 0], coords[:, 1])))


def is_valid_polygon(points) -> bool:
    """True when ``points`` form a simple polygon of positive area."""
    poly = Polygon(points)
    return bool(shapely.is_valid(poly)) and poly.area > 0.0


def __getattr__(name: str):
    # footprint_at lives in lgmcts.scene.geometry (which imports this module); kept importable from here
    if name == "footprint_at":
        from lgmcts.scene.geometry import footprint_at  # deferred: geometry imports this module
        return footprint_at
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
