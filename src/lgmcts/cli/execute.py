"""``lgmcts execute``: run a plan in MuJoCo and check that it achieves what it should.

Exit codes: 0 the plan executed successfully, 1 execution failed (the first failing action
and why are printed), 2 bad input (unreadable scene/plan/goal, a scene that cannot stand).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from lgmcts.cli import argtypes
from lgmcts.cli.robot_args import add_robot_args, robot_and_base


OUT_FILES = ("start.png", "end.png", "final_scene.json", "result.json")  # written into --out DIR


def register(sub) -> None:
    p = sub.add_parser(
        "execute", help="execute a plan in MuJoCo and check the result",
        description="Execute a plan in the MuJoCo simulator (suction gripper or fast kinematic mode), "
                    "check every action and, with --goal, the final arrangement.")
    p.add_argument("--scene", required=True, metavar="S", help="start scene (lgmcts.scene/1 JSON)")
    p.add_argument("--plan", required=True, metavar="P", help="plan to execute (lgmcts.plan/1 JSON)")
    p.add_argument("--goal", metavar="G", help="goals the end must satisfy (lgmcts.goal/1 JSON)")
    p.add_argument("--mode", choices=["gripper", "fast", "arm"], default="gripper",
                   help="gripper: physical suction pick and place (default); fast: kinematic placement; "
                        "arm: the --robot arm (default ur5e) with its suction tool")
    add_robot_args(p, robot_help="arm mode: the arm (default ur5e)")
    p.add_argument("--video", metavar="FILE", help="write a video of the execution (.mp4 or .gif)")
    p.add_argument("--out", metavar="DIR", help="write start.png, end.png, final_scene.json and result.json here")
    p.add_argument("--place-noise", type=argtypes.place_noise_m, default=0.0, metavar="M",
                   help="gripper mode: std. dev. (m) of Gaussian noise on target x, y (default 0: exact; "
                        f"at most {argtypes.MAX_PLACE_NOISE_M} m)")
    p.add_argument("--seed", type=argtypes.seed, default=0, help="seed of the placement noise (default 0)")
    p.add_argument("--json", action="store_true", help="print the execution result as JSON")
    p.add_argument("--force", action="store_true", help="replace existing output files (never an input)")
    p.set_defaults(func=run)


def run(args) -> int:
    from lgmcts.errors import ExecutionError
    from lgmcts.physics import ExecutionConfig, execute_plan
    from lgmcts.outputs import check_dir_writable, check_writable, write_atomic
    from lgmcts.planner.plan import check_plan_fits_scene, load_plan
    from lgmcts.scene import load_scene, save_scene

    if args.video and Path(args.video).suffix.lower() not in (".mp4", ".gif"):
        raise ExecutionError(f"cannot write a video to {args.video!r}: unknown file type.",
                             remedy="Name the video file with .mp4 or .gif.")
    inputs = (args.scene, args.plan, args.goal)
    out = check_dir_writable(args.out) if args.out else None
    if out is not None:
        for name in OUT_FILES:
            check_writable(out / name, inputs=inputs, force=args.force)
    if args.video:
        check_writable(args.video, inputs=inputs, force=args.force)
    scene = load_scene(args.scene)
    plan = load_plan(args.plan, scene=scene)
    check_plan_fits_scene(scene, plan, source=args.plan)
    goals = None
    if args.goal:
        from lgmcts.goals import load_goals
        from lgmcts.patterns import validate_goals

        goals = load_goals(args.goal)
        validate_goals(goals, scene)
    robot, base = robot_and_base(args, default_robot="ur5e" if args.mode == "arm" else None)
    arm = dict(robot=robot.name, robot_base=base) if args.mode == "arm" else {}
    result = execute_plan(scene, plan, goals=goals, mode=args.mode, video=args.video,
                          images_dir=out, seed=args.seed, config=ExecutionConfig(place_noise_m=args.place_noise, **arm))
    if out is not None:
        save_scene(result.final_scene, out / "final_scene.json")
        write_atomic(out / "result.json", json.dumps(result.to_dict(), indent=1) + "\n")
    if args.json:
        print(json.dumps(result.to_dict(), indent=1))
    else:
        print(result.summary())
        for a in result.actions:
            mark = "ok  " if a.ok else "FAIL"
            print(f"  {mark} action {a.index}: object {a.object} ({a.purpose}) landed "
                  f"{a.position_error_m * 1000:.1f} mm from target" + ("" if a.ok else f" - {a.reason}"))
        if result.goal_problems:
            for line in result.goal_problems:
                print(f"  goal: {line}")
        for p in result.pictures:
            print(f"  picture: {p}")
        if result.video:
            print(f"  video: {result.video}")
        if out is not None:
            print(f"  wrote: {out / 'final_scene.json'}, {out / 'result.json'}")
        if result.render_note:
            print(f"  note: {result.render_note}", file=sys.stderr)
    return 0 if result.success else 1
