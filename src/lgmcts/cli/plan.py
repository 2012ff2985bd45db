"""``lgmcts plan``: plan a rearrangement for goals (a goal file, or an instruction in words).

    lgmcts plan --scene S --goal G [--seed N] [--max-iter N] [--samples K] [--refine] [--out DIR] [--json]
    lgmcts plan --scene S "put the red blocks in a line" [--llm MODEL --base-url URL] ...
    lgmcts plan --scene S --goal G --execute [--mode gripper|fast] [--video FILE] [--json]

Files: the plan is always written, to ``--plan-file`` if given, else ``DIR/plan.json`` with
``--out DIR``, else ``./plan.json``. With ``--out DIR`` the command also writes
``start.png``, ``end.png`` and ``storyboard.png`` (one panel per action), and, for an
instruction, the parsed ``goal.json``.

Output: a short human summary, or with ``--json`` the ``lgmcts.plan/1`` document (plus the
execution result under ``"execution"`` with ``--execute``).

Exit codes: 0 solved (and, with ``--execute``, executed successfully); 1 unsolved or
infeasible within the budget, or execution failed; 2 bad input.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

PROGRESS_AFTER_S = 2.0  # s: show a progress bar on a terminal once a search runs this long


def register(sub) -> None:
    p = sub.add_parser(
        "plan", help="plan pick-and-place actions for goals or an instruction",
        description="Plan a rearrangement with Monte-Carlo tree search (LGMCTS): goal placements, "
                    "obstacle relocations and unstacking, validated before it is reported.",
        epilog="The plan file goes to --plan-file, else DIR/plan.json with --out DIR, else ./plan.json. "
               "Exit codes: 0 solved (and executed, with --execute), 1 unsolved/infeasible or execution "
               "failed, 2 bad input.")
    p.add_argument("instruction", nargs="?", metavar="INSTRUCTION",
                   help='what to do, in words (instead of --goal), e.g. "put the red blocks in a line"')
    p.add_argument("--scene", required=True, metavar="S", help="start scene (lgmcts.scene/1 JSON)")
    p.add_argument("--goal", metavar="G", help="goals (lgmcts.goal/1 JSON); or give an INSTRUCTION")
    p.add_argument("--llm", metavar="MODEL", help="parse the instruction with this LLM (OpenAI-compatible API)")
    p.add_argument("--base-url", metavar="URL", help="LLM endpoint (default: $OPENAI_BASE_URL)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0); same seed, same plan")
    p.add_argument("--max-iter", type=int, default=None, metavar="N", help="search iterations (default 10000)")
    p.add_argument("--samples", type=int, default=None, metavar="K", help="samples per goal and node (default 5)")
    p.add_argument("--time-limit", type=float, default=None, metavar="SEC",
                   help="wall-clock cap on the search (s, default 8); results depend on timing only when it is reached")
    p.add_argument("--refine", action="store_true", help="after the first solution, look for a shorter plan")
    p.add_argument("--out", metavar="DIR", help="write plan.json and pictures (start, end, storyboard) here")
    p.add_argument("--plan-file", metavar="FILE", help="where to write the plan (see below)")
    p.add_argument("--json", action="store_true", help="print the plan as JSON instead of a summary")
    p.add_argument("--execute", action="store_true", help="execute the plan in MuJoCo and check the result")
    p.add_argument("--mode", choices=["gripper", "fast"], default="gripper",
                   help="with --execute: gripper (suction pick and place, default) or fast (kinematic)")
    p.add_argument("--video", metavar="FILE", help="with --execute: write a video (.mp4 or .gif)")
    p.set_defaults(func=run)


def _config(args):
    from lgmcts.errors import GoalError
    from lgmcts.planner import PlannerConfig

    kw = {}
    for name, value in (("max_iter", args.max_iter), ("samples", args.samples)):
        if value is not None:
            if value < 1:
                raise GoalError(f"--{name.replace('_', '-')} must be a positive integer, got {value}.",
                                remedy="Give a number of at least 1.")
            kw[name] = value
    if args.time_limit is not None:
        if not args.time_limit > 0:
            raise GoalError(f"--time-limit must be positive, got {args.time_limit}.", remedy="Give seconds > 0.")
        kw["time_budget_s"] = args.time_limit
    return PlannerConfig(refine=args.refine, **kw)


def _goals(args, scene):
    """``(goals, parse_result_or_None)`` from --goal or the instruction."""
    from lgmcts.errors import GoalError, MissingDependencyError

    if args.goal and args.instruction:
        raise GoalError("give either --goal or an INSTRUCTION, not both.",
                        remedy='Drop one: `lgmcts plan --scene S --goal G` or `lgmcts plan --scene S "..."`.')
    if args.goal:
        from lgmcts.goals import load_goals

        return load_goals(args.goal), None
    if not args.instruction or not args.instruction.strip():
        raise GoalError("nothing to plan for: no --goal and no instruction.",
                        remedy='Give --goal GOAL.json or an instruction in quotes, e.g. "put the blocks in a line".')
    try:
        from lgmcts.language import parse
    except ImportError as exc:
        raise MissingDependencyError(f"instructions in words need the language package ({exc}).",
                                     remedy="Reinstall lgmcts with its dependencies, or pass --goal GOAL.json.") from None
    result = parse(args.instruction, scene, llm=args.llm, base_url=args.base_url)
    return result.goals, result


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
    from lgmcts.planner import plan, save_plan
    from lgmcts.scene import load_scene

    if args.video and not args.execute:
        raise ExecutionError("--video needs --execute.", remedy="Add --execute, or drop --video.")
    if args.video and Path(args.video).suffix.lower() not in (".mp4", ".gif"):
        raise ExecutionError(f"cannot write a video to {args.video!r}: unknown file type.",
                             remedy="Name the video file with .mp4 or .gif.")
    scene = load_scene(args.scene)
    config = _config(args)
    goals, parsed = _goals(args, scene)
    progress = _Progress(config.max_iter)
    try:
        result = plan(scene, goals, config, seed=args.seed, progress=progress)
    finally:
        progress.close()

    out = Path(args.out) if args.out else None
    plan_path = Path(args.plan_file) if args.plan_file else (out / "plan.json" if out else Path("plan.json"))
    plan_path.parent.mkdir(parents=True, exist_ok=True)
    save_plan(result.plan, plan_path)
    written = [str(plan_path)]
    if out is not None:
        from lgmcts.viz.scene_plot import save_scene_png
        from lgmcts.viz.storyboard import save_storyboard

        out.mkdir(parents=True, exist_ok=True)
        if parsed is not None:
            save_goals(goals, out / "goal.json")
            written.append(str(out / "goal.json"))
        written.append(str(save_scene_png(scene, out / "start.png", goals=goals, title="start")))
        written.append(str(save_scene_png(result.final_scene, out / "end.png", goals=goals,
                                          title=f"end ({result.status})")))
        written.append(str(save_storyboard(scene, result.plan, out / "storyboard.png", goals=goals)))

    execution = None
    if args.execute and result.solved:
        from lgmcts.physics import execute_plan

        sim_dir = out / "sim" if out is not None else None
        execution = execute_plan(scene, result.plan, goals=goals, mode=args.mode, video=args.video,
                                 images_dir=sim_dir, seed=args.seed)
        written.extend(execution.pictures)
        if execution.video:
            written.append(str(execution.video))
    if args.json:
        doc = result.to_plan_dict()
        if args.execute:
            doc["execution"] = execution.to_dict() if execution is not None else None
        print(json.dumps(doc, indent=1))
    else:
        if parsed is not None:
            print("goals: " + "; ".join(g.describe() for g in goals.goals))
        print(result.summary())
        for k, a in enumerate(result.plan.actions, start=1):
            print(_describe_action(scene, k, a))
        print("wrote: " + ", ".join(written))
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
