"""``lgmcts schema KIND``: print the JSON Schema of a format lgmcts reads or writes.

Kinds: scene, goal, plan, execution, record, task, run, camera, robot-plan (see :mod:`lgmcts.cli.formats`).
"""

from __future__ import annotations

import json

from lgmcts.cli.formats import SCHEMAS


def register(sub) -> None:
    p = sub.add_parser("schema", help="print the JSON Schema of a file format",
                       description="Print the JSON Schema of a format: scene and goal (lgmcts.scene/1, "
                                   "lgmcts.goal/1, read and written), plan (lgmcts.plan/1), execution "
                                   "(result.json), and the bench files record (results.jsonl lines), task "
                                   "(tasks.jsonl lines), run (run.json), camera (lgmcts.camera/1) and robot-plan "
                                   "(lgmcts.robot-plan/1).")
    p.add_argument("kind", choices=list(SCHEMAS), help="which format")
    p.set_defaults(func=run)


def run(args) -> int:
    print(json.dumps(SCHEMAS[args.kind](), indent=1))
    return 0
