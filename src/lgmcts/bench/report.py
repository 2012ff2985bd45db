"""Reports of run directories: the paper's Table I and Table II, breakdowns, CSV, plots, gallery.

Definitions (every rate is over all recorded tasks of the suite and method):

* success: the record's ``failure`` is null (parsed, planned, executed or, with execution
  off, geometrically replayed, and the ground-truth goal holds). Table I uses it.
* SR_p: ``plan_ok`` true. SR_ep: ``exec_ok`` true ("n/a" when execution was off).
* goal match: ``goal_match`` true among parsed tasks. Sentence-BERT: share of parsed tasks in
  which the Sentence-BERT match (not an exact key) decided at least one goal's pattern.

Files written to ``OUT`` (default ``<first run dir>/report``): ``report.md``,
``table1.csv``, ``table2.csv``, ``witness.csv`` (clutter-v1), ``failures.csv``, and with plots ``success_vs_budget.png``,
``plan_time.png``, ``time_vs_objects.png``, ``gallery.png``.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from lgmcts.bench.breakdowns import has_witness, split_of, witness_table
from lgmcts.bench.results import TASKS_FILE, failure_class, read_jsonl, read_results
from lgmcts.bench.registry import get_suite
from lgmcts.bench.suite import index_of_task
from lgmcts.errors import BenchmarkError
from lgmcts.outputs import check_dir_writable, check_writable, make_dirs, write_atomic

GALLERY_SUCCESSES = 3  # successful examples in the gallery (per run)
PAPER_TABLE1 = {"StructDiffusion (paper)": {"line": 61.49, "circle": 81.41, "tower": 98.95, "dinner": 69.38},
                "LGMCTS (paper)": {"line": 95.99, "circle": 95.25, "tower": 100.0, "dinner": 100.0}}
PAPER_TABLE2 = {"LFSP (paper)": (100.0, 45.2), "PMCTS (paper)": (82.9, 74.1), "LGMCTS (paper)": (90.9, 79.2)}
# Row groups of Tables I and II, in this order: what each method is given and whose run it is.
OURS, GIVEN_POSES, ABLATION, QUOTED = "ours", "given ground-truth poses", "ablation", "quoted from the paper"
METHOD_KIND = {"lgmcts": OURS, "lfsp": OURS, "pmcts": GIVEN_POSES, "sequential": ABLATION}
KIND_ORDER = (OURS, GIVEN_POSES, ABLATION, QUOTED)
TABLE1_NOTE = (
    "Rows marked *ours*, *given ground-truth poses* and *ablation* are our runs on `structformer-v1`, our "
    "regeneration of the StructFormer families from seeds (not the StructFormer data set), graded by our own "
    "success checks. Rows *quoted from the paper* are copied from its Table I (the StructFormer test set, the "
    "authors' grading): they are context, not a like-for-like comparison. PMCTS is given the ground-truth "
    "poses, which is why the paper leaves it out of this table.")
TABLE2_NOTE = (
    "Rows marked *ours*, *given ground-truth poses* and *ablation* are our runs on `elgr-v1` and `elgr-v2`, our "
    "regenerations of ELGR-style tasks from seeds (elgr-v2: the same distribution, instructions worded as people "
    "type them), executed in our MuJoCo model and graded by our own checks. Rows *quoted "
    "from the paper* are copied from its Table II (its ELGR-Bench on VIMA): context, not a like-for-like "
    "comparison. PMCTS is given the ground-truth goal poses. `sequential` is our ablation, not a baseline of "
    "the paper: the same priors with no tree, no relocation and no unstacking, restarted until it has drawn "
    "as many poses as the search's iteration budget (the value of the tree, not of retrying).")


SPLITS_NOTE = (
    "Every suite has a development split (the first half of its indices; structformer-v1: of each family) and a "
    "test split (the second half); rows give the test split first. elgr-v1 and structformer-v1 were tuned on in "
    "the first wave, all of their tasks, so neither of their splits is held out; elgr-v2 and clutter-v1 were "
    "tuned on their development split only.")


def method_kind(method: str) -> str:
    """The row group of a method: ours, given ground-truth poses, ablation (unknown methods: ours)."""
    return METHOD_KIND.get(method, OURS)


def _by_kind(methods) -> list[str]:
    return sorted(methods, key=lambda m: (KIND_ORDER.index(method_kind(m)), m))


def _pct(values) -> str:
    vals = [v for v in values if v is not None]
    if not vals:
        return "n/a"
    return f"{100.0 * sum(bool(v) for v in vals) / len(vals):.2f}%"


REPORT_FILES = ("report.md", "table1.csv", "table2.csv", "failures.csv", "success_vs_budget.png", "plan_time.png",
                "time_vs_objects.png", "gallery.png")  # every file write_report may write into OUT


def _check_unique(recs: list[dict], run_dir) -> None:
    """One record per (task, method) in a run folder; duplicates would be counted twice."""
    seen, dups = set(), []
    for r in recs:
        key = (r.get("task"), r.get("method"))
        if key in seen:
            dups.append(key)
        seen.add(key)
    if dups:
        shown = ", ".join(f"{t} ({m})" for t, m in dups[:3])
        raise BenchmarkError(f"{Path(run_dir) / 'results.jsonl'} has {len(dups)} duplicate task record(s), "
                             f"e.g. {shown}: they would be counted twice.",
                             remedy="Keep one record per task and method (for example rerun into a new --out "
                                    "folder); two runs must not share a folder.")


def _load(run_dirs) -> tuple[list[dict], dict[str, dict], list[dict]]:
    records, tasks, runs = [], {}, []
    for d in run_dirs:
        recs = read_results(d)
        _check_unique(recs, d)
        records += recs
        for t in read_jsonl(Path(d) / TASKS_FILE):
            tasks[t["task"]] = t
        p = Path(d) / "run.json"
        raw = json.loads(p.read_text()) if p.exists() else {}
        runs += raw if isinstance(raw, list) else [raw]
    return records, tasks, runs


def _md_table(header: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _write_csv(path: Path, header: list[str], rows: list[list]) -> None:
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows(rows)
    write_atomic(path, buf.getvalue())


def _family(rec: dict, tasks: dict) -> str:
    info = tasks.get(rec["task"])
    if info and info.get("family"):
        return info["family"]
    return get_suite(rec["suite"]).family_of(index_of_task(rec["task"]))


SPLIT_ORDER = ("test", "dev")  # the test split is the headline; the development split stands beside it


def _splits(records) -> dict[int, str]:
    """``id(record) -> "dev" | "test"`` from each suite's own split."""
    cache: dict = {}
    return {id(r): split_of(r["suite"], index_of_task(r["task"]), cache) for r in records}


def table1(records, tasks) -> tuple[list[str], list[list]]:
    """Success per StructFormer family, method and split (paper Table I), with the paper's rows."""
    recs = [r for r in records if r["suite"].startswith("structformer")]
    split = _splits(recs)
    families = ["line", "circle", "tower", "dinner"]
    by = defaultdict(list)
    counts = Counter()
    for r in recs:
        by[(r["method"], split[id(r)], _family(r, tasks))].append(r["failure"] is None)
    for t in {r["task"]: _family(r, tasks) for r in recs}.values():
        counts[t] += 1
    header = ["rows", "method", "split"] + [f"{f} ({counts[f]})" for f in families]
    present = {(r["method"], split[id(r)]) for r in recs}
    rows = [[method_kind(m), m, sp] + [_pct(by[(m, sp, f)]) for f in families]
            for m in _by_kind({m for m, _ in present}) for sp in SPLIT_ORDER if (m, sp) in present]
    rows += [[QUOTED, name, "-"] + [f"{vals[f]:.2f}%" for f in families] for name, vals in PAPER_TABLE1.items()]
    return header, rows


def table2(records, suite_prefix: str = "elgr", tasks: dict | None = None) -> tuple[list[str], list[list]]:
    """SR_p and SR_ep per suite, method and split (paper Table II) with parse and plan statistics.

    "actions / lower bound" is the mean over planned tasks of the plan length divided by the
    task's lower bound (``tasks.jsonl``: :func:`lgmcts.planner.bounds.plan_lower_bound`; tasks
    with a bound of 0, already satisfied, are left out).
    """
    tasks = tasks or {}
    recs = [r for r in records if r["suite"].startswith(suite_prefix)]
    split = _splits(recs)
    header = ["rows", "suite", "method", "split", "tasks", "SR_p", "SR_ep", "success", "goal match", "Sentence-BERT",
              "mean actions", "actions / lower bound", "mean relocations", "mean unstack", "median plan s",
              "p90 plan s", "median exec s"]
    rows = []
    present = {(r["suite"], r["method"], split[id(r)]) for r in recs}
    order = sorted(present, key=lambda k: (k[0], KIND_ORDER.index(method_kind(k[1])), k[1], SPLIT_ORDER.index(k[2])))
    for suite, m, sp in order:
        rs = [r for r in recs if r["suite"] == suite and r["method"] == m and split[id(r)] == sp]
        head = [method_kind(m), suite, m, sp, len(rs)]
        if all(r["plan_ok"] is None for r in rs):
            rows.append(head + ["not run", "not run", "not run"] + ["-"] * 9)
            continue
        ok = [r for r in rs if r["plan_ok"]]
        pt = [r["plan_time_s"] for r in rs if r["plan_time_s"] is not None]
        et = [r["exec_time_s"] for r in rs if r["exec_time_s"] is not None]

        def mean(key):
            vals = [r[key] for r in ok if r[key] is not None]
            return f"{np.mean(vals):.2f}" if vals else "-"

        ratios = [r["n_actions"] / tasks[r["task"]]["lower_bound"] for r in ok
                  if r["n_actions"] is not None and (tasks.get(r["task"]) or {}).get("lower_bound")]
        rows.append(head + [_pct([r["plan_ok"] for r in rs]), _pct([r["exec_ok"] for r in rs]),
                            _pct([r["failure"] is None for r in rs]), _pct([r["goal_match"] for r in rs]),
                            _pct([r["embedding_goals"] > 0 if r.get("embedding_goals") is not None else None
                                  for r in rs]),
                            mean("n_actions"), f"{np.mean(ratios):.2f}" if ratios else "-",
                            mean("n_relocations"), mean("n_unstack"),
                            f"{np.median(pt):.3f}" if pt else "-", f"{np.percentile(pt, 90):.3f}" if pt else "-",
                            f"{np.median(et):.3f}" if et else "-"])
    if suite_prefix == "elgr":
        rows += [[QUOTED, "paper", name, "-", "-", f"{p:.1f}%", f"{e:.1f}%"] + ["-"] * 10
                 for name, (p, e) in PAPER_TABLE2.items()]
    return header, rows


def breakdown(records, tasks, key: str) -> tuple[list[str], list[list]]:
    """Success per method by ``key``: "family" or "start" (plain, crowded, stacked, both)."""
    recs = [r for r in records if r["suite"].startswith("elgr") and r["plan_ok"] is not None]

    def group(r):
        if key == "family":
            return _family(r, tasks)
        info = tasks.get(r["task"], {})
        c, s = bool(info.get("crowded")), bool(info.get("stacked"))
        return {(False, False): "plain", (True, False): "crowded", (False, True): "stacked"}.get((c, s), "both")

    groups = sorted({group(r) for r in recs})
    methods = sorted({r["method"] for r in recs})
    by = defaultdict(list)
    for r in recs:
        by[(r["method"], group(r))].append(r["failure"] is None)
    n = Counter(group(r) for r in recs if r["method"] == methods[0]) if methods else Counter()
    header = [key] + [f"{m} success" for m in methods]
    rows = [[f"{g} ({n[g]})"] + [_pct(by[(m, g)]) for m in methods] for g in groups]
    return header, rows


def failure_table(records) -> tuple[list[str], list[list]]:
    """Count of failure classes per (suite, method), with one example reason each."""
    rows = []
    by = defaultdict(list)
    for r in records:
        if r["failure"] is not None and r["plan_ok"] is not None:
            by[(r["suite"], r["method"], failure_class(r["failure"]))].append(r)
    for (suite, m, cls), rs in sorted(by.items(), key=lambda kv: (kv[0][0], kv[0][1], -len(kv[1]))):
        rows.append([suite, m, cls, len(rs), rs[0]["task"], rs[0]["failure"][:160]])
    return ["suite", "method", "class", "count", "example task", "example reason"], rows


def write_report(run_dirs, *, out_dir=None, markdown_path=None, command: str | None = None,
                 plots: bool = True, force: bool = False) -> str:
    """Write the report files and return the Markdown text (also printed by the CLI).

    Every output is checked before anything is written (:mod:`lgmcts.outputs`): existing report
    files are replaced only with ``force``, the runs' own files never.

    Raises:
        BenchmarkError: a missing or malformed run folder, duplicate task records.
        OutputError: an output that cannot or must not be written.
    """
    run_dirs = [Path(d) for d in run_dirs]
    records, tasks, runs = _load(run_dirs)
    out = Path(out_dir) if out_dir else run_dirs[0] / "report"
    inputs = [d / name for d in run_dirs for name in ("results.jsonl", TASKS_FILE, "run.json")]
    check_dir_writable(out)
    for name in REPORT_FILES:
        check_writable(out / name, inputs=inputs, force=force)
    if markdown_path:
        check_writable(markdown_path, inputs=inputs, force=force)
    make_dirs(out)
    parts = ["# Benchmark results", ""]
    if command:
        parts += ["Generated by:", "", "```", command, "```", ""]
    for run in runs:
        if run:
            subset = (f"{run.get('tasks')} task(s) from index {run.get('first')} in steps of {run.get('step')}"
                      if run.get("tasks") is not None else "")
            parts.append(f"- run: suite `{run.get('suite')}`, methods {run.get('methods')}, {subset}"
                         f"{' (resumed)' if run.get('resume') else ''}, settings `{json.dumps(run.get('config'))}`, "
                         f"workers {run.get('workers')}")
    parts.append("")
    parts += [SPLITS_NOTE, ""]
    parts += ["Success = the record has no failure (ground-truth goal holds after execution, or after geometric "
              "replay when execution is off). SR_p = a complete plan within the budget; SR_ep = executed in "
              "MuJoCo and the settled scene passes every ground-truth goal check.", ""]
    if any(r["suite"].startswith("structformer") for r in records):
        h, rows = table1(records, tasks)
        _write_csv(out / "table1.csv", h, rows)
        parts += ["## Table I: StructFormer-style families (structformer-v1)", "", _md_table(h, rows), "",
                  TABLE1_NOTE, ""]
    if any(r["suite"].startswith("elgr") for r in records):
        h, rows = table2(records, tasks=tasks)
        _write_csv(out / "table2.csv", h, rows)
        parts += ["## Table II: ELGR-style multi-pattern tasks (elgr-v1, elgr-v2)", "", _md_table(h, rows), "",
                  TABLE2_NOTE, ""]
        for suite_id in sorted({r["suite"] for r in records if r["suite"].startswith("elgr")}):
            for key in ("start", "family"):
                h, rows = breakdown([r for r in records if r["suite"] == suite_id], tasks, key)
                if rows:
                    parts += [f"### {suite_id} success by {key}", "", _md_table(h, rows), ""]
    if any(r["suite"].startswith("structformer") for r in records):
        h, rows = table2(records, "structformer", tasks=tasks)
        parts += ["### structformer-v1 plan statistics", "", _md_table(h, rows), ""]
    if has_witness(records, tasks):
        h, rows = witness_table(records, tasks)
        _write_csv(out / "witness.csv", h, rows)
        parts += ["## Suites with witness plans (clutter-v1): by split, kind and object count", "",
                  "Plan length over solved tasks against the witness plan (the scrambling moves reversed, an upper "
                  "bound on the shortest plan) and a lower bound (objects that must move); dev is the tuning split, "
                  "test the reported one.", "", _md_table(h, rows), ""]
    h, rows = failure_table(records)
    _write_csv(out / "failures.csv", h, rows)
    parts += ["## Failure classes", "", _md_table(h, rows) if rows else "No failures.", ""]
    if plots and records:
        from lgmcts.bench.plots import draw_plots  # deferred: matplotlib is slow to import; only when plots are asked for

        names = draw_plots(records, tasks, runs, run_dirs, out)
        parts += ["## Plots", ""] + [f"![{n}]({{img}}{n})" for n in names] + [""]
    text = "\n".join(parts)

    write_atomic(out / "report.md", text.replace("{img}", ""))
    if markdown_path:
        md = Path(markdown_path)
        make_dirs(md.parent)
        prefix = Path(os.path.relpath(out.resolve(), md.parent.resolve())).as_posix() + "/"
        write_atomic(md, text.replace("{img}", prefix))
    return text.replace("{img}", "")
