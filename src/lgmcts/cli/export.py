"""``lgmcts export``: turn a plan into a robot program (``lgmcts.robot-plan/1`` JSON or URScript).

    lgmcts export --scene S --plan P --robot ur5e [--robot-base X,Y,Z,YAW] --format json|urscript --out F

Exit codes: 0 written; 2 bad input (unreadable files, a waypoint out of the arm's reach).
"""

from __future__ import annotations

from pathlib import Path

from lgmcts.cli.robot_args import add_robot_args, robot_and_base


def register(sub) -> None:
    p = sub.add_parser(
        "export", help="export a plan as a robot program (JSON waypoints or URScript)",
        description="Compute the arm's waypoints (approach, grasp, lift, carry, place, release, retreat) of "
                    "every plan action with closed-form IK and write them as lgmcts.robot-plan/1 JSON or as "
                    "a URScript program. See docs/robot.md before running one on a real arm.")
    p.add_argument("--scene", required=True, metavar="S", help="start scene (lgmcts.scene/1 JSON)")
    p.add_argument("--plan", required=True, metavar="P", help="plan (lgmcts.plan/1 JSON)")
    add_robot_args(p, robot_help="the arm (ur5e)", required=True)
    p.add_argument("--format", choices=["json", "urscript"], default="json", help="output format (default json)")
    p.add_argument("--out", required=True, metavar="F", help="file to write (never one of the inputs)")
    p.set_defaults(func=run)


def run(args) -> int:
    from lgmcts.errors import PlanFileError
    from lgmcts.planner.plan import load_plan
    from lgmcts.robot.export import robot_plan, save_robot_plan
    from lgmcts.scene import load_scene

    out = Path(args.out)
    for name in (args.scene, args.plan):
        if out.exists() and Path(name).exists() and out.resolve() == Path(name).resolve():
            raise PlanFileError(f"--out {args.out} is one of the input files.", remedy="Write to another file.")
    robot, base = robot_and_base(args)
    scene = load_scene(args.scene)
    plan = load_plan(args.plan, scene=scene)
    doc = robot_plan(scene, plan, robot, base)
    path = save_robot_plan(doc, out, args.format)
    n = sum(len(a["waypoints"]) for a in doc["actions"])
    print(f"wrote {path}: {args.format} program for the {robot.name}, {len(doc['actions'])} action(s), "
          f"{n} waypoint(s)")
    return 0
