"""Plans from the planner execute successfully in both modes over seeded scenes and goals."""

import numpy as np
import pytest

from conftest import random_scene
from lgmcts.goals import Goal, GoalSet
from lgmcts.physics import execute_plan

planner = pytest.importorskip("lgmcts.planner.planner")

SUPPORTS = ("square", "round", "hexagon", "block")


def _task(seed: int):
    """A seeded scene (some with a stacked object) and one or two goals over its objects."""
    scene = random_scene(100 + seed, n=7, n_stacked=1 if seed % 3 == 0 else 0)
    rng = np.random.default_rng(seed)
    ids = [o.id for o in scene.objects]
    kind = ("line", "circle", "rectangle", "tower", "line+spatial", "circle+spatial")[seed % 6]
    bases = [o.id for o in scene.objects if o.name in SUPPORTS]
    if kind == "tower" and len(bases) < 2:
        kind = "line"
    if kind == "tower":
        goals = (Goal("tower", tuple(int(i) for i in rng.choice(bases, 2, replace=False))),)
    elif "+" in kind:
        first, _ = kind.split("+")
        n = 3 if first == "line" else 4
        members = [int(i) for i in rng.choice(ids, n + 2, replace=False)]
        rel = ("left", "right", "front", "behind")[seed % 4]
        goals = (Goal(first, tuple(members[:n])), Goal("spatial", (members[n],), (rel,), members[n + 1]))
    else:
        n = {"line": 3, "circle": 4, "rectangle": 4}[kind]
        goals = (Goal(kind, tuple(int(i) for i in rng.choice(ids, n, replace=False))),)
    return kind, scene, GoalSet(goals)


@pytest.mark.parametrize("seed", range(12))
def test_planned_plans_execute_in_fast_mode(seed):
    kind, scene, goals = _task(seed)
    result = planner.plan(scene, goals, seed=seed)
    if result.status != "solved":
        pytest.skip(f"planner did not solve {kind} (status {result.status})")
    r = execute_plan(scene, result.plan, goals=goals, mode="fast")
    assert r.success, f"{kind}: {r.summary()} {r.goal_problems}"
    assert r.goals_checked


@pytest.mark.parametrize("seed", (0, 3, 4))
def test_planned_plans_execute_with_the_gripper(seed):
    kind, scene, goals = _task(seed)
    result = planner.plan(scene, goals, seed=seed)
    if result.status != "solved":
        pytest.skip(f"planner did not solve {kind} (status {result.status})")
    r = execute_plan(scene, result.plan, goals=goals, mode="gripper")
    assert r.success, f"{kind}: {r.summary()} {r.goal_problems}"


def test_a_plan_result_is_accepted_and_a_wrong_type_is_a_typed_error():
    from lgmcts.errors import PlanFileError

    kind, scene, goals = _task(1)
    result = planner.plan(scene, goals, seed=1)
    assert result.status == "solved"
    assert execute_plan(scene, result, goals=goals, mode="fast").success
    with pytest.raises(PlanFileError, match="expected a Plan"):
        execute_plan(scene, [1, 2], mode="fast")
