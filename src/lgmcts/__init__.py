"""lgmcts: language-guided Monte-Carlo tree search for executable object rearrangement.

The front door: the few names a user needs. Everything else is internal.
"""

from lgmcts.errors import (
    GoalError,
    InfeasibleGoalError,
    LgmctsError,
    ParseError,
    PlanFileError,
    SceneError,
)
from lgmcts.goals import Goal, GoalSet, goals_from_dict, goals_to_dict, load_goals, save_goals
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace, load_scene, save_scene, scene_from_dict, scene_to_dict

__version__ = "0.1.0"

__all__ = [
    "Goal", "GoalError", "GoalSet", "InfeasibleGoalError", "LgmctsError", "ParseError", "PlanFileError",
    "Pose2D", "Scene", "SceneError", "SceneObject", "Workspace", "goals_from_dict", "goals_to_dict",
    "load_goals", "load_scene", "save_goals", "save_scene", "scene_from_dict", "scene_to_dict",
]
