"""A storyboard of a plan: one top-view panel per action, then the end.

Each panel shows the scene *before* the action, the moved object highlighted, a dashed
outline where it will go and an arrow from its old to its new pose. The purpose decides the
colour: goal placements in blue, relocations in orange, unstacking in purple, so the
clearing moves of Algorithm 1 stand out. The last panel is the final scene with the goals.

>>> from lgmcts.planner.plan import Action, Plan
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.4, 0.0)),))
>>> p = Plan("solved", (Action(0, Pose2D(0.4, 0.0), Pose2D(0.6, 0.2, 0.5), None, "goal"),))
>>> import tempfile, os
>>> os.path.getsize(save_storyboard(s, p, os.path.join(tempfile.mkdtemp(), "story.png"))) > 0
True
"""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.lines import Line2D

from lgmcts.goals.model import GoalSet
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene.geometry import object_footprint_at
from lgmcts.scene.model import Scene
from lgmcts.viz.scene_plot import draw_footprint, draw_move_arrow, draw_scene, new_figure

PURPOSE_COLORS = {"goal": "#1f5fbf", "relocate": "#e07b00", "unstack": "#8e44ad"}
PURPOSE_STYLES = {"goal": "solid", "relocate": "dashed", "unstack": "dashed"}
MAX_COLUMNS = 4  # panels per row
PANEL_WIDTH_IN = 4.2  # inches per panel


def draw_action(ax, scene: Scene, action: Action, number: int, *, goals: GoalSet | None = None) -> None:
    """Panel for action ``number`` (1-based) drawn on ``scene``, the scene before the action."""
    obj = scene.obj(action.object)
    color = PURPOSE_COLORS.get(action.purpose, "black")
    onto = f" onto {action.on}" if action.on is not None else ""
    moved = math.hypot(action.to_pose.x - action.from_pose.x, action.to_pose.y - action.from_pose.y)
    title = (f"{number}. {action.purpose}: {obj.color} {obj.name} ({obj.id}){onto}, "
             f"{moved * 100:.0f} cm").replace("  ", " ")
    draw_scene(ax, scene, highlight=(action.object,), title=title)
    ax.title.set_color(color)
    ghost = object_footprint_at(obj, action.to_pose)
    draw_footprint(ax, ghost, facecolor="none", edgecolor=color, linewidth=2.2, linestyle="--", zorder=18)
    draw_move_arrow(ax, action.from_pose, action.to_pose, style=PURPOSE_STYLES.get(action.purpose, "solid"),
                    color=color, zorder=19)


def save_storyboard(scene: Scene, plan: Plan, path, *, goals: GoalSet | None = None,
                    title: str | None = None, dpi: int = 110) -> Path:
    """Write the storyboard of ``plan`` from ``scene`` to a PNG at ``path``; returns the path.

    Args:
        scene: the start scene.
        plan: the actions (any status; a partial plan is drawn the same way).
        goals: drawn on the final panel when given.
        title: figure title (default: status and action counts).
    """
    fig = storyboard_figure(scene, plan, goals=goals, title=title)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    return out


def storyboard_figure(scene: Scene, plan: Plan, *, goals: GoalSet | None = None, title: str | None = None):
    """The storyboard as a :class:`matplotlib.figure.Figure`: ``len(plan.actions) + 1`` panels
    (one per action, then the end), at most ``MAX_COLUMNS`` per row; unused cells are hidden."""
    actions = plan.actions
    n_panels = len(actions) + 1
    ncols = min(MAX_COLUMNS, n_panels)
    nrows = math.ceil(n_panels / ncols)
    fig, axes = new_figure(scene.workspace, ncols=ncols, nrows=nrows, width_in=PANEL_WIDTH_IN * ncols)
    flat = [ax for row in axes for ax in row]
    current = scene
    for k, a in enumerate(actions, start=1):
        draw_action(flat[k - 1], current, a, k, goals=goals)
        current = current.with_pose(a.object, a.to_pose, a.on)
    draw_scene(flat[len(actions)], current, goals=goals, title="end" if actions else "start = end (nothing to move)")
    for ax in flat[n_panels:]:
        ax.set_axis_off()
    for k, ax in enumerate(flat[:n_panels]):  # axis labels only on the outer panels
        if k % ncols:
            ax.set_ylabel("")
        if k + ncols < n_panels:
            ax.set_xlabel("")
    counts = {p: sum(a.purpose == p for a in actions) for p in PURPOSE_COLORS}
    fig.suptitle(title or (f"{plan.status}: {len(actions)} action(s) - "
                           + ", ".join(f"{n} {p}" for p, n in counts.items() if n)), fontsize=12)
    handles = [Line2D([0], [0], color=c, linewidth=2, linestyle=PURPOSE_STYLES[p], label=p)
               for p, c in PURPOSE_COLORS.items()]
    fig.legend(handles=handles, loc="upper right", fontsize=9, title="purpose")
    return fig
