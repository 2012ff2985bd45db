"""UR5e in the loop: the cost of reachability on plan time, arm-mode execution time, SR_ep.

Run: ``nice -n 10 .venv/bin/python benchmarks/arm_reach.py [--suite elgr-v1] [--tasks N]
[--offset K] [--base X,Y,Z,YAW] [--no-arm]``.

Tasks are evenly spaced tasks of the suite (``--offset`` shifts the spacing, so disjoint
subsets can be drawn). For each task the planner (the task's ground-truth goals, K = 5,
10,000 iterations, seed 0) plans once untimed (to warm the scene's free-space caches), then
``--reps`` times each, interleaved, keeping the least CPU time: without reachability and with
``--robot ur5e`` reachability
(``PlannerConfig(reach=ArmReach(UR5E, base))``; its radial tables are computed once per
process and height, so the first task pays for them). The reach plan is executed in
fast mode and in arm mode (``--no-arm``: fast only); a task succeeds (SR_ep) when the plan
was found, executed without failure and the settled end meets the ground truth
(:func:`lgmcts.bench.judge.truth_holds`).

Prints one JSON line per task and a summary line: solved shares, plan CPU time medians (ms)
with and without reach, the median per-task ratio and the ratio of the sums, SR_ep in fast and arm mode, arm and fast
wall time per action (s), arm failure codes.
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import time

from lgmcts.bench import get_suite
from lgmcts.bench.judge import truth_holds
from lgmcts.physics import ExecutionConfig, execute_plan
from lgmcts.planner import PlannerConfig, plan
from lgmcts.robot import UR5E, BasePose
from lgmcts.robot.reach import ArmReach


def _exec(task, p, mode: str, base: BasePose):
    r = execute_plan(task.scene, p, goals=task.goals, mode=mode, config=ExecutionConfig(robot_base=base))
    ok = r.success and truth_holds(task, r.final_scene)[0]
    return ok, r.code, r.wall_time_s, len(p.actions)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="elgr-v1")
    ap.add_argument("--tasks", type=int, default=20)
    ap.add_argument("--offset", type=int, default=0, help="index offset of the evenly spaced subset")
    ap.add_argument("--base", default="0,0,0,0", help="robot base x,y,z (m), yaw (deg); default 0,0,0,0")
    ap.add_argument("--reps", type=int, default=3, help="timed repetitions of each plan (least CPU time kept)")
    ap.add_argument("--no-arm", action="store_true", help="skip arm-mode execution (plan times and fast mode only)")
    args = ap.parse_args()
    base = BasePose.parse(args.base)
    suite = get_suite(args.suite)
    stride = max(1, suite.size // args.tasks)
    rows = []
    t_start = time.perf_counter()
    for k in range(args.tasks):
        task = suite.generate((k * stride + args.offset) % suite.size)
        plan(task.scene, task.goals, PlannerConfig(), seed=0)  # warm the scene's caches for both timings
        t_free = t_reach = float("inf")
        for _ in range(args.reps):  # interleaved; the least CPU time of each (robust to other load)
            t0 = time.process_time()
            free = plan(task.scene, task.goals, PlannerConfig(), seed=0)
            t_free = min(t_free, time.process_time() - t0)
            t0 = time.process_time()
            reach = plan(task.scene, task.goals, PlannerConfig(reach=ArmReach(UR5E, base)), seed=0)
            t_reach = min(t_reach, time.process_time() - t0)
        same = [(a.object, a.to_pose) for a in free.plan.actions] == [(a.object, a.to_pose) for a in reach.plan.actions]
        row = {"task": task.index, "solved": free.solved, "solved_reach": reach.solved, "same_plan": same,
               "plan_ms": round(t_free * 1e3, 2), "plan_reach_ms": round(t_reach * 1e3, 2),
               "reach_message": "" if reach.solved else reach.message[-200:]}
        if reach.solved and reach.plan.actions:
            ok, code, wall, n = _exec(task, reach.plan, "fast", base)
            row.update(fast_ok=ok, fast_code=code, fast_s_per_action=round(wall / n, 4), n_actions=n)
            if not args.no_arm:
                ok, code, wall, n = _exec(task, reach.plan, "arm", base)
                row.update(arm_ok=ok, arm_code=code, arm_s_per_action=round(wall / n, 4))
        elif reach.solved:  # nothing to move: success in every mode
            row.update(fast_ok=True, arm_ok=None if args.no_arm else True, n_actions=0)
        rows.append(row)
        print(json.dumps(row), flush=True)
    n = len(rows)
    both = [r for r in rows if r["solved"] and r["solved_reach"]]
    ratios = [r["plan_reach_ms"] / r["plan_ms"] for r in both if r["plan_ms"] > 0]
    per_action = lambda key: [r[key] for r in rows if key in r]  # noqa: E731
    summary = {
        "suite": args.suite, "tasks": n, "base": base.as_list(),
        "solved": sum(r["solved"] for r in rows) / n, "solved_reach": sum(r["solved_reach"] for r in rows) / n,
        "plan_ms_median": statistics.median(r["plan_ms"] for r in both) if both else None,
        "plan_reach_ms_median": statistics.median(r["plan_reach_ms"] for r in both) if both else None,
        "plan_time_ratio_median": round(statistics.median(ratios), 3) if ratios else None,
        "plan_time_ratio_of_sums": round(sum(r["plan_reach_ms"] for r in both) / sum(r["plan_ms"] for r in both), 3)
        if both else None,
        "same_plan": sum(r["same_plan"] for r in rows) / n,
        "SR_ep_fast": sum(bool(r.get("fast_ok")) for r in rows) / n,
        "SR_ep_arm": None if args.no_arm else sum(bool(r.get("arm_ok")) for r in rows) / n,
        "fast_s_per_action_median": statistics.median(per_action("fast_s_per_action") or [float("nan")]),
        "arm_s_per_action_median": None if args.no_arm else statistics.median(per_action("arm_s_per_action") or [float("nan")]),
        "arm_codes": dict(collections.Counter(str(r.get("arm_code")) for r in rows if r.get("arm_ok") is False)),
        "fast_codes": dict(collections.Counter(str(r.get("fast_code")) for r in rows if r.get("fast_ok") is False)),
        "wall_s": round(time.perf_counter() - t_start, 1),
    }
    print(json.dumps({"summary": summary}))


if __name__ == "__main__":
    main()
