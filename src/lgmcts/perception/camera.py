"""The pinhole camera model and the ``lgmcts.camera/1`` file format.

Conventions (OpenCV):

* Intrinsics ``fx, fy, cx, cy`` in pixels; pixel ``(u, v)`` has its origin at the centre of the
  top-left pixel, ``u`` to the right, ``v`` down. Optional distortion ``[k1, k2, p1, p2, k3]``
  (OpenCV's plumb-bob model); our renders are undistorted (all zeros).
* The camera frame: ``+x`` right in the image, ``+y`` down, ``+z`` forward along the optical axis.
* The pose is ``world_from_camera``: ``position`` (m, world frame) and ``quaternion_wxyz``, the
  rotation taking camera-frame vectors into the world frame (scalar first). A point is
  ``p_world = R @ p_camera + position``.
* Depth images hold the z coordinate in the camera frame (not the ray length), in metres as
  float32 in ``depth.npy`` (``depth_unit_m`` is the quantisation of the sensor, 1 mm on a D455);
  0 means "no reading".

The default camera (:func:`default_camera`) is a RealSense D455-like depth sensor at
640 x 480 (fx = fy = 385 px, about 80 x 64 degrees), 0.25 m in front of the workspace centre
(towards the robot) and 0.62 m above the table, looking at the centre of the workspace (0.67 m
away): the whole default workspace is in view with a margin of at least 60 pixels, the image's
up is the world's +x (away from the robot) and the robot's left (+y) is on the image's left.

>>> cam = default_camera()
>>> u, v, z = cam.project_world([[0.5, 0.0, 0.0]])[0]
>>> f"{u:.1f} {v:.1f} {z:.3f}"  # the image centre (cx, cy) = (319.5, 239.5), 0.669 m away
'319.5 239.5 0.669'
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from scipy.spatial.transform import Rotation

from lgmcts.errors import PerceptionError
from lgmcts.jsonfile import read_json_file
from lgmcts.scene.model import Workspace

CAMERA_FORMAT = "lgmcts.camera/1"

D455_WIDTH_PX, D455_HEIGHT_PX = 640, 480
D455_FOCAL_PX = 385.0  # D455 depth stream at 640 x 480 (about 80 x 64 degrees field of view)
D455_DEPTH_UNIT_M = 0.001
DEFAULT_EYE_OFFSET_M = (-0.25, 0.0, 0.62)  # camera position relative to the workspace centre on the table
WORKSPACE_MARGIN_PX = 4  # the workspace corners must project at least this far inside the image


@dataclass(frozen=True, kw_only=True)
class CameraSpec:
    """A calibrated pinhole RGB-D camera (colour and depth registered to the same pixels).

    Attributes:
        width_px, height_px: image size.
        fx, fy, cx, cy: intrinsics (pixels, OpenCV).
        distortion: ``(k1, k2, p1, p2, k3)``; zeros for an ideal lens.
        position_m: camera centre in the world frame.
        quaternion_wxyz: rotation ``world_from_camera`` (camera axes: x right, y down, z forward).
        depth_unit_m: depth quantisation step of the sensor (m).
    """

    width_px: int
    height_px: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    position_m: tuple[float, float, float] = (0.0, 0.0, 1.0)
    quaternion_wxyz: tuple[float, float, float, float] = (0.0, 1.0, 0.0, 0.0)
    depth_unit_m: float = D455_DEPTH_UNIT_M
    name: str = field(default="camera")

    @property
    def rotation(self) -> np.ndarray:
        """``world_from_camera`` rotation matrix (3, 3)."""
        w, x, y, z = self.quaternion_wxyz
        return Rotation.from_quat([x, y, z, w]).as_matrix()

    @property
    def K(self) -> np.ndarray:  # noqa: N802 - the usual name of the intrinsic matrix
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def has_distortion(self) -> bool:
        return any(abs(d) > 0.0 for d in self.distortion)

    def rays_camera(self) -> np.ndarray:
        """Per-pixel ray directions (height, width, 3) in the camera frame with z = 1 (undistorted);
        cached per camera, read-only."""
        return _rays(self)

    def rays_world(self) -> np.ndarray:
        """The same rays (height, width, 3) turned into the world frame (``R @ ray``): the world
        point of pixel ``(v, u)`` at depth ``d`` is ``d * rays_world()[v, u] + position_m``;
        cached per camera, read-only."""
        return _rays_world(self)

    def _rays_uncached(self) -> np.ndarray:
        u, v = np.meshgrid(np.arange(self.width_px, dtype=np.float64), np.arange(self.height_px, dtype=np.float64))
        if self.has_distortion:
            import cv2

            pts = np.stack([u.ravel(), v.ravel()], axis=1).reshape(-1, 1, 2)
            und = cv2.undistortPoints(pts, self.K, np.asarray(self.distortion, dtype=np.float64)).reshape(
                self.height_px, self.width_px, 2)
            xn, yn = und[..., 0], und[..., 1]
        else:
            xn, yn = (u - self.cx) / self.fx, (v - self.cy) / self.fy
        return np.stack([xn, yn, np.ones_like(xn)], axis=-1)

    def project_world(self, points_world) -> np.ndarray:
        """Pixels ``(N, 3)`` of ``(u, v, depth_m)`` for world points ``(N, 3)`` (no distortion applied
        when the camera has none; otherwise OpenCV's model)."""
        p = np.asarray(points_world, dtype=np.float64).reshape(-1, 3)
        pc = (p - np.asarray(self.position_m)) @ self.rotation  # R^T (p - t)
        z = pc[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            xn, yn = pc[:, 0] / z, pc[:, 1] / z
        if self.has_distortion:
            k1, k2, p1, p2, k3 = (list(self.distortion) + [0.0] * 5)[:5]
            r2 = xn * xn + yn * yn
            radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 ** 3
            xd = xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn)
            yd = yn * radial + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn
            xn, yn = xd, yd
        return np.stack([self.fx * xn + self.cx, self.fy * yn + self.cy, z], axis=1)

    def workspace_in_view(self, workspace: Workspace) -> tuple[bool, str]:
        """Whether every corner of the workspace (on the table, z = 0) is in front of the camera and
        inside the image; (False, why) otherwise."""
        corners = [(x, y, 0.0) for x in workspace.x for y in workspace.y]
        uvz = self.project_world(corners)
        bad = []
        for (x, y, _), (u, v, z) in zip(corners, uvz):
            m = WORKSPACE_MARGIN_PX
            if not (z > 0 and m <= u <= self.width_px - 1 - m and m <= v <= self.height_px - 1 - m):
                bad.append(f"({x:.2f}, {y:.2f}) at pixel ({u:.0f}, {v:.0f})" if z > 0 else f"({x:.2f}, {y:.2f}) behind")
        if bad:
            return False, "workspace corner(s) " + ", ".join(bad) + f" outside the {self.width_px}x{self.height_px} image"
        return True, ""


@lru_cache(maxsize=8)
def _rays(cam: CameraSpec) -> np.ndarray:
    rays = cam._rays_uncached()
    rays.setflags(write=False)
    return rays


@lru_cache(maxsize=8)
def _rays_world(cam: CameraSpec) -> np.ndarray:
    rays = cam.rays_camera() @ cam.rotation.T
    rays.setflags(write=False)
    return rays


def look_at_quaternion(eye, target, up=(0.0, 0.0, 1.0)) -> tuple[float, float, float, float]:
    """``world_from_camera`` quaternion (w, x, y, z) of an OpenCV camera at ``eye`` looking at
    ``target`` with the image's "up" (-y) as close to ``up`` as possible.

    >>> [abs(round(v, 3)) for v in look_at_quaternion((0, 0, 1), (0.001, 0, 0), up=(1, 0, 0))]
    [0.0, 0.707, 0.707, 0.0]
    """
    eye, target, up = (np.asarray(v, dtype=float) for v in (eye, target, up))
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-9:
        raise PerceptionError("the camera's up direction is parallel to its viewing direction.",
                              remedy="Give an up vector that is not along the line of sight.")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    qx, qy, qz, qw = Rotation.from_matrix(np.stack([x, y, z], axis=1)).as_quat()
    return (float(qw), float(qx), float(qy), float(qz))


def default_camera(workspace: Workspace | None = None) -> CameraSpec:
    """The documented D455-like camera over ``workspace`` (default: the default workspace)."""
    ws = workspace or Workspace()
    cx, cy = (ws.x[0] + ws.x[1]) / 2, (ws.y[0] + ws.y[1]) / 2
    scale = max(1.0, ws.width_x / 0.4, ws.width_y / 0.8)  # larger tables: step back proportionally
    eye = (cx + DEFAULT_EYE_OFFSET_M[0] * scale, cy + DEFAULT_EYE_OFFSET_M[1], DEFAULT_EYE_OFFSET_M[2] * scale)
    return CameraSpec(width_px=D455_WIDTH_PX, height_px=D455_HEIGHT_PX, fx=D455_FOCAL_PX, fy=D455_FOCAL_PX,
                      cx=(D455_WIDTH_PX - 1) / 2, cy=(D455_HEIGHT_PX - 1) / 2, position_m=eye,
                      quaternion_wxyz=look_at_quaternion(eye, (cx, cy, 0.0), up=(1.0, 0.0, 0.0)),
                      name="d455-like")


# ---------------------------------------------------------------- file format

class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Intrinsics(_Strict):
    fx: Annotated[float, Field(gt=0, description="focal length along u (pixels)")]
    fy: Annotated[float, Field(gt=0, description="focal length along v (pixels)")]
    cx: Annotated[float, Field(description="principal point u (pixels, origin at the top-left pixel's centre)")]
    cy: Annotated[float, Field(description="principal point v (pixels)")]
    distortion: Annotated[list[float], Field(default=[0.0] * 5, min_length=0, max_length=5,
                                             description="OpenCV [k1, k2, p1, p2, k3]")]


class _Pose(_Strict):
    position: Annotated[list[float], Field(min_length=3, max_length=3, description="camera centre, world frame (m)")]
    quaternion_wxyz: Annotated[list[float], Field(
        min_length=4, max_length=4,
        description="world_from_camera rotation, scalar first; camera axes x right, y down, z forward (OpenCV)")]


class CameraFileSpec(_Strict):
    """JSON document of format ``lgmcts.camera/1``."""

    format: Literal["lgmcts.camera/1"]
    name: str = "camera"
    width: Annotated[int, Field(gt=0, description="image width (pixels)")]
    height: Annotated[int, Field(gt=0, description="image height (pixels)")]
    intrinsics: _Intrinsics
    pose: _Pose
    depth_unit_m: Annotated[float, Field(gt=0, default=D455_DEPTH_UNIT_M,
                                         description="depth quantisation step (m); depth.npy is in metres")]


def camera_json_schema() -> dict:
    """The JSON Schema of ``lgmcts.camera/1`` (printed by ``lgmcts schema camera``)."""
    schema = CameraFileSpec.model_json_schema()
    schema["$id"] = "https://lgmcts.dev/schema/camera-1.json"
    schema["title"] = CAMERA_FORMAT
    return schema


def camera_to_dict(cam: CameraSpec) -> dict:
    """The ``lgmcts.camera/1`` document of ``cam`` (round-trips through :func:`camera_from_dict`)."""
    return {"format": CAMERA_FORMAT, "name": cam.name, "width": cam.width_px, "height": cam.height_px,
            "intrinsics": {"fx": cam.fx, "fy": cam.fy, "cx": cam.cx, "cy": cam.cy,
                           "distortion": list(cam.distortion)},
            "pose": {"position": list(cam.position_m), "quaternion_wxyz": list(cam.quaternion_wxyz)},
            "depth_unit_m": cam.depth_unit_m}


def camera_from_dict(raw, *, source: str | None = None) -> CameraSpec:
    """A validated :class:`CameraSpec` from a decoded ``lgmcts.camera/1`` document.

    Raises:
        PerceptionError: naming the field that is wrong.
    """
    w = f"{source}: " if source else ""
    if not isinstance(raw, dict) or raw.get("format") != CAMERA_FORMAT:
        got = raw.get("format") if isinstance(raw, dict) else type(raw).__name__
        raise PerceptionError(f"{w}field 'format' is {got!r}, expected {CAMERA_FORMAT!r}.",
                              remedy=f'Start the file with {{"format": "{CAMERA_FORMAT}", ...}}; '
                                     "`lgmcts schema camera` shows the format.")
    try:
        spec = CameraFileSpec.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = ".".join(str(p) for p in err["loc"])
        raise PerceptionError(f"{w}field '{loc}': {err['msg']} (got {err.get('input')!r}).",
                              remedy="See `lgmcts schema camera` for the expected fields.") from None
    q = np.asarray(spec.pose.quaternion_wxyz, dtype=float)
    norm = float(np.linalg.norm(q))
    if not (math.isfinite(norm) and abs(norm - 1.0) < 1e-3):
        raise PerceptionError(f"{w}field 'pose.quaternion_wxyz' {spec.pose.quaternion_wxyz} is not a unit "
                              f"quaternion (norm {norm:.4f}).", remedy="Normalise the quaternion (w, x, y, z).")
    dist = tuple(float(d) for d in spec.intrinsics.distortion) + (0.0,) * (5 - len(spec.intrinsics.distortion))
    i = spec.intrinsics
    return CameraSpec(width_px=spec.width, height_px=spec.height, fx=i.fx, fy=i.fy, cx=i.cx, cy=i.cy,
                      distortion=dist, position_m=tuple(float(v) for v in spec.pose.position),
                      quaternion_wxyz=tuple(float(v) for v in (q if abs(norm - 1.0) < 1e-9 else q / norm)), depth_unit_m=spec.depth_unit_m,
                      name=spec.name)


def load_camera(path: str | Path) -> CameraSpec:
    """Load and validate a ``lgmcts.camera/1`` file (raises :class:`PerceptionError`)."""
    raw = read_json_file(path, PerceptionError, "camera", schema_hint="lgmcts schema camera")
    return camera_from_dict(raw, source=str(path))


def camera_json(cam: CameraSpec) -> str:
    return json.dumps(camera_to_dict(cam), indent=1) + "\n"


def with_size(cam: CameraSpec, width_px: int, height_px: int) -> CameraSpec:
    """The same camera at another resolution (intrinsics scaled)."""
    sx, sy = width_px / cam.width_px, height_px / cam.height_px
    return replace(cam, width_px=width_px, height_px=height_px, fx=cam.fx * sx, fy=cam.fy * sy,
                   cx=(cam.cx + 0.5) * sx - 0.5, cy=(cam.cy + 0.5) * sy - 0.5)
