"""The catalogue of canonical scenes shared by the scene tests."""

from __future__ import annotations

import math

from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
L_SHAPE = ((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02))
STAR = tuple(
    (r * math.cos(math.pi / 2 + k * math.pi / 5), r * math.sin(math.pi / 2 + k * math.pi / 5))
    for k, r in zip(range(10), [0.025, 0.011] * 5)
)


def _block(i, x, y, yaw=0.0, color="red", on=None, size=0.04):
    return SceneObject(i, "block", color, Box((size, size, size)), Pose2D(x, y, yaw), on)


def empty() -> Scene:
    return Scene(WS, ())


def single() -> Scene:
    return Scene(WS, (_block(0, 0.5, 0.0),))


def crowded() -> Scene:
    objs = []
    k = 0
    for i in range(4):
        for j in range(8):
            objs.append(_block(k, 0.35 + i * 0.1, -0.35 + j * 0.1, yaw=0.3 * k, color=("red", "blue")[k % 2]))
            k += 1
    return Scene(WS, tuple(objs))


def stacked() -> Scene:
    return Scene(WS, (
        _block(0, 0.45, 0.1),
        SceneObject(1, "bowl", "blue", Cylinder(0.03, 0.02), Pose2D(0.45, 0.1, 0.0), on=0),
        _block(2, 0.45, 0.1, color="green", on=1, size=0.03),
        _block(3, 0.6, -0.2, color="yellow"),
    ))


def nearly_full() -> Scene:
    objs = []
    k = 0
    for i in range(8):
        for j in range(16):
            objs.append(_block(k, 0.325 + i * 0.05, -0.375 + j * 0.05, size=0.045))
            k += 1
    return Scene(WS, tuple(objs[:-3]))


def prisms() -> Scene:
    return Scene(WS, (
        SceneObject(0, "letter L", "green", Prism(L_SHAPE, 0.018), Pose2D(0.4, -0.2, 0.6)),
        SceneObject(1, "star", "yellow", Prism(STAR, 0.018), Pose2D(0.5, 0.0, 0.0)),
        SceneObject(2, "letter L", "purple", Prism(L_SHAPE, 0.018), Pose2D(0.6, 0.2, -1.0)),
        # A second L nested into the first one's notch region without overlapping.
        SceneObject(3, "round", "white", Cylinder(0.02, 0.018), Pose2D(0.4, 0.3, 0.0)),
    ))


def at_border() -> Scene:
    return Scene(WS, (_block(0, 0.32, -0.38), _block(1, 0.68, 0.38, color="blue")))


CATALOGUE = {
    "empty": empty, "single": single, "crowded": crowded, "stacked": stacked,
    "nearly_full": nearly_full, "prisms": prisms, "at_border": at_border,
}
