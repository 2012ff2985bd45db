"""Golden plan catalogue: seeded plans and goal-check verdicts, recorded once and compared after a refactoring.

Run: ``python benchmarks/golden_plans.py record FILE`` before a change, then
``python benchmarks/golden_plans.py compare FILE`` after it (exit 1 and a list of differences
when any plan, status or verdict changed). It also hashes a sample of benchmark tasks
(elgr-v1, elgr-v2, clutter-v1, structformer-v1), so generator refactorings can be checked to
leave the tasks byte-identical.

The catalogue: the ``reference``, ``n6``, ``n10`` and ``n10s`` settings of
``benchmarks/plan_speed.py`` (seeds 0-14 each), ground-truth goals of a sample of elgr-v1 and
clutter-v1 tasks, and PMCTS (``plan_to_poses``) runs to the targets of a few elgr-v1 tasks.
Searches run without a time budget, so every plan is reproducible on a loaded machine.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from plan_speed import case  # noqa: E402

from lgmcts.bench.registry import get_suite  # noqa: E402
from lgmcts.bench.suite import write_task  # noqa: E402
from lgmcts.patterns import check_goals  # noqa: E402
from lgmcts.planner import PlannerConfig, plan, plan_to_dict, plan_to_poses  # noqa: E402

SETTINGS = ("reference", "n6", "n10", "n10s")
SEEDS = range(15)
TASKS = {"elgr-v1": (0, 7, 45, 130, 260, 401, 555, 800, 1001, 1203, 1450, 1599),
         "clutter-v1": (0, 3, 11, 29, 47, 60, 88, 101)}
HASHED = {"elgr-v1": (0, 1, 2, 45, 130, 401, 800, 1203, 1599), "elgr-v2": (0, 1, 2, 17, 100, 333, 612),
          "clutter-v1": (0, 3, 11, 47), "structformer-v1": (0, 5, 50, 333)}
CONFIG = PlannerConfig(time_budget_s=None, max_iter=3_000)


def _plan_record(res) -> dict:
    doc = plan_to_dict(res.plan)
    doc.get("stats", {}).pop("time_s", None)
    return {"status": res.status, "plan": doc, "iterations": res.iterations, "nodes": res.nodes,
            "remaining": list(res.remaining_goals), "message": res.message}


def _task_hash(task, tmp: Path) -> str:
    d = write_task(task, tmp)
    h = hashlib.sha256()
    for f in sorted(d.iterdir()):
        h.update(f.name.encode() + b"\0" + f.read_bytes())
    return h.hexdigest()


def catalogue() -> dict:
    import tempfile

    out: dict = {}
    for setting in SETTINGS:
        for seed in SEEDS:
            scene, goals = case(setting, seed)
            res = plan(scene, goals, CONFIG, seed=seed)
            out[f"{setting}/{seed}"] = {**_plan_record(res), "start_check": check_goals(goals, scene).ok,
                                        "final_check": check_goals(goals, res.final_scene, start=scene).ok}
    for suite_id, indices in TASKS.items():
        suite = get_suite(suite_id)
        for i in indices:
            task = suite.generate(i)
            res = plan(task.scene, task.goals, CONFIG, seed=i)
            out[f"{suite_id}/{i}"] = {**_plan_record(res), "target_check": check_goals(task.goals, task.target).ok,
                                      "final_check": check_goals(task.goals, res.final_scene, start=task.scene).ok}
            if suite_id == "elgr-v1" and i % 2 == 0:
                moved = {o.id: o.pose for o in task.target.objects if o.pose != task.scene.pose(o.id)}
                on = {o.id: o.on for o in task.target.objects if o.id in moved and o.on is not None}
                res = plan_to_poses(task.scene, moved, CONFIG, seed=i, on=on)
                out[f"pmcts/{suite_id}/{i}"] = _plan_record(res)
    with tempfile.TemporaryDirectory() as tmp:
        for suite_id, indices in HASHED.items():
            suite = get_suite(suite_id)
            for i in indices:
                out[f"task/{suite_id}/{i}"] = _task_hash(suite.generate(i), Path(tmp))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=("record", "compare"))
    ap.add_argument("file", help="the catalogue JSON (record: written; compare: read)")
    args = ap.parse_args()
    now = catalogue()
    if args.mode == "record":
        Path(args.file).write_text(json.dumps(now, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        solved = sum(1 for v in now.values() if isinstance(v, dict) and v["status"] == "solved")
        print(f"recorded {len(now)} entries ({solved} solved plans) to {args.file}")
        return 0
    old = json.loads(Path(args.file).read_text(encoding="utf-8"))
    diff = [k for k in sorted(set(old) | set(now)) if old.get(k) != now.get(k)]
    for k in diff:
        print(f"CHANGED {k}:\n  before {json.dumps(old.get(k))[:400]}\n  after  {json.dumps(now.get(k))[:400]}")
    print(f"{len(now)} entries, {len(diff)} changed")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
