"""Footprint extents along a direction, and the side-by-side yaw of elongated shapes.

Patterns that put objects next to each other (a row, a neighbour of an anchor) need how far
a footprint reaches along the direction that joins them, not its bounding radius: a fork
0.2 m long reaches 0.1 m along its long axis but only 0.012 m across it.

* :func:`half_extent` ``(shape, yaw, angle)``: the largest ``|v . u|`` (m) over the footprint
  vertices ``v`` (object origin at 0) at object yaw ``yaw`` (rad), ``u`` the unit vector at
  ``angle`` (rad). The footprint lies between the two lines perpendicular to ``u`` at that
  distance from the object's origin.
* :func:`side_by_side_offset` ``(shape)``: the yaw offset (rad) from a row's direction that
  puts the shape's narrow side along the row: ``pi / 2`` when the footprint is more than
  ``ELONGATION_RATIO`` times longer along its object x axis than along y (a fork, a phone
  along x), else ``0``. A member of a row at yaw ``direction + offset`` reaches
  :func:`along_extent` along the row and :func:`across_extent` across it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from lgmcts.scene.shapes import Shape, footprint_vertices

ELONGATION_RATIO = 1.2  # a footprint longer than this ratio along x than y is turned side-on in rows


def half_extent(shape: Shape, yaw: float, angle: float) -> float:
    """Largest distance (m) of the footprint from the object's origin along direction ``angle``."""
    v = footprint_vertices(shape)
    a = angle - yaw
    return float(np.max(np.abs(v[:, 0] * math.cos(a) + v[:, 1] * math.sin(a))))


def half_extents_at(shape: Shape, yaw: float, angles: np.ndarray) -> np.ndarray:
    """:func:`half_extent` for an array of directions (rad), same shape as ``angles``."""
    v = footprint_vertices(shape)
    a = np.asarray(angles, dtype=float) - yaw
    flat = a.reshape(1, -1)
    c, s = np.cos(flat), np.sin(flat)
    # vertices along the first axis and directions contiguous along the last: the same products,
    # about 3x faster than broadcasting a short vertex axis innermost
    out = np.max(np.abs(v[:, 0:1] * c + v[:, 1:2] * s), axis=0)
    return out.reshape(a.shape)


@lru_cache(maxsize=4096)
def _axis_extents(shape: Shape) -> tuple[float, float]:
    v = footprint_vertices(shape)
    return float(np.max(np.abs(v[:, 0]))), float(np.max(np.abs(v[:, 1])))


def is_elongated(shape: Shape) -> bool:
    """The footprint reaches more than ``ELONGATION_RATIO`` times farther along x than along y."""
    hx, hy = _axis_extents(shape)
    return hx > ELONGATION_RATIO * hy


def side_by_side_offset(shape: Shape) -> float:
    """Yaw offset (rad, ``0`` or ``pi / 2``) from a row's direction for ``shape`` (module docstring)."""
    return math.pi / 2.0 if is_elongated(shape) else 0.0


def along_extent(shape: Shape) -> float:
    """Half-extent (m) along a row of a member at yaw ``direction + side_by_side_offset``."""
    hx, hy = _axis_extents(shape)
    return hy if is_elongated(shape) else hx


def across_extent(shape: Shape) -> float:
    """Half-extent (m) across a row of a member at yaw ``direction + side_by_side_offset``."""
    hx, hy = _axis_extents(shape)
    return hx if is_elongated(shape) else hy
