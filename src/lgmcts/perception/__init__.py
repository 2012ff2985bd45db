"""Perception: from an RGB-D camera to a scene (and renders of our MuJoCo model to test it on).

>>> from lgmcts.perception import default_camera, perceive, render_frame  # doctest: +SKIP
>>> frame = render_frame(scene, default_camera(scene.workspace))           # doctest: +SKIP
>>> perceive(frame.rgb, frame.depth_m, frame.camera).scene                 # doctest: +SKIP

Modules, in pipeline order:

* :mod:`~lgmcts.perception.camera`: the pinhole camera and the ``lgmcts.camera/1`` format;
  the D455-like default camera.
* :mod:`~lgmcts.perception.render` and :mod:`~lgmcts.perception.noise`: RGB-D frames of a scene
  with the physics model, and seeded consumer-sensor noise.
* :mod:`~lgmcts.perception.cloud`: back-projection and the RANSAC table plane.
* :mod:`~lgmcts.perception.segment`: the top-view height map, plateaus or instance masks.
* :mod:`~lgmcts.perception.fit`: box / cylinder / prism footprints with yaw and size.
* :mod:`~lgmcts.perception.naming`: colour names (CIELAB palette) and shape names.
* :mod:`~lgmcts.perception.perceive`: the whole step, :func:`perceive`.
* :mod:`~lgmcts.perception.io`: reading inputs, atomic writes, debug pictures.
* :mod:`~lgmcts.perception.catalogue`: seeded round-trip scenes and their scoring.

``MUJOCO_GL`` defaults to ``egl`` (set before MuJoCo is imported by the render module).
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from lgmcts.perception.camera import CameraSpec, default_camera, load_camera  # noqa: E402
from lgmcts.perception.perceive import PerceptionResult, perceive, perceive_frame  # noqa: E402
from lgmcts.perception.render import Frame, render_frame  # noqa: E402

__all__ = ["CameraSpec", "Frame", "PerceptionResult", "default_camera", "load_camera", "perceive", "perceive_frame",
           "render_frame"]
