"""Back-projection of a depth image and the robust fit of the table plane.

The table plane is found with RANSAC over the back-projected points (plane hypotheses from
three random points, scored by the count of inliers within ``PLANE_INLIER_M``), then refined
by least squares on the inliers. Heights above the table are then measured along the fitted
normal, so a slightly wrong camera height or tilt in the camera file does not bias the
object heights. RANSAC is a dozen lines of vectorised numpy here; it does not warrant a
point-cloud library (Open3D's wheel is several hundred MB).

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> pts = np.c_[rng.uniform(0, 1, (500, 2)), 0.002 * rng.standard_normal(500)]
>>> plane = fit_table_plane(pts, rng=np.random.default_rng(1))
>>> [round(abs(float(v)), 2) for v in plane.normal], plane.inlier_fraction > 0.9
([0.0, 0.0, 1.0], True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgmcts.errors import PerceptionError
from lgmcts.perception.camera import CameraSpec

PLANE_INLIER_M = 0.004  # a point within 4 mm of the plane is on the table
RANSAC_ITERATIONS = 100
RANSAC_SAMPLE = 4_000  # points scored per hypothesis
REFINE_POINTS = 50_000  # the least-squares refinement uses about this many points (evenly strided)
MIN_TABLE_FRACTION = 0.15  # of the valid pixels
MAX_TABLE_TILT_DEG = 25.0  # the fitted normal must be this close to the world's +z
TABLE_SEARCH_M = 0.05  # the table top is searched within this of the world's z = 0


@dataclass(frozen=True)
class Plane:
    """The plane ``normal . p + offset = 0`` (world frame, unit normal pointing up, m)."""

    normal: np.ndarray
    offset: float
    inlier_fraction: float

    def height(self, points: np.ndarray) -> np.ndarray:
        """Signed height (m) of points ``(..., 3)`` above the plane."""
        return _dot3(points, self.normal) + self.offset


def _plane_distance(xyz: np.ndarray, normal, offset) -> np.ndarray:
    """Signed distances ``normal . p + offset`` of the points ``xyz`` (3, N) (broadcasting
    ``normal[k]`` and ``offset`` against the rows), as multiply-adds (no BLAS: see :func:`_dot3`)."""
    out = normal[0] * xyz[0]
    out += normal[1] * xyz[1]
    out += normal[2] * xyz[2]
    out += offset
    return out


def _dot3(points: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``points @ v`` for points ``(..., 3)`` as three multiply-adds. A matrix product would call
    the BLAS, whose thread pool spins on every core for these thin products: on a shared
    machine that costs several times the arithmetic."""
    out = points[..., 0] * v[0]
    out += points[..., 1] * v[1]
    out += points[..., 2] * v[2]
    return out


def back_project(depth_m: np.ndarray, cam: CameraSpec) -> np.ndarray:
    """World points ``(h, w, 3)`` of every pixel (NaN where depth is 0 or not finite).

    One multiply-add per coordinate with the camera's cached world-frame rays
    (:meth:`CameraSpec.rays_world`), in float64."""
    d = depth_m.astype(np.float64)  # a copy: the input stays as it is
    with np.errstate(invalid="ignore"):
        d[~(np.isfinite(d) & (d > 0))] = np.nan
    points = cam.rays_world() * d[..., None]
    points += np.asarray(cam.position_m)
    return points


def finite_points(points: np.ndarray) -> np.ndarray:
    """Boolean ``(h, w)``: pixels of a point image ``(h, w, 3)`` whose three coordinates are finite."""
    return np.isfinite(points[..., 0]) & np.isfinite(points[..., 1]) & np.isfinite(points[..., 2])


def fit_table_plane(points: np.ndarray, *, rng: np.random.Generator) -> Plane:
    """RANSAC plane of the dominant, roughly horizontal surface of ``points`` (N, 3).

    Raises:
        PerceptionError: fewer than ``MIN_TABLE_FRACTION`` of the points lie on any near-horizontal plane.
    """
    pts = points[np.all(np.isfinite(points), axis=1)]
    near = pts[np.abs(pts[:, 2]) < TABLE_SEARCH_M]  # the world frame puts the table top at z = 0
    return _fit_near_table(np.ascontiguousarray(near.T), len(pts), rng)


def fit_table_plane_image(points: np.ndarray, valid: np.ndarray, *, rng: np.random.Generator) -> Plane:
    """:func:`fit_table_plane` of the ``valid`` pixels of a point image ``(h, w, 3)``: the same
    plane (to float rounding), without copying every valid point first."""
    with np.errstate(invalid="ignore"):
        near = valid & (np.abs(points[..., 2]) < TABLE_SEARCH_M)
    xyz = np.ascontiguousarray(np.take(points.reshape(-1, 3), np.flatnonzero(near), axis=0).T)  # (3, N)
    return _fit_near_table(xyz, int(np.count_nonzero(valid)), rng)


def _fit_near_table(xyz: np.ndarray, n_valid: int, rng: np.random.Generator) -> Plane:
    """The RANSAC fit on the points near the table height, ``xyz`` (3, N) (one contiguous row per
    coordinate: the scoring runs along rows), of ``n_valid`` finite ones."""
    n_near = xyz.shape[1]
    if n_valid < 100:
        raise PerceptionError(f"the depth image has only {n_valid} valid reading(s).",
                              remedy="Check the depth file (metres, float32, 0 for no reading) and the camera file.")
    if n_near < MIN_TABLE_FRACTION * n_valid:
        raise PerceptionError(f"no table in view: only {n_near} of {n_valid} depth readings lie within "
                              f"{TABLE_SEARCH_M * 100:.0f} cm of the table height (world z = 0).",
                              remedy="Point the camera at the table, and check the camera pose in the camera file "
                                     "(world frame, table top at z = 0) and the depth units (metres).")
    sample = xyz[:, rng.integers(0, n_near, size=RANSAC_SAMPLE)]  # with replacement: no permutation of all points
    tri = sample.T[rng.integers(0, RANSAC_SAMPLE, size=(RANSAC_ITERATIONS, 3))]  # (hypotheses, 3 points, xyz)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(n, axis=1)
    keep = norm > 1e-9
    n = n[keep] / norm[keep, None]
    n *= np.sign(n[:, 2:3] + 1e-12)
    horizontal = n[:, 2] > np.cos(np.radians(MAX_TABLE_TILT_DEG))
    n, p0 = n[horizontal], tri[keep][horizontal, 0]
    if len(n) == 0:
        raise PerceptionError("no horizontal plane (table) found in the depth image.",
                              remedy="Point the camera at the table and check the camera pose in the camera file.")
    d = -np.einsum("ij,ij->i", n, p0)
    dist = _plane_distance(sample, n.T[:, :, None], d[:, None])  # (hypotheses, samples)
    counts = np.count_nonzero(np.abs(dist, out=dist) < PLANE_INLIER_M, axis=1)
    best = int(np.argmax(counts))
    step = max(1, n_near // REFINE_POINTS)  # the refinement and the share of inliers use strided points
    sub = xyz[:, ::step]
    inl = np.compress(np.abs(_plane_distance(sub, n[best], d[best])) < PLANE_INLIER_M, sub, axis=1)
    centre = inl.mean(axis=1)
    q = inl - centre[:, None]
    _, vecs = np.linalg.eigh(np.einsum("ik,jk->ij", q, q))  # the normal: the direction of least spread
    normal = vecs[:, 0] * np.sign(vecs[2, 0])
    offset = -float(normal @ centre)
    frac = float(np.mean(np.abs(_plane_distance(sub, normal, offset)) < PLANE_INLIER_M)) * n_near / n_valid
    if frac < MIN_TABLE_FRACTION or normal[2] < np.cos(np.radians(MAX_TABLE_TILT_DEG)):
        raise PerceptionError(f"no table in view: the best horizontal plane holds {frac:.0%} of the depth "
                              f"readings (at least {MIN_TABLE_FRACTION:.0%} needed).",
                              remedy="Point the camera at the table, or check that the depth file matches the "
                                     "camera file (units: metres).")
    return Plane(normal=normal, offset=offset, inlier_fraction=frac)
