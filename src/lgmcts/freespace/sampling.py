"""Sampling poses from ``density x f_free``.

:func:`sample_pose` draws a cell with probability proportional to ``density * f_free``, a
continuous position uniformly inside it, and returns a pose only after the exact check
(:func:`~lgmcts.freespace.masks.exact_free`) passes; when the conservative product is empty,
the exact mask over the density's support is tried once. A density on a few cells is decided
exactly first, so that a prior under an obstacle costs no rasters.
"""

from __future__ import annotations

import numpy as np

from lgmcts.freespace.masks import (_exact_mask, _fast_mask, exact_cells, exact_free, obstacle_ids, obstacles_near,
                                    occupancy)
from lgmcts.scene.grid import Grid, cell_cdf, draw_cells
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

DEFAULT_MAX_TRIES = 32  # cells drawn by sample_pose before it gives up
EXACT_FIRST_MAX_CELLS = 64  # a density on at most this many cells is decided exactly before any raster


def sample_pose(
    scene: Scene,
    obj_id: int,
    grid: Grid,
    rng: np.random.Generator,
    *,
    yaw: float,
    density: np.ndarray | None = None,
    ignore=(),
    clearance_m: float = 0.0,
    max_tries: int = DEFAULT_MAX_TRIES,
    exact_fallback: bool = True,
) -> Pose2D | None:
    """Draw a collision-free pose for ``obj_id`` from ``density x f_free``.

    Each try draws a cell with probability proportional to ``density * free_mask`` and a
    position uniformly inside it; if that position fails the exact check, the cell centre
    (free by construction of the mask) is tried. When the product with the fast,
    conservative mask is zero everywhere and ``exact_fallback`` is set, the exact mask
    (``free_mask(..., exact=True)``) restricted to the density's support is tried once, so
    that narrow gaps the rasters miss are still found (about 1 ms for a concentrated
    density, 10-30 ms for a uniform one). A density on at most ``EXACT_FIRST_MAX_CELLS`` cells is
    decided exactly first (:func:`~lgmcts.freespace.masks.exact_cells`, no rasters): when no
    centre is free the answer is None at once, else that mask is the exact pass. Every returned
    pose passes :func:`exact_free` with the same ``ignore`` and ``clearance_m``.

    Args:
        density: non-negative array of shape ``grid.shape`` (unnormalised), or None (uniform).
        yaw: yaw (rad) of the returned pose.
        max_tries: cells drawn before giving up.
        exact_fallback: retry with the exact mask when the conservative product is empty.

    Returns:
        A :class:`Pose2D`, or None when the product is zero everywhere or every try failed.
        Consumes ``rng`` (same state, same result).
    """
    d = None
    if density is not None:
        d = np.asarray(density, dtype=np.float64)
        if d.shape != grid.shape:
            raise ValueError(f"density has shape {d.shape}, expected the grid shape {grid.shape}")
        d = np.where(np.isfinite(d) & (d > 0.0), d, 0.0)
        if not d.any():
            return None
    obstacles = obstacle_ids(scene, obj_id, ignore)
    support = None if d is None else d > 0.0  # the product is 0 elsewhere: masks computed only here
    exact_mask = None
    if support is not None and np.count_nonzero(support) <= EXACT_FIRST_MAX_CELLS:
        # a few cells (a concentrated prior, often under an obstacle): the exact test at their
        # centres costs less than rasterising footprints at new poses, and when no centre is
        # free neither mask is (the fast mask lies inside the exact one): None, as below
        exact_mask = exact_cells(scene, obj_id, obstacles, yaw, grid, clearance_m, support)
        if not exact_mask.any():
            return None
    if support is not None:  # obstacles far from the support decide no cell of it
        obstacles = obstacles_near(scene, obj_id, obstacles, yaw, grid, clearance_m, support)
    occ = occupancy(scene, obstacles, grid, clearance_m=clearance_m)  # shared by both passes
    for exact in (False, True) if exact_fallback else (False,):
        if exact and exact_mask is not None:
            mask = exact_mask
        elif exact:  # only where the density lives: cheap for the concentrated priors of k >= 2
            mask = _exact_mask(scene, obj_id, obstacles, yaw, grid, clearance_m, where=support, occ=occ)
        else:  # free_mask's conservative mask, restricted to the support
            mask = _fast_mask(scene, obj_id, yaw, grid, occ, where=support)
        cells, cdf = cell_cdf(mask if d is None else mask * d)
        if len(cdf) and cdf[-1] > 0.0:
            return _draw(scene, obj_id, grid, rng, yaw, (cells, cdf), ignore, clearance_m, max_tries)
    return None


def _draw(scene, obj_id, grid, rng, yaw, weights, ignore, clearance_m, max_tries) -> Pose2D | None:
    """Up to ``max_tries`` cells from the sparse cumulative weights ``(cells, cdf)``
    (:func:`~lgmcts.scene.grid.cell_cdf`); the first exactly free pose."""
    cells, cdf = weights
    drawn = draw_cells(cells, cdf, rng.random(max_tries) * cdf[-1], grid.nx * grid.ny)
    jitter = rng.random((max_tries, 2))
    x0, y0 = grid.workspace.x[0], grid.workspace.y[0]
    for flat, (u, v) in zip(drawn, jitter):
        i, j = divmod(int(flat), grid.nx)
        for fx, fy in ((u, v), (0.5, 0.5)):
            pose = Pose2D(float(x0 + (j + fx) * grid.dx), float(y0 + (i + fy) * grid.dy), float(yaw))
            if exact_free(scene, obj_id, pose, ignore=ignore, clearance_m=clearance_m):
                return pose
    return None
