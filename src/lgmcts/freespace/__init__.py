"""Free space f_free on the workspace grid, and sampling from ``density x f_free``.

Three modules, bottom up:

* :mod:`lgmcts.freespace.raster`: rasterising footprints on the grid (conservative outer and
  inner rasters), the footprint kernels per yaw bin, and their correlation (FFT, or a gather
  at a few cells);
* :mod:`lgmcts.freespace.masks`: :func:`free_mask` (fast and conservative, or exact at every
  cell centre), and the exact checks for one pose, :func:`exact_free` and :func:`colliders`;
* :mod:`lgmcts.freespace.sampling`: :func:`sample_pose`, a pose drawn from ``density x f_free``
  and confirmed by :func:`exact_free`.

The exact tests are :func:`lgmcts.scene.geometry.overlaps` / ``overlapping`` with their
tolerances (``OVERLAP_AREA_TOL``, ``CLEARANCE_TOL_M``): one overlap primitive for the
whole library. Every name below is importable from ``lgmcts.freespace``.

Units: metres, radians, world frame. Measured speed: ``benchmarks/freespace_speed.py``.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> from lgmcts.scene.grid import Grid
>>> import numpy as np
>>> s = Scene(Workspace((0.3, 0.7), (-0.4, 0.4)),
...           (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.5, 0.0)),
...            SceneObject(1, "block", "blue", Box((0.05, 0.05, 0.05)), Pose2D(0.4, 0.2))))
>>> g = Grid(s.workspace)
>>> m = free_mask(s, 0, 0.0, g)
>>> bool(m[g.index_of(0.4, 0.2)]), bool(m[g.index_of(0.6, -0.2)])
(False, True)
>>> p = sample_pose(s, 0, g, np.random.default_rng(0), yaw=0.0)
>>> exact_free(s, 0, p)
True
"""

# The private names are re-exported too: they were importable from the one-module lgmcts.freespace.
from lgmcts.freespace.masks import (  # noqa: F401
    _GATHER_MAX_CELLS, _exact_mask, _obstacle_polys, _workspace_erosion, colliders, exact_free, free_mask,
    obstacle_ids, occupancy)
from lgmcts.freespace.raster import (  # noqa: F401
    _BUFFER_INFLATE, _BUFFER_SEGS, _RASTER_EPS, YAW_BINS, _conservative_buffer, _convex_pieces, _correlate,
    _correlate_at, _grid_key, _inner_obstacle_cells, _obstacle_cells, _raster_cells, _raster_pieces,
    _shape_pieces, footprint_kernel, inner_footprint_kernel, yaw_bin)
from lgmcts.freespace.sampling import DEFAULT_MAX_TRIES, _draw, sample_pose  # noqa: F401
from lgmcts.scene.geometry import CLEARANCE_TOL_M, footprint_at  # noqa: F401 - re-exported for importers of freespace

CLEARANCE_TOL = CLEARANCE_TOL_M  # m: the former name of freespace's clearance tolerance (the same value)

__all__ = [
    "CLEARANCE_TOL", "DEFAULT_MAX_TRIES", "YAW_BINS", "colliders", "exact_free", "footprint_at",
    "footprint_kernel", "free_mask", "inner_footprint_kernel", "obstacle_ids", "occupancy", "sample_pose",
    "yaw_bin",
]
