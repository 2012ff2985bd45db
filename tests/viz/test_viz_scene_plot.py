"""Scene pictures: files are written, every shape/stack/goal type draws, the robot view holds."""

from __future__ import annotations

import math

import matplotlib.colors as mcolors
import matplotlib.image as mpimg
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch

from lgmcts.goals import Goal, GoalSet
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace
from lgmcts.viz import color_of, draw_move_arrow, draw_scene, save_scene_png

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
L = Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02)), 0.02)


def rich_scene() -> Scene:
    o = lambda i, shape, x, y, yaw=0.0, on=None, color="red", name="block": SceneObject(  # noqa: E731
        i, name, color, shape, Pose2D(x, y, yaw), on)
    return Scene(WS, (
        o(0, Box((0.05, 0.05, 0.05)), 0.45, 0.10), o(1, Cylinder(0.04, 0.03), 0.45, 0.10, on=0, color="blue",
                                                      name="bowl"),
        o(2, Box((0.03, 0.03, 0.03)), 0.45, 0.10, 0.3, on=1, color="orange"),
        o(3, L, 0.5, -0.2, 0.6, color="green", name="letter L"),
        o(4, Cylinder(0.03, 0.08), 0.62, 0.25, color="dark green", name="cup"),
        o(5, Box((0.04, 0.04, 0.04)), 0.35, -0.3, 0.3, color="mauve-ish", name="cube"),
        o(6, Box((0.10, 0.03, 0.03)), 0.58, 0.0, 1.2, color="grey", name="bar"),
        o(7, Cylinder(0.05, 0.01), 0.62, -0.25, color="wooden", name="plate"),
        o(8, Box((0.04, 0.04, 0.04)), 0.38, 0.3, 0.8, color="purple"),
    ))


ALL_GOALS = GoalSet((
    Goal("line", (3, 5, 8)), Goal("circle", (4, 6, 7)), Goal("rectangle", (3, 4, 5, 7)),
    Goal("tower", (0, 1, 2)), Goal("spatial", (8,), ("left", "behind"), 7),
))


def _png_ok(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    img = mpimg.imread(path)
    assert img.std() > 0.05, "picture is (nearly) uniform"
    return img


def test_scene_png_is_written(tmp_path):
    out = save_scene_png(rich_scene(), tmp_path / "sub" / "scene.png", title="rich")
    assert out == tmp_path / "sub" / "scene.png"
    _png_ok(out)


@pytest.mark.parametrize("k", range(len(ALL_GOALS.goals)))
def test_each_goal_type_draws(tmp_path, k):
    goals = GoalSet((ALL_GOALS.goals[k],))
    fig = Figure()
    ax = fig.subplots()
    draw_scene(ax, rich_scene(), goals=goals)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [f"goal 0: {goals.goals[0].describe()}"]
    _png_ok(save_scene_png(rich_scene(), tmp_path / f"g{k}.png", goals=goals))


def test_all_goals_together(tmp_path):
    _png_ok(save_scene_png(rich_scene(), tmp_path / "all.png", goals=ALL_GOALS))


def test_every_object_and_stack_is_labelled():
    fig = Figure()
    ax = fig.subplots()
    scene = rich_scene()
    draw_scene(ax, scene, highlight=(6,))
    texts = " ".join(t.get_text() for t in ax.texts)
    for o in scene.objects:
        assert o.name in texts
    assert "2 block on 1" in texts and "1 bowl on 0" in texts and "robot" in texts
    # one filled footprint per object, plus a halo for the highlighted one
    filled = [p for p in ax.patches if p.get_fill() and p.get_facecolor()[3] > 0]
    assert len(filled) >= len(scene.objects)


def test_robot_view_orientation():
    """+x points up the page, +y (robot's left) points left, the robot is below the table."""
    fig = Figure()
    ax = fig.subplots()
    draw_scene(ax, rich_scene())
    fig.canvas.draw()
    to_px = ax.transData.transform
    far, near = to_px((0.0, 0.65)), to_px((0.0, 0.35))  # axes data are (y, x)
    left, right = to_px((0.3, 0.5)), to_px((-0.3, 0.5))
    assert far[1] > near[1], "+x must point up"
    assert left[0] < right[0], "+y must point left"
    robot = next(t for t in ax.texts if "robot" in t.get_text())
    assert to_px(robot.get_position())[1] < to_px((0.0, 0.3))[1]


def test_colour_names():
    assert color_of("red") == mcolors.to_rgba("red")
    assert color_of("Dark Green") == mcolors.to_rgba("darkgreen")
    assert color_of("grey") == mcolors.to_rgba("gray")
    assert color_of("light blue") == mcolors.to_rgba("lightblue")
    assert color_of("shiny red") == mcolors.to_rgba("red")
    assert color_of("wooden") == mcolors.to_rgba("burlywood")
    assert color_of("unobtainium") == mcolors.to_rgba("#b0b0b0")
    assert color_of("") == mcolors.to_rgba("#b0b0b0")
    assert color_of("0.5") == mcolors.to_rgba("#b0b0b0")


def test_move_arrow():
    fig = Figure()
    ax = fig.subplots()
    draw_scene(ax, rich_scene())
    n = len(ax.patches)
    arrow = draw_move_arrow(ax, Pose2D(0.4, 0.2, 0.0), Pose2D(0.6, -0.1, math.pi), style="dashed", label="move 1")
    assert isinstance(arrow, FancyArrowPatch) and len(ax.patches) == n + 1
    assert any(t.get_text() == "move 1" for t in ax.texts)


def test_empty_scene_and_unknown_pattern(tmp_path):
    empty = Scene(WS, ())
    _png_ok(save_scene_png(empty, tmp_path / "empty.png"))
    odd = GoalSet((Goal("zigzag", (3, 5, 8)),))
    img = _png_ok(save_scene_png(rich_scene(), tmp_path / "odd.png", goals=odd))
    assert np.isfinite(img).all()
