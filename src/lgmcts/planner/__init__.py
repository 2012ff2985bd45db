"""The rearrangement planner: Algorithm 1 on the MCTS core, plans, results, validation.

>>> from lgmcts.planner import PlannerConfig
>>> PlannerConfig().max_iter
10000
"""

from lgmcts.planner.config import PLACEMENT_CLEARANCE_M, PlannerConfig, PlanResult
from lgmcts.planner.feasibility import ContradictoryGoalsError
from lgmcts.planner.plan import (
    PLAN_FORMAT,
    Action,
    Plan,
    apply_action,
    apply_plan,
    load_plan,
    plan_from_dict,
    plan_to_dict,
    save_plan,
)
from lgmcts.planner.planner import PlanValidationError, plan
from lgmcts.planner.pmcts import plan_to_poses
from lgmcts.planner.validate import ValidationReport, validate_plan

__all__ = [
    "PLACEMENT_CLEARANCE_M", "PLAN_FORMAT", "Action", "ContradictoryGoalsError", "Plan", "PlanResult", "PlanValidationError",
    "PlannerConfig", "ValidationReport", "apply_action", "apply_plan", "load_plan", "plan", "plan_from_dict",
    "plan_to_dict", "plan_to_poses", "save_plan", "validate_plan",
]
