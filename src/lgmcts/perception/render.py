"""RGB-D frames of a scene from a calibrated camera, rendered with our MuJoCo model.

The scene is built with :func:`lgmcts.physics.model.build_spec` (the same model the
executors simulate) plus one fixed camera with the intrinsics of the :class:`CameraSpec`
(MuJoCo's sensor-size camera model, so ``fx != fy`` and an off-centre principal point work).
Shadows and reflections are off, as in :mod:`lgmcts.physics.render`; the gripper's geoms are
hidden. A camera with lens distortion is rendered as its pinhole twin, then distorted with
OpenCV's model (:func:`_distorted`); perception undistorts through
:meth:`CameraSpec.rays_camera`.

A :class:`Frame` holds ``rgb`` (h, w, 3) uint8, ``depth_m`` (h, w) float32 (camera-frame z, 0 = no
reading) and ``segmentation`` (h, w) uint16 (scene object id + 1; 0 for the table and the
background). :mod:`lgmcts.perception.noise` makes a clean frame realistic.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(3, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.5, 0.0)),))
>>> f = render_frame(s, default_camera())
>>> f.rgb.shape, f.depth_m.dtype, int(f.segmentation[240, 320])
((480, 640, 3), dtype('float32'), 4)
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import dataclass, replace  # noqa: E402
from functools import lru_cache  # noqa: E402
from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from lgmcts.errors import PerceptionError  # noqa: E402
from lgmcts.perception.camera import CameraSpec, camera_json, default_camera  # noqa: E402
from lgmcts.physics.model import GRIPPER_GEOM_GROUP, build_spec  # noqa: E402
from lgmcts.scene.model import Scene  # noqa: E402

CAMERA_NAME = "perception"
DEPTH_FAR_M = 5.0  # farther readings (the floor far away, the sky) count as "no reading"
_CV_TO_MJ = np.diag([1.0, -1.0, -1.0])  # OpenCV camera axes -> MuJoCo's (x right, y up, looking along -z)


@dataclass(frozen=True)
class Frame:
    """One registered RGB-D frame (and, for renders, the true instance segmentation).

    Attributes:
        rgb: (h, w, 3) uint8.
        depth_m: (h, w) float32, camera-frame z in metres, 0 where there is no reading.
        segmentation: (h, w) uint16 instance ids (object id + 1; 0 table/background), or None.
        camera: the camera the frame was taken with.
    """

    rgb: np.ndarray
    depth_m: np.ndarray
    camera: CameraSpec
    segmentation: np.ndarray | None = None


def _add_camera(spec: mujoco.MjSpec, cam: CameraSpec) -> None:
    rot_mj = cam.rotation @ _CV_TO_MJ
    qx, qy, qz, qw = Rotation.from_matrix(rot_mj).as_quat()
    c = spec.worldbody.add_camera(name=CAMERA_NAME, pos=list(cam.position_m), quat=[qw, qx, qy, qz])
    w, h = cam.width_px, cam.height_px
    c.resolution = [w, h]
    c.sensor_size = [float(w), float(h)]  # 1 length unit = 1 pixel: focal and principal point in pixels
    c.focal_pixel = [cam.fx, cam.fy]
    # MuJoCo's principal point is an offset of the image centre from the optical axis (checked by
    # back-projecting renders of a camera with cx, cy off centre: tests/perception/test_render.py).
    c.principal_pixel = [(w - 1) / 2.0 - cam.cx, (h - 1) / 2.0 - cam.cy]
    spec.visual.global_.offwidth = max(int(spec.visual.global_.offwidth), w)
    spec.visual.global_.offheight = max(int(spec.visual.global_.offheight), h)


def build_render_model(scene: Scene, cam: CameraSpec) -> tuple[mujoco.MjModel, np.ndarray]:
    """The compiled model of ``scene`` with the camera, and the geom -> instance id map (ngeom,)."""
    spec = build_spec(scene)
    _add_camera(spec, cam)
    model = spec.compile()
    inst = np.zeros(model.ngeom + 1, dtype=np.uint16)  # index ngeom: background (-1)
    for o in scene.objects:
        body = model.body(f"obj{o.id}").id
        inst[:-1][model.geom_bodyid == body] = o.id + 1
    return model, inst


def render_frame(scene: Scene, cam: CameraSpec | None = None) -> Frame:
    """A clean (noise-free) RGB-D frame of ``scene`` as it is described (objects at their poses,
    stacked on their supports; no settling).

    Raises:
        PerceptionError: no OpenGL context (set ``MUJOCO_GL=egl``).
    """
    cam = cam or default_camera(scene.workspace)
    if cam.has_distortion:
        return _distorted(render_frame(scene, replace(cam, distortion=(0.0,) * 5)), cam)
    model, inst = build_render_model(scene, cam)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    try:
        renderer = mujoco.Renderer(model, height=cam.height_px, width=cam.width_px)
    except Exception as exc:  # noqa: BLE001 - any GL failure
        raise PerceptionError(f"offscreen rendering is unavailable ({type(exc).__name__}: {exc}).",
                              remedy="Set MUJOCO_GL=egl (or osmesa) before starting, on a machine with EGL.") from None
    try:
        opt = mujoco.MjvOption()
        opt.geomgroup[GRIPPER_GEOM_GROUP] = 0
        renderer.update_scene(data, camera=CAMERA_NAME, scene_option=opt)
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        rgb = renderer.render().copy()
        renderer.enable_depth_rendering()
        renderer.update_scene(data, camera=CAMERA_NAME, scene_option=opt)
        depth = renderer.render().astype(np.float32)
        renderer.disable_depth_rendering()
        renderer.enable_segmentation_rendering()
        renderer.update_scene(data, camera=CAMERA_NAME, scene_option=opt)
        seg = renderer.render()
    finally:
        renderer.close()
    depth[(depth <= 0) | (depth > DEPTH_FAR_M)] = 0.0
    geom = seg[..., 0].astype(np.int64)
    is_geom = seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
    geom = np.where(is_geom & (geom >= 0), geom, -1)
    return Frame(rgb=rgb, depth_m=depth, camera=cam, segmentation=inst[geom])


def _distorted(frame: Frame, cam: CameraSpec) -> Frame:
    """The pinhole ``frame`` as seen through the lens of ``cam``: each pixel of the distorted
    image samples the pinhole image where its ray meets it (``cv2.undistortPoints``, then
    ``cv2.remap``; colour bilinear, depth and ids nearest, 0 where the ray leaves the render).
    Depth (camera-frame z of the surface point) is the same through any lens."""
    import cv2

    mx, my = _lens_maps(cam)

    def remap(img, interp):
        return cv2.remap(img, mx, my, interp, borderMode=cv2.BORDER_CONSTANT, borderValue=0)

    seg = None if frame.segmentation is None else remap(frame.segmentation, cv2.INTER_NEAREST)
    return Frame(rgb=remap(frame.rgb, cv2.INTER_LINEAR), depth_m=remap(frame.depth_m, cv2.INTER_NEAREST),
                 camera=cam, segmentation=seg)


@lru_cache(maxsize=8)
def _lens_maps(cam: CameraSpec) -> tuple[np.ndarray, np.ndarray]:
    """The ``cv2.remap`` maps (x, y) float32 (h, w) of :func:`_distorted`: for each pixel of the
    distorted image, where its ray meets the pinhole image; cached per camera, read-only."""
    import cv2

    u, v = np.meshgrid(np.arange(cam.width_px, dtype=np.float64), np.arange(cam.height_px, dtype=np.float64))
    pts = np.stack([u.ravel(), v.ravel()], axis=1).reshape(-1, 1, 2)
    und = cv2.undistortPoints(pts, cam.K, np.asarray(cam.distortion, dtype=np.float64), P=cam.K)
    maps = und.reshape(cam.height_px, cam.width_px, 2).astype(np.float32)
    mx, my = np.ascontiguousarray(maps[..., 0]), np.ascontiguousarray(maps[..., 1])
    mx.setflags(write=False)
    my.setflags(write=False)
    return mx, my


def write_frame(frame: Frame, out_dir: str | Path) -> dict[str, str]:
    """Write ``rgb.png``, ``depth.npy``, ``segmentation.png`` (16-bit) and ``camera.json`` into
    ``out_dir`` (each atomically: a temporary file renamed). Returns {kind: path}."""
    import cv2

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = {}

    def _atomic(name: str, write) -> None:
        final = out / name
        tmp = out / f".{name}.tmp{final.suffix}"
        write(tmp)
        os.replace(tmp, final)
        written[name.split(".")[0]] = str(final)

    _atomic("rgb.png", lambda p: _check(cv2.imwrite(str(p), frame.rgb[..., ::-1]), p))
    _atomic("depth.npy", lambda p: np.save(p, frame.depth_m.astype(np.float32)))
    if frame.segmentation is not None:
        _atomic("segmentation.png", lambda p: _check(cv2.imwrite(str(p), frame.segmentation.astype(np.uint16)), p))
    _atomic("camera.json", lambda p: Path(p).write_text(camera_json(frame.camera), encoding="utf-8"))
    return written


def _check(ok: bool, path) -> None:
    if not ok:
        raise PerceptionError(f"could not write image {path}.", remedy="Check the output directory is writable.")


__all__ = ["Frame", "build_render_model", "render_frame", "write_frame"]
