"""Planning in clutter (issue 11): sound early answers, contradictions, anchors and tower bases
that are moved to make room, members kept where they stand, determinism."""

import pytest

from lgmcts.bench import get_suite
from lgmcts.cli import main
from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet, goals_to_dict
from lgmcts.patterns import check_goals
from lgmcts.planner import ContradictoryGoalsError, PlannerConfig, plan, validate_plan
from lgmcts.planner.feasibility import infeasibility
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace, scene_to_dict
from lgmcts.scene.grid import Grid

WS = Workspace((0.3, 0.7), (-0.4, 0.4))


def block(i, x, y, size=0.04, yaw=0.0):
    return SceneObject(i, "block", "red", Box((size, size, 0.02)), Pose2D(x, y, yaw))


def test_precheck_never_rejects_a_feasible_benchmark_task():
    # every task of both suites is feasible by construction; the pre-check may never say otherwise
    for sid, indices in (("clutter-v1", range(0, 300, 31)), ("elgr-v1", range(0, 800, 83))):
        suite = get_suite(sid)
        for i in indices:
            t = suite.generate(i)
            assert infeasibility(t.scene, t.goals, Grid(t.scene.workspace)) is None, t.id
            assert infeasibility(t.target, t.goals, Grid(t.scene.workspace)) is None, t.id


def test_a_line_of_seven_big_boxes_already_standing_is_solved_with_zero_actions():
    # 7 boxes of 8.5 cm side by side across the table (y), gaps of 2.5 cm: a line already
    scene = Scene(WS, tuple(block(i, 0.5, -0.33 + 0.11 * i, size=0.085) for i in range(7)))
    goals = GoalSet((Goal("line", tuple(range(7))),))
    assert check_goals(goals, scene).ok
    res = plan(scene, goals, seed=0)
    assert res.status == "solved" and res.plan.actions == () and res.iterations == 0


def test_a_satisfied_target_scene_is_solved_with_zero_actions():
    t = get_suite("clutter-v1").generate(2)
    res = plan(t.target, t.goals, seed=0)
    assert res.status == "solved" and res.plan.actions == ()


@pytest.mark.parametrize("goals, words", [
    ((Goal("line", (0, 1, 2, 3)), Goal("circle", (0, 1, 2, 3))), "line and spread around a circle"),
    ((Goal("spatial", (0,), ("left",), 1), Goal("spatial", (0,), ("right",), 1)), "contradict"),
    ((Goal("spatial", (0,), ("behind",), 1), Goal("spatial", (1,), ("behind",), 0)), "contradict"),
    ((Goal("tower", (0, 1)), Goal("tower", (2, 1))), "object 1"),
    ((Goal("tower", (0, 1)), Goal("tower", (1, 0))), "object"),
])
def test_contradicting_goals_are_a_typed_error_naming_both(goals, words):
    scene = Scene(WS, tuple(block(i, 0.35 + 0.08 * i, -0.2 + 0.1 * i) for i in range(5)))
    with pytest.raises(GoalError) as info:  # ContradictoryGoalsError, or validate_goals' own (spatial)
        plan(scene, GoalSet(goals), seed=0)
    msg = str(info.value)
    if goals[1].pattern == "circle":
        assert isinstance(info.value, ContradictoryGoalsError)
    assert "#1" in msg and "#2" in msg and words in msg and info.value.remedy


def test_goals_that_only_share_objects_compatibly_are_not_contradictions():
    scene = Scene(WS, tuple(block(i, 0.35 + 0.08 * (i % 4), -0.3 + 0.15 * (i // 4)) for i in range(8)))
    goals = GoalSet((Goal("line", (0, 1, 2)), Goal("circle", (0, 4, 5, 6)),
                     Goal("spatial", (7,), ("left",), 3), Goal("spatial", (7,), ("front",), 3)))
    res = plan(scene, goals, PlannerConfig(max_iter=50), seed=0)  # runs: no error up front
    assert res.status in ("solved", "unsolved", "infeasible")


def test_cli_exits_2_on_contradicting_goals(tmp_path, capsys):
    scene = Scene(WS, tuple(block(i, 0.35 + 0.08 * i, -0.2 + 0.1 * i) for i in range(4)))
    (tmp_path / "s.json").write_text(__import__("json").dumps(scene_to_dict(scene)))
    goals = GoalSet((Goal("line", (0, 1, 2, 3)), Goal("circle", (0, 1, 2, 3))))
    (tmp_path / "g.json").write_text(__import__("json").dumps(goals_to_dict(goals)))
    code = main(["plan", "--scene", str(tmp_path / "s.json"), "--goal", str(tmp_path / "g.json"),
                 "--plan-file", str(tmp_path / "p.json")])
    err = capsys.readouterr().err
    assert code == 2 and "error:" in err and "#1" in err and "#2" in err and "fix:" in err


def test_an_anchor_by_the_edge_is_moved_and_the_spatial_goal_still_holds():
    # the anchor touches the left edge (+y): nothing fits to its left until it is moved
    scene = Scene(WS, (block(0, 0.5, 0.378), block(1, 0.4, -0.2), block(2, 0.6, 0.0)))
    goals = GoalSet((Goal("spatial", (1,), ("left",), 0), Goal("line", (1, 2))))
    res = plan(scene, goals, seed=0)
    assert res.status == "solved", res.message
    assert 0 in [a.object for a in res.plan.actions]  # the anchor moved
    assert validate_plan(scene, goals, res.plan).ok and check_goals(goals, res.final_scene).ok


def test_a_tower_base_that_is_an_anchor_is_moved_with_its_dependents_rechecked():
    # a plate by the left edge is the tower base and the anchor of "fork left of plate"
    plate = SceneObject(0, "plate", "white", Cylinder(0.1, 0.02), Pose2D(0.6, 0.395))
    bowl = SceneObject(1, "bowl", "blue", Cylinder(0.07, 0.05), Pose2D(0.45, -0.3))
    fork = SceneObject(2, "fork", "gray", Box((0.19, 0.025, 0.013)), Pose2D(0.3, -0.05, 0.0))
    knife = SceneObject(3, "knife", "gray", Box((0.21, 0.02, 0.013)), Pose2D(0.8, -0.4, 0.0))
    ws = Workspace((0.2, 1.0), (-0.5, 0.5))
    scene = Scene(ws, (plate, bowl, fork, knife))
    goals = GoalSet((Goal("tower", (0, 1)), Goal("spatial", (2,), ("left",), 0),
                     Goal("spatial", (3,), ("right",), 0)))
    res = plan(scene, goals, seed=0)
    assert res.status == "solved", res.message
    moves = [a.object for a in res.plan.actions]
    assert 0 in moves
    assert validate_plan(scene, goals, res.plan).ok and check_goals(goals, res.final_scene).ok
    # the goals anchored on the plate were met after its last move
    last_plate = max(k for k, o in enumerate(moves) if o == 0)
    assert {1, 2, 3} <= set(moves[last_plate + 1:]) | {o for o in (1, 2, 3) if o not in moves}


def test_fixed_objects_are_never_picked_up():
    scene = Scene(WS, (block(0, 0.5, 0.378), block(1, 0.4, -0.2)))
    goals = GoalSet((Goal("spatial", (1,), ("left",), 0),))
    from lgmcts.planner.domain import RearrangementProblem
    from lgmcts.planner.targets import PatternTargets
    import numpy as np

    grid = Grid(WS)
    model = PatternTargets(goals, grid, fixed_ids=frozenset({0}))
    problem = RearrangementProblem(model, grid, PlannerConfig())
    rng = np.random.default_rng(0)
    state = model.root(scene)
    outs = [problem.sample(state, rng) for _ in range(20)]
    assert all(o is None or o.__class__.__name__ == "_Exhausted" or o.action.object != 0 for o in outs)


def test_members_already_in_place_are_kept_and_plans_get_shorter():
    t = get_suite("clutter-v1").generate(220)
    short = plan(t.scene, t.goals, seed=0)
    every = plan(t.scene, t.goals, PlannerConfig(keep_prob=0.0), seed=0)
    assert short.solved and every.solved
    assert validate_plan(t.scene, t.goals, short.plan).ok
    assert len(short.plan.actions) < len(every.plan.actions)
    assert all(a is not None for a in short.plan.actions)


def test_time_limit_stops_with_the_best_partial_plan_and_the_reason():
    t = get_suite("clutter-v1").generate(30)
    res = plan(t.scene, t.goals, PlannerConfig(time_budget_s=0.02), seed=0)
    assert res.status == "unsolved" and "time limit" in res.message
    assert validate_plan(t.scene, None, res.plan).ok  # the partial plan is executable


def test_clutter_plans_are_deterministic():
    t = get_suite("clutter-v1").generate(4)
    a, b = plan(t.scene, t.goals, seed=3), plan(t.scene, t.goals, seed=3)
    assert a.solved and [x.to_dict() for x in a.plan.actions] == [x.to_dict() for x in b.plan.actions]
    assert validate_plan(t.scene, t.goals, a.plan).ok


def test_room_mask_keeps_an_anchor_off_the_edge_its_relation_points_to():
    from lgmcts.planner.targets import PatternTargets

    scene = Scene(WS, (block(0, 0.5, 0.0), block(1, 0.4, -0.2)))
    grid = Grid(WS)
    model = PatternTargets(GoalSet((Goal("spatial", (1,), ("left",), 0),)), grid)
    mask = model.room_mask(scene, 0)
    xs, ys = grid.mesh
    need = scene.obj(0).radius + 2 * scene.obj(1).radius
    assert not mask[ys > WS.y[1] - need + 0.002].any()  # nothing to its left: no room
    assert mask[(ys < 0.0)].all()  # far from the left edge: room everywhere
    assert model.room_mask(scene, 1) is None  # nothing is anchored on object 1
