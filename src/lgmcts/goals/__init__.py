"""The goal format ``lgmcts.goal/1``."""

from lgmcts.goals.io import GOAL_FORMAT, goal_json_schema, goals_from_dict, goals_to_dict, load_goals, save_goals
from lgmcts.goals.model import CONTRADICTORY, RELATION_DIRECTIONS, RELATIONS, Goal, GoalSet

__all__ = ["CONTRADICTORY", "GOAL_FORMAT", "Goal", "GoalSet", "RELATIONS", "RELATION_DIRECTIONS",
           "goal_json_schema", "goals_from_dict", "goals_to_dict", "load_goals", "save_goals"]
