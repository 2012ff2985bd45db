"""Top-down pictures of a scene, as the robot sees the table.

Page convention ("robot view"): world +x (away from the robot) points up the page and world
+y (the robot's left) points left, so the robot stands below the table. Internally a world
point ``(x, y)`` is drawn at axes coordinates ``(y, x)`` with the horizontal axis inverted;
tick labels therefore read true world coordinates (m). Every function here draws on a given
matplotlib ``Axes`` so that storyboards and videos can compose them.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.5, 0.0)),))
>>> import tempfile, os
>>> path = save_scene_png(s, os.path.join(tempfile.mkdtemp(), "s.png"))
>>> os.path.getsize(path) > 0
True
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib.colors as mcolors
import matplotlib.patheffects as pe
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, Polygon as PolygonPatch, Wedge
from matplotlib.transforms import ScaledTranslation
from shapely.geometry import MultiPoint

from lgmcts.goals.model import GoalSet
from lgmcts.scene.geometry import support_chain
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D

FALLBACK_COLOR = "#b0b0b0"  # objects whose colour name matplotlib does not know
GOAL_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2")
TABLE_MARGIN_M = 0.02  # m of blank page around the table
ROBOT_GAP_M = 0.05  # m between the table's near edge and the robot marker
_TEXT_HALO = [pe.withStroke(linewidth=2.5, foreground="white")]
_COLOR_ALIASES = {"grey": "gray", "purple": "purple", "wood": "burlywood", "wooden": "burlywood",
                  "transparent": "whitesmoke", "clear": "whitesmoke", "silver": "silver", "metal": "lightsteelblue"}


def to_page(x, y):
    """Axes coordinates of world points: ``(y, x)`` (the horizontal axis is inverted)."""
    return y, x


def color_of(name: str):
    """RGBA for a free-text colour name ("red", "dark green", "grey"); ``FALLBACK_COLOR`` if unknown."""
    n = (name or "").strip().lower()
    words = n.split()
    candidates = [n, n.replace(" ", ""), n.replace("grey", "gray").replace(" ", ""), f"xkcd:{n}",
                  _COLOR_ALIASES.get(n, ""), *(_COLOR_ALIASES.get(w, w) for w in reversed(words))]
    for c in candidates:
        if c and not c.replace(".", "").isdigit() and mcolors.is_color_like(c):
            return mcolors.to_rgba(c)
    return mcolors.to_rgba(FALLBACK_COLOR)


def setup_table_axes(ax: Axes, workspace: Workspace, *, robot: bool = True, fill: bool = True,
                     title: str | None = None) -> None:
    """Limits, aspect, axis labels, the table outline (filled unless ``fill=False``) and the robot marker."""
    m = TABLE_MARGIN_M
    low_x = workspace.x[0] - (ROBOT_GAP_M + 0.04 if robot else m)
    ax.set_xlim(workspace.y[1] + m, workspace.y[0] - m)  # inverted: +y (robot's left) on the left
    ax.set_ylim(low_x, workspace.x[1] + m)
    ax.set_aspect("equal")
    ax.set_xlabel("y (m)   \u2190 robot's left  |  robot's right \u2192")
    ax.set_ylabel("x (m)   away from robot \u2191")
    ax.add_patch(PolygonPatch(np.array([to_page(x, y) for x, y in (
        (workspace.x[0], workspace.y[0]), (workspace.x[1], workspace.y[0]),
        (workspace.x[1], workspace.y[1]), (workspace.x[0], workspace.y[1]))]),
        closed=True, facecolor="#f4efe6" if fill else "none", edgecolor="#7a6a55", linewidth=1.5,
        zorder=0 if fill else 1))
    if robot:
        cy = 0.5 * (workspace.y[0] + workspace.y[1])
        rx = workspace.x[0] - ROBOT_GAP_M
        ax.add_patch(Wedge(to_page(rx, cy), 0.03, 0.0, 180.0, facecolor="#555555", edgecolor="black", zorder=1))
        ax.text(*to_page(rx - 0.012, cy), "robot (looks along +x)", ha="center", va="top", fontsize=8,
                color="#333333")
    if title:
        ax.set_title(title, fontsize=10)


def draw_footprint(ax: Axes, polygon, *, facecolor="none", edgecolor="black", linewidth=1.0, linestyle="-",
                   alpha=1.0, zorder=2, hatch=None, label=None):
    """Draw a shapely polygon (world frame) as a patch; returns the patch."""
    coords = np.asarray(polygon.exterior.coords)
    patch = PolygonPatch(np.c_[coords[:, 1], coords[:, 0]], closed=True, facecolor=facecolor, edgecolor=edgecolor,
                         linewidth=linewidth, linestyle=linestyle, alpha=alpha, zorder=zorder, hatch=hatch,
                         label=label)
    ax.add_patch(patch)
    return patch


def _heading_tick(ax: Axes, obj: SceneObject, zorder: float) -> None:
    """A short line from the centre along the object's +x axis, so yaw is visible."""
    r = 0.6 * obj.radius
    p = obj.pose
    ax.plot(*zip(to_page(p.x, p.y), to_page(p.x + r * math.cos(p.yaw), p.y + r * math.sin(p.yaw))),
            color="black", linewidth=0.8, alpha=0.6, zorder=zorder)


def _stack_root(scene: Scene, oid: int) -> int:
    chain = support_chain(scene, oid)
    return chain[-1] if chain else oid


def draw_objects(ax: Axes, scene: Scene, *, highlight=(), labels: bool = True, alpha: float = 0.9) -> None:
    """Footprints filled with each object's colour, bottom of stacks first, with id/name labels.

    Objects resting on another have a thick dashed outline and a diamond at their centre;
    each stack gets one label listing its members top to bottom with "on N".
    """
    order = sorted(scene.objects, key=lambda o: (len(support_chain(scene, o.id)), o.id))
    for o in order:
        level = len(support_chain(scene, o.id))
        z = 2 + level
        hl = o.id in highlight
        draw_footprint(ax, o.footprint, facecolor=color_of(o.color), alpha=alpha if level == 0 else 0.75,
                       edgecolor="black", linewidth=2.4 if (hl or level) else 1.0,
                       linestyle="--" if level else "-", zorder=z)
        if hl:
            draw_footprint(ax, o.footprint.buffer(0.006), edgecolor="#ffcc00", linewidth=2.5, zorder=z - 0.1)
        _heading_tick(ax, o, z + 0.05)
        if level:
            ax.plot(*to_page(o.pose.x, o.pose.y), marker="D", markersize=5, color="white", markeredgecolor="black",
                    zorder=z + 0.1)
    if not labels:
        return
    stacks: dict[int, list[SceneObject]] = {}
    for o in scene.objects:
        stacks.setdefault(_stack_root(scene, o.id), []).append(o)
    for root, members in stacks.items():
        members.sort(key=lambda o: -len(support_chain(scene, o.id)))  # top first
        if len(members) == 1:
            text = f"{root}\n{members[0].name}"
        else:
            text = "stack:\n" + "\n".join(f"{o.id} {o.name}" + (f" on {o.on}" if o.on is not None else "")
                                           for o in members)
        p = scene.pose(root)
        if len(members) == 1:
            ax.text(*to_page(p.x, p.y), text, ha="center", va="center", fontsize=7.5, fontweight="bold", zorder=20,
                    path_effects=_TEXT_HALO)
            continue
        # Stacks: the label sits beside the stack (page right = world -y) with a leader line.
        right_y = min(o.footprint.bounds[1] for o in members) - 0.012
        ax.annotate(text, xy=to_page(p.x, p.y), xytext=to_page(p.x, right_y), ha="left", va="center", fontsize=7,
                    fontweight="bold", zorder=20, path_effects=_TEXT_HALO,
                    arrowprops=dict(arrowstyle="-", color="black", linewidth=0.8))


def draw_move_arrow(ax: Axes, from_pose: Pose2D, to_pose: Pose2D, *, style: str = "solid", color="black",
                    label: str | None = None, zorder: float = 15):
    """An arrow from ``from_pose`` to ``to_pose`` (world frame); ``style`` is a matplotlib linestyle
    ("solid", "dashed", "dotted"). Returns the arrow patch."""
    arrow = FancyArrowPatch(to_page(from_pose.x, from_pose.y), to_page(to_pose.x, to_pose.y),
                            arrowstyle="-|>", mutation_scale=14, linewidth=1.6, linestyle=style, color=color,
                            shrinkA=2, shrinkB=2, zorder=zorder)
    ax.add_patch(arrow)
    if label:
        mx, my = 0.5 * (from_pose.x + to_pose.x), 0.5 * (from_pose.y + to_pose.y)
        ax.text(*to_page(mx, my), label, fontsize=7, color=color, ha="center", va="bottom", zorder=zorder,
                path_effects=_TEXT_HALO)
    return arrow


def _centres(scene: Scene, ids) -> np.ndarray:
    return np.array([[scene.pose(i).x, scene.pose(i).y] for i in ids if scene.has(i)], dtype=float).reshape(-1, 2)


def draw_goal(ax: Axes, scene: Scene, goal, *, color, label: str) -> None:
    """Overlay one goal on the scene at the members' current positions.

    line: dotted line through the members (ordered along their main axis); circle: dotted
    circle around the members' centroid; rectangle: dotted minimum rotated rectangle; tower:
    a triangle marker on the bottom member; spatial: an arrow from the anchor to each object.
    Unknown patterns: a dotted polyline through the members.
    """
    pts = _centres(scene, goal.objects)
    kw = dict(color=color, linewidth=2.0, zorder=12)
    if len(pts) == 0:
        return
    if goal.pattern == "spatial" and goal.anchor is not None and scene.has(goal.anchor):
        a = scene.pose(goal.anchor)
        for oid in goal.objects:
            if scene.has(oid):
                draw_move_arrow(ax, a, scene.pose(oid), style="dashed", color=color)
        ax.plot(*to_page(a.x, a.y), marker="X", markersize=10, color=color, markeredgecolor="white", zorder=13)
        ax.plot([], [], color=color, linestyle="--", label=label)
        return
    if goal.pattern == "tower":
        base = scene.obj(goal.objects[0]) if scene.has(goal.objects[0]) else None
        if base is not None:
            draw_footprint(ax, base.footprint.buffer(0.008), edgecolor=color, linewidth=2.5, linestyle="-.",
                           zorder=12, label=label)
            ax.text(*to_page(base.pose.x - base.radius - 0.012, base.pose.y), "tower base", color=color,
                    fontsize=7, ha="center", va="top", zorder=13, path_effects=_TEXT_HALO)
        return
    if goal.pattern == "circle" and len(pts) >= 3:
        c = pts.mean(axis=0)
        r = float(np.mean(np.hypot(*(pts - c).T)))
        t = np.linspace(0.0, 2.0 * math.pi, 100)
        ax.plot(c[1] + r * np.sin(t), c[0] + r * np.cos(t), linestyle=":", label=label, **kw)
        return
    if goal.pattern == "rectangle" and len(pts) >= 3:
        rect = MultiPoint([tuple(p) for p in pts]).minimum_rotated_rectangle
        if rect.geom_type == "Polygon":
            c = np.asarray(rect.exterior.coords)
            ax.plot(c[:, 1], c[:, 0], linestyle=":", label=label, **kw)
            return
    # line (and fallback): order along the principal axis
    if len(pts) >= 2:
        d = pts - pts.mean(axis=0)
        axis = np.linalg.svd(d, full_matrices=False)[2][0]
        pts = pts[np.argsort(d @ axis)]
    ax.plot(pts[:, 1], pts[:, 0], linestyle=":", marker="o", markersize=3, label=label, **kw)


GOAL_LEGEND_BELOW_PT = 30.0  # pt below the axes: room for the tick labels and the x-axis label


def draw_goals(ax: Axes, scene: Scene, goals: GoalSet) -> None:
    """Overlay every goal in its own colour with a legend entry ``goal k: ...``."""
    for k, g in enumerate(goals.goals):
        draw_goal(ax, scene, g, color=GOAL_COLORS[k % len(GOAL_COLORS)], label=f"goal {k}: {g.describe()}")
    if goals.goals:  # below the tick labels and the x-axis label, never over them

        below = ScaledTranslation(0.0, -GOAL_LEGEND_BELOW_PT / 72.0, ax.figure.dpi_scale_trans)
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.0), bbox_transform=ax.transAxes + below, fontsize=8,
                  frameon=False, ncol=2)


def draw_scene(ax: Axes, scene: Scene, *, goals: GoalSet | None = None, highlight=(), title: str | None = None,
               labels: bool = True) -> None:
    """The table from above (robot view): footprints, ids, names, colours, stacks, optional goals.

    Args:
        ax: matplotlib axes to draw on.
        scene: the scene.
        goals: if given, overlay each goal (see :func:`draw_goal`).
        highlight: ids drawn with a thick outline and a yellow halo.
        title: axes title.
        labels: write ids and names.
    """
    setup_table_axes(ax, scene.workspace, title=title)
    draw_objects(ax, scene, highlight=highlight, labels=labels)
    if goals is not None:
        draw_goals(ax, scene, goals)


def new_figure(workspace: Workspace, *, ncols: int = 1, nrows: int = 1, width_in: float = 9.0):
    """A figure sized for ``nrows x ncols`` robot-view panels of ``workspace``.

    Uses :class:`matplotlib.figure.Figure` directly (no pyplot, no global backend state);
    ``fig.savefig`` renders with Agg. Returns ``(fig, axes)`` with ``axes`` of shape (nrows, ncols).
    """
    aspect = (workspace.width_x + 0.12) / (workspace.width_y + 0.04)
    panel_w = width_in / ncols
    fig = Figure(figsize=(width_in, nrows * (0.85 * panel_w * aspect + 0.9)))
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes


def save_scene_png(scene: Scene, path, *, goals: GoalSet | None = None, title: str | None = None, highlight=(),
                   dpi: int = 130) -> Path:
    """Draw ``scene`` (and ``goals``) to a PNG at ``path``; returns the path written."""
    fig, axes = new_figure(scene.workspace)
    if goals is not None and goals.goals:
        fig.set_size_inches(fig.get_size_inches()[0], fig.get_size_inches()[1] + 0.3 * (len(goals.goals) + 1))
    draw_scene(axes[0, 0], scene, goals=goals, highlight=highlight,
               title=title or f"{len(scene.objects)} objects, top view")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    return out
