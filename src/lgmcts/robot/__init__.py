"""Arms from published kinematics: FK, closed-form IK, reachability, MuJoCo models, program export.

>>> from lgmcts.robot import get_robot
>>> get_robot("ur5e").tool_offset_m
0.12

Modules: :mod:`~lgmcts.robot.base` (the ``Robot`` contract, ``BasePose``),
:mod:`~lgmcts.robot.ur5e` (the UR5e as data), :mod:`~lgmcts.robot.kinematics` (FK, IK),
:mod:`~lgmcts.robot.model` (the arm in a ``mujoco.MjSpec``), :mod:`~lgmcts.robot.reach`
(f_reach and the exact reachability check), :mod:`~lgmcts.robot.motion` (the waypoints of a
pick and place) and :mod:`~lgmcts.robot.export` (``lgmcts.robot-plan/1`` and URScript).
"""

from lgmcts.errors import ExecutionError
from lgmcts.robot.base import DEFAULT_BASE, BasePose, DHTable, Robot
from lgmcts.robot.ur5e import UR5E

ROBOTS = {"ur5e": UR5E}  # add an arm here: its Robot value with its own ik function


def get_robot(name: str) -> Robot:
    """The registered arm called ``name`` (see ``ROBOTS``)."""
    try:
        return ROBOTS[name.strip().lower()]
    except KeyError:
        raise ExecutionError(f"unknown robot {name!r}.", remedy=f"Use one of {sorted(ROBOTS)}.") from None


__all__ = ["DEFAULT_BASE", "BasePose", "DHTable", "ROBOTS", "Robot", "UR5E", "get_robot"]
