"""``lgmcts schema scene|goal|robot-plan``: print a JSON Schema."""

from __future__ import annotations

import json


def register(sub) -> None:
    p = sub.add_parser("schema", help="print the JSON Schema of a file format",
                       description="Print the JSON Schema of lgmcts.scene/1, lgmcts.goal/1 or lgmcts.robot-plan/1.")
    p.add_argument("kind", choices=["scene", "goal", "robot-plan"], help="which format")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.kind == "scene":
        from lgmcts.scene.io import scene_json_schema

        schema = scene_json_schema()
    elif args.kind == "robot-plan":
        from lgmcts.robot.export import robot_plan_json_schema

        schema = robot_plan_json_schema()
    else:
        from lgmcts.goals.io import goal_json_schema

        schema = goal_json_schema()
    print(json.dumps(schema, indent=1))
    return 0
