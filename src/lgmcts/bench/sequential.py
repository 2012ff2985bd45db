"""The sequential-sampling baseline: the pattern priors sampled greedily, no tree, no relocation.

Goals are worked through in a fixed order (goals whose anchor another goal moves wait for
it; otherwise file order), and each goal's members in list order. For each member the pose
is drawn from the product of the priors of every goal containing it times f_free
(:func:`lgmcts.freespace.sample_pose`), once. There is no backtracking, no relocation of
obstacles and no unstacking: a covered member (something rests on it) or a member with no
free pose ends the attempt. This is what the paper's search adds over plain sequential
sampling (IV-B).

Restarts: for a fair contrast with the tree search (the value of the tree, not of retrying),
:func:`sequential_plan` starts over from the original scene after a failed attempt until it
has drawn as many poses as the search's iteration budget (``budget_draws``, one draw per
placed member; the search samples about one pose per iteration). A start that no attempt can
change (a covered goal member: there is no unstacking) ends at the first attempt.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from lgmcts.goals import GoalSet
from lgmcts.planner import Action, Plan
from lgmcts.scene import Scene
from lgmcts.scene.grid import Grid

SEQUENTIAL_CLEARANCE_M = 0.003  # m: the planner's placement clearance, for a fair comparison


@dataclass(frozen=True)
class SequentialResult:
    """Outcome of :func:`sequential_plan`: ``ok`` when every member was placed and the goals hold.

    ``attempts`` counts the attempts made and ``draws`` the poses drawn over all of them.
    """

    ok: bool
    plan: Plan
    final_scene: Scene
    failure: str | None
    time_s: float
    attempts: int = 1
    draws: int = 0


def _goal_order(goals: GoalSet) -> list[int]:
    moved_by = {o: k for k, g in enumerate(goals.goals) for o in g.objects}
    order: list[int] = []
    pending = list(range(len(goals)))
    while pending:
        for k in pending:
            a = goals.goals[k].anchor
            if a is None or moved_by.get(a) is None or moved_by[a] in order or moved_by[a] == k:
                order.append(k)
                pending.remove(k)
                break
        else:  # a cycle of anchors: file order
            order += pending
            break
    return order


def sequential_plan(scene: Scene, goals: GoalSet, *, seed: int = 0, budget_draws: int = 1) -> SequentialResult:
    """Place every goal member once, greedily, from prior x f_free, restarting after a failure.

    Args:
        scene, goals: the start and the goal.
        seed: seed of the one random stream shared by all attempts.
        budget_draws: restart until this many poses have been drawn over all attempts (give
            the tree search's ``max_iter``); 1 makes a single attempt.

    Returns the first successful attempt, else the last failed one (see module docstring).
    """
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    grid = Grid(scene.workspace)
    attempts = draws = 0
    while True:
        attempts += 1
        res, used, structural = _attempt(scene, goals, rng, grid)
        draws += used
        if res.ok or structural or draws >= budget_draws or used == 0:
            failure = res.failure if res.ok or attempts == 1 else f"{res.failure} (after {attempts} attempts)"
            return SequentialResult(res.ok, res.plan, res.final_scene, failure, time.perf_counter() - t0,
                                    attempts, draws)


def _attempt(scene: Scene, goals: GoalSet, rng: np.random.Generator, grid: Grid):
    """One greedy pass. Returns (result, poses drawn, whether the failure is structural)."""
    from lgmcts.freespace import sample_pose  # deferred: free space builds FFT kernels; only this baseline uses it here
    from lgmcts.patterns import PriorContext, check_goals, get_pattern  # deferred with sample_pose

    t0 = time.perf_counter()
    start = scene
    placed: dict[int, list] = {k: [] for k in range(len(goals))}
    done: set[int] = set()
    actions: list[Action] = []

    drawn = 0

    def stop(failure: str | None, structural: bool = False):
        plan = Plan("solved" if failure is None else "unsolved", tuple(actions), {"time_s": time.perf_counter() - t0})
        return SequentialResult(failure is None, plan, scene, failure, time.perf_counter() - t0), drawn, structural

    for k in _goal_order(goals):
        for obj in goals.goals[k].objects:
            if obj in done:
                continue
            if not scene.is_clear(obj):
                return stop(f"covered: object {obj} has object(s) {list(scene.children(obj))} on it "
                            f"(no unstacking)", structural=start.children(obj) == scene.children(obj))
            member_of = [j for j in range(len(goals)) if obj in goals.goals[j].objects]
            contexts = [(get_pattern(goals.goals[j].pattern),
                         PriorContext(goals.goals[j], obj, tuple(placed[j]), scene)) for j in member_of]
            support = next((s for s in (spec.support(ctx) for spec, ctx in contexts) if s is not None), None)
            if support is not None:
                base = scene.pose(support)
                if not scene.is_clear(support):
                    return stop(f"covered: support {support} of object {obj} is not clear",
                                structural=start.children(support) == scene.children(support))
                pose = base.with_xy(base.x, base.y)
            else:
                density = np.ones(grid.shape)
                for spec, ctx in contexts:
                    density = density * spec.density(ctx, grid)
                if not density.any():
                    return stop(f"no pose: the priors of object {obj} do not overlap")
                drawn += 1
                first = contexts[0]
                guess = first[0].sample(first[1], rng)
                yaw = first[0].yaw(first[1], guess.x, guess.y, rng)
                pose = sample_pose(scene, obj, grid, rng, yaw=yaw, density=density,
                                   clearance_m=SEQUENTIAL_CLEARANCE_M)
                if pose is None:
                    return stop(f"no pose: no free pose for object {obj} in its prior (no relocation)")
            actions.append(Action(obj, scene.pose(obj), pose, support, "goal"))
            scene = scene.with_pose(obj, pose, support)
            for j in member_of:
                placed[j].append((obj, pose))
            done.add(obj)
    report = check_goals(goals, scene)
    if not report.ok:
        return stop("check: " + "; ".join(report.failure_lines(goals))[:200])
    return stop(None)
