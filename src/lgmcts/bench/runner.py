"""The evaluator: run a method over a suite locally (process pool) or on Dask, resumably.

Output directory layout::

    OUT/results.jsonl      one record per (task, method), fields of lgmcts.bench.results
    OUT/tasks.jsonl        one line per task: family, n_objects, crowded, stacked (for reports)
    OUT/run.json           every invocation's settings (suite, methods, budget, execute mode, tasks)
    OUT/artifacts/<method>/<task>/plan.json, final.scene.json
                           for every failed task and every ``GALLERY_EVERY``-th task (gallery)

Records are appended as tasks finish, so an interrupted run keeps what it did;
``resume=True`` skips (task, method) pairs already in ``results.jsonl``. A task that raises
becomes a failure record. Locally, ``workers > 1`` uses a process pool over the cores;
``dask="local"`` starts a ``distributed.LocalCluster`` on 127.0.0.1 and ``dask="tcp://..."``
connects to a scheduler; both go through the cluster's ``concurrent.futures`` executor and
write the same files.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from lgmcts.bench.methods import RunConfig, evaluate, get_method
from lgmcts.bench.results import RESULTS_FILE, TASKS_FILE, append_record, read_jsonl
from lgmcts.bench.suite import get_suite, task_id

GALLERY_EVERY = 250  # keep artifacts of every n-th task even when it succeeds
CHUNK_PER_WORKER = 4  # tasks in flight per worker
TASK_EXTRAS = ("kind", "witness_length", "lower_bound", "free_fraction")  # meta copied to tasks.jsonl when present


@dataclass(frozen=True)
class RunSummary:
    """What a run did: counts, successes, wall time (s)."""

    suite: str
    methods: tuple[str, ...]
    done: int
    skipped: int
    successes: int
    wall_time_s: float
    out_dir: str


def _save_artifacts(out_dir: Path, method: str, index: int, evaluation, suite_id: str) -> None:
    from lgmcts.planner import save_plan
    from lgmcts.scene import save_scene

    d = out_dir / "artifacts" / method / task_id(suite_id, index)
    d.mkdir(parents=True, exist_ok=True)
    if evaluation.plan is not None:
        save_plan(evaluation.plan, d / "plan.json")
    if evaluation.final_scene is not None:
        save_scene(evaluation.final_scene, d / "final.scene.json")


def evaluate_index(suite_id: str, index: int, methods: tuple[str, ...], config: RunConfig) -> list:
    """Generate task ``index`` and evaluate every method on it; picklable for workers.

    Returns ``[(task_info, evaluation), ...]``; never raises (generation errors become
    crash records).
    """
    from lgmcts.bench.methods import Evaluation
    from lgmcts.bench.results import make_record

    suite = get_suite(suite_id)
    try:
        task = suite.generate(index)
    except Exception as exc:  # noqa: BLE001
        info = {"task": task_id(suite_id, index), "family": suite.family_of(index)}
        return [(info, Evaluation(make_record(task=info["task"], suite=suite_id, method=m, plan_ok=False,
                                              failure=f"crash: generation: {type(exc).__name__}: {exc}")))
                for m in methods]
    info = {"task": task.id, "family": task.family, "n_objects": len(task.scene.objects),
            "crowded": task.meta.get("crowded"), "stacked": task.meta.get("stacked")}
    info.update({k: task.meta[k] for k in TASK_EXTRAS if k in task.meta})
    return [(info, evaluate(task, m, config)) for m in methods]


def _executor(workers: int, dask: str | None):
    """(executor, closer) for the requested back end; None executor: run inline."""
    if dask:
        from distributed import Client, LocalCluster

        if dask == "local":
            cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None)
            client = Client(cluster)

            def close():
                client.close()
                cluster.close()
        else:
            client = Client(dask)
            close = client.close
        return client.get_executor(pure=False), close
    if workers <= 1:
        return None, lambda: None
    import multiprocessing as mp

    ex = cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"))
    return ex, lambda: ex.shutdown(wait=True, cancel_futures=True)


def run_suite(suite_id: str, *, methods=("lgmcts",), out_dir, limit: int | None = None, indices=None,
              workers: int = 1, config: RunConfig | None = None, resume: bool = False, dask: str | None = None,
              progress: bool = True, split: str | None = None) -> RunSummary:
    """Evaluate ``methods`` on the first ``limit`` tasks of ``suite_id`` (or on ``indices``).

    Args:
        out_dir: run directory (created); see the module docstring for its files.
        workers: processes (local) or Dask workers (``dask="local"``); 1 runs inline.
        config: execution mode, budget, seed, LLM; default: the suite's execution mode.
        resume: skip (task, method) pairs already recorded in ``out_dir``.
        dask: None, "local", or a scheduler address "tcp://HOST:PORT".
        progress: draw a tqdm bar (tasks done, success so far, rate, ETA).
        split: ``dev`` or ``test``: with ``indices`` None, the split's first ``limit`` tasks;
            recorded in ``run.json`` either way.
    """
    suite = get_suite(suite_id)
    methods = tuple(methods)
    for m in methods:
        get_method(m)
    config = config or RunConfig(execute=suite.default_execute)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results_path, tasks_path = out / RESULTS_FILE, out / TASKS_FILE
    if indices is None and split is not None:
        indices = suite.split(split)[:limit]
    if indices is None:
        indices = range(min(limit, suite.size) if limit is not None else suite.size)
    indices = list(indices)
    done_pairs = set()
    if resume:
        done_pairs = {(r.get("task"), r.get("method")) for r in read_jsonl(results_path)}
    elif results_path.exists() and results_path.stat().st_size > 0:
        from lgmcts.errors import BenchmarkError

        raise BenchmarkError(f"{results_path} already has results.",
                             remedy="Pass --resume to continue that run, or choose a new --out directory.")
    known_tasks = {r.get("task") for r in read_jsonl(tasks_path)}
    todo = [(i, tuple(m for m in methods if (task_id(suite_id, i), m) not in done_pairs)) for i in indices]
    todo = [(i, ms) for i, ms in todo if ms]
    skipped = len(indices) - len(todo)
    history = []
    if (out / "run.json").exists():
        try:
            prev = json.loads((out / "run.json").read_text())
            history = prev if isinstance(prev, list) else [prev]
        except json.JSONDecodeError:
            history = []
    history.append({"suite": suite_id, "methods": list(methods), "config": asdict(config), "limit": limit,
                    "tasks": len(indices), "first": indices[0] if indices else None,
                    "step": (indices[1] - indices[0]) if len(indices) > 1 else 1, "resume": resume,
                    "split": split, "workers": workers, "dask": dask})
    (out / "run.json").write_text(json.dumps(history, indent=1) + "\n")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), desc=f"{suite_id} {'+'.join(methods)}", unit="task", dynamic_ncols=True)
    t0 = time.perf_counter()
    stats = {"n": 0, "ok": 0}

    def consume(index: int, items) -> None:
        for info, ev in items:
            rec = ev.record
            append_record(results_path, rec)
            if info["task"] not in known_tasks:
                append_record(tasks_path, info)
                known_tasks.add(info["task"])
            stats["n"] += 1
            stats["ok"] += rec["failure"] is None
            if rec["failure"] is not None or index % GALLERY_EVERY == 0:
                _save_artifacts(out, rec["method"], index, ev, suite_id)
        if bar is not None:
            bar.update(1)
            bar.set_postfix(success=f"{stats['ok']}/{stats['n']} ({100.0 * stats['ok'] / max(1, stats['n']):.1f}%)")

    executor, close = _executor(workers, dask)
    try:
        if executor is None:
            for i, ms in todo:
                consume(i, evaluate_index(suite_id, i, ms, config))
        else:
            in_flight: dict = {}
            queue = list(todo)
            cap = max(1, workers) * CHUNK_PER_WORKER
            while queue or in_flight:
                while queue and len(in_flight) < cap:
                    i, ms = queue.pop(0)
                    in_flight[executor.submit(evaluate_index, suite_id, i, ms, config)] = (i, ms)
                finished, _ = cf.wait(list(in_flight), return_when=cf.FIRST_COMPLETED)
                for fut in finished:
                    i, ms = in_flight.pop(fut)
                    try:
                        items = fut.result()
                    except Exception as exc:  # noqa: BLE001 - a dead worker: record, go on
                        from lgmcts.bench.methods import Evaluation
                        from lgmcts.bench.results import make_record

                        info = {"task": task_id(suite_id, i), "family": suite.family_of(i)}
                        items = [(info, Evaluation(make_record(task=info["task"], suite=suite_id, method=m,
                                                               plan_ok=False,
                                                               failure=f"crash: worker: {type(exc).__name__}: {exc}")))
                                 for m in ms]
                    consume(i, items)
    finally:
        close()
        if bar is not None:
            bar.close()
    return RunSummary(suite_id, methods, stats["n"], skipped, stats["ok"], time.perf_counter() - t0, str(out))


def default_workers() -> int:
    return max(1, (os.cpu_count() or 1))
