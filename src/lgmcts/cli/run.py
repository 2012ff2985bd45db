"""``lgmcts run``: from a camera image to a checked rearrangement (closing the loop).

    lgmcts run --rgb RGB --depth DEPTH --camera CAM "INSTRUCTION" [--masks M] [--labels L]
               [--workspace X0 X1 Y0 Y1] [--execute [--mode gripper|fast]] [--end-noise none|realistic]
               [--seed N] [--max-iter N] [--llm MODEL --base-url URL] [--out DIR] [--json]

Perceive the start scene, parse the instruction on it, plan (with the clearance of
:func:`lgmcts.perception.margins.perceived_clearance_m`, 9 mm, that covers the perceived
footprints' error); with ``--execute``, execute the
plan in simulation (a MuJoCo model of the *perceived* scene), render the end state from the
same camera, perceive it again and check the goals on the perceived end scene: the check a
real robot can make with its own camera. With ``--out DIR``: ``scene.json`` (perceived start),
``goal.json``, ``plan.json`` and, with ``--execute``, ``end/`` (rgb.png, depth.npy,
camera.json of the end render), ``end.scene.json`` (the perceived end) and ``report.json``.

Exit codes: 0 planned (and, with --execute, executed and the goals hold on the perceived end),
1 not solved / execution failed / goals not met on the perceived end, 2 bad input.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def register(sub) -> None:
    from lgmcts.cli.perceive import add_input_args

    p = sub.add_parser("run", help="perceive, parse, plan, execute and check on the perceived end (closed loop)",
                       description="Closed loop: RGB-D image -> scene -> goals -> plan -> simulated execution -> "
                                   "end render -> perceived end scene -> goal check.")
    p.add_argument("instruction", metavar="INSTRUCTION", help="what to do, in words")
    add_input_args(p)
    p.add_argument("--execute", action="store_true", help="execute in simulation and check on the perceived end")
    p.add_argument("--mode", choices=["gripper", "fast"], default="gripper", help="execution mode (default gripper)")
    p.add_argument("--end-noise", choices=["none", "realistic"], default="realistic",
                   help="sensor noise of the end render (default realistic)")
    p.add_argument("--seed", type=int, default=0, help="seed of planning, execution and noise (default 0)")
    p.add_argument("--max-iter", type=int, default=10_000, metavar="N", help="search iterations (default 10000)")
    p.add_argument("--llm", metavar="MODEL", help="parse with this LLM (OpenAI-compatible API)")
    p.add_argument("--base-url", metavar="URL", help="LLM endpoint (default: $OPENAI_BASE_URL)")
    p.add_argument("--out", metavar="DIR", help="write the scenes, goals, plan, end images and report here")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(func=run)


def check_on_camera(final_scene, goals, cam, *, noise: str, seed: int):
    """Render ``final_scene`` from ``cam``, perceive it, relabel to the scene's ids and check the
    goals. Returns (frame, perceived end scene, SuccessReport)."""
    from lgmcts.bench.perceived import relabel
    from lgmcts.patterns import check_goals
    from lgmcts.perception.noise import apply_noise
    from lgmcts.perception.perceive import perceive_frame
    from lgmcts.perception.render import render_frame

    frame = apply_noise(render_frame(final_scene, cam), noise, seed=seed)
    seen = relabel(perceive_frame(frame, workspace=final_scene.workspace, seed=seed).scene, final_scene)
    missing = [i for g in goals.goals for i in g.objects if not seen.has(i)]
    if missing:
        from lgmcts.patterns.success import SuccessReport

        return frame, seen, SuccessReport(False, (), (f"object(s) {sorted(set(missing))} not seen at the end",))
    return frame, seen, check_goals(goals, seen)


def names_in_doubt(perceived, instruction: str) -> list[str]:
    """One line per perceived object whose name the view could not settle
    (``PerceivedObject.alternatives``) where the instruction names it or an alternative: the plan
    trusts the likelier name, and the person should check it (a star taken for a flower leaves
    "the stars" one short without a word of complaint)."""
    from lgmcts.bench.perceived import mentions  # deferred: the bench's word test, with the catalogue's plurals

    out = []
    for p in perceived.objects:
        obj = perceived.scene.obj(p.object_id)
        named = [n for n in (obj.name, *p.alternatives) if mentions(instruction, n)]
        if p.alternatives and named:
            out.append(f"the instruction names {', '.join(repr(n) for n in named)}, and the {obj.describe()} "
                       f"may be a {' or a '.join(p.alternatives)}: its outline fits both within the noise of "
                       "this view; the plan trusts the likelier name. Check it: move the object nearer the camera "
                       "and take another picture, or give its name (--masks with --labels)")
    return out


def run(args) -> int:
    from lgmcts.cli.perceive import describe, perceive_args
    from lgmcts.goals import save_goals
    from lgmcts.language import parse
    from lgmcts.perception.camera import load_camera
    from lgmcts.perception.io import atomic_write_text
    from lgmcts.perception.margins import perceived_clearance_m
    from lgmcts.planner import PlannerConfig, plan, save_plan
    from lgmcts.planner.config import PLACEMENT_CLEARANCE_M
    from lgmcts.scene.io import scene_to_dict

    perceived = perceive_args(args)
    for w in perceived.warnings:
        print(f"warning: {w}", file=sys.stderr)
    scene = perceived.scene
    doubts = names_in_doubt(perceived, args.instruction)
    for w in doubts:
        print(f"warning: {w}", file=sys.stderr)
    parsed = parse(args.instruction, scene, llm=args.llm, base_url=args.base_url)
    goals = parsed.goals
    # the plan keeps the clearance that covers the perceived footprints' error (perception.margins)
    result = plan(scene, goals, PlannerConfig(max_iter=args.max_iter,
                                              clearance_m=perceived_clearance_m(PLACEMENT_CLEARANCE_M)), seed=args.seed)
    out = Path(args.out) if args.out else None
    report = {"perceived_objects": len(scene.objects), "warnings": list(perceived.warnings), "name_doubts": doubts,
              "goals": [g.describe() for g in goals.goals], "plan": result.status,
              "actions": len(result.plan.actions)}
    if out is not None:
        atomic_write_text(out / "scene.json", json.dumps(scene_to_dict(scene), indent=1) + "\n")
        save_goals(goals, out / "goal.json")
        save_plan(result.plan, out / "plan.json")
    execution = end_check = None
    if args.execute and result.solved:
        from lgmcts.physics import execute_plan

        execution = execute_plan(scene, result.plan, goals=goals, mode=args.mode, seed=args.seed)
        report["execution"] = {"success": execution.success, "code": execution.code, "reason": execution.reason}
        if execution.final_scene is not None:
            cam = load_camera(args.camera)
            frame, seen, end_check = check_on_camera(execution.final_scene, goals, cam, noise=args.end_noise,
                                                     seed=args.seed)
            report["perceived_end"] = {"ok": end_check.ok, "failures": list(end_check.failures)}
            if out is not None:
                from lgmcts.perception.render import write_frame

                write_frame(frame, out / "end")
                atomic_write_text(out / "end.scene.json", json.dumps(scene_to_dict(seen), indent=1) + "\n")
    if out is not None:
        atomic_write_text(out / "report.json", json.dumps(report, indent=1) + "\n")
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        print(describe(perceived))
        print("goals: " + "; ".join(report["goals"]))
        print(result.summary())
        if execution is not None:
            print(f"execution ({args.mode}): " + execution.summary())
        if end_check is not None:
            verdict = "goals hold" if end_check.ok else "goals NOT met: " + "; ".join(end_check.failures)
            print(f"perceived end scene: {verdict}")
        if out is not None:
            print(f"wrote: {out}/")
    if not result.solved:
        return 1
    if args.execute:
        return 0 if execution is not None and execution.success and end_check is not None and end_check.ok else 1
    return 0
