"""The target model contract: both shipped models answer TargetModel, and a new model plugs into
the same search (run_model) without touching the planner."""

import time

import numpy as np

from lgmcts.goals import Goal, GoalSet
from lgmcts.planner import PlannerConfig, validate_plan
from lgmcts.planner.planner import run_model
from lgmcts.planner.pmcts import PoseTargets
from lgmcts.planner.state import PlanState
from lgmcts.planner.target_model import Target, TargetModel
from lgmcts.planner.targets import PatternTargets
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid

WS = Workspace()
BLK = Box((0.04, 0.04, 0.04))


def _scene():
    return Scene(WS, tuple(SceneObject(i, "block", "red", BLK, Pose2D(0.4 + 0.08 * i, -0.3 + 0.05 * i)) for i in range(4)))


class RightHalf:
    """A new kind of goal: these objects must end up with y > 0.2 (anywhere there)."""

    def __init__(self, ids, grid):
        self.ids, self.grid = tuple(ids), grid
        self.n_requirements = len(self.ids)
        self.fixed_ids = frozenset()
        d = (grid.mesh[1] > 0.2).astype(float)
        c = np.cumsum(d.ravel())
        self._prior = (d, c, float(c[-1]))

    def root(self, scene):
        return PlanState(scene, tuple(() for _ in self.ids))

    def groups(self, state):
        return [(o,) for k, o in enumerate(self.ids) if not state.placed[k]]

    def target(self, state, obj):
        return Target(obj, density_fn=lambda: self._prior, yaw_hint=0.0)

    def apply(self, state, obj, pose, on, purpose):
        placed = list(state.placed)
        if obj in self.ids:
            k = self.ids.index(obj)
            placed[k] = ((obj, pose),) if purpose == "goal" else ()
        return PlanState(state.scene.with_pose(obj, pose, on), tuple(placed))

    def accepts(self, old, new):
        return True

    def keep_out(self, state, moving):
        return ()


def test_the_shipped_models_answer_the_contract():
    grid = Grid(WS)
    scene = _scene()
    assert isinstance(PatternTargets(GoalSet((Goal("line", (0, 1, 2)),)), grid), TargetModel)
    assert isinstance(PoseTargets(scene, {0: Pose2D(0.5, 0.0)}, None, grid), TargetModel)
    assert isinstance(RightHalf((0,), grid), TargetModel)
    assert not isinstance(object(), TargetModel)


def test_a_new_target_model_plugs_into_the_same_search():
    grid = Grid(WS)
    scene = _scene()
    config = PlannerConfig(time_budget_s=None, max_iter=500)
    res = run_model(scene, GoalSet(), RightHalf((1, 2), grid), grid, config, 3, None, time.perf_counter())
    assert res.status == "solved"
    assert sorted(a.object for a in res.plan.actions) == [1, 2]
    for o in (1, 2):
        assert res.final_scene.pose(o).y > 0.2 - 0.005  # a cell of the prior (5 mm) plus jitter inside it
    assert validate_plan(scene, None, res.plan).ok
    again = run_model(scene, GoalSet(), RightHalf((1, 2), grid), grid, config, 3, None, time.perf_counter())
    assert again.plan.actions == res.plan.actions  # same seed, same plan


def test_a_grid_prior_draws_the_cells_of_a_dense_cumsum_and_knows_when_it_is_empty():
    """GridPrior (the product density of a target): values at the floor are zeroed, draws pick the
    cells a dense cumsum + searchsorted picks, ``empty`` is ``not total > 0``, and the region is
    the support when it is narrow."""
    from lgmcts.planner.target_model import DENSITY_FLOOR, KEEP_OUT_MAX_FRACTION, GridPrior

    grid = Grid(WS)
    rng = np.random.default_rng(4)
    for k in range(30):
        d = rng.random(grid.shape) * (rng.random(grid.shape) < (0.02, 0.3, 0.9)[k % 3])
        d[rng.random(grid.shape) < 0.01] = DENSITY_FLOOR / 2  # below the floor: zero
        if k % 10 == 9:
            d[:] = DENSITY_FLOOR / 2
        if k % 10 == 8:  # one faint cell: not empty
            d[:] = 0.0
            d[5, 7] = 1e-9
        prior = GridPrior(d)
        want = np.where(d > DENSITY_FLOOR, d, 0.0)
        np.testing.assert_array_equal(prior.density, want)
        c = np.cumsum(want.ravel())
        assert prior.total == c[-1] and prior.empty == (not prior.total > 0)
        assert Target(0, density_fn=lambda: prior).empty == prior.empty
        if not prior.empty:
            u = rng.random(200) * prior.total
            cells = np.minimum(np.searchsorted(c, u, side="right"), want.size - 1)
            from lgmcts.scene.grid import draw_cells
            np.testing.assert_array_equal(draw_cells(prior.cells, prior.cdf, u, want.size), cells)
        support = want > 0
        if support.mean() <= KEEP_OUT_MAX_FRACTION:
            np.testing.assert_array_equal(prior.region, support)
        else:
            assert prior.region is None
