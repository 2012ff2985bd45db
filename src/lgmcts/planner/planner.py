"""Entry point :func:`plan` (LGMCTS, pattern goals) and :func:`run_model`, the search for any target model.

:func:`plan` validates its input, answers what it can before searching (already met,
infeasible, no room), then runs the search core on the rearrangement domain with the
:class:`~lgmcts.planner.targets.PatternTargets` model. :func:`run_model` takes any
:class:`~lgmcts.planner.target_model.TargetModel` (the PMCTS baseline,
:func:`lgmcts.planner.pmcts.plan_to_poses`, plugs in there) and replays a solution with
:func:`~lgmcts.planner.validate.validate_plan` before reporting it solved: a solution that
fails validation is a bug and raises :class:`PlanValidationError`.

>>> from lgmcts.goals import Goal, GoalSet
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.4 + 0.1 * i, 0.2 * i)) for i in range(3)))
>>> r = plan(s, GoalSet((Goal("line", (0, 1, 2)),)), seed=0)
>>> r.status, all(a.purpose == "goal" for a in r.plan.actions)
('solved', True)
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Callable

import numpy as np

from lgmcts.errors import PlanValidationError  # re-exported from here
from lgmcts.goals.model import GoalSet
from lgmcts.patterns import check_goals, validate_goals
from lgmcts.planner.anchors import anchor_resolutions, has_anchor_choices
from lgmcts.planner.config import PlannerConfig, PlanResult
from lgmcts.planner.domain import RearrangementProblem
from lgmcts.planner.feasibility import check_contradictions, infeasibility, prior_has_no_room
from lgmcts.planner.plan import Plan
from lgmcts.planner.target_model import TargetModel
from lgmcts.planner.targets import PatternTargets
from lgmcts.planner.validate import validate_plan
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.search import run_search

ProgressFn = Callable[[int, int, float], None]  # (iteration, nodes, best reward in [0, 1])


def plan(scene: Scene, goals: GoalSet, config: PlannerConfig | None = None, *, seed: int = 0,
         progress: ProgressFn | None = None) -> PlanResult:
    """Plan pick-and-place actions that arrange ``scene`` as ``goals`` ask.

    Args:
        scene: the start scene.
        goals: the goal set (validated against the scene first).
        config: planner knobs; default :class:`PlannerConfig` (10,000 iterations, K = 5).
        seed: seed of the only random generator; same inputs and seed give the same plan.
        progress: optional callback ``(iteration, nodes, best_reward)`` for long searches.

    Returns:
        A :class:`PlanResult`: ``solved`` with a validated plan, ``unsolved`` with the best
        partial plan, or ``infeasible`` with the reason in ``message``.

    A spatial goal with ``anchors`` (any one of them) is planned with each choice in turn,
    most promising first (:mod:`lgmcts.planner.anchors`), until one is solved; the result's
    ``goals`` then name the chosen anchor.

    Raises:
        GoalError: the goals do not fit the scene.
        ContradictoryGoalsError: two goals contradict each other (a ``GoalError`` naming both).
        PlanValidationError: a found plan failed validation (a bug).
    """
    if not has_anchor_choices(goals):
        return _plan_goals(scene, goals, config, seed=seed, progress=progress)
    validate_goals(goals, scene)
    tried: list[str] = []
    result = None
    for resolved in anchor_resolutions(goals, scene):
        result = _plan_goals(scene, resolved, config, seed=seed, progress=progress)
        chosen = [g.anchor for g, o in zip(resolved.goals, goals.goals) if o.anchors]
        if result.status == "solved":
            note = f" (anchors chosen: {chosen}; tried before: {tried})" if tried else f" (anchors chosen: {chosen})"
            return replace(result, message=(result.message + note).strip())
        tried.append(f"{chosen}: {result.status}")
    return replace(result, message=f"{result.message} No choice of anchors worked; tried {tried}.")


def _plan_goals(scene: Scene, goals: GoalSet, config: PlannerConfig | None, *, seed: int,
                progress: ProgressFn | None) -> PlanResult:
    """:func:`plan` for goals whose anchors are chosen."""
    config = config or PlannerConfig()
    t0 = time.perf_counter()
    validate_goals(goals, scene)
    check_contradictions(goals)
    if check_goals(goals, scene).ok:  # before anything that could call a satisfied scene infeasible
        return _stopped(scene, goals, "solved", "the scene already meets every goal; nothing to move.", t0,
                        config, seed)
    grid = Grid(scene.workspace, config.cell_m)
    reason = infeasibility(scene, goals, grid)
    if reason is not None:
        return _stopped(scene, goals, "infeasible", f"infeasible: {reason}", t0, config, seed)
    model = PatternTargets(goals, grid, clearance_m=config.clearance_m)
    reason = prior_has_no_room(scene, goals, grid, model.fixed_ids)
    if reason is not None:
        return _stopped(scene, goals, "unsolved", f"unsolved: {reason}", t0, config, seed)
    return run_model(scene, goals, model, grid, config, seed, progress, t0)


def run_model(scene: Scene, goals: GoalSet, model: TargetModel, grid: Grid, config: PlannerConfig, seed: int,
              progress: ProgressFn | None, t0: float) -> PlanResult:
    """Search for a plan that meets every requirement of ``model`` (the plug-in point of target models).

    Args:
        scene: the start scene; goals: the goals that the final scene is checked against (an
            empty set for models without pattern goals, e.g. :func:`lgmcts.planner.pmcts.plan_to_poses`).
        model: the :class:`~lgmcts.planner.target_model.TargetModel`; grid: the prior and f_free grid.
        config, seed, progress: as for :func:`plan`; t0: ``time.perf_counter()`` at the call's start
            (the time budget and the reported time count from it).

    Returns:
        A :class:`PlanResult`; a solution is replayed with :func:`validate_plan` first.

    Raises:
        PlanValidationError: a found plan failed validation (a bug).
    """
    problem = RearrangementProblem(model, grid, config)
    max_depth = config.max_actions or 2 * (model.n_requirements + len(scene.objects)) + 4
    res, iterations, restarts, stop = _run_with_restarts(problem, model.root(scene), config, max_depth, seed,
                                                         progress, t0)
    stats = {"iterations": iterations, "nodes": res.nodes, "time_s": 0.0, "seed": seed,
             "samples": config.samples, "max_iter": config.max_iter, "restarts": restarts}
    solved, actions = res.solved, _moves(res.actions)
    best_actions = _moves(res.best_actions)
    if not solved and len(goals) and res.best_actions:
        # the best partial plan may already meet every goal (an object that was never moved
        # happens to stand where its goals want it): that is a solution, validated like any other
        if check_goals(goals, res.best_states[-1].scene, start=scene).ok:
            solved, actions = True, best_actions
    if solved:
        plan_ = Plan("solved", tuple(actions), stats)
        report = validate_plan(scene, goals if len(goals) else None, plan_)
        if not report.ok:
            raise PlanValidationError(f"the planner produced a plan that fails validation "
                                      f"({report.describe()}); this is a bug in lgmcts, please report it "
                                      f"with the scene, goals and seed {seed}.")
        final = res.states[-1].scene if res.solved else res.best_states[-1].scene
        status, message = "solved", ""
    else:
        status = "infeasible" if stop == "exhausted" else "unsolved"
        plan_ = Plan(status, best_actions, stats)
        final = res.best_states[-1].scene
        message = ("infeasible: every branch of the search ended in a dead end (given the goals' priors, no "
                   "collision-free way to continue); check that the goals fit the table and agree with "
                   "each other." if status == "infeasible" else
                   f"unsolved: the time limit of {config.time_budget_s:g} s ran out after {iterations} "
                   f"iterations; the best partial plan meets {res.best_reward:.0%} of the requirements. Try "
                   "--time-limit, or another --seed." if stop == "time" else
                   f"unsolved: the budget of {config.max_iter} iterations ran out; the best partial plan "
                   f"meets {res.best_reward:.0%} of the requirements. Try --max-iter or another --seed.")
    if not solved and problem.dead_ends:
        (why, obj), n = problem.dead_ends.most_common(1)[0]
        what = {"empty-prior": "its goals' prior is empty there (no position satisfies them)",
                "no-target": "it cannot be stacked as asked (conflicting supports, or the support's "
                             "centre is not on its footprint)",
                "unreachable": problem.reach_notes.get(obj, "the arm cannot reach it"),
                "off-table": "its only pose (on its support's centre, or the one given) leaves the workspace"}[why]
        message += f" Most frequent dead end ({n} time(s)): object {obj} has nowhere to go: {what}."
    time_s = time.perf_counter() - t0
    stats["time_s"] = round(time_s, 6)
    remaining = () if solved else _remaining(goals, final)
    return PlanResult(status, plan_, final, iterations, res.nodes, time_s, remaining, goals, message)


def _run_with_restarts(problem, root, config: PlannerConfig, max_depth: int, seed: int, progress, t0: float):
    """The search, restarted with a fresh tree and stream when a run of ``restart_iter`` iterations
    (doubling each time) finds nothing, within ``max_iter`` iterations and ``time_budget_s`` in all.

    Run ``k`` uses ``default_rng([seed, k])`` (run 0: ``default_rng(seed)``), so results stay
    deterministic. A run that proves every branch a dead end ends the search. Returns
    ``(result, total iterations, restarts, stop)``; the result is the solved run or the run whose
    best partial plan meets the most requirements; ``stop`` is ``solved``, ``exhausted`` (every
    branch of the last run was a dead end), ``time`` or ``iterations``.
    """
    base = config.search_config(max_depth=max_depth)
    best, total, k, stop = None, 0, 0, "iterations"
    chunk = config.restart_iter or config.max_iter
    while True:
        left = config.max_iter - total
        time_left = None if config.time_budget_s is None else config.time_budget_s - (time.perf_counter() - t0)
        if best is not None and (left <= 0 or (time_left is not None and time_left <= 0)):
            stop = "iterations" if left <= 0 else "time"
            break
        sc = replace(base, max_iter=max(0, min(chunk, left)), time_budget_s=None if time_left is None else max(
            time_left, 0.0))
        res = run_search(problem, root, sc, np.random.default_rng(seed if k == 0 else [seed, k]), progress=progress)
        total += res.iterations
        if best is None or res.solved or res.best_reward > best.best_reward:
            best = res
        if res.solved or res.status == "exhausted" or res.iterations < sc.max_iter:
            stop = "solved" if res.solved else ("exhausted" if res.status == "exhausted" else "time")
            if stop == "exhausted" and not best.solved:
                best = res
            break
        k += 1
        chunk *= 2
    return best, total, k, stop


def _moves(actions) -> tuple:
    """The physical actions of a search path (members counted as placed where they stand have None)."""
    return tuple(a for a in actions if a is not None)


def _remaining(goals: GoalSet, scene: Scene) -> tuple[int, ...]:
    if not len(goals):
        return ()

    report = check_goals(goals, scene)
    return tuple(k for k, r in enumerate(report.results) if not r.ok)


def _stopped(scene, goals, status, message, t0, config, seed) -> PlanResult:
    time_s = time.perf_counter() - t0
    stats = {"iterations": 0, "nodes": 0, "time_s": round(time_s, 6), "seed": seed, "samples": config.samples,
             "max_iter": config.max_iter}
    remaining = () if status == "solved" else tuple(range(len(goals)))
    return PlanResult(status, Plan(status, (), stats), scene, 0, 0, time_s, remaining, goals, message)
