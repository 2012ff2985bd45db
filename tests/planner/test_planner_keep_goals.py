"""Keep goals in planning and checking: kept objects are never picked up and must not move."""

from __future__ import annotations

from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import check_goals, validate_goals
from lgmcts.planner import PlannerConfig, plan
from lgmcts.planner.plan import Action, Plan
from lgmcts.planner.validate import validate_plan
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

import pytest

BLK = Box((0.04, 0.04, 0.04))


def _scene(on_top: bool = False) -> Scene:
    objs = [SceneObject(0, "block", "red", BLK, Pose2D(0.40, 0.00)),
            SceneObject(1, "block", "blue", BLK, Pose2D(0.40, 0.00) if on_top else Pose2D(0.60, 0.30), 0 if on_top else None),
            SceneObject(2, "block", "green", BLK, Pose2D(0.62, -0.25)),
            SceneObject(3, "block", "yellow", BLK, Pose2D(0.35, 0.28))]
    return Scene(Workspace(), tuple(objs))


def test_kept_objects_are_not_moved_and_the_other_goals_are_met():
    s = _scene()
    goals = GoalSet((Goal("line", (0, 2, 3)), Goal("keep", (1,))))
    r = plan(s, goals, PlannerConfig(max_iter=2000), seed=0)
    assert r.status == "solved"
    assert all(a.object != 1 for a in r.plan.actions)
    assert check_goals(goals, r.final_scene, start=s).ok


def test_a_kept_object_is_not_unstacked_even_when_that_is_the_only_way():
    s = _scene(on_top=True)  # the kept blue block rests on the red block, which the line must move
    free = plan(s, GoalSet((Goal("line", (0, 2, 3)),)), PlannerConfig(max_iter=2000), seed=0)
    assert free.status == "solved" and any(a.object == 1 for a in free.plan.actions)
    goals = GoalSet((Goal("line", (0, 2, 3)), Goal("keep", (1,))))
    kept = plan(s, goals, PlannerConfig(max_iter=300), seed=0)
    assert all(a.object != 1 for a in kept.plan.actions)
    if kept.status == "solved":  # the line may be built through the red block where it stands, under the kept one
        assert all(a.object != 0 for a in kept.plan.actions)
        assert validate_plan(s, goals, kept.plan).ok
        assert check_goals(goals, kept.final_scene, start=s).ok


def test_only_keep_goals_need_no_action():
    r = plan(_scene(), GoalSet((Goal("keep", (1, 2)),)), seed=0)
    assert r.status == "solved" and r.plan.actions == ()


def test_validate_plan_and_check_goals_enforce_keep():
    s = _scene()
    goals = GoalSet((Goal("keep", (1,)),))
    moved = Plan("solved", (Action(1, s.pose(1), Pose2D(0.60, 0.10), None, "relocate"),))
    report = validate_plan(s, goals, moved)
    assert not report.ok and report.action_index == 1 and "keep goal" in report.message
    end = s.with_pose(1, Pose2D(0.60, 0.10))
    assert check_goals(goals, end, start=s).ok is False
    assert "moved 0.2000 m" in check_goals(goals, end, start=s).results[0].reason
    assert check_goals(goals, s.with_pose(1, Pose2D(0.603, 0.30)), start=s).ok  # settling drift is tolerated


def test_goals_that_keep_and_move_the_same_object_are_invalid():
    with pytest.raises(GoalError) as info:
        validate_goals(GoalSet((Goal("line", (0, 1, 2)), Goal("keep", (1,)))), _scene())
    assert "keeps blue block (id 1) in place" in str(info.value)


def test_the_domain_never_chooses_a_kept_object_to_unstack_or_relocate():
    import numpy as np

    from lgmcts.planner.domain import RearrangementProblem
    from lgmcts.planner.targets import PatternTargets
    from lgmcts.scene.grid import Grid

    s = _scene(on_top=True)
    cfg = PlannerConfig(max_iter=10)
    grid = Grid(s.workspace, cfg.cell_m)
    for goals, may_move_1 in ((GoalSet((Goal("line", (0, 2, 3)),)), True),
                              (GoalSet((Goal("line", (0, 2, 3)), Goal("keep", (1,)))), False)):
        model = PatternTargets(goals, grid)
        problem = RearrangementProblem(model, grid, cfg)
        state = model.root(s)
        rng = np.random.default_rng(0)
        movers = {t.action.object for t in (problem.simulate(state, 0, rng) for _ in range(5))
                  if t is not None and hasattr(t, "action")}
        assert (1 in movers) == may_move_1


def test_relocation_never_picks_a_kept_blocker():
    import numpy as np

    from lgmcts.planner.domain import RearrangementProblem
    from lgmcts.planner.targets import PatternTargets
    from lgmcts.scene.grid import Grid

    s = _scene()
    cfg = PlannerConfig(max_iter=10)
    grid = Grid(s.workspace, cfg.cell_m)
    for goals, expect_mover in ((GoalSet((Goal("line", (0, 2, 3)),)), 1),
                                (GoalSet((Goal("line", (0, 2, 3)), Goal("keep", (1,)))), None)):
        model = PatternTargets(goals, grid)
        problem = RearrangementProblem(model, grid, cfg)
        state = model.root(s)
        t = problem._relocate(state, 0, model.target(state, 0), s.pose(1), (1,), np.random.default_rng(0))
        assert (t.action.object if t is not None else None) == expect_mover
