"""The storyboard has one legible panel per action, coloured by purpose, then the end."""

from __future__ import annotations

from lgmcts.goals import Goal, GoalSet
from lgmcts.planner import Action, Plan
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
from lgmcts.viz.storyboard import PURPOSE_COLORS, save_storyboard, storyboard_figure
from matplotlib.colors import to_rgba

BLOCK = Box((0.04, 0.04, 0.04))


def _case():
    scene = Scene(Workspace(), (
        SceneObject(0, "block", "red", BLOCK, Pose2D(0.4, 0.0)),
        SceneObject(1, "cube", "yellow", Box((0.03, 0.03, 0.03)), Pose2D(0.4, 0.0), on=0),
        SceneObject(2, "block", "blue", BLOCK, Pose2D(0.6, 0.2)),
    ))
    acts = (
        Action(1, Pose2D(0.4, 0.0), Pose2D(0.5, 0.3), None, "unstack"),
        Action(2, Pose2D(0.6, 0.2), Pose2D(0.6, -0.3), None, "relocate"),
        Action(0, Pose2D(0.4, 0.0), Pose2D(0.6, 0.2, 0.5), None, "goal"),
        Action(1, Pose2D(0.5, 0.3), Pose2D(0.6, 0.2, 0.5), 0, "goal"),
        Action(2, Pose2D(0.6, -0.3), Pose2D(0.45, -0.1), None, "goal"),
    )
    return scene, Plan("solved", acts), GoalSet((Goal("tower", (0, 1)),))


def test_one_panel_per_action_then_the_end():
    scene, plan, goals = _case()
    fig = storyboard_figure(scene, plan, goals=goals)
    visible = [ax for ax in fig.axes if ax.axison]
    assert len(visible) == len(plan.actions) + 1
    titles = [ax.get_title() for ax in visible]
    assert titles[0].startswith("1. unstack") and titles[1].startswith("2. relocate")
    assert "onto 0" in titles[3] and titles[-1] == "end"
    for ax, a in zip(visible, plan.actions):  # the clearing moves stand out by colour
        assert to_rgba(ax.title.get_color()) == to_rgba(PURPOSE_COLORS[a.purpose])


def test_storyboard_png_is_written(tmp_path):
    scene, plan, goals = _case()
    path = save_storyboard(scene, plan, tmp_path / "sub" / "story.png", goals=goals)
    assert path.exists() and path.stat().st_size > 10_000


def test_empty_plan_still_draws_the_scene(tmp_path):
    scene, _, _ = _case()
    fig = storyboard_figure(scene, Plan("solved", ()))
    assert [ax.get_title() for ax in fig.axes if ax.axison] == ["start = end (nothing to move)"]
