"""Physics: execute plans in MuJoCo with a suction gripper (or kinematically) and check them.

>>> from lgmcts.physics import execute_plan  # doctest: +SKIP
>>> result = execute_plan(scene, plan, goals=goals, mode="fast")  # doctest: +SKIP
>>> result.success, result.failed_action, result.code, result.reason  # doctest: +SKIP

How an execution goes (:func:`execute_plan`):

1. :mod:`~lgmcts.physics.model` builds the world: a table whose top is the workspace, every
   object a free body of its real shape (non-convex prisms split into convex mesh pieces by
   :mod:`~lgmcts.physics.convex`), stacked objects on their supports, a mocap suction cup.
2. :mod:`~lgmcts.physics.settle` settles the start; a scene that cannot stand as described
   (overlapping bodies, a top-heavy tower, an object whose mass overhangs its support) is an
   :class:`~lgmcts.errors.ExecutionError`.
3. For each action: an object with something resting on it cannot be picked
   (``covered_pick``); otherwise the executor of the chosen mode moves it
   (:mod:`~lgmcts.physics.gripper` or :mod:`~lgmcts.physics.fast`), picking it where it
   actually is in the simulation. The world settles and :mod:`~lgmcts.physics.checks` judges
   the result with named tolerances. Execution stops at the first failing action.
4. The settled end is read back (:mod:`~lgmcts.physics.state`: poses, and support relations
   inferred from contacts and heights) as a :class:`~lgmcts.scene.Scene` and, with goals,
   judged by :func:`lgmcts.patterns.check_goals`.

Failure codes (``ExecutionResult.code``): see :data:`FAILURE_CODES` and
:mod:`lgmcts.physics.checks`.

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
