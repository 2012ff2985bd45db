"""lgmcts: language-guided Monte-Carlo tree search for executable object rearrangement.

The front door: the few names a user needs. Everything else is internal.

>>> import lgmcts
>>> scene = lgmcts.load_scene("examples/scenes/demo-unstack-relocate.json")  # doctest: +SKIP
>>> result = lgmcts.plan(scene, lgmcts.parse("put the red blocks in a line", scene).goals)  # doctest: +SKIP
>>> lgmcts.execute_plan(scene, result.plan, goals=result.goals, mode="fast").success  # doctest: +SKIP
True

Every name but the errors is imported on first use, so that ``import lgmcts`` (and the
command line's start-up) stays light: ``parse`` / ``ParseResult`` (language, loads
Sentence-BERT on demand), ``execute_plan`` / ``ExecutionConfig`` / ``ExecutionResult``
(MuJoCo), the benchmark entry points ``get_suite`` / ``run_suite`` / ``evaluate``, and the
scene, goal, pattern and planner names. Errors are typed (:mod:`lgmcts.errors`): each has a
``message`` and a ``remedy``; :class:`PlanValidationError` alone signals a bug in lgmcts
rather than bad input.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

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

__version__ = "0.1.0"

# Every public name except the errors is imported on first use (PEP 562), so that
# `import lgmcts.cli` and `lgmcts --help` do not pay for numpy, shapely and pydantic.
_LAZY = {
    **{name: ("lgmcts.goals", name) for name in ("Goal", "GoalSet", "goals_from_dict", "goals_to_dict", "load_goals",
                                               "save_goals")},
    **{name: ("lgmcts.patterns", name) for name in ("PatternSpec", "check_goals", "register_pattern", "validate_goals")},
    **{name: ("lgmcts.planner", name) for name in ("Action", "Plan", "PlannerConfig", "PlanResult", "load_plan", "plan",
                                                 "plan_to_poses", "save_plan", "validate_plan")},
    **{name: ("lgmcts.scene", name) for name in ("Pose2D", "Scene", "SceneObject", "Workspace", "load_scene", "save_scene",
                                               "scene_from_dict", "scene_to_dict")},
    "parse": ("lgmcts.language", "parse"),
    "ParseResult": ("lgmcts.language", "ParseResult"),
    "execute_plan": ("lgmcts.physics", "execute_plan"),
    "ExecutionConfig": ("lgmcts.physics", "ExecutionConfig"),
    "ExecutionResult": ("lgmcts.physics", "ExecutionResult"),
    "get_suite": ("lgmcts.bench", "get_suite"),
    "run_suite": ("lgmcts.bench", "run_suite"),
    "evaluate": ("lgmcts.bench", "evaluate"),
}

if TYPE_CHECKING:  # the lazy names, for type checkers and IDEs
    from lgmcts.bench import evaluate, get_suite, run_suite
    from lgmcts.goals import Goal, GoalSet, goals_from_dict, goals_to_dict, load_goals, save_goals
    from lgmcts.language import ParseResult, parse
    from lgmcts.patterns import PatternSpec, check_goals, register_pattern, validate_goals
    from lgmcts.physics import ExecutionConfig, ExecutionResult, execute_plan
    from lgmcts.planner import (Action, Plan, PlannerConfig, PlanResult, load_plan, plan, plan_to_poses, save_plan,
                                validate_plan)
    from lgmcts.scene import (Pose2D, Scene, SceneObject, Workspace, load_scene, save_scene, scene_from_dict,
                              scene_to_dict)


def __getattr__(name: str):
    if name in _LAZY:
        module, attr = _LAZY[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value  # later look-ups skip __getattr__
        return value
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
