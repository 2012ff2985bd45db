"""``lgmcts bench generate|run|report|parse``: benchmark suites, evaluation and reports."""

from __future__ import annotations

import argparse

from lgmcts.cli import argtypes

SPLIT_HELP = ("only the development (dev) or the test split of the suite: dev = the first half of the indices, "
              "test = the second half (structformer-v1: the halves of each family); tune on dev, report test")


def register(subparsers) -> None:
    p = subparsers.add_parser("bench", help="generate benchmark tasks, evaluate methods, write reports",
                              description="Benchmarks of paper V (elgr-v1, structformer-v1) and clutter-v1 (issue 11).")
    sub = p.add_subparsers(dest="bench_command", metavar="SUBCOMMAND")

    g = sub.add_parser("generate", help="write the tasks of a suite as files")
    g.add_argument("suite", help="suite id: elgr-v1, elgr-v2, structformer-v1 or clutter-v1")
    g.add_argument("--split", choices=("dev", "test"), default=None, help=SPLIT_HELP)
    g.add_argument("--limit", type=argtypes.count, default=None, help="only the first N tasks (of the split, with --split)")
    g.add_argument("--out", required=True, help="directory; each task goes to OUT/<task id>/")
    g.add_argument("--force", action="store_true", help="replace task folders that exist already")
    g.set_defaults(func=_generate)

    r = sub.add_parser("run", help="evaluate methods on a suite (results.jsonl)")
    r.add_argument("suite")
    r.add_argument("--method", default="lgmcts",
                   help="lgmcts, pmcts, sequential, lfsp, or a comma-separated list (default lgmcts)")
    r.add_argument("--split", choices=("dev", "test"), default=None, help=SPLIT_HELP)
    r.add_argument("--start", type=argtypes.index, default=0,
                   help="skip the first N tasks (of the split, with --split) before --limit and --every: a part "
                        "of a split not looked at before, e.g. --split test --start 200 --limit 200")
    r.add_argument("--limit", type=argtypes.count, default=None, help="only the first N tasks (of the split, with --split)")
    r.add_argument("--every", type=argtypes.count, default=1,
                   help="only every k-th task, a deterministic subset (elgr-v1 cycles its 10 pattern pairs by "
                        "index: use a k coprime with 10, e.g. 3 or 7, to keep every pair)")
    r.add_argument("--workers", type=argtypes.workers, default=None, help="processes (default: the number of cores)")
    r.add_argument("--execute", choices=("gripper", "fast", "none"), default=None,
                   help="execution mode (default: the suite's, fast for elgr-v1, none for structformer-v1)")
    r.add_argument("--max-iter", type=argtypes.iterations, default=10_000,
                   help="planner iteration budget (default 10000)")
    r.add_argument("--seed", type=argtypes.seed, default=0, help="base seed of the tasks' random streams (default 0)")
    r.add_argument("--llm", default=None, help="model for the LLM parser (lgmcts) and for lfsp")
    r.add_argument("--base-url", default=None, help="OpenAI-compatible endpoint (default OPENAI_BASE_URL)")
    r.add_argument("--out", required=True, help="run directory")
    r.add_argument("--resume", action="store_true",
                   help="skip tasks already in OUT/results.jsonl (same suite and settings only)")
    r.add_argument("--dask", default=None, metavar="ADDRESS",
                   help="run on Dask: 'local' (a LocalCluster on 127.0.0.1) or tcp://HOST:PORT")
    r.add_argument("--perceive", choices=("none", "clean", "realistic", "labelled"), default="none",
                   help="methods see the true start scene (none, default) or the scene perceived from a render "
                        "of it, without (clean) or with (realistic) sensor noise, or realistic with names from a "
                        "simulated detector (labelled); success is judged on the true end")
    r.add_argument("--dask-timeout-s", type=argtypes.timeout_s, default=None, metavar="S",
                   help="how long to try reaching a tcp:// Dask scheduler (default 10 s)")
    r.add_argument("--no-progress", action="store_true",
                   help="no progress bar (there is none anyway when stderr is not a terminal)")
    r.set_defaults(func=_run)

    rep = sub.add_parser("report", help="tables, CSV, Markdown and plots of a run directory")
    rep.add_argument("run_dirs", nargs="+", metavar="DIR")
    rep.add_argument("--out", default=None, help="where to write report files (default DIR/report)")
    rep.add_argument("--markdown", default=None, help="also write the Markdown report to this path")
    rep.add_argument("--command", default=None, help="command line to quote in the Markdown report")
    rep.add_argument("--no-plots", action="store_true", help="tables only, no pictures")
    rep.add_argument("--force", action="store_true", help="replace report files that exist already")
    rep.set_defaults(func=_report)
    from lgmcts.cli import bench_parse  # `lgmcts bench parse` (its own module)
    bench_parse.register(sub)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _generate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from lgmcts.bench import get_suite, write_task
    from lgmcts.errors import OutputError
    from lgmcts.outputs import check_dir_writable

    suite = get_suite(args.suite)
    out = check_dir_writable(args.out)
    indices = _indices(suite, args.split, args.limit)
    from lgmcts.bench.suite import task_id

    existing = [task_id(suite.id, i) for i in indices if (out / task_id(suite.id, i)).exists()]
    if existing and not args.force:
        raise OutputError(f"refusing to overwrite {len(existing)} task folder(s) in {str(out)!r} "
                          f"(first: {existing[0]}).", remedy="Pass --force to regenerate them, or choose another --out.")
    for i in indices:
        write_task(suite.generate(i), Path(args.out))
    what = f" ({args.split} split)" if args.split else ""
    print(f"wrote {len(indices)} task(s) of {suite.id}{what} to {args.out}")
    return 0


def _indices(suite, split: str | None, limit: int | None, every: int = 1, start: int = 0) -> list[int]:
    """The task indices: the split (or the whole suite) from its ``start``-th, the first ``limit`` of
    those, every ``every``-th."""
    pool = suite.split(split) if split else list(range(suite.size))
    pool = pool[start:]
    if limit is not None:
        pool = pool[:max(0, limit)]
    return pool[::max(1, every)]


def _run(args: argparse.Namespace) -> int:
    import sys

    from lgmcts.bench import get_suite
    from lgmcts.bench.methods import RunConfig
    from lgmcts.bench.runner import DASK_TIMEOUT_S, RunInterrupted, default_workers, run_suite
    from lgmcts.errors import BenchmarkError

    suite = get_suite(args.suite)
    if args.dask_timeout_s is not None and not args.dask:
        raise BenchmarkError("--dask-timeout-s only applies with --dask.", remedy="Add --dask ADDRESS, or drop it.")
    config = RunConfig(execute=args.execute or suite.default_execute, max_iter=args.max_iter, seed=args.seed,
                       llm=args.llm, base_url=args.base_url, perceive=args.perceive)
    indices = _indices(suite, args.split, args.limit, args.every, args.start)
    methods = tuple(m.strip() for m in args.method.split(",") if m.strip())
    try:
        summary = run_suite(suite.id, methods=methods, out_dir=args.out, indices=indices, limit=args.limit,
                            workers=args.workers or default_workers(), config=config, resume=args.resume,
                            dask=args.dask, progress=not args.no_progress,
                            dask_timeout_s=args.dask_timeout_s or DASK_TIMEOUT_S, split=args.split)
    except RunInterrupted as exc:
        print(f"stopped by {exc}: the records written so far are kept in {args.out}; continue with --resume",
              file=sys.stderr)
        return 128 + exc.signum
    for note in summary.notes:
        print(f"note: {note}", file=sys.stderr)
    rate = 100.0 * summary.successes / max(1, summary.done)
    print(f"{summary.done} record(s) written, {summary.skipped} task(s) skipped (already done); "
          f"success {summary.successes}/{summary.done} ({rate:.1f}%) in {summary.wall_time_s:.1f} s -> {args.out}")
    return 0


def _report(args: argparse.Namespace) -> int:
    from lgmcts.bench.report import write_report

    text = write_report(args.run_dirs, out_dir=args.out, markdown_path=args.markdown, command=args.command,
                        plots=not args.no_plots, force=args.force)
    print(text)
    return 0
