"""Planner settings compared on a suite's development split (how the clutter-v1 defaults were chosen).

Run: ``.venv/bin/python benchmarks/planner_settings.py [--suite clutter-v1] [--every 5]
[--setting "keep_prob=0.0" --setting "restart_iter=None" ...]``.

Each ``--setting`` is a comma-separated list of :class:`lgmcts.planner.PlannerConfig`
keyword arguments (Python literals) applied on top of the defaults; the empty setting is the
defaults. Every ``--every``-th task of the ``dev`` split is planned once per setting (seed 0),
settings interleaved task by task so that a busy machine slows them alike. Per setting it
prints the tasks solved, iterations (median, mean), wall time (median, p95, max; s) and, over
solved tasks with a witness plan, plan length against the witness (mean ratio), plus CPU time
(less sensitive to other processes than wall time).
"""

from __future__ import annotations

import argparse
import ast
import time

import numpy as np

from lgmcts.bench import get_suite
from lgmcts.planner import PlannerConfig, plan


def parse_setting(text: str) -> dict:
    """``"keep_prob=0.0,restart_iter=None"`` -> ``{"keep_prob": 0.0, "restart_iter": None}``."""
    out = {}
    for part in filter(None, (p.strip() for p in text.split(","))):
        key, _, value = part.partition("=")
        out[key.strip()] = ast.literal_eval(value.strip())
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--suite", default="clutter-v1")
    ap.add_argument("--every", type=int, default=5)
    ap.add_argument("--setting", action="append", default=None)
    args = ap.parse_args()
    settings = args.setting or ["", "keep_prob=0.0", "restart_iter=None", "keep_prob=0.0,restart_iter=None"]
    suite = get_suite(args.suite)
    rows: dict[str, list] = {s: [] for s in settings}
    for i in suite.split("dev")[::args.every]:
        task = suite.generate(i)
        for s in settings:
            t0, c0 = time.perf_counter(), time.process_time()
            res = plan(task.scene, task.goals, PlannerConfig(**parse_setting(s)), seed=0)
            rows[s].append((res.solved, len(res.plan.actions), res.iterations, time.perf_counter() - t0,
                            time.process_time() - c0, task.meta.get("witness_length")))
    for s, r in rows.items():
        ok = [x for x in r if x[0]]
        ratio = [x[1] / x[5] for x in ok if x[5]]
        wall = [x[3] for x in r]
        print(f"{s or 'defaults':40s} solved {len(ok)}/{len(r)}  iterations median {np.median([x[2] for x in r]):.0f} "
              f"mean {np.mean([x[2] for x in r]):.0f}  wall s median {np.median(wall):.3f} p95 "
              f"{np.percentile(wall, 95):.3f} max {max(wall):.2f}  cpu s median {np.median([x[4] for x in r]):.3f}"
              + (f"  length / witness {np.mean(ratio):.3f}" if ratio else ""))


if __name__ == "__main__":
    main()
