"""Plots of benchmark runs: success against iteration budget, plan times, gallery.

Matplotlib through :class:`matplotlib.figure.Figure` (no pyplot state). Success at budget
``B`` counts tasks whose plan was found within ``B`` iterations: the planner returns its
first solution and is deterministic, so one run at the largest budget gives the whole curve.
"""

from __future__ import annotations

import json
import textwrap
from collections import defaultdict
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from lgmcts.bench.results import failure_class
from lgmcts.bench.registry import get_suite
from lgmcts.bench.suite import index_of_task
from lgmcts.scene import Pose2D

GALLERY_MAX_ROWS = 10
GALLERY_SUCCESSES = 3


def _series(records):
    by = defaultdict(list)
    for r in records:
        if r["plan_ok"] is not None:
            by[f"{r['suite']} {r['method']}"].append(r)
    return dict(sorted(by.items()))


def _budget_plot(records, runs, path: Path) -> None:
    max_iter = max([int((run.get("config") or {}).get("max_iter", 10_000)) for run in runs] or [10_000])
    budgets = np.unique(np.round(np.logspace(0, np.log10(max_iter), 60)).astype(int))
    fig = Figure(figsize=(7, 4.2))
    ax = fig.subplots()
    for name, rs in _series(records).items():
        its = [r["iterations"] for r in rs]
        if all(i is None for i in its):
            continue
        solved = np.array([r["iterations"] for r in rs if r["plan_ok"] and r["iterations"] is not None])
        ax.plot(budgets, [100.0 * np.sum(solved <= b) / len(rs) for b in budgets], label=name)
    ax.set_xscale("log")
    ax.set_xlabel("iteration budget")
    ax.set_ylabel("SR_p (%)")
    ax.set_title("planning success against iteration budget")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    else:  # only methods without a search (sequential, lfsp): nothing to plot against the budget
        ax.text(0.5, 0.5, "no method with a search in these runs", ha="center", va="center", transform=ax.transAxes)
    fig.savefig(path, dpi=120, bbox_inches="tight")


def _time_plot(records, path: Path) -> None:
    fig = Figure(figsize=(7, 4.2))
    ax = fig.subplots()
    for name, rs in _series(records).items():
        t = np.array([r["plan_time_s"] for r in rs if r["plan_time_s"] is not None and r["plan_time_s"] > 0])
        if len(t):
            ax.hist(np.log10(t), bins=40, histtype="step", label=f"{name} (median {np.median(t) * 1e3:.0f} ms)")
    ax.set_xlabel("log10 plan time (s)")
    ax.set_ylabel("tasks")
    ax.set_title("plan time distribution")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120, bbox_inches="tight")


def _objects_plot(records, tasks, path: Path) -> None:
    fig = Figure(figsize=(7, 4.2))
    ax = fig.subplots()
    for name, rs in _series(records).items():
        pts = defaultdict(list)
        for r in rs:
            n = (tasks.get(r["task"]) or {}).get("n_objects")
            if n is not None and r["plan_time_s"] is not None:
                pts[n].append(r["plan_time_s"])
        if pts:
            ns = sorted(pts)
            ax.plot(ns, [np.median(pts[n]) for n in ns], marker="o", label=f"{name} median")
            ax.fill_between(ns, [np.percentile(pts[n], 10) for n in ns], [np.percentile(pts[n], 90) for n in ns],
                            alpha=0.15)
    ax.set_yscale("log")
    ax.set_xlabel("objects in the scene")
    ax.set_ylabel("plan time (s), median and 10-90%")
    ax.set_title("plan time against number of objects")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120, bbox_inches="tight")


def _gallery_examples(records, run_dirs):
    picks, seen = [], set()
    for r in records:
        if r["failure"] is None or r["plan_ok"] is None:
            continue
        key = (r["suite"], r["method"], failure_class(r["failure"]))
        if key not in seen:
            seen.add(key)
            picks.append(r)
    def has_final(r) -> bool:
        return any((Path(d) / "artifacts" / r["method"] / r["task"] / "final.scene.json").exists() for d in run_dirs)

    successes = [r for r in records if r["failure"] is None and has_final(r)][:GALLERY_SUCCESSES]
    return (successes + picks)[:GALLERY_MAX_ROWS]


def _lenient_final(start, path: Path):
    """The final scene of a failed run may be invalid (that is why it failed): apply its poses
    and supports to the start scene without validation, so it can still be drawn."""
    scene = start
    for o in json.loads(path.read_text()).get("objects", []):
        if scene.has(o["id"]):
            scene = scene.with_pose(o["id"], Pose2D.from_list(o["pose"]), o.get("on"))
    return scene


def _wrap(text: str, width: int = 70) -> str:
    return textwrap.fill(text, width)


def _gallery(records, run_dirs, path: Path) -> bool:
    from lgmcts.viz.scene_plot import draw_scene, new_figure  # deferred: viz sits above bench in the layering

    examples = _gallery_examples(records, run_dirs)
    if not examples:
        return False
    suite = get_suite(examples[0]["suite"])
    ws = suite.generate(index_of_task(examples[0]["task"])).scene.workspace
    fig, axes = new_figure(ws, ncols=2, nrows=len(examples), width_in=10.0)
    for row, r in enumerate(examples):
        task = get_suite(r["suite"]).generate(index_of_task(r["task"]))
        verdict = "success" if r["failure"] is None else r["failure"][:150]
        draw_scene(axes[row, 0], task.scene, title=_wrap(f"{r['task']} start: \"{task.instruction}\""), labels=True)
        final = None
        for d in run_dirs:
            p = Path(d) / "artifacts" / r["method"] / r["task"] / "final.scene.json"
            if p.exists():
                final = _lenient_final(task.scene, p)
                break
        if final is not None:
            draw_scene(axes[row, 1], final, goals=task.goals, title=_wrap(f"{r['method']}: {verdict}"), labels=True)
        else:  # no plan: show the ground-truth arrangement the method did not reach
            draw_scene(axes[row, 1], task.target, goals=task.goals,
                       title=_wrap(f"ground truth; {r['method']}: {verdict}"), labels=True)
        for ax in axes[row]:
            ax.title.set_fontsize(8)
    fig.subplots_adjust(hspace=0.75)
    fig.savefig(path, dpi=90, bbox_inches="tight")
    return True


def draw_plots(records, tasks, runs, run_dirs, out: Path) -> list[str]:
    """Write the plots into ``out``; returns their file names."""
    names = ["success_vs_budget.png", "plan_time.png", "time_vs_objects.png"]
    _budget_plot(records, runs, out / names[0])
    _time_plot(records, out / names[1])
    _objects_plot(records, tasks, out / names[2])
    if _gallery(records, run_dirs, out / "gallery.png"):
        names.append("gallery.png")
    return names
