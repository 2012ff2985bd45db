"""Offscreen pictures and videos of a simulation (MuJoCo's renderer, EGL on headless machines).

``MUJOCO_GL`` must be chosen before MuJoCo is first imported; this module defaults it to
``egl``. Shadows and reflections are off for speed. When no OpenGL context can be created,
:class:`Camera` reports why in ``note`` and returns no images, so executions still run and
say that no picture was made.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from lgmcts.outputs import save_atomic
from lgmcts.physics.sim import Simulation  # noqa: E402

IMAGE_WIDTH_PX, IMAGE_HEIGHT_PX = 640, 480
VIDEO_WIDTH_PX, VIDEO_HEIGHT_PX = 480, 360
CAMERA_ELEVATION_DEG = -55.0  # looking down at the table
CAMERA_AZIMUTH_DEG = 0.0  # from the robot's side (small x) towards +x
CAMERA_DISTANCE_M = 0.95
VIDEO_FPS = 25.0  # played at 2x real time (frames are FRAME_INTERVAL_S = 80 ms of simulation apart)


class Camera:
    """A fixed camera over the table, from the robot's side.

    Attributes:
        note: empty when rendering works; otherwise why not (e.g. "offscreen rendering is unavailable (...)").
    """

    def __init__(self, sim: Simulation, width: int = IMAGE_WIDTH_PX, height: int = IMAGE_HEIGHT_PX) -> None:
        self.note = ""
        self._renderer = None
        try:
            self._renderer = mujoco.Renderer(sim.model, height=height, width=width)
        except Exception as exc:  # noqa: BLE001 - any GL failure means "no pictures", never a crash
            self.note = f"offscreen rendering is unavailable ({type(exc).__name__}: {exc})"
            return
        ws = sim.sm.scene.workspace
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = ((ws.x[0] + ws.x[1]) / 2, (ws.y[0] + ws.y[1]) / 2, 0.0)
        cam.distance = CAMERA_DISTANCE_M * max(1.0, max(ws.width_x, ws.width_y) / 0.8)
        cam.azimuth = CAMERA_AZIMUTH_DEG
        cam.elevation = CAMERA_ELEVATION_DEG
        view = getattr(sim, "camera_view", None)  # a simulation may ask for its own view (arm mode)
        if view is not None:
            cam.lookat[:], cam.azimuth, cam.elevation, cam.distance = view
        self._cam = cam

    @property
    def ok(self) -> bool:
        return self._renderer is not None

    def image(self, sim: Simulation) -> np.ndarray | None:
        """RGB image (height, width, 3) uint8 of the current state, or None when rendering fails."""
        if self._renderer is None:
            return None
        try:
            self._renderer.update_scene(sim.data, camera=self._cam)
            scn = self._renderer.scene
            scn.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            scn.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
            return self._renderer.render().copy()
        except Exception as exc:  # noqa: BLE001
            self.note = f"rendering failed ({type(exc).__name__}: {exc})"
            self.close()
            return None

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def save_image(image: np.ndarray, path: str | Path) -> str:
    """Write an RGB image as PNG; returns the path written."""
    import imageio.v3 as iio  # deferred: imageio only when a picture is written

    save_atomic(path, lambda tmp: iio.imwrite(str(tmp), image))
    return str(path)


class VideoRecorder:
    """Collects frames (``recorder(sim)`` callback of :class:`Simulation`) and writes mp4 or gif.

    Frames are ``FRAME_INTERVAL_S`` of simulated time apart and play at ``VIDEO_FPS``; a GIF
    keeps every second frame (same speed, half the size)."""

    def __init__(self, sim: Simulation) -> None:
        self.camera = Camera(sim, VIDEO_WIDTH_PX, VIDEO_HEIGHT_PX)
        self.frames: list[np.ndarray] = []

    @property
    def note(self) -> str:
        return self.camera.note

    def __call__(self, sim: Simulation) -> None:
        img = self.camera.image(sim)
        if img is not None:
            self.frames.append(img)

    def write(self, path: str | Path) -> str | None:
        """Write the frames to ``path`` (``.mp4`` or ``.gif``); None when there is nothing to write."""
        self.camera.close()
        if not self.frames:
            return None
        import imageio.v2 as imageio  # deferred: imageio only when a video is written

        p = Path(path)
        fps = VIDEO_FPS

        def save(tmp: Path) -> None:
            if p.suffix.lower() == ".gif":
                import imageio.v3 as iio  # deferred: imageio only when a video is written

                iio.imwrite(str(tmp), np.stack(self.frames[::2]), duration=int(round(2000.0 / fps)), loop=0)  # ms
            else:
                with imageio.get_writer(str(tmp), fps=fps, codec="libx264", quality=6, macro_block_size=8) as w:
                    for f in self.frames:
                        w.append_data(f)

        save_atomic(p, save)
        return str(p)
