"""Pictures of the sampling distributions, like the paper's Fig. 3 and Fig. 4.

For the next member of a goal: the pattern prior ``f_prior`` (paper IV-B), the free space
``f_free`` of the member at its yaw (:func:`lgmcts.freespace.free_mask`) and their product
``f = f_prior x f_free``, each drawn on the table in the robot view of
:mod:`lgmcts.viz.scene_plot` (black = 0, white = the panel's maximum), with the scene's
footprints outlined on top, the goal's placed members marked by stars and the member
being placed outlined dashed at its current pose.

The sequence picture (Fig. 3) places a goal's members one by one, each drawn from
``f_prior x f_free`` with the given ``rng``, and shows the prior of member ``K`` for
``K = 0, 1, 2, 3`` members already placed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle

from lgmcts.freespace import exact_free, free_mask, sample_pose
from lgmcts.goals.model import GoalSet
from lgmcts.patterns.base import PatternSpec, PriorContext
from lgmcts.patterns.registry import get_pattern
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D
from lgmcts.viz.scene_plot import (
    GOAL_COLORS,
    color_of,
    draw_footprint,
    draw_goal,
    draw_scene,
    new_figure,
    setup_table_axes,
    to_page,
)

MEMBER_TRIES = 8  # draws from f_prior x f_free per member before falling back to the prior alone
SMALL_SUPPORT_FRACTION = 0.01  # densities on fewer cells than this are circled so they stay visible


@dataclass(frozen=True)
class PriorPanels:
    """The three arrays of a prior picture, each of shape ``grid.shape`` (ny, nx).

    Attributes:
        prior: ``f_prior`` (unnormalised, >= 0).
        free: ``f_free`` as 0/1 floats; for stacked members (``support`` set) the support
            cell is 1 when the support is clear.
        product: ``prior * free``.
        yaw: yaw (rad) at which ``free`` was computed.
        support: id the member will rest on (towers), or None.
        context: the prior context (goal, member, placed members, scene).
    """

    prior: np.ndarray
    free: np.ndarray
    product: np.ndarray
    yaw: float
    support: int | None
    context: PriorContext


def _spec_for(goals: GoalSet, goal_index: int, spec: PatternSpec | None) -> PatternSpec:
    if spec is not None:
        return spec

    return get_pattern(goals.goals[goal_index].pattern)


def move_with_stack(scene: Scene, obj_id: int, pose: Pose2D, on: int | None = None) -> Scene:
    """``scene`` with ``obj_id`` at ``pose`` (resting on ``on``) and everything stacked on it
    carried along rigidly (the same planar motion applied to their poses)."""
    old = scene.pose(obj_id)
    dyaw = pose.yaw - old.yaw
    c, s = math.cos(dyaw), math.sin(dyaw)
    out = scene.with_pose(obj_id, pose, on=on)
    for oid in scene.above(obj_id):
        p = scene.obj(oid)
        rx, ry = p.pose.x - old.x, p.pose.y - old.y
        moved = Pose2D(pose.x + c * rx - s * ry, pose.y + s * rx + c * ry, p.pose.yaw + dyaw)
        out = out.with_pose(oid, moved, on=p.on)
    return out


def _apply_placed(scene: Scene, placed) -> Scene:
    """``scene`` with every placed member at its placed pose (members moved here go on the table)."""
    for oid, pose in placed:
        if scene.pose(oid) != pose:
            scene = move_with_stack(scene, oid, pose)
    return scene


def prior_panels(scene: Scene, goals: GoalSet, goal_index: int, obj_id: int, *, placed=(), grid: Grid | None = None,
                 spec: PatternSpec | None = None) -> PriorPanels:
    """Compute ``f_prior``, ``f_free`` and their product for ``obj_id``, the next member of goal ``goal_index``.

    Args:
        scene: the scene (members in ``placed`` are moved to their placed poses if needed).
        goals: the goal set; ``goal_index`` counts from 0.
        obj_id: the member to place next.
        placed: ``((id, Pose2D), ...)`` members of the goal already placed, in order.
        grid: the grid (default: 5 mm cells over the workspace).
        spec: the pattern (default: looked up in the registry by the goal's pattern name).

    ``f_free`` is computed at the pattern's ``yaw_hint`` when it has one, else at the
    member's current yaw.
    """
    scene = _apply_placed(scene, placed)
    grid = grid or Grid(scene.workspace)
    pattern = _spec_for(goals, goal_index, spec)
    ctx = PriorContext(goals.goals[goal_index], obj_id, tuple(placed), scene)
    prior = np.asarray(pattern.density(ctx, grid), dtype=float)
    support = pattern.support(ctx)
    hint = _yaw_hint(pattern, ctx)
    yaw = float(hint) if hint is not None else scene.pose(obj_id).yaw
    if support is None:
        free = free_mask(scene, obj_id, yaw, grid).astype(float)
    else:
        free = np.zeros(grid.shape)
        clear = set(scene.above(support)) <= {obj_id, *scene.above(obj_id)}
        if clear:
            p = scene.pose(support)
            free[grid.index_of(p.x, p.y)] = 1.0
    return PriorPanels(prior, free, prior * free, yaw, support, ctx)


def _yaw_hint(pattern: PatternSpec, ctx: PriorContext) -> float | None:
    hint = getattr(pattern, "yaw_hint", None)
    return None if hint is None else hint(ctx)


def _sample_member(pattern: PatternSpec, ctx: PriorContext, grid: Grid,
                   rng: np.random.Generator) -> tuple[Pose2D, int | None]:
    """A pose for ``ctx.obj_id`` from ``f_prior x f_free`` (exactly collision-free), and its support.

    Stacked members take the pattern's own sample (on the support). When no free position
    is found in ``MEMBER_TRIES`` draws, the pose is drawn from the prior alone.
    """
    support = pattern.support(ctx)
    if support is not None:
        return pattern.sample(ctx, rng), support
    scene, oid = ctx.scene, ctx.obj_id
    density = pattern.density(ctx, grid)
    hint = _yaw_hint(pattern, ctx)
    yaw0 = float(hint) if hint is not None else scene.pose(oid).yaw
    for _ in range(MEMBER_TRIES):
        p = sample_pose(scene, oid, grid, rng, yaw=yaw0, density=density)
        if p is None:
            break
        if hint is not None:
            return p, None
        q = Pose2D(p.x, p.y, pattern.yaw(ctx, p.x, p.y, rng))
        if exact_free(scene, oid, q):
            return q, None
    return pattern.sample(ctx, rng), None


def sample_members(scene: Scene, goals: GoalSet, goal_index: int, k: int, *, rng: np.random.Generator,
                   grid: Grid | None = None, spec: PatternSpec | None = None):
    """Place the first ``k`` members of goal ``goal_index`` one by one from ``f_prior x f_free``.

    Returns ``(scene_after, placed)`` with ``placed = ((id, Pose2D), ...)`` in placement order
    (the goal's list order). Consumes ``rng``.
    """
    grid = grid or Grid(scene.workspace)
    pattern = _spec_for(goals, goal_index, spec)
    goal = goals.goals[goal_index]
    placed: list[tuple[int, Pose2D]] = []
    for oid in goal.objects[:k]:
        ctx = PriorContext(goal, oid, tuple(placed), scene)
        pose, support = _sample_member(pattern, ctx, grid, rng)
        scene = move_with_stack(scene, oid, pose, on=support)
        placed.append((oid, pose))
    return scene, tuple(placed)


def draw_density(ax: Axes, scene: Scene, grid: Grid, values: np.ndarray, *, title: str = "", placed=(),
                 obj_id: int | None = None) -> None:
    """A grid array as a grey image on the table (black 0, white max), scene outlines on top.

    Args:
        values: array of shape ``grid.shape`` (ny, nx); normalised by its maximum for display.
        placed: ``((id, Pose2D), ...)`` marked with white stars.
        obj_id: the member being placed, outlined dashed at its current pose.
    """
    v = np.asarray(values, dtype=float)
    vmax = float(v.max()) if v.size and v.max() > 0 else 1.0
    ws = scene.workspace
    ax.imshow(v.T / vmax, origin="lower", extent=(ws.y[0], ws.y[1], ws.x[0], ws.x[1]), cmap="gray", vmin=0.0,
              vmax=1.0, interpolation="nearest", zorder=0.5)
    setup_table_axes(ax, ws, fill=False, title=title)
    _ring_small_support(ax, grid, v)
    for o in scene.objects:
        draw_footprint(ax, o.footprint, edgecolor=color_of(o.color), linewidth=1.2, zorder=3)
    if obj_id is not None:
        o = scene.obj(obj_id)
        draw_footprint(ax, o.footprint, edgecolor="#ffcc00", linewidth=1.8, linestyle="--", zorder=4)
        ax.text(*to_page(o.pose.x, o.pose.y), str(obj_id), color="#ffcc00", fontsize=8, ha="center", va="center",
                fontweight="bold", zorder=5)
    for oid, pose in placed:
        ax.plot(*to_page(pose.x, pose.y), marker="*", markersize=15, color="white", markeredgecolor="black",
                linestyle="none", zorder=6)
        ax.text(*to_page(pose.x - 0.02, pose.y), str(oid), color="black", fontsize=7, ha="center", va="top",
                zorder=6, bbox=dict(boxstyle="round,pad=0.1", facecolor="white", edgecolor="none", alpha=0.8))


def _ring_small_support(ax: Axes, grid: Grid, v: np.ndarray) -> None:
    """Circle a density whose mass covers under ``SMALL_SUPPORT_FRACTION`` of the cells (else it is a speck)."""
    nz = v > 0
    if not nz.any() or nz.mean() >= SMALL_SUPPORT_FRACTION:
        return
    X, Y = grid.mesh
    w = np.where(nz, v, 0.0)
    cx, cy = float((X * w).sum() / w.sum()), float((Y * w).sum() / w.sum())
    r = max(0.02, float(np.hypot(X[nz] - cx, Y[nz] - cy).max()) + 0.012)
    ax.add_patch(Circle(to_page(cx, cy), r, fill=False, edgecolor="#00e5ff", linewidth=1.6, zorder=7))
    above = cx + r + 0.02 <= grid.workspace.x[1]
    ax.text(*to_page(cx + r + 0.004 if above else cx - r - 0.004, cy), "prior mass", color="#00e5ff", fontsize=7,
            ha="center", va="bottom" if above else "top", zorder=7, fontweight="bold")


def _placed_desc(placed, n: int) -> str:
    return f"K = {len(placed)} of {n} placed"


def save_prior_png(scene: Scene, goals: GoalSet, goal_index: int, obj_id: int, path, *, placed=(),
                   rng: np.random.Generator | None = None, grid: Grid | None = None,
                   spec: PatternSpec | None = None, dpi: int = 110) -> Path:
    """Fig. 4-style picture for ``obj_id``: the scene, ``f_prior``, ``f_free`` and ``f``; returns the path.

    ``rng`` is accepted for symmetry with the sequence picture; nothing here is random
    (``f_free`` uses the pattern's yaw hint or the member's current yaw).
    """
    del rng
    panels = prior_panels(scene, goals, goal_index, obj_id, placed=placed, grid=grid, spec=spec)
    ctx = panels.context
    grid = grid or Grid(ctx.scene.workspace)
    goal = ctx.goal
    fig, axes = new_figure(ctx.scene.workspace, nrows=2, ncols=2, width_in=13.0)
    color = GOAL_COLORS[goal_index % len(GOAL_COLORS)]
    draw_scene(axes[0, 0], ctx.scene, highlight=(obj_id,), title=f"goal {goal_index}: {goal.describe()}\n"
               f"placing object {obj_id} ({_placed_desc(placed, ctx.n_total)})")
    draw_goal(axes[0, 0], ctx.scene, goal, color=color, label=f"goal {goal_index}")
    for oid, pose in placed:
        axes[0, 0].plot(*to_page(pose.x, pose.y), marker="*", markersize=13, color="white",
                        markeredgecolor="black", linestyle="none", zorder=21)
    where = f"on object {panels.support}" if panels.support is not None else f"at yaw {math.degrees(panels.yaw):.0f} deg"
    draw_density(axes[0, 1], ctx.scene, grid, panels.prior, title=f"f_prior  ({goal.pattern}, "
                 f"{_placed_desc(placed, ctx.n_total)})", placed=placed, obj_id=obj_id)
    draw_density(axes[1, 0], ctx.scene, grid, panels.free, title=f"f_free of object {obj_id} {where}",
                 placed=placed, obj_id=obj_id)
    empty = "" if panels.product.any() else "  -- empty: no free position"
    draw_density(axes[1, 1], ctx.scene, grid, panels.product, title=f"f = f_prior x f_free{empty}", placed=placed,
                 obj_id=obj_id)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    return out


def save_prior_sequence_png(scene: Scene, goals: GoalSet, goal_index: int, path, *, rng: np.random.Generator,
                            k_max: int = 3, grid: Grid | None = None, spec: PatternSpec | None = None,
                            dpi: int = 110) -> Path:
    """Fig. 3-style picture: the prior of member ``K`` for ``K = 0 .. min(k_max, n - 1)``.

    Members are placed one by one from ``f_prior x f_free`` (consuming ``rng``); placed
    members are white stars. Returns the path written.
    """
    grid = grid or Grid(scene.workspace)
    pattern = _spec_for(goals, goal_index, spec)
    goal = goals.goals[goal_index]
    ks = list(range(min(k_max, len(goal.objects) - 1) + 1))
    ncols = 2 if len(ks) > 1 else 1
    nrows = math.ceil(len(ks) / ncols)
    fig, axes = new_figure(scene.workspace, nrows=nrows, ncols=ncols, width_in=13.0 if ncols == 2 else 7.0)
    placed: list[tuple[int, Pose2D]] = []
    for k in ks:
        oid = goal.objects[k]
        ctx = PriorContext(goal, oid, tuple(placed), scene)
        prior = pattern.density(ctx, grid)
        ax = axes[k // ncols, k % ncols]
        draw_density(ax, scene, grid, prior, title=f"K = {k}: prior of object {oid}", placed=placed, obj_id=oid)
        pose, support = _sample_member(pattern, ctx, grid, rng)
        scene = move_with_stack(scene, oid, pose, on=support)
        placed.append((oid, pose))
    for k in range(len(ks), nrows * ncols):
        axes[k // ncols, k % ncols].set_axis_off()
    fig.suptitle(f"goal {goal_index}: {goal.describe()} -- prior as members are placed (white stars)", fontsize=11)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    return out
