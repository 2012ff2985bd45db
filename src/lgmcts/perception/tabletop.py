"""The table under the objects: a depth frame's world points, the table plane, the workspace on
it, every pixel's height above it, and the top-view cells the camera sees no reading in.

:func:`find_table_top` is the first step of :func:`lgmcts.perception.perceive.perceive`: it
back-projects the depth image (:func:`~lgmcts.perception.cloud.back_project`), fits the table
plane by RANSAC on the points near the table height
(:func:`~lgmcts.perception.cloud.fit_table_plane_image`), takes the workspace from the table
top's extent when none is given (:func:`table_workspace`), checks that the camera sees all of
it, and measures every pixel's height along the plane's normal. The work is whole-image numpy
on views of the one float64 point image (no per-pixel Python, no copy of every valid point):
it is the fixed cost of a frame, paid whatever the number of objects.

>>> import numpy as np
>>> from lgmcts.perception.camera import default_camera
>>> cam = default_camera()
>>> # a table top at z = 0 filling the view, 0.62 m below the camera (depth: camera-frame z)
>>> depth = (-cam.position_m[2] / cam.rays_world()[..., 2]).astype(np.float32)
>>> top = find_table_top(depth, cam, workspace=Workspace(), seed=0)
>>> round(float(np.nanmax(np.abs(top.heights))), 4), bool(top.table_px.all())
(0.0, True)
>>> find_table_top(depth, cam, workspace=None, seed=0)  # its extent is not in view
Traceback (most recent call last):
...
lgmcts.errors.PerceptionError: the table reaches the edge of the image, ...
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from lgmcts.errors import PerceptionError
from lgmcts.perception.camera import CameraSpec
from lgmcts.perception.cloud import PLANE_INLIER_M, Plane, back_project, finite_points, fit_table_plane_image
from lgmcts.scene.model import Workspace

WORKSPACE_ROUND_M = 0.005  # a detected table extent is rounded to this grid
WORKSPACE_EXTENT_POINTS = 40_000  # more table points than this: every 4th sets the extent


@dataclass(frozen=True)
class TableTop:
    """The table in one depth frame.

    Attributes:
        points: (h, w, 3) float64 world points (m), NaN where there is no reading.
        valid: (h, w) bool, pixels with a reading.
        plane: the fitted table plane.
        workspace: the workspace (given, or the table top's extent).
        heights: (h, w) float64 height above the plane (m), NaN where there is no reading.
        table_px: (h, w) bool, pixels within ``PLANE_INLIER_M`` of the plane.
    """

    points: np.ndarray
    valid: np.ndarray
    plane: Plane
    workspace: Workspace
    heights: np.ndarray
    table_px: np.ndarray


def find_table_top(depth_m: np.ndarray, cam: CameraSpec, *, workspace: Workspace | None, seed: int) -> TableTop:
    """Back-project ``depth_m`` (h, w) float32 metres, fit the table plane (RANSAC seeded by
    ``seed``) and find the workspace (``None``: the table top's extent).

    Raises:
        PerceptionError: no table in view, the table's extent not in view, or a workspace the
            camera does not see.
    """
    points = back_project(depth_m, cam)
    valid = finite_points(points)
    plane = fit_table_plane_image(points, valid, rng=np.random.default_rng(seed))
    heights = plane.height(points)
    with np.errstate(invalid="ignore"):
        table_px = valid & (np.abs(heights) < PLANE_INLIER_M)
    if workspace is None:
        workspace = table_workspace(points, plane, cam, table_px=table_px)
    ok, why = cam.workspace_in_view(workspace)
    if not ok:
        raise PerceptionError(f"the camera does not see the whole workspace: {why}.",
                              remedy="Move or turn the camera (or fix its pose in the camera file) so that the "
                                     "workspace is in view, or give a smaller --workspace.")
    return TableTop(points, valid, plane, workspace, heights, table_px)


def table_workspace(points: np.ndarray, plane: Plane, cam: CameraSpec, *,
                    table_px: np.ndarray | None = None) -> Workspace:
    """The table top's axis-aligned extent, from the plane's inlier pixels (the largest
    connected piece of them); ``table_px``: those pixels (h, w) bool when already known.

    Raises:
        PerceptionError: the table reaches the image border (its extent is not in view).
    """
    if table_px is None:
        with np.errstate(invalid="ignore"):
            table_px = np.abs(plane.height(points)) < PLANE_INLIER_M
    on = cv2.morphologyEx(table_px.view(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(on, connectivity=8)
    if n <= 1:
        raise PerceptionError("no table in view.", remedy="Point the camera at the table.")
    big = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    c0, r0, w, hgt = (int(v) for v in stats[big, :4])  # the piece's bounding box: left, top, width, height
    if c0 == 0 or r0 == 0 or c0 + w == on.shape[1] or r0 + hgt == on.shape[0]:
        raise PerceptionError("the table reaches the edge of the image, so its extent (the workspace) is not in view.",
                              remedy="Give the workspace explicitly (--workspace X0 X1 Y0 Y1), or move the camera "
                                     "back so that the whole table top is in view.")
    table = labels[r0:r0 + hgt, c0:c0 + w] == big
    xy = points[r0:r0 + hgt, c0:c0 + w, :2][table]
    xy = xy[::4] if len(xy) > WORKSPACE_EXTENT_POINTS else xy  # the extent is rounded to WORKSPACE_ROUND_M anyway
    lo, hi = np.percentile(xy, [0.05, 99.95], axis=0)
    r = WORKSPACE_ROUND_M
    return Workspace((round(lo[0] / r) * r, round(hi[0] / r) * r), (round(lo[1] / r) * r, round(hi[1] / r) * r))


def unseen_cells(points: np.ndarray, valid: np.ndarray, shape: tuple[int, int], x0_m: float, y0_m: float,
                 cell_m: float) -> np.ndarray:
    """Cells ``(M, 2)`` (row, col) of a top-view grid of ``shape`` (rows, cols) with corner
    ``(x0_m, y0_m)`` and square cells of ``cell_m`` that hold no reading of ``points`` (h, w, 3)
    at the ``valid`` pixels (hidden behind taller objects, or dropped out), after closing gaps of
    one cell (far from the camera the grid is finer than the pixels)."""
    ny, nx = shape
    with np.errstate(invalid="ignore"):
        col = (points[..., 0] - x0_m) / cell_m
        row = (points[..., 1] - y0_m) / cell_m
        inside = valid & (col >= 0) & (col < nx) & (row >= 0) & (row < ny)
    flat = np.floor(row[inside]).astype(np.int64) * nx + np.floor(col[inside]).astype(np.int64)
    seen = np.zeros(ny * nx, np.uint8)
    seen[flat] = 1
    seen = cv2.morphologyEx(seen.reshape(ny, nx), cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
    return np.argwhere(seen == 0)


__all__ = ["TableTop", "find_table_top", "table_workspace", "unseen_cells"]
