"""lgmcts: language-guided Monte-Carlo tree search for executable object rearrangement.

The front door: the few names a user needs. Everything else is internal.

>>> import lgmcts
>>> scene = lgmcts.load_scene("examples/scenes/demo-unstack-relocate.json")  # doctest: +SKIP
>>> result = lgmcts.plan(scene, lgmcts.parse("put the red blocks in a line", scene).goals)  # doctest: +SKIP
>>> lgmcts.execute_plan(scene, result.plan, goals=result.goals, mode="fast").success  # doctest: +SKIP
True

``parse`` (language, loads Sentence-BERT on demand), ``execute_plan`` (MuJoCo) and the
benchmark entry points are imported lazily so that ``import lgmcts`` stays light.
"""

from __future__ import annotations

import importlib

from lgmcts.errors import (
    ExecutionError,
    GoalError,
    InfeasibleGoalError,
    LgmctsError,
    LLMError,
    ParseError,
    PlanFileError,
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
    "ExecutionResult": ("lgmcts.physics", "ExecutionResult"),
}


def __getattr__(name: str):
    if name in _LAZY:
        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'lgmcts' has no attribute {name!r}")


__all__ = [
    "Action", "ExecutionError", "ExecutionResult", "Goal", "GoalError", "GoalSet", "InfeasibleGoalError",
    "LLMError", "LgmctsError", "ParseError", "ParseResult", "PatternSpec", "Plan", "PlanFileError", "PlanResult",
    "PlannerConfig", "Pose2D", "Scene", "SceneError", "SceneObject", "Workspace", "check_goals", "execute_plan",
    "goals_from_dict", "goals_to_dict", "load_goals", "load_plan", "load_scene", "parse", "plan", "plan_to_poses",
    "register_pattern", "save_goals", "save_plan", "save_scene", "scene_from_dict", "scene_to_dict",
    "validate_goals", "validate_plan",
]
