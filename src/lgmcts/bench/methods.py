"""The methods compared on the suites, behind one interface, and the evaluation of one task.

A method is a function ``method(task, config) -> MethodOutcome`` registered under a name:

* ``lgmcts``: parse the instruction (offline parser; ``config.llm`` for a model), plan with
  MCTS (:func:`lgmcts.planner.plan`). Suites with given goals skip the parser.
* ``pmcts``: the ground-truth goal poses of ``target.scene.json`` are given; MCTS only orders
  the moves and clears the way (:func:`lgmcts.planner.plan_to_poses`).
* ``sequential`` (an ablation, not a baseline of the paper): the ground-truth goal through the
  same priors, sampled greedily with no tree, no relocation and no unstacking, restarted
  until it has drawn as many poses as the search's iteration budget
  (:mod:`lgmcts.bench.sequential`).
* ``lfsp``: an LLM gives object ids and goal poses directly (:mod:`lgmcts.bench.lfsp`);
  not run without an endpoint.

With ``config.perceive`` set, the method sees the perceived start (:mod:`lgmcts.bench.perceived`),
looks a second time when it cannot use the first (:func:`_ungrounded`), and ``lgmcts`` / ``pmcts``
plan with the clearance of :func:`lgmcts.perception.margins.perceived_clearance_m`; ``lgmcts``
draws up to ``ROBUST_PLAN_TRIES`` plans for one whose end holds in every frame the camera cannot
tell apart (:func:`lgmcts.perception.margins.holds_in_every_frame`).

:func:`evaluate` runs a method on a task, executes its plan (``config.execute``), judges the
final scene against the ground truth (:func:`lgmcts.bench.judge.judge`) and returns the fixed record of
:mod:`lgmcts.bench.results`. It never raises: a crash becomes a failure record.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field, replace
from typing import Callable

from lgmcts.bench.judge import goals_match, judge
from lgmcts.bench.registry import get_suite
from lgmcts.bench.results import make_record
from lgmcts.errors import BenchmarkError, LgmctsError
from lgmcts.goals import GoalSet

EXECUTE_MODES = ("gripper", "fast", "none")


@dataclass(frozen=True, kw_only=True)
class RunConfig:
    """How to evaluate: execution mode, planner budget, seed, LLM endpoint (never the key).

    Attributes:
        execute: "gripper", "fast" or "none" (plans are then judged geometrically).
        max_iter: planner iteration budget (paper: 10,000).
        seed: seed of every method's random generator.
        llm: model name for the LLM parser (lgmcts) and LFSP; None: offline / LFSP not run.
        base_url: OpenAI-compatible endpoint root; None: ``OPENAI_BASE_URL``.
        perceive: "none" (methods see the true start scene), "clean", "realistic" or "labelled"
            (realistic, names from a simulated detector): they see the scene perceived from a render
            of it (:mod:`lgmcts.bench.perceived`); success is still judged on the true simulated end.
    """

    execute: str = "fast"
    max_iter: int = 10_000
    seed: int = 0
    llm: str | None = None
    base_url: str | None = None
    perceive: str = "none"

    def __post_init__(self) -> None:
        if self.execute not in EXECUTE_MODES:
            raise BenchmarkError(f"unknown execution mode {self.execute!r}.", remedy=f"Use one of {list(EXECUTE_MODES)}.")
        if self.perceive not in ("none", "clean", "realistic", "labelled"):
            raise BenchmarkError(f"unknown perception mode {self.perceive!r}.",
                                 remedy="Use none, clean, realistic or labelled.")


@dataclass(frozen=True)
class MethodOutcome:
    """What a method produced before execution.

    Attributes:
        goals: the goals the plan pursues (for the executor's own check); may be empty.
        plan: the plan (None: no plan).
        plan_ok: a complete plan within budget (SR_p); None: the method did not run.
        parse_ok, goal_match, embedding_goals: see :data:`lgmcts.bench.results.RECORD_FIELDS`
            (None: no parsing).
        iterations: search iterations, or None.
        plan_time_s: wall time (s) of parsing and planning.
        failure: short reason when plan_ok is not True.
    """

    goals: GoalSet = field(default_factory=GoalSet)
    plan: object | None = None
    plan_ok: bool | None = False
    parse_ok: bool | None = None
    goal_match: bool | None = None
    embedding_goals: int | None = None
    iterations: int | None = None
    plan_time_s: float | None = None
    failure: str | None = None


MethodFn = Callable[[object, RunConfig], MethodOutcome]
_METHODS: dict[str, MethodFn] = {}


def register_method(name: str, fn: MethodFn) -> None:
    """Make ``fn(task, config) -> MethodOutcome`` available as ``--method name``."""
    _METHODS[name] = fn


def method_names() -> list[str]:
    return list(_METHODS)


def get_method(name: str) -> MethodFn:
    if name not in _METHODS:
        raise BenchmarkError(f"unknown method {name!r}.", remedy=f"Use one of {list(_METHODS)}.")
    return _METHODS[name]


def _parsed(task) -> bool:
    return get_suite(task.suite).parsed


def _planner_outcome(result, goals, t0, **kw) -> MethodOutcome:
    ok = result.status == "solved"
    message = result.message or f"goals not met: {list(result.remaining_goals)}"
    if message.startswith(f"{result.status}:"):
        message = message.split(":", 1)[1].strip()
    failure = None if ok else f"{result.status}: {message}"
    return MethodOutcome(goals, result.plan if ok else None, ok, iterations=result.iterations,
                         plan_time_s=time.perf_counter() - t0, failure=failure, **kw)


def planner_config(config: RunConfig):
    """The planner's knobs for a run: its budget and, when the method sees a perceived scene,
    the wider placement clearance that covers the perceived footprints' error
    (:func:`lgmcts.perception.margins.perceived_clearance_m`)."""
    from lgmcts.planner import PlannerConfig  # deferred: report/generate commands need no planner
    from lgmcts.planner.config import PLACEMENT_CLEARANCE_M  # deferred: as above

    if config.perceive == "none":
        return PlannerConfig(max_iter=config.max_iter)
    from lgmcts.perception.margins import perceived_clearance_m  # deferred: perception only for --perceive runs

    return PlannerConfig(max_iter=config.max_iter, clearance_m=perceived_clearance_m(PLACEMENT_CLEARANCE_M))


def run_lgmcts(task, config: RunConfig) -> MethodOutcome:
    from lgmcts.planner import plan  # deferred: report/generate commands need no planner

    t0 = time.perf_counter()
    parsed = {}
    goals = task.goals
    if _parsed(task):
        from lgmcts.language import parse  # deferred: loads Sentence-BERT; only parsed suites use it

        try:
            result = parse(task.instruction, task.scene, llm=config.llm, base_url=config.base_url)
        except LgmctsError as exc:
            return MethodOutcome(plan_ok=False, parse_ok=False, plan_time_s=time.perf_counter() - t0,
                                 failure=f"parse: {exc.message}")
        goals = result.goals
        parsed = dict(parse_ok=True, goal_match=goals_match(goals, task.goals, task.anchor_choices),
                      embedding_goals=sum("Sentence-BERT" in e.match for e in result.evidence))
    try:
        result = plan(task.scene, goals, planner_config(config), seed=config.seed)
        if config.perceive != "none" and result.status == "solved":
            result = _robust_plan(task.scene, goals, config, result)
    except LgmctsError as exc:
        return MethodOutcome(goals, None, False, plan_time_s=time.perf_counter() - t0,
                             failure=f"goal: {exc.message}", **parsed)
    return _planner_outcome(result, goals, t0, **parsed)


ROBUST_PLAN_TRIES = 3  # plans drawn (seeds seed, seed + 1, ...) for one whose end holds in every perceived frame


def _robust_plan(scene, goals, config: RunConfig, first):
    """On a perceived scene: the first of up to ``ROBUST_PLAN_TRIES`` solved plans (the first is
    ``first``, the others from the next seeds) whose planned end meets the goals whichever frame
    the camera could not tell apart is each object's
    (:func:`lgmcts.perception.margins.holds_in_every_frame`); ``first`` when none does."""
    from lgmcts.perception.margins import holds_in_every_frame  # deferred: perception only for --perceive runs
    from lgmcts.planner import plan  # deferred: as in run_lgmcts

    result = first
    for k in range(1, ROBUST_PLAN_TRIES + 1):
        if holds_in_every_frame(result.final_scene, result.goals):
            return result
        if k == ROBUST_PLAN_TRIES:
            break
        result = plan(scene, goals, planner_config(config), seed=config.seed + k)
        if result.status != "solved":
            break
    return first


def run_pmcts(task, config: RunConfig) -> MethodOutcome:
    from lgmcts.planner import plan_to_poses  # deferred: report/generate commands need no planner

    t0 = time.perf_counter()
    moved = task.goals.moved_objects
    targets = {i: task.target.pose(i) for i in moved}
    on = {i: task.target.obj(i).on for i in moved if task.target.obj(i).on is not None}
    try:
        result = plan_to_poses(task.scene, targets, planner_config(config), seed=config.seed, on=on)
    except LgmctsError as exc:
        return MethodOutcome(task.goals, None, False, plan_time_s=time.perf_counter() - t0,
                             failure=f"targets: {exc.message}")
    return _planner_outcome(result, task.goals, t0)


def run_sequential(task, config: RunConfig) -> MethodOutcome:
    from lgmcts.bench.sequential import sequential_plan  # deferred: pulls in the planner and free space

    res = sequential_plan(task.scene, task.goals, seed=config.seed, budget_draws=config.max_iter)
    return MethodOutcome(task.goals, res.plan if res.ok else None, res.ok, iterations=res.draws,
                         plan_time_s=res.time_s, failure=None if res.ok else res.failure)


def run_lfsp(task, config: RunConfig) -> MethodOutcome:
    from lgmcts.bench.lfsp import FEW_SHOT, lfsp_plan  # deferred: the LLM client is only needed with --llm

    base_url = config.base_url or os.environ.get("OPENAI_BASE_URL")
    if not config.llm or not base_url:
        return MethodOutcome(plan_ok=None, failure="not run: no LLM endpoint configured (use --llm MODEL "
                                                   "with --base-url URL or OPENAI_BASE_URL)")
    suite = get_suite(task.suite)
    examples = [suite.generate((task.index + k + 1) % suite.size) for k in range(FEW_SHOT)]
    t0 = time.perf_counter()
    plan, failure = lfsp_plan(task, examples, model=config.llm, base_url=base_url, parsed=suite.parsed)
    return MethodOutcome(task.goals, plan, plan is not None, plan_time_s=time.perf_counter() - t0, failure=failure)


for _name, _fn in (("lgmcts", run_lgmcts), ("pmcts", run_pmcts), ("sequential", run_sequential),
                   ("lfsp", run_lfsp)):
    register_method(_name, _fn)


@dataclass(frozen=True)
class Evaluation:
    """A record plus what the report's gallery needs: the plan and the final scene (or None)."""

    record: dict
    plan: object | None = None
    final_scene: object | None = None


def _ungrounded(out: MethodOutcome) -> bool:
    """The method could not use what the camera saw: the parse failed, or the perceived start
    was not a valid arrangement."""
    return out.parse_ok is False or (out.failure or "").startswith("infeasible: the start scene is not a valid")


def evaluate(task, method: str, config: RunConfig) -> Evaluation:
    """Run ``method`` on ``task``, execute, judge against the ground truth. Never raises."""
    base = {"task": task.id, "suite": task.suite, "method": method}
    try:
        seen = task
        if config.perceive != "none":  # the method sees only what the camera perceived of the start
            # deferred: perception renders with MuJoCo; only --perceive runs
            from lgmcts.bench.perceived import perceive_task

            look = perceive_task(task, config.perceive, seed=config.seed * 100_003 + task.index)
            seen = look.task
        out = get_method(method)(seen, config)
        if seen is not task:  # look again, after moving aside what may hide objects or is named in doubt
            from lgmcts.bench.perceived import look_again, names_in_doubt  # deferred: as above

            ungrounded = _ungrounded(out)
            doubts = () if ungrounded else names_in_doubt(look, task.instruction)
            again = look_again(task, look, config.perceive, seed=config.seed * 100_003 + task.index,
                               ids=doubts or None) if ungrounded or doubts else None
            if again is not None:
                out_again = get_method(method)(again.task, config)
                if ungrounded or not _ungrounded(out_again):  # a usable first look is kept over an unusable second
                    look, seen, out = again, again.task, out_again
        if seen is not task and out.plan is not None:  # (after the moves made to look under objects)
            from lgmcts.bench.perceived import plan_in_true_frames  # deferred: as above

            moved = plan_in_true_frames(out.plan, seen.scene, look.truth)
            out = replace(out, plan=replace(moved, actions=look.prelude + moved.actions))
    except Exception as exc:  # noqa: BLE001 - a crashed task is a failure record, never an aborted run
        return Evaluation(make_record(**base, plan_ok=False, exec_ok=False if config.execute != "none" else None,
                                      failure=f"crash: {type(exc).__name__}: {exc}"))
    plan = out.plan
    no_exec = False if config.execute != "none" else None
    if plan is not None and not isinstance(getattr(plan, "actions", None), tuple):
        return Evaluation(make_record(**base, plan_ok=False, exec_ok=no_exec,
                                      failure=f"crash: method {method!r} returned a {type(plan).__name__}, not a Plan"))
    acts = plan.actions if plan is not None else ()
    fields = dict(base, parse_ok=out.parse_ok, goal_match=out.goal_match, embedding_goals=out.embedding_goals,
                  plan_ok=out.plan_ok,
                  n_actions=len(acts) if plan is not None else None,
                  n_relocations=sum(a.purpose == "relocate" for a in acts) if plan is not None else None,
                  n_unstack=sum(a.purpose == "unstack" for a in acts) if plan is not None else None,
                  iterations=out.iterations, plan_time_s=out.plan_time_s, failure=out.failure)
    if out.plan_ok is None:  # not run
        return Evaluation(make_record(**fields))
    if not out.plan_ok:
        fields["exec_ok"] = no_exec
        return Evaluation(make_record(**fields))
    try:
        final, failure, exec_ok = judge(task, plan, out, config, fields)
    except Exception as exc:  # noqa: BLE001
        fields.update(exec_ok=no_exec,
                      failure=f"crash: {type(exc).__name__}: {exc}")
        return Evaluation(make_record(**fields), plan)
    fields.update(exec_ok=exec_ok, failure=failure)
    return Evaluation(make_record(**fields), plan, final)
