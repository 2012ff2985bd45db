"""Wall time of executing plans in MuJoCo, per action and per plan, in both modes.

Run: ``.venv/bin/python benchmarks/execute_speed.py [--tasks N] [--actions K]``.

Scenes are the starts of ``elgr-v1`` tasks (up to 10 kitting objects, 1.8 cm tall prisms,
boxes and cylinders). Each plan has K actions (default 10): objects that are clear, taken
round-robin, moved to collision-free poses sampled with ``lgmcts.freespace.sample_pose``
(1 cm clearance, random yaw), stacked objects unstacked first. The plans are executable by
construction, so every run should succeed; the script reports if one does not.

Prints one JSON line per mode: plans, successes, wall time per plan (median, p90, max),
per action (median, p90), simulated time per action, and model build + start settle time.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import numpy as np

from lgmcts.bench import get_suite
from lgmcts.freespace import sample_pose
from lgmcts.physics import execute_plan
from lgmcts.physics.model import build_model
from lgmcts.physics.settle import settle_start
from lgmcts.physics.sim import Simulation
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene.grid import Grid

CLEARANCE_M = 0.01


def relocation_plan(scene, n_actions: int, seed: int) -> Plan | None:
    """An executable plan of ``n_actions`` moves to free poses (None if the table is too full)."""
    rng = np.random.default_rng(seed)
    grid = Grid(scene.workspace)
    cur = scene
    actions = []
    order = [o.id for o in scene.objects if o.on is not None] + [o.id for o in scene.objects if o.on is None]
    k = 0
    while len(actions) < n_actions and k < 10 * n_actions:
        oid = order[k % len(order)]
        k += 1
        if not cur.is_clear(oid):
            continue
        pose = sample_pose(cur, oid, grid, rng, yaw=float(rng.uniform(-math.pi, math.pi)), clearance_m=CLEARANCE_M)
        if pose is None:
            continue
        purpose = "unstack" if cur.obj(oid).on is not None else "relocate"
        actions.append(Action(oid, cur.pose(oid), pose, None, purpose))
        cur = cur.with_pose(oid, pose, None)
    return Plan("solved", tuple(actions)) if len(actions) == n_actions else None


def pct(values, q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=20, help="number of elgr-v1 scenes (default 20)")
    ap.add_argument("--actions", type=int, default=10, help="actions per plan (default 10)")
    ap.add_argument("--gripper-tasks", type=int, default=8, help="scenes also run in gripper mode (default 8)")
    args = ap.parse_args()
    suite = get_suite("elgr-v1")
    stride = max(1, suite.size // args.tasks)
    cases = []
    for i in range(args.tasks):
        scene = suite.generate(i * stride).scene
        plan = relocation_plan(scene, args.actions, seed=i)
        if plan is not None:
            cases.append((i * stride, scene, plan))

    setup = []
    for _, scene, _ in cases:
        t0 = time.perf_counter()
        settle_start(Simulation(build_model(scene)), scene)
        setup.append(time.perf_counter() - t0)

    for mode, n in (("fast", len(cases)), ("gripper", min(args.gripper_tasks, len(cases)))):
        per_plan, per_action, sim_action, failures = [], [], [], []
        for idx, scene, plan in cases[:n]:
            r = execute_plan(scene, plan, mode=mode)
            per_plan.append(r.wall_time_s)
            per_action += [a.wall_time_s for a in r.actions]
            sim_action += [a.sim_time_s for a in r.actions]
            if not r.success:
                failures.append(f"task {idx}: {r.reason}")
        print(json.dumps({
            "mode": mode, "plans": n, "actions_per_plan": args.actions, "successes": n - len(failures),
            "plan_wall_s_median": round(statistics.median(per_plan), 4), "plan_wall_s_p90": round(pct(per_plan, 90), 4),
            "plan_wall_s_max": round(max(per_plan), 4),
            "action_wall_ms_median": round(1000 * statistics.median(per_action), 2),
            "action_wall_ms_p90": round(1000 * pct(per_action, 90), 2),
            "action_sim_s_median": round(statistics.median(sim_action), 3),
            "build_and_settle_start_ms_median": round(1000 * statistics.median(setup), 1),
            "failures": failures[:5]}))


if __name__ == "__main__":
    main()
