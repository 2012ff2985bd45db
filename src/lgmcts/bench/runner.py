"""The evaluator: run a method over a suite locally (process pool) or on Dask, resumably.

Output directory layout::

    OUT/results.jsonl      one record per (task, method), fields of lgmcts.bench.results
    OUT/tasks.jsonl        one line per task: family, n_objects, crowded, stacked (for reports)
    OUT/run.json           every invocation's settings (suite, methods, budget, execute mode, tasks)
    OUT/artifacts/<method>/<task>/plan.json, final.scene.json
                           for every failed task and every ``GALLERY_EVERY``-th task (gallery)

Records are appended as tasks finish, so an interrupted run keeps what it did;
``resume=True`` skips (task, method) pairs already in ``results.jsonl``. The folder is locked
for the run (``OUT/.lock``, :mod:`lgmcts.bench.lock`); a resume must use the settings of the
run it continues (suite, execution mode, budget, seed, LLM: :func:`resume_mismatches`), and a
torn last line left by a killed run is cut off before anything is appended. SIGTERM stops the
workers at once and returns with the records so far (:class:`RunInterrupted`). A task that raises
becomes a failure record. Locally, ``workers > 1`` uses a process pool over the cores;
``dask="local"`` starts a ``distributed.LocalCluster`` on 127.0.0.1 and ``dask="tcp://..."``
connects to a scheduler; both go through the cluster's ``concurrent.futures`` executor and
write the same files.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import os
import signal
import sys
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from lgmcts.bench.lock import RunLock
from lgmcts.bench.methods import Evaluation, RunConfig, evaluate, get_method
from lgmcts.bench.results import RESULTS_FILE, TASKS_FILE, append_record, make_record, read_jsonl, repair_torn_tail
from lgmcts.bench.registry import get_suite
from lgmcts.bench.suite import task_id
from lgmcts.errors import BenchmarkError, LgmctsError, MissingDependencyError
from lgmcts.outputs import check_dir_writable, make_dirs, write_atomic

GALLERY_EVERY = 250  # keep artifacts of every n-th task even when it succeeds
CHUNK_PER_WORKER = 4  # tasks in flight per worker
TASK_EXTRAS = ("kind", "witness_length", "lower_bound", "free_fraction")  # meta copied to tasks.jsonl when present
DASK_TIMEOUT_S = 10.0  # s: how long to try reaching a Dask scheduler
RESUME_KEYS = ("execute", "max_iter", "seed", "llm", "base_url", "perceive")  # RunConfig fields a resume must keep


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by SIGTERM (or SIGINT); the records written so far are intact."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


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
    notes: tuple[str, ...] = ()


def _save_artifacts(out_dir: Path, method: str, index: int, evaluation, suite_id: str) -> None:
    from lgmcts.planner import save_plan  # deferred: `lgmcts bench report` needs no planner
    from lgmcts.scene import save_scene  # deferred with save_plan (only run directories that keep artifacts)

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
    if "lower_bound" not in info:  # every suite: the report compares plan lengths with it
        from lgmcts.planner.bounds import plan_lower_bound  # deferred: the planner only for runs

        try:
            info["lower_bound"] = plan_lower_bound(task.scene, task.goals)
        except LgmctsError:
            pass  # a goal the bound cannot read: the record is still made, without a bound
    return [(info, evaluate(task, m, config)) for m in methods]


def _executor(workers: int, dask: str | None, dask_timeout_s: float = DASK_TIMEOUT_S):
    """(executor, closer) for the requested back end; None executor: run inline."""
    if dask:
        try:
            from distributed import Client, LocalCluster  # deferred: Dask is slow to import and only --dask uses it
        except ImportError:
            raise MissingDependencyError("--dask needs the 'distributed' package.",
                                         remedy="pip install distributed, or run without --dask.") from None

        if dask == "local":
            cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None)
            client = Client(cluster)

            def close():
                client.close()
                cluster.close()
        else:
            try:
                client = Client(dask, timeout=dask_timeout_s)
            except (OSError, TimeoutError, ValueError) as exc:
                raise BenchmarkError(f"cannot reach the Dask scheduler at {dask!r} within {dask_timeout_s:g} s "
                                     f"({type(exc).__name__}: {str(exc)[:200]}).",
                                     remedy="Start the scheduler (`dask scheduler`), check the address, or give "
                                            "more time with --dask-timeout-s.") from None
            close = client.close
        return client.get_executor(pure=False), close
    if workers <= 1:
        return None, lambda: None
    import multiprocessing as mp  # deferred: only process-pool runs use it

    ex = cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"))

    def close(interrupted: bool = False) -> None:
        if interrupted:  # stop the workers now: tasks in flight are lost, records written are kept
            for proc in list((getattr(ex, "_processes", None) or {}).values()):
                proc.terminate()
        ex.shutdown(wait=not interrupted, cancel_futures=True)
        if interrupted:
            for proc in list((getattr(ex, "_processes", None) or {}).values()):
                proc.join(timeout=5)

    return ex, close


def resume_mismatches(previous: dict, suite_id: str, config: RunConfig) -> list[str]:
    """The settings in which a resume differs from the run it continues ("name: was X, now Y")."""
    diffs = []
    if previous.get("suite") != suite_id:
        diffs.append(f"suite: was {previous.get('suite')}, now {suite_id}")
    before, now = previous.get("config") or {}, asdict(config)
    for key in RESUME_KEYS:
        if key in before and before[key] != now[key]:
            diffs.append(f"{key}: was {before[key]!r}, now {now[key]!r}")
    return diffs


def _read_history(out: Path) -> list[dict]:
    p = out / "run.json"
    if not p.exists():
        return []
    try:
        prev = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise BenchmarkError(f"{p} is not readable JSON ({exc}).",
                             remedy="Restore it, or start a new run in another --out folder.") from None
    history = prev if isinstance(prev, list) else [prev]
    return [h for h in history if isinstance(h, dict)]


class _SignalsToInterrupt:
    """While active (main thread only), SIGTERM raises :class:`RunInterrupted` in the main thread."""

    def __enter__(self):
        self.previous = None
        if threading.current_thread() is threading.main_thread():
            def handler(signum, frame):
                raise RunInterrupted(signum)

            self.previous = signal.signal(signal.SIGTERM, handler)
        return self

    def __exit__(self, *exc) -> None:
        if self.previous is not None:
            signal.signal(signal.SIGTERM, self.previous)


def run_suite(suite_id: str, *, methods=("lgmcts",), out_dir, limit: int | None = None, indices=None,
              workers: int = 1, config: RunConfig | None = None, resume: bool = False, dask: str | None = None,
              progress: bool = True, dask_timeout_s: float = DASK_TIMEOUT_S,
              split: str | None = None) -> RunSummary:
    """Evaluate ``methods`` on the first ``limit`` tasks of ``suite_id`` (or on ``indices``).

    Args:
        out_dir: run directory (created); see the module docstring for its files.
        workers: processes (local) or Dask workers (``dask="local"``); 1 runs inline.
        config: execution mode, budget, seed, LLM; default: the suite's execution mode.
        resume: skip (task, method) pairs already recorded in ``out_dir``.
        dask: None, "local", or a scheduler address "tcp://HOST:PORT".
        progress: draw a tqdm bar (tasks done, success so far, rate, ETA); only when stderr is a
            terminal, so logs get no carriage returns.
        dask_timeout_s: how long to try reaching a ``tcp://`` scheduler (s).
        split: ``dev`` or ``test``: with ``indices`` None, the split's first ``limit`` tasks;
            recorded in ``run.json`` either way (a resume must keep it).

    Raises:
        BenchmarkError: unknown suite or method, a folder locked by another run, results
            without ``resume``, or a resume whose settings differ from the run's.
        RunInterrupted: on SIGTERM; the records written until then are complete lines.
    """
    suite = get_suite(suite_id)
    methods = tuple(methods)
    for m in methods:
        get_method(m)
    config = config or RunConfig(execute=suite.default_execute)
    if workers < 1:
        raise BenchmarkError(f"workers must be at least 1, got {workers}.", remedy="Give --workers 1 or more.")
    if indices is None and split is not None:
        indices = suite.split(split)[:limit]
    if indices is None:
        indices = range(min(limit, suite.size) if limit is not None else suite.size)
    indices = list(indices)
    out = Path(out_dir)

    make_dirs(check_dir_writable(out))
    with RunLock(out), _SignalsToInterrupt():
        return _run_locked(suite, methods, out, indices, limit, workers, config, resume, dask, progress,
                           dask_timeout_s, split)


def _run_locked(suite, methods, out: Path, indices: list[int], limit, workers: int, config: RunConfig,
                resume: bool, dask, progress: bool, dask_timeout_s: float, split: str | None) -> RunSummary:
    suite_id = suite.id
    results_path, tasks_path = out / RESULTS_FILE, out / TASKS_FILE
    history = _read_history(out)
    notes = []
    done_pairs = set()
    if resume:
        if history:
            diffs = resume_mismatches(history[-1], suite_id, config)
            if history[-1].get("split") != split:
                diffs.append(f"split: was {history[-1].get('split')}, now {split}")
            if diffs:
                raise BenchmarkError(f"--resume with other settings than the run in {str(out)!r}: "
                                     + "; ".join(diffs) + ".",
                                     remedy="Resume with the run's settings, or start a new run in another --out "
                                            "folder (mixing them would make the records incomparable).")
        for path in (results_path, tasks_path):
            note = repair_torn_tail(path)
            if note:
                notes.append(note)
        previous = read_jsonl(results_path)
        other = sorted({r.get("suite") for r in previous} - {suite_id}, key=str)
        if other:
            raise BenchmarkError(f"--resume of {suite_id} on {str(out)!r}, which holds records of {other}.",
                                 remedy="Resume with the run's suite, or choose another --out folder.")
        done_pairs = {(r.get("task"), r.get("method")) for r in previous}
    elif results_path.exists() and results_path.stat().st_size > 0:
        raise BenchmarkError(f"{results_path} already has results.",
                             remedy="Pass --resume to continue that run, or choose a new --out directory.")
    known_tasks = {r.get("task") for r in read_jsonl(tasks_path)}
    todo = [(i, tuple(m for m in methods if (task_id(suite_id, i), m) not in done_pairs)) for i in indices]
    todo = [(i, ms) for i, ms in todo if ms]
    skipped = len(indices) - len(todo)
    history.append({"suite": suite_id, "methods": list(methods), "config": asdict(config), "limit": limit,
                    "tasks": len(indices), "first": indices[0] if indices else None,
                    "step": (indices[1] - indices[0]) if len(indices) > 1 else 1, "resume": resume,
                    "split": split, "workers": workers, "dask": dask})

    write_atomic(out / "run.json", json.dumps(history, indent=1) + "\n")
    bar = None
    if progress and sys.stderr.isatty():
        from tqdm import tqdm  # deferred: only when a progress bar is asked for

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

    executor, close = _executor(workers, dask, dask_timeout_s)
    interrupted = False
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
                        info = {"task": task_id(suite_id, i), "family": suite.family_of(i)}
                        items = [(info, Evaluation(make_record(task=info["task"], suite=suite_id, method=m,
                                                               plan_ok=False,
                                                               failure=f"crash: worker: {type(exc).__name__}: {exc}")))
                                 for m in ms]
                    consume(i, items)
    except KeyboardInterrupt:
        interrupted = True
        raise
    finally:
        if executor is not None and not dask:
            close(interrupted)
        else:
            close()
        if bar is not None:
            bar.close()
    return RunSummary(suite_id, methods, stats["n"], skipped, stats["ok"], time.perf_counter() - t0, str(out),
                      tuple(notes))


def default_workers() -> int:
    return max(1, (os.cpu_count() or 1))
