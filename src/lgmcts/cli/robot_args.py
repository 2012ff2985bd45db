"""Shared ``--robot`` / ``--robot-base`` options of ``plan``, ``execute`` and ``export`` (not a command)."""

from __future__ import annotations

BASE_HELP = ("robot base pose in the world frame: x,y,z in m and yaw in deg (default 0,0,0,0: at the "
             "origin, table-top height, looking along +x)")


def add_robot_args(p, *, robot_help: str, required: bool = False) -> None:
    p.add_argument("--robot", metavar="NAME", required=required, help=robot_help)
    p.add_argument("--robot-base", metavar="X,Y,Z,YAW", help=BASE_HELP)


def robot_and_base(args, *, default_robot: str | None = None):
    """``(Robot | None, BasePose)`` from the parsed options (typed errors for bad values)."""
    from lgmcts.errors import ExecutionError
    from lgmcts.robot import DEFAULT_BASE, BasePose, get_robot

    name = args.robot or default_robot
    base = BasePose.parse(args.robot_base) if args.robot_base else DEFAULT_BASE
    if name is None:
        if args.robot_base:
            raise ExecutionError("--robot-base needs --robot.", remedy="Add --robot ur5e, or drop --robot-base.")
        return None, base
    return get_robot(name), base
