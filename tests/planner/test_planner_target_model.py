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
