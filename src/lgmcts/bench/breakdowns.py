"""Report breakdowns of suites with witness plans (``clutter-v1``): by split, kind and object count.

For each method, split (``dev``/``test``, from the suite's own split) and group: the success
rate, the median, p95 and largest plan time, the number of tasks over ``SLOW_TASK_S``, and
plan length against the task's witness plan (the scrambling moves reversed, an upper bound on
the shortest plan) and its lower bound (:func:`lgmcts.planner.bounds.plan_lower_bound`), over
the solved tasks. The witness length and lower bound come from ``tasks.jsonl`` (written by the
runner from the task's meta).
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from lgmcts.bench.registry import get_suite
from lgmcts.bench.suite import index_of_task

SLOW_TASK_S = 10.0  # s: the cap on one task's plan time
OBJECT_BINS = ((0, 12), (13, 16), (17, 20), (21, 25))  # inclusive object-count bins

HEADER = ["split", "group", "method", "tasks", "success", "median plan s", "p95 plan s", "max plan s",
          f"> {SLOW_TASK_S:g} s", "mean actions", "mean witness", "mean lower bound", "actions / witness"]


def has_witness(records, tasks) -> bool:
    return any("witness_length" in tasks.get(r["task"], {}) for r in records)


def split_of(suite_id: str, index: int, cache: dict) -> str:
    """``"dev"`` or ``"test"``: the split of task ``index`` of ``suite_id`` (``cache``: a dict to reuse)."""
    if suite_id not in cache:
        cache[suite_id] = set(get_suite(suite_id).split("dev"))
    return "dev" if index in cache[suite_id] else "test"


def _bin(n: int | None) -> str:
    if n is None:
        return "objects ?"
    for lo, hi in OBJECT_BINS:
        if lo <= n <= hi:
            return f"objects {lo}-{hi}"
    return f"objects {n}"


def witness_table(records, tasks) -> tuple[list[str], list[list]]:
    """Rows per (split, group, method): group ``all``, each kind, each object-count bin."""
    cache: dict = {}
    by = defaultdict(list)
    for r in records:
        info = tasks.get(r["task"], {})
        if "witness_length" not in info or r["plan_ok"] is None:
            continue
        split = split_of(r["suite"], index_of_task(r["task"]), cache)
        kind = info.get("kind") or info.get("family") or "?"
        for group in ("all", f"kind {kind}", _bin(info.get("n_objects"))):
            by[(split, group, r["method"])].append((r, info))
    order = {"all": 0, "kind": 1, "objects": 2}
    rows = []
    for (split, group, method) in sorted(by, key=lambda k: (k[0], order[k[1].split()[0]], k[1], k[2])):
        items = by[(split, group, method)]
        pt = [r["plan_time_s"] for r, _ in items if r["plan_time_s"] is not None]
        ok = [(r, i) for r, i in items if r["failure"] is None and r["n_actions"] is not None]
        acts = [r["n_actions"] for r, _ in ok]
        wit = [i["witness_length"] for _, i in ok]
        lb = [i["lower_bound"] for _, i in ok if "lower_bound" in i]
        rows.append([split, group, method, len(items), f"{100.0 * len(ok) / len(items):.2f}%",
                     f"{np.median(pt):.3f}" if pt else "-", f"{np.percentile(pt, 95):.3f}" if pt else "-",
                     f"{max(pt):.2f}" if pt else "-", sum(t > SLOW_TASK_S for t in pt),
                     f"{np.mean(acts):.2f}" if acts else "-", f"{np.mean(wit):.2f}" if wit else "-",
                     f"{np.mean(lb):.2f}" if lb else "-",
                     f"{np.mean(np.array(acts) / np.array(wit)):.2f}" if acts else "-"])
    return HEADER, rows
