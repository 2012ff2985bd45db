"""How often the fast (kinematic) mode's verdict differs from the suction gripper's.

Run: ``.venv/bin/python benchmarks/fast_vs_gripper.py [--suite ID] [--tasks N] [--seed S]``.

Tasks are evenly spaced tasks of a suite (default ``elgr-v1``; ``structformer-v1`` adds
towers of household objects). For each, the planner's plan is
executed in both modes with the task's goals (the success check includes the final goal
check). Since valid plans should pass in both modes, each plan also gets a *perturbed*
twin: every target shifted by a random offset of 0 to 4 cm and turned by up to 0.6 rad
(seeded), which makes a mix of executable and broken plans, the case where the modes
could disagree.

Prints one JSON line per plan set with the number of plans, how many each mode accepts,
the agreement rate, the confusion counts and the failure codes of the disagreements.
"""

from __future__ import annotations

import argparse
import collections
import json
import math
import time

import numpy as np

from lgmcts.bench import get_suite
from lgmcts.physics import execute_plan
from lgmcts.planner import plan as make_plan
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene.pose import Pose2D

MAX_SHIFT_M = 0.04
MAX_TURN_RAD = 0.6


def perturbed(plan: Plan, rng: np.random.Generator) -> Plan:
    """The plan with every target shifted by up to MAX_SHIFT_M and turned by up to MAX_TURN_RAD."""
    out = []
    for a in plan.actions:
        r, ang = MAX_SHIFT_M * math.sqrt(rng.random()), rng.uniform(-math.pi, math.pi)
        t = a.to_pose
        out.append(Action(a.object, a.from_pose,
                          Pose2D(t.x + r * math.cos(ang), t.y + r * math.sin(ang),
                                 t.yaw + rng.uniform(-MAX_TURN_RAD, MAX_TURN_RAD)), a.on, a.purpose))
    return Plan(plan.status, tuple(out), dict(plan.stats))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="elgr-v1", help="benchmark suite id (default elgr-v1)")
    ap.add_argument("--tasks", type=int, default=40, help="number of tasks (default 40)")
    ap.add_argument("--seed", type=int, default=0, help="planner and perturbation seed (default 0)")
    args = ap.parse_args()
    suite = get_suite(args.suite)
    stride = max(1, suite.size // args.tasks)
    rng = np.random.default_rng(args.seed)
    sets: dict[str, list] = {"planner": [], "perturbed": []}
    t0 = time.perf_counter()
    unsolved = 0
    for k in range(args.tasks):
        task = suite.generate(k * stride)
        res = make_plan(task.scene, task.goals, seed=args.seed)
        if res.status != "solved":
            unsolved += 1
            continue
        for name, plan in (("planner", res.plan), ("perturbed", perturbed(res.plan, rng))):
            verdicts = {}
            for mode in ("fast", "gripper"):
                r = execute_plan(task.scene, plan, goals=task.goals, mode=mode)
                verdicts[mode] = (r.success, r.code)
            sets[name].append((task.index, verdicts))
    for name, rows in sets.items():
        confusion = collections.Counter()
        codes = {m: collections.Counter(str(v[m][1]) for _, v in rows if not v[m][0]) for m in ("fast", "gripper")}
        disagreements = []
        for idx, v in rows:
            key = f"fast_{'ok' if v['fast'][0] else 'fail'}/gripper_{'ok' if v['gripper'][0] else 'fail'}"
            confusion[key] += 1
            if v["fast"][0] != v["gripper"][0]:
                disagreements.append({"task": idx, "fast": v["fast"][1], "gripper": v["gripper"][1]})
        n = len(rows)
        print(json.dumps({
            "suite": args.suite, "plans": name, "n": n, "unsolved_tasks_skipped": unsolved,
            "fast_ok": sum(v["fast"][0] for _, v in rows), "gripper_ok": sum(v["gripper"][0] for _, v in rows),
            "agreement": round(1 - len(disagreements) / n, 4) if n else None,
            "confusion": dict(sorted(confusion.items())),
            "failure_codes": {m: dict(sorted(c.items())) for m, c in codes.items()}, "disagreements": disagreements[:10],
            "wall_s_total": round(time.perf_counter() - t0, 1)}))


if __name__ == "__main__":
    main()
