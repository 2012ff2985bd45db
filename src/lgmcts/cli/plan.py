"""``lgmcts plan``: plan a rearrangement for goals (a goal file, or an instruction in words).

    lgmcts plan --scene S --goal G [--seed N] [--max-iter N] [--samples K] [--refine] [--out DIR] [--json]
    lgmcts plan --scene S "put the red blocks in a line" [--llm MODEL --base-url URL] ...
    lgmcts plan --scene S --goal G --execute [--mode gripper|fast|arm] [--video FILE] [--json]
    lgmcts plan --scene S --goal G --robot ur5e [--robot-base X,Y,Z,YAW]   # only poses the arm reaches

Files are written only where asked: the plan to ``--plan-file``, else ``DIR/plan.json`` with
``--out DIR``; without either, nothing is written. With ``--out DIR`` the command also writes
``start.png``, ``end.png`` and ``storyboard.png`` (one panel per action), for an instruction
the parsed ``goal.json``, and with ``--execute`` the MuJoCo renders ``sim/start.png`` and
``sim/end.png``. Every output is checked before the search starts (lgmcts.outputs): an input
of the command is never overwritten, an existing file only with ``--force``; each is written
atomically and named on the ``wrote:`` line (on stderr with ``--json``).

Output: a short human summary, or with ``--json`` the ``lgmcts.plan/1`` document (plus the
execution result under ``"execution"`` with ``--execute``).

Exit codes: 0 solved (and, with ``--execute``, executed successfully); 1 unsolved or
infeasible within the budget, or execution failed; 2 bad input.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

from lgmcts.cli import argtypes
from lgmcts.cli.robot_args import add_robot_args, robot_and_base

PROGRESS_AFTER_S = 2.0  # s: show a progress bar on a terminal once a search runs this long


def register(sub) -> None:
    p = sub.add_parser(
        "plan", help="plan pick-and-place actions for goals or an instruction",
        description="Plan a rearrangement with Monte-Carlo tree search (LGMCTS): goal placements, "
                    "obstacle relocations and unstacking, validated before it is reported.",
        epilog="The plan file goes to --plan-file, else DIR/plan.json with --out DIR; without either, "
               "nothing is written. Existing files are replaced only with --force, inputs never. Exit codes: 0 solved (and executed, with --execute), 1 unsolved/infeasible or execution "
               "failed, 2 bad input.")
    p.add_argument("instruction", nargs="?", metavar="INSTRUCTION",
                   help='what to do, in words (instead of --goal), e.g. "put the red blocks in a line"')
    p.add_argument("--scene", required=True, metavar="S", help="start scene (lgmcts.scene/1 JSON)")
    p.add_argument("--goal", metavar="G", help="goals (lgmcts.goal/1 JSON); or give an INSTRUCTION")
    p.add_argument("--llm", metavar="MODEL", help="parse the instruction with this LLM (OpenAI-compatible API)")
    p.add_argument("--base-url", metavar="URL", help="LLM endpoint (default: $OPENAI_BASE_URL)")
    p.add_argument("--seed", type=argtypes.seed, default=0, help="random seed (default 0); same seed, same plan")
    p.add_argument("--max-iter", type=argtypes.iterations, default=None, metavar="N",
                   help="search iterations (default 10000)")
    p.add_argument("--samples", type=argtypes.samples, default=None, metavar="K",
                   help="samples per goal and node (default 5)")
    p.add_argument("--time-limit", type=argtypes.time_limit_s, default=None, metavar="SEC",
                   help="wall-clock cap on the search (s, default 8); results depend on timing only when it is reached")
    p.add_argument("--refine", action="store_true", help="after the first solution, look for a shorter plan")
    p.add_argument("--out", metavar="DIR", help="write plan.json and pictures (start, end, storyboard) here")
    p.add_argument("--plan-file", metavar="FILE", help="where to write the plan (see below)")
    p.add_argument("--force", action="store_true", help="replace existing output files (never an input)")
    p.add_argument("--json", action="store_true", help="print the plan as JSON instead of a summary")
    p.add_argument("--execute", action="store_true", help="execute the plan in MuJoCo and check the result")
    p.add_argument("--mode", choices=["gripper", "fast", "arm"], default="gripper",
                   help="with --execute: gripper (suction pick and place, default), fast (kinematic) or arm "
                        "(the --robot arm, default ur5e)")
    add_robot_args(p, robot_help="plan for this arm (ur5e): only poses it can pick and place from above "
                                 "(default: no arm, any pose)")
    p.add_argument("--video", metavar="FILE", help="with --execute: write a video (.mp4 or .gif)")
    p.set_defaults(func=run)


def _config(args):
    robot, base = robot_and_base(args) if args.robot or args.robot_base else (None, None)  # no arm: skip its import
    reach = None
    if robot is not None:
        from lgmcts.robot.reach import ArmReach  # deferred: only --robot plans load the arm model

        reach = ArmReach(robot, base)
    return planner_config(max_iter=args.max_iter, samples=args.samples, time_limit=args.time_limit,
                          refine=args.refine, reach=reach)


def planner_config(*, max_iter=None, samples=None, time_limit=None, refine=False, reach=None):
    """The :class:`PlannerConfig` of the plan options (None: default); shared with ``lgmcts serve``.

    ``reach``: the arm's reachability (:class:`lgmcts.robot.reach.ArmReach`), or None for any pose.

    Raises:
        GoalError: an option out of range (the message names the flag).
    """
    import argparse

    from lgmcts.errors import GoalError
    from lgmcts.planner import PlannerConfig

    kw = {}
    checks = (("max_iter", "--max-iter", argtypes.iterations, max_iter),
              ("samples", "--samples", argtypes.samples, samples),
              ("time_budget_s", "--time-limit", argtypes.time_limit_s, time_limit))
    for field, flag, check, value in checks:  # the flags' own range checks, with the CLI's words
        if value is None:
            continue
        text = str(int(value)) if isinstance(value, float) and value.is_integer() else str(value)  # 0.0 -> '0'
        try:
            kw[field] = check(text)
        except argparse.ArgumentTypeError as exc:
            raise GoalError(f"lgmcts plan: argument {flag}: {exc}",
                            remedy="see `lgmcts plan --help` for the arguments and their ranges.") from None
    if reach is not None:
        kw["reach"] = reach
    return PlannerConfig(refine=refine, **kw)


def _output_paths(args) -> dict[str, Path]:
    """Every file this invocation will write, checked before any work (name -> path)."""
    from lgmcts.outputs import check_dir_writable, check_writable

    inputs = (args.scene, args.goal)
    paths: dict[str, Path] = {}

    def add(name: str, path) -> None:
        from lgmcts.errors import OutputError

        path = check_writable(path, inputs=inputs, force=args.force)
        for other, q in paths.items():
            if os.path.realpath(q) == os.path.realpath(path):
                raise OutputError(f"two outputs would go to {str(path)!r} (the {other} and the {name}).",
                                  remedy="Give --plan-file, --video and --out paths that differ.")
        paths[name] = path

    if args.plan_file:
        add("plan", args.plan_file)
    if args.out:
        out = check_dir_writable(args.out)
        if not args.plan_file:
            add("plan", out / "plan.json")
        if not args.goal:
            add("goal", out / "goal.json")
        for name in ("start", "end", "storyboard"):
            add(name, out / f"{name}.png")
        if args.execute:
            check_dir_writable(out / "sim")
            for name in ("start", "end"):
                add(f"sim/{name}", out / "sim" / f"{name}.png")
    if args.video:
        add("video", args.video)
    return paths


def _goals(args, scene):
    """``(goals, parse_result_or_None)`` from --goal or the instruction."""
    from lgmcts.errors import MissingDependencyError

    check_goal_source(has_goal=bool(args.goal), instruction=args.instruction)
    if args.goal:
        from lgmcts.goals import load_goals

        return load_goals(args.goal), None
    try:
        from lgmcts.language import parse
    except ImportError as exc:
        raise MissingDependencyError(f"instructions in words need the language package ({exc}).",
                                     remedy="Reinstall lgmcts with its dependencies, or pass --goal GOAL.json.") from None
    result = parse(args.instruction, scene, llm=args.llm, base_url=args.base_url)
    return result.goals, result


def check_goal_source(*, has_goal: bool, instruction: str | None) -> None:
    """Goals come from a goal document or an instruction in words: exactly one (shared with ``lgmcts serve``).

    Raises:
        GoalError: both or neither given.
    """
    from lgmcts.errors import GoalError

    if has_goal and instruction:
        raise GoalError("give either --goal or an INSTRUCTION, not both.",
                        remedy='Drop one: `lgmcts plan --scene S --goal G` or `lgmcts plan --scene S "..."`.')
    if not has_goal and (not instruction or not instruction.strip()):
        raise GoalError("nothing to plan for: no --goal and no instruction.",
                        remedy='Give --goal GOAL.json or an instruction in quotes, e.g. "put the blocks in a line".')


class _Progress:
    """tqdm on stderr, shown only on a terminal and only once the search runs a while."""

    def __init__(self, total: int):
        self.total, self.t0, self.bar = total, time.perf_counter(), None

    def __call__(self, iteration: int, nodes: int, best: float) -> None:
        if self.bar is None:
            if not sys.stderr.isatty() or time.perf_counter() - self.t0 < PROGRESS_AFTER_S:
                return
            from tqdm import tqdm

            self.bar = tqdm(total=self.total, desc="searching", unit="it", file=sys.stderr, leave=False)
        self.bar.n = iteration
        self.bar.set_postfix(nodes=nodes, best=f"{best:.0%}", refresh=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _describe_action(scene, k, a) -> str:
    o = scene.obj(a.object)
    onto = f" onto object {a.on}" if a.on is not None else ""
    return (f"  {k:2d}. {a.purpose:8s} {o.describe()} -> [{a.to_pose.x:.3f}, {a.to_pose.y:.3f}, "
            f"{a.to_pose.yaw:.2f}]{onto}")


def run(args) -> int:
    from lgmcts.errors import ExecutionError
    from lgmcts.goals import save_goals
    from lgmcts.outputs import save_atomic
    from lgmcts.planner import plan, save_plan
    from lgmcts.scene import load_scene

    if args.video and not args.execute:
        raise ExecutionError("--video needs --execute.", remedy="Add --execute, or drop --video.")
    if args.video and Path(args.video).suffix.lower() not in (".mp4", ".gif"):
        raise ExecutionError(f"cannot write a video to {args.video!r}: unknown file type.",
                             remedy="Name the video file with .mp4 or .gif.")
    paths = _output_paths(args)
    scene = load_scene(args.scene)
    config = _config(args)
    goals, parsed = _goals(args, scene)
    progress = _Progress(config.max_iter)
    try:
        result = plan(scene, goals, config, seed=args.seed, progress=progress)
    finally:
        progress.close()

    written = []
    if "plan" in paths:
        save_plan(result.plan, paths["plan"])
        written.append(str(paths["plan"]))
    if args.out:
        from lgmcts.viz.scene_plot import save_scene_png
        from lgmcts.viz.storyboard import save_storyboard

        if parsed is not None:
            save_goals(goals, paths["goal"])
            written.append(str(paths["goal"]))
        save_atomic(paths["start"], lambda p: save_scene_png(scene, p, goals=goals, title="start"))
        save_atomic(paths["end"], lambda p: save_scene_png(result.final_scene, p, goals=goals,
                                                           title=f"end ({result.status})"))
        save_atomic(paths["storyboard"], lambda p: save_storyboard(scene, result.plan, p, goals=goals))
        written += [str(paths[k]) for k in ("start", "end", "storyboard")]

    execution = None
    if args.execute and result.solved:
        from lgmcts.physics import execute_plan

        sim_dir = Path(args.out) / "sim" if args.out else None
        from lgmcts.physics import ExecutionConfig

        robot, base = robot_and_base(args, default_robot="ur5e" if args.mode == "arm" else None)
        arm = dict(robot=robot.name, robot_base=base) if args.mode == "arm" else {}
        execution = execute_plan(scene, result.plan, goals=goals, mode=args.mode, video=args.video,
                                 images_dir=sim_dir, seed=args.seed, config=ExecutionConfig(**arm))
        written.extend(execution.pictures)
        if execution.video:
            written.append(str(execution.video))
    wrote = "wrote: " + (", ".join(written) if written else "nothing (give --plan-file FILE or --out DIR to keep the plan)")
    if args.json:
        doc = result.to_plan_dict()
        if args.execute:
            doc["execution"] = execution.to_dict() if execution is not None else None
        print(json.dumps(doc, indent=1))
        if written:
            print(wrote, file=sys.stderr)
    else:
        if parsed is not None:
            print("goals: " + "; ".join(g.describe() for g in goals.goals))
        print(result.summary())
        for k, a in enumerate(result.plan.actions, start=1):
            print(_describe_action(scene, k, a))
        print(wrote)
        if args.execute:
            if execution is None:
                print("execution: skipped (no complete plan to execute)")
            else:
                print(f"execution ({args.mode}): " + execution.summary())
    if not result.solved:
        return 1
    if args.execute:
        return 0 if execution is not None and execution.success else 1
    return 0
