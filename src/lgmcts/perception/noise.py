"""Seeded sensor noise that makes a clean render look like a consumer RGB-D camera.

``realistic`` (:func:`add_realistic_noise`) models an active-stereo sensor such as the
RealSense D455 (baseline ``STEREO_BASELINE_M`` = 95 mm):

* depth noise growing with the square of distance, as for any stereo sensor:
  ``sigma_z = z^2 * DISPARITY_NOISE_PX / (fx * baseline)``, about 1.4 mm at 0.75 m, plus a small
  smooth (spatially correlated) error of ``SMOOTH_DEPTH_NOISE_M``;
* quantisation to the camera's ``depth_unit_m`` (1 mm);
* missing readings where stereo fails: the occlusion band on the left of every foreground edge
  (pixels of the background that the second imager cannot see; its width follows from the
  disparity step), a random half of the pixels along depth edges, and sparse speckle;
* colour: a global gain and white balance (lighting variation), a gentle brightness ramp
  across the image, and per-pixel Gaussian noise.

Everything is drawn from ``numpy.random.default_rng(seed)``: same seed, same frame.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lgmcts.perception.render import Frame

NOISE_LEVELS = ("none", "realistic")
STEREO_BASELINE_M = 0.095
DISPARITY_NOISE_PX = 0.1  # subpixel disparity error (1 sigma)
SMOOTH_DEPTH_NOISE_M = 0.0003
EDGE_JUMP_M = 0.01  # depth steps larger than this inside a 3x3 window are "edges"
EDGE_DROPOUT_P = 0.5
SPECKLE_DROPOUT_P = 0.002
MAX_SHADOW_PX = 16
GAIN_RANGE = (0.9, 1.1)
WHITE_BALANCE_RANGE = (0.97, 1.03)
RAMP_AMPLITUDE = 0.06  # +-6 % brightness across the image
COLOR_NOISE_SIGMA = 2.5  # of 255


def _smooth_field(rng: np.random.Generator, shape: tuple[int, int], cells: int = 8) -> np.ndarray:
    import cv2

    coarse = rng.standard_normal((cells, cells)).astype(np.float32)
    return cv2.resize(coarse, (shape[1], shape[0]), interpolation=cv2.INTER_CUBIC)


def _stereo_shadow(depth: np.ndarray, fx: float) -> np.ndarray:
    """Pixels the right imager cannot see: background pixels left of a nearer surface whose
    disparity exceeds theirs by more than their column distance."""
    with np.errstate(divide="ignore"):
        disp = np.where(depth > 0, fx * STEREO_BASELINE_M / np.maximum(depth, 1e-6), 0.0)
    shadow = np.zeros(depth.shape, dtype=bool)
    for s in range(1, MAX_SHADOW_PX + 1):
        shadow[:, :-s] |= (disp[:, s:] - disp[:, :-s]) > s
    return shadow


def add_realistic_noise(frame: Frame, seed: int = 0) -> Frame:
    """A noisy copy of a clean ``frame`` (the segmentation is kept as the truth)."""
    import cv2

    rng = np.random.default_rng(seed)
    cam = frame.camera
    depth = frame.depth_m.astype(np.float64)
    valid = depth > 0
    h, w = depth.shape
    sigma = depth ** 2 * DISPARITY_NOISE_PX / (cam.fx * STEREO_BASELINE_M)
    noisy = depth + sigma * rng.standard_normal(depth.shape) + SMOOTH_DEPTH_NOISE_M * _smooth_field(rng, (h, w))
    unit = cam.depth_unit_m
    noisy = np.round(noisy / unit) * unit
    kernel = np.ones((3, 3), np.uint8)
    d32 = np.where(valid, depth, 0).astype(np.float32)
    far = np.where(valid, depth, 1e3).astype(np.float32)
    jump = cv2.dilate(d32, kernel) - cv2.erode(far, kernel)
    edges = valid & (jump > EDGE_JUMP_M)
    drop = _stereo_shadow(np.where(valid, depth, 0.0), cam.fx)
    drop |= edges & (rng.random(depth.shape) < EDGE_DROPOUT_P)
    drop |= rng.random(depth.shape) < SPECKLE_DROPOUT_P
    noisy[drop | ~valid] = 0.0

    rgb = frame.rgb.astype(np.float32)
    gain = rng.uniform(*GAIN_RANGE) * rng.uniform(*WHITE_BALANCE_RANGE, size=3)
    ang = rng.uniform(0, 2 * np.pi)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    ramp = 1.0 + RAMP_AMPLITUDE * (((xx / w - 0.5) * np.cos(ang) + (yy / h - 0.5) * np.sin(ang)) * 2.0)
    rgb = rgb * gain[None, None, :] * ramp[..., None] + COLOR_NOISE_SIGMA * rng.standard_normal(rgb.shape)
    rgb = np.clip(np.round(rgb), 0, 255).astype(np.uint8)
    return replace(frame, rgb=rgb, depth_m=noisy.astype(np.float32))


def apply_noise(frame: Frame, noise: str, seed: int = 0) -> Frame:
    """``frame`` unchanged for ``noise="none"``, :func:`add_realistic_noise` for ``"realistic"``."""
    if noise == "none":
        return frame
    if noise == "realistic":
        return add_realistic_noise(frame, seed)
    from lgmcts.errors import PerceptionError

    raise PerceptionError(f"unknown noise model {noise!r}.", remedy=f"Use one of {list(NOISE_LEVELS)}.")
