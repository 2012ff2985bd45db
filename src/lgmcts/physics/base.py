"""The contract every executor answers, and the outcome of one move.

An executor moves one object as an action asks: ``move(sim, action, states) -> MoveOutcome``.
It does not settle the world afterwards nor judge where things ended up; the caller
(:func:`lgmcts.physics.execute_plan`) settles and runs :func:`lgmcts.physics.checks.check_action`
the same way for every executor, so the modes differ only in how an object gets to its target.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import ObjectState

MODES = ("gripper", "fast", "arm")


@dataclass(frozen=True)
class MoveOutcome:
    """What the executor saw while moving.

    Attributes:
        code: None when the move went as planned, else a failure code of
            :data:`lgmcts.physics.checks.FAILURE_CODES` (``collision``, ``grasp_failed``).
        reason: empty when ``code`` is None; otherwise what happened, naming objects.
    """

    code: str | None = None
    reason: str = ""


class Executor(Protocol):
    """Moves one object. ``mode`` is its name in :data:`MODES`."""

    mode: str

    def move(self, sim: Simulation, action, states: dict[int, ObjectState]) -> MoveOutcome:
        """Carry ``action.object`` to ``action.to_pose`` on ``action.on`` (None: the table).

        ``states`` are the settled object states before the move. The object is known to be clear
        (nothing rests on it). Time may pass (``sim.step``) or the state may change kinematically.
        """
        ...
