"""Physics: execute plans in MuJoCo with a suction gripper (or kinematically) and check them.

>>> from lgmcts.physics import execute_plan  # doctest: +SKIP
>>> result = execute_plan(scene, plan, goals=goals, mode="fast")  # doctest: +SKIP
>>> result.success, result.failed_action, result.reason  # doctest: +SKIP

``MUJOCO_GL`` defaults to ``egl`` (headless offscreen rendering); it must be set before
MuJoCo is first imported, which is why it is set here.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from lgmcts.physics.base import MODES, Executor, MoveOutcome  # noqa: E402
from lgmcts.physics.checks import FAILURE_CODES, yaw_error, yaw_period  # noqa: E402
from lgmcts.physics.model import build_model, color_rgba  # noqa: E402
from lgmcts.physics.result import ActionReport, ExecutionResult  # noqa: E402
from lgmcts.physics.run import ExecutionConfig, execute_plan  # noqa: E402

__all__ = ["ActionReport", "ExecutionConfig", "ExecutionResult", "Executor", "FAILURE_CODES", "MODES",
           "MoveOutcome", "build_model", "color_rgba", "execute_plan", "yaw_error", "yaw_period"]
