"""``lgmcts validate SCENE GOAL PLAN``: replay a plan geometrically and check the result.

Prints ``OK`` or the first violation with its action number (``action 3: ...``, or
``final arrangement: ...`` when every action is sound but the goals are not met).

Exit codes: 0 valid, 1 a violation, 2 unreadable or inconsistent files.
"""

from __future__ import annotations

import json


def register(sub) -> None:
    p = sub.add_parser(
        "validate", help="check a plan geometrically against its scene and goals",
        description="Replay a plan on its scene, independent of the planner: nothing on a picked object, "
                    "placements inside the workspace and overlapping nothing but their support, and the "
                    "final arrangement passing every goal's success check.",
        epilog="Exit codes: 0 valid, 1 a violation (printed with its action number), 2 bad input.")
    p.add_argument("scene", metavar="SCENE", help="start scene (lgmcts.scene/1 JSON)")
    p.add_argument("goal", metavar="GOAL", help="goals (lgmcts.goal/1 JSON)")
    p.add_argument("plan", metavar="PLAN", help="plan (lgmcts.plan/1 JSON)")
    p.add_argument("--json", action="store_true", help='print {"ok": ..., "action": ..., "message": ...}')
    p.set_defaults(func=run)


def run(args) -> int:
    from lgmcts.goals import load_goals
    from lgmcts.patterns import validate_goals
    from lgmcts.planner import load_plan, validate_plan
    from lgmcts.scene import load_scene

    scene = load_scene(args.scene)
    goals = load_goals(args.goal)
    validate_goals(goals, scene)
    plan = load_plan(args.plan, scene=scene)
    report = validate_plan(scene, goals, plan)
    if args.json:
        print(json.dumps({"ok": report.ok, "action": report.action_index, "message": report.message}))
    else:
        print(report.describe())
    return 0 if report.ok else 1
