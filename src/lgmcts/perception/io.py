"""Reading RGB-D inputs (colour PNG/JPEG, depth ``.npy``/16-bit PNG, masks, labels) with typed
errors, atomic writes, and the debug pictures of ``lgmcts perceive --debug-dir``.

Depth files: ``.npy`` holds metres (float); a 16-bit PNG holds multiples of the camera's
``depth_unit_m`` (1 mm on a D455), as RealSense tools save it.
"""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

import cv2
import numpy as np

from lgmcts.errors import PerceptionError


def _exists(path: str | Path, kind: str) -> Path:
    p = Path(path)
    if not p.is_file():
        raise PerceptionError(f"{kind} file {str(p)!r} does not exist.", remedy="Check the path.")
    return p


def decode_rgb(data: bytes, source: str) -> np.ndarray:
    """An RGB uint8 image (h, w, 3) from the bytes of a PNG or JPEG file; ``source`` names it in errors."""
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR) if data else None
    if img is None:
        raise PerceptionError(f"cannot read colour image {source} (not a PNG/JPEG image?).",
                              remedy="Give an 8-bit RGB PNG or JPEG.")
    return img[..., ::-1].copy()


def decode_depth(data: bytes, depth_unit_m: float, source: str, *, npy: bool) -> np.ndarray:
    """Depth in metres (h, w) float32 from the bytes of a ``.npy`` file (metres, ``npy=True``) or
    of a 16-bit PNG (sensor units of ``depth_unit_m``)."""
    if npy:
        try:
            d = np.load(io.BytesIO(data), allow_pickle=False)
        except (ValueError, OSError, EOFError) as exc:
            raise PerceptionError(f"cannot read depth file {source}: {exc}.",
                                  remedy="Give a .npy array of float depths in metres.") from None
        if not isinstance(d, np.ndarray) or d.ndim != 2 or not np.issubdtype(d.dtype, np.number):
            shape, dtype = getattr(d, "shape", None), getattr(d, "dtype", type(d).__name__)
            raise PerceptionError(f"depth file {source} holds an array of shape {shape} and type {dtype}.",
                                  remedy="Give a 2-D array (height, width) of depths in metres.")
        return np.nan_to_num(d.astype(np.float32), nan=0.0, posinf=0.0, neginf=0.0)
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED) if data else None
    if img is None or img.ndim != 2 or img.dtype != np.uint16:
        raise PerceptionError(f"cannot read depth image {source} as a 16-bit single-channel PNG.",
                              remedy="Give depth.npy (metres) or a 16-bit PNG in the camera's depth units.")
    return img.astype(np.float32) * float(depth_unit_m)


def decode_masks(data: bytes, source: str) -> np.ndarray:
    """Instance ids (h, w) int64 from the bytes of a single-channel 8- or 16-bit PNG (0 = background)."""
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED) if data else None
    if img is None or img.ndim != 2:
        raise PerceptionError(f"cannot read masks {source} as a single-channel PNG of instance ids.",
                              remedy="Give an 8- or 16-bit single-channel PNG, 0 for the background.")
    return img.astype(np.int64)


def read_rgb(path: str | Path) -> np.ndarray:
    """An RGB uint8 image (h, w, 3) from a PNG or JPEG file."""
    return decode_rgb(_exists(path, "colour image").read_bytes(), repr(str(path)))


def read_depth(path: str | Path, depth_unit_m: float) -> np.ndarray:
    """Depth in metres (h, w) float32 from ``.npy`` (metres) or a 16-bit PNG (sensor units)."""
    p = _exists(path, "depth")
    return decode_depth(p.read_bytes(), depth_unit_m, repr(str(p)), npy=p.suffix.lower() == ".npy")


def read_masks(path: str | Path) -> np.ndarray:
    """Instance ids (h, w) int64 from a single-channel 8- or 16-bit PNG (0 = background)."""
    return decode_masks(_exists(path, "mask").read_bytes(), repr(str(path)))


def read_labels(path: str | Path) -> dict[str, str]:
    """``{"<mask id>": "name"}`` from a JSON file."""
    from lgmcts.jsonfile import read_json_file

    raw = read_json_file(path, PerceptionError, "labels")
    if not isinstance(raw, dict) or not all(isinstance(v, str) for v in raw.values()):
        raise PerceptionError(f"labels file {str(path)!r} must map mask ids to names, e.g. {{\"1\": \"bowl\"}}.",
                              remedy="Write a JSON object with string keys (mask ids) and string values.")
    return {str(k): v for k, v in raw.items()}


def atomic_write_text(path: str | Path, text: str) -> str:
    """Write ``text`` to ``path`` atomically (:func:`lgmcts.outputs.write_atomic`); returns the path."""
    from lgmcts.outputs import write_atomic

    return str(write_atomic(path, text))


def atomic_write_png(path: str | Path, image_rgb: np.ndarray) -> str:
    """Write an RGB (or single-channel) image as PNG atomically (:func:`lgmcts.outputs.save_atomic`)."""
    from lgmcts.outputs import save_atomic

    img = image_rgb[..., ::-1] if image_rgb.ndim == 3 else image_rgb

    def save(tmp: Path) -> None:
        if not cv2.imwrite(str(tmp), img):
            raise PerceptionError(f"could not write {str(path)!r}.", remedy="Check that the directory is writable.")

    return str(save_atomic(path, save))


_PALETTE = np.array([(230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48), (145, 30, 180),
                     (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212), (0, 128, 128),
                     (220, 190, 255), (170, 110, 40), (128, 0, 0), (0, 0, 128), (128, 128, 0)], np.uint8)


def overlay_png(result, path: str | Path) -> str:
    """The colour image with each perceived object's pixels tinted and its id written on it."""
    rgb = result.debug["rgb"].copy()
    lab = result.debug["pixel_labels"]
    out = rgb.astype(np.float32)
    for o in result.scene.objects:
        m = lab == o.id + 1
        if not m.any():
            continue
        col = _PALETTE[o.id % len(_PALETTE)].astype(np.float32)
        out[m] = 0.45 * out[m] + 0.55 * col
        edge = cv2.morphologyEx(m.astype(np.uint8), cv2.MORPH_GRADIENT, np.ones((3, 3), np.uint8)) > 0
        out[edge] = col
    img = np.clip(out, 0, 255).astype(np.uint8)
    for o in result.scene.objects:
        ys, xs = np.nonzero(lab == o.id + 1)
        if len(xs):
            cv2.putText(img, str(o.id), (int(xs.mean()) - 6, int(ys.mean()) + 5), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                        (255, 255, 255), 2, cv2.LINE_AA)
            cv2.putText(img, str(o.id), (int(xs.mean()) - 6, int(ys.mean()) + 5), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                        (0, 0, 0), 1, cv2.LINE_AA)
    return atomic_write_png(path, img)


def topview_png(result, path: str | Path, px_per_m: float = 1000.0) -> str:
    """The top-view height map (grey: higher is brighter) with each fitted footprint outlined."""
    tv = result.debug["top_view"]
    ws = result.scene.workspace
    h = tv.height
    grey = np.clip(h / max(float(h.max()), 0.02) * 200 + 40 * (h > 0), 0, 255).astype(np.uint8)
    # image rows = -y (left of the robot at the top), columns = x (away from the robot to the right)
    scale = px_per_m * 0.0025  # cells are 2.5 mm
    big = cv2.resize(grey, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    img = cv2.cvtColor(big[::-1].copy(), cv2.COLOR_GRAY2RGB)  # +y up: the robot's left at the top
    rows = img.shape[0]

    def to_px(xy):
        return np.c_[(xy[:, 0] - tv.x0) * px_per_m, rows - (xy[:, 1] - tv.y0) * px_per_m]

    wsr = np.array([[ws.x[0], ws.y[0]], [ws.x[1], ws.y[0]], [ws.x[1], ws.y[1]], [ws.x[0], ws.y[1]]])
    cv2.polylines(img, [np.round(to_px(wsr)).astype(np.int32)], True, (120, 120, 255), 1)
    for o in result.scene.objects:
        col = tuple(int(c) for c in _PALETTE[o.id % len(_PALETTE)])
        fp = np.asarray(o.footprint.exterior.coords)
        cv2.polylines(img, [np.round(to_px(fp)).astype(np.int32)], True, col, 2, cv2.LINE_AA)
        c = to_px(np.array([[o.pose.x, o.pose.y]]))[0]
        axis = to_px(np.array([[o.pose.x + 0.015 * np.cos(o.pose.yaw), o.pose.y + 0.015 * np.sin(o.pose.yaw)]]))[0]
        cv2.line(img, tuple(np.round(c).astype(int)), tuple(np.round(axis).astype(int)), col, 1, cv2.LINE_AA)
        cv2.putText(img, f"{o.id} {o.name}", (int(c[0]) + 4, int(c[1]) - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                    (255, 255, 255), 1, cv2.LINE_AA)
    cv2.putText(img, "top view (x ->, y ^), fitted footprints", (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                (255, 255, 255), 1, cv2.LINE_AA)
    return atomic_write_png(path, img)


def write_debug(result, out_dir: str | Path) -> list[str]:
    """``overlay.png``, ``topview.png``, ``scene.png`` (as ``lgmcts show`` draws it) and
    ``perception.json`` (per-object fit details and warnings) into ``out_dir``."""
    from lgmcts.viz.scene_plot import save_scene_png

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [overlay_png(result, out / "overlay.png"), topview_png(result, out / "topview.png")]
    tmp = out / ".scene.tmp.png"
    save_scene_png(result.scene, tmp, title=f"perceived: {len(result.scene.objects)} objects")
    os.replace(tmp, out / "scene.png")
    written.append(str(out / "scene.png"))
    written.append(atomic_write_text(out / "perception.json", json.dumps(perception_report(result), indent=1) + "\n"))
    return written


def perception_report(result) -> dict:
    """A JSON-able summary: per object the fit, top height and the other names its view could not
    rule out (``alternatives``), the plane, the objects resting on something hidden
    (``hidden_under``), warnings, time."""
    return {"objects": [{"id": i.object_id, "segment": i.segment_id, "kind": i.kind, "iou": i.iou, "top_m": i.top_m,
                         "pixels": i.n_pixels, "alternatives": list(i.alternatives)} for i in result.objects],
            "plane": {"normal": [round(float(v), 5) for v in result.plane.normal],
                      "offset_m": round(result.plane.offset, 5),
                      "inlier_fraction": round(result.plane.inlier_fraction, 3)},
            "hidden_under": list(result.hidden_under), "warnings": list(result.warnings),
            "time_s": round(result.time_s, 4)}
