"""Closed-form fits of lines and circles to object centres (world frame, metres).

The success checks of ``line`` and ``circle`` judge residuals against these fits, so they
are deterministic and need no starting guess:

* :func:`fit_line` is the total-least-squares line (principal axis of the centred points).
* :func:`fit_circle` is the algebraic (Kasa) circle ``x^2 + y^2 + D x + E y + F = 0`` solved
  by linear least squares; collinear or coincident points return ``None`` instead of a
  circle of enormous radius.

>>> fit = fit_line([[0.0, 0.0], [1.0, 0.0], [2.0, 0.01]])
>>> round(float(fit.residuals.max()), 4)
0.0033
>>> round(fit_circle([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]).radius, 6)
1.0
>>> fit_circle([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]) is None
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lgmcts.errors import SceneError

# Points whose spread across their principal axis is below this fraction of the spread
# along it count as collinear for circle fitting (no finite circle is meaningful).
COLLINEAR_RATIO = 1e-6


@dataclass(frozen=True)
class LineFit:
    """A total-least-squares line.

    Attributes:
        point: a point on the line (the centroid), shape (2,), m.
        direction: unit direction, shape (2,).
        residuals: perpendicular distance of each input point, shape (n,), m.
    """

    point: np.ndarray
    direction: np.ndarray
    residuals: np.ndarray


@dataclass(frozen=True)
class CircleFit:
    """An algebraic circle fit.

    Attributes:
        centre: shape (2,), m.
        radius: m.
        residuals: ``| |p_i - centre| - radius |`` for each input point, shape (n,), m.
        angles: polar angle of each point about the centre, shape (n,), rad in (-pi, pi].
    """

    centre: np.ndarray
    radius: float
    residuals: np.ndarray
    angles: np.ndarray


def _as_points(points) -> np.ndarray:
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if not np.all(np.isfinite(pts)):
        raise SceneError(f"cannot fit a line or circle to non-finite centres {pts.tolist()}.",
                         remedy="Give every object a finite position (x, y in metres).")
    return pts


def fit_line(points) -> LineFit:
    """Total-least-squares line through ``points`` of shape (n, 2), n >= 1.

    The direction is the principal axis of the centred points, in closed form: the angle
    ``theta = atan2(2 s_xy, s_xx - s_yy) / 2`` of the 2 x 2 scatter matrix's larger eigenvector
    (in ``(-pi/2, pi/2]``); for a single point or coincident points it is +x and every residual
    is zero.
    """
    pts = _as_points(points)
    centroid = pts.mean(axis=0)
    centred = pts - centroid
    if len(pts) < 2 or not np.any(centred):
        direction = np.array([1.0, 0.0])
    else:
        x, y = centred[:, 0], centred[:, 1]
        theta = 0.5 * math.atan2(2.0 * float(x @ y), float(x @ x) - float(y @ y))
        direction = np.array([math.cos(theta), math.sin(theta)])
    normal = np.array([-direction[1], direction[0]])
    residuals = np.abs(centred @ normal)
    return LineFit(centroid, direction, residuals)


def fit_circle(points) -> CircleFit | None:
    """Algebraic least-squares circle through ``points`` of shape (n, 2), n >= 3.

    Returns None when fewer than 3 points are given or the points are (numerically)
    collinear or coincident, so callers can fail with a clear reason.
    """
    pts = _as_points(points)
    if len(pts) < 3:
        return None
    centroid = pts.mean(axis=0)
    centred = pts - centroid
    sv = np.linalg.svd(centred, compute_uv=False)
    if sv[0] <= 0.0 or sv[1] <= COLLINEAR_RATIO * sv[0]:
        return None
    # Solve in centred coordinates for conditioning: u^2 + v^2 + D u + E v + F = 0.
    a = np.c_[centred, np.ones(len(pts))]
    b = -(centred**2).sum(axis=1)
    (d, e, f), *_ = np.linalg.lstsq(a, b, rcond=None)
    centre_c = np.array([-d / 2.0, -e / 2.0])
    r2 = float(centre_c @ centre_c - f)
    if not np.isfinite(r2) or r2 <= 0.0:
        return None
    radius = float(np.sqrt(r2))
    rel = centred - centre_c
    dist = np.hypot(rel[:, 0], rel[:, 1])
    return CircleFit(centre_c + centroid, radius, np.abs(dist - radius), np.arctan2(rel[:, 1], rel[:, 0]))


def max_angular_gap(angles) -> float:
    """Largest gap (rad) between circularly consecutive ``angles`` (rad); 2*pi for one angle.

    >>> round(max_angular_gap([0.0, np.pi / 2, np.pi]), 6) == round(np.pi, 6)
    True
    """
    a = np.sort(np.mod(np.asarray(angles, dtype=float), 2.0 * np.pi))
    if len(a) < 2:
        return float(2.0 * np.pi)
    gaps = np.diff(np.r_[a, a[0] + 2.0 * np.pi])
    return float(gaps.max())
