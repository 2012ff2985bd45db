"""lgmcts: language-guided Monte-Carlo tree search for executable object rearrangement.

The front door: the few names a user needs. Everything else is internal.

>>> import lgmcts
>>> scene = lgmcts.load_scene("examples/scenes/demo-unstack-relocate.json")  # doctest: +SKIP
>>> result = lgmcts.plan(scene, lgmcts.parse("put the red blocks in a line", scene).goals)  # doctest: +SKIP
>>> lgmcts.execute_plan(scene, result.plan, goals=result.goals, mode="fast").success  # doctest: +SKIP
True

``parse`` / ``ParseResult`` (language, loads Sentence-BERT on demand), ``execute_plan`` /
``ExecutionConfig`` / ``ExecutionResult`` (MuJoCo) and the benchmark entry points
``get_suite`` / ``run_suite`` / ``evaluate`` are imported lazily so that ``import lgmcts``
stays light. Errors are typed (:mod:`lgmcts.errors`): each has a ``message`` and a ``remedy``;
:class:`PlanValidationError` alone signals a bug in lgmcts rather than bad input.
"""

from __future__ import annotations

import importlib

from lgmcts.errors import (
    BenchmarkError,
    ConfigError,
    ExecutionError,
    GoalError,
    LgmctsError,
    LLMError,
    ParseError,
    PlanFileError,
    PlanValidationError,
    SceneError,
)
from lgmcts.goals import Goal, GoalSet, goals_from_dict, goals_to_dict, load_goals, save_goals
from lgmcts.patterns import PatternSpec, check_goals, register_pattern, validate_goals
from lgmcts.planner import Action, Plan, PlannerConfig, PlanResult, load_plan, plan, plan_to_poses, save_plan, validate_plan
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace, load_scene, save_scene, scene_from_dict, scene_to_dict

__version__ = "0.1.0"

_LAZY = {
    "parse": ("lgmcts.language", "parse"),
    "ParseResult": ("lgmcts.language", "ParseResult"),
    "execute_plan": ("lgmcts.physics", "execute_plan"),
    "ExecutionConfig": ("lgmcts.physics", "ExecutionConfig"),
    "ExecutionResult": ("lgmcts.physics", "ExecutionResult"),
    "get_suite": ("lgmcts.bench", "get_suite"),
    "run_suite": ("lgmcts.bench", "run_suite"),
    "evaluate": ("lgmcts.bench", "evaluate"),
}


def __getattr__(name: str):
    if name in _LAZY:
        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'lgmcts' has no attribute {name!r}")


__all__ = [
    "Action", "BenchmarkError", "ConfigError", "ExecutionConfig", "ExecutionError", "ExecutionResult", "Goal",
    "GoalError", "GoalSet", "LLMError", "LgmctsError", "ParseError", "ParseResult", "PatternSpec", "Plan",
    "PlanFileError", "PlanResult", "PlanValidationError", "PlannerConfig", "Pose2D", "Scene", "SceneError",
    "SceneObject", "Workspace", "check_goals", "evaluate", "execute_plan", "get_suite", "goals_from_dict",
    "goals_to_dict", "load_goals", "load_plan", "load_scene", "parse", "plan", "plan_to_poses", "register_pattern",
    "run_suite", "save_goals", "save_plan", "save_scene", "scene_from_dict", "scene_to_dict", "validate_goals",
    "validate_plan",
]


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
