"""Prior pictures: panels are the right arrays, files are written, sampling is seeded."""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest

from lgmcts.freespace import exact_free, free_mask
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns.base import PatternSpec
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid
from lgmcts.viz.prior_plot import (
    move_with_stack,
    prior_panels,
    sample_members,
    save_prior_png,
    save_prior_sequence_png,
)

WS = Workspace((0.3, 0.7), (-0.4, 0.4))
GRID = Grid(WS)


class NearHalf(PatternSpec):
    """Toy pattern: the first member anywhere with x < 0.5; later ones within 8 cm of the first."""

    name = "near-half"
    min_objects = 2

    def density(self, ctx, grid):
        X, Y = grid.mesh
        if not ctx.placed:
            return (X < 0.5).astype(float)
        p = ctx.placed[0][1]
        return (np.hypot(X - p.x, Y - p.y) < 0.08).astype(float)

    def sample(self, ctx, rng):
        return Pose2D(0.4, 0.0, 0.0)


def scene() -> Scene:
    blocks = [SceneObject(i, "block", c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.07 * i, -0.3 + 0.15 * i, 0.2 * i))
              for i, c in enumerate(("red", "green", "blue", "yellow"))]
    extra = [SceneObject(4, "bowl", "cyan", Cylinder(0.04, 0.03), Pose2D(0.6, 0.25, 0.0)),
             SceneObject(5, "cup", "orange", Cylinder(0.025, 0.05), Pose2D(0.6, 0.25, 0.0), on=4),
             SceneObject(6, "block", "purple", Box((0.05, 0.05, 0.05)), Pose2D(0.62, -0.25, 0.0))]
    return Scene(WS, tuple(blocks + extra))


TOY = GoalSet((Goal("near-half", (0, 1, 2)),))


def test_panels_are_prior_free_and_product():
    s = scene()
    panels = prior_panels(s, TOY, 0, 0, spec=NearHalf())
    X, _ = GRID.mesh
    np.testing.assert_array_equal(panels.prior, (X < 0.5).astype(float))
    np.testing.assert_array_equal(panels.free, free_mask(s, 0, s.pose(0).yaw, GRID).astype(float))
    np.testing.assert_array_equal(panels.product, panels.prior * panels.free)
    assert panels.support is None and panels.yaw == s.pose(0).yaw


def test_placed_members_condition_the_prior():
    s = scene()
    first = Pose2D(0.45, 0.1, 0.0)
    panels = prior_panels(s, TOY, 0, 1, placed=((0, first),), spec=NearHalf())
    assert panels.context.scene.pose(0) == first  # the placed member was moved
    i, j = GRID.index_of(0.45, 0.15)
    assert panels.prior[i, j] == 1.0 and panels.prior[GRID.index_of(0.65, -0.3)] == 0.0


def test_sample_members_is_seeded_and_collision_free():
    s = scene()
    a = sample_members(s, TOY, 0, 3, rng=np.random.default_rng(4), spec=NearHalf())
    b = sample_members(s, TOY, 0, 3, rng=np.random.default_rng(4), spec=NearHalf())
    c = sample_members(s, TOY, 0, 3, rng=np.random.default_rng(5), spec=NearHalf())
    assert a[1] == b[1] and a[1] != c[1]
    after, placed = a
    assert [i for i, _ in placed] == [0, 1, 2]
    assert placed[0][1].x < 0.5
    for oid, pose in placed:
        assert after.pose(oid) == pose and exact_free(after, oid, pose)
        assert placed[0][1].distance_to(pose) < 0.08 + 0.01


def test_move_with_stack_carries_the_stack():
    s = scene()
    moved = move_with_stack(s, 4, Pose2D(0.45, 0.3, 0.5))
    assert moved.pose(5).x == pytest.approx(0.45) and moved.pose(5).y == pytest.approx(0.3)
    assert moved.obj(5).on == 4 and moved.pose(5).yaw == pytest.approx(0.5)


def _png_ok(path):
    assert path.exists() and path.stat().st_size > 5000
    assert mpimg.imread(path).std() > 0.05


def test_toy_pictures_are_written(tmp_path):
    s = scene()
    after, placed = sample_members(s, TOY, 0, 1, rng=np.random.default_rng(0), spec=NearHalf())
    _png_ok(save_prior_png(after, TOY, 0, 1, tmp_path / "p.png", placed=placed, spec=NearHalf()))
    _png_ok(save_prior_sequence_png(s, TOY, 0, tmp_path / "q.png", rng=np.random.default_rng(0), spec=NearHalf()))


BUILTIN = {
    "line": Goal("line", (0, 1, 2, 3)),
    "circle": Goal("circle", (0, 1, 2, 3)),
    "rectangle": Goal("rectangle", (0, 1, 2, 3)),
    "tower": Goal("tower", (6, 0, 1)),
    "spatial": Goal("spatial", (1,), ("right",), 6),
}


@pytest.mark.parametrize("name", sorted(BUILTIN))
def test_builtin_patterns_draw(tmp_path, name):
    pytest.importorskip("lgmcts.patterns.registry")
    goals = GoalSet((BUILTIN[name],))
    s = scene()
    goal = goals.goals[0]
    k = min(2, len(goal.objects) - 1)
    after, placed = sample_members(s, goals, 0, k, rng=np.random.default_rng(1))
    panels = prior_panels(after, goals, 0, goal.objects[k], placed=placed)
    assert panels.prior.shape == GRID.shape and panels.prior.max() > 0
    if name == "tower":
        assert panels.support == goal.objects[k - 1]
        assert after.obj(goal.objects[1]).on == goal.objects[0]
    _png_ok(save_prior_png(after, goals, 0, goal.objects[k], tmp_path / f"{name}.png", placed=placed))
    _png_ok(save_prior_sequence_png(s, goals, 0, tmp_path / f"{name}-seq.png", rng=np.random.default_rng(1)))
